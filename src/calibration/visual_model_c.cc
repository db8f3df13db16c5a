// Model C for a camera pair in which one camera's motions come from monocular
// visual odometry (it sees no board) and the other's from its board poses.
//
// The board camera ("metric", m) chooses the frame pairs, exactly as board
// odometry does on its own (ComputeBoardOdometry over the frames the VO
// localised); the VO camera's motions over the same frame pairs come with the
// joint covariance of its final bundle adjustment (VisualOdometryMotions).
// EstimateModelCWithScale then solves M_m X = X S(M_v) for X = T_m_v and the
// VO's scale. When the VO camera is the pair's camera a, X is inverted to the
// pair's T_a_b.
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "pair_models.h"
#include "trust_gates.h"
#include "rigcal/estimation/model_ax_xb_scaled.h"
#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/uncertainty/table1_prediction.h"

namespace rigcal::internal {
namespace {

// Relative sigma of the scale prior that makes the VO's joint motion covariance
// positive definite (in the VO's gauge the initial baseline is exact, so the
// joint covariance is singular along a global rescaling). Small, because the
// estimator's scale test and sigma read the motions' marginal covariances: a
// common rescaling noise of 1e-4 adds 1e-4 (relative) to sigma_scale, against
// the ~1e-3 the data gives.
constexpr double kVoScalePriorSigma = 1e-4;

// The board of `poses` with the most usable poses in the frames of `localised`.
int BestBoard(const CameraBoardPoses& poses, const std::map<std::string, int>& localised) {
  std::map<int, int> count;
  for (const BoardPose& p : poses.poses) {
    if (p.IsUsable() && localised.count(p.frame_id)) ++count[p.board_id];
  }
  int best = -1, best_n = 0;
  for (const auto& [board, n] : count) {
    if (n > best_n) best = board, best_n = n;
  }
  return best;
}

// What to do to make visual odometry work, by its failure.
std::string VoAdvice(const VisualOdometryResult& vo) {
  switch (vo.status) {
    case VoStatus::kNoTexture:
      return "Point the camera at textured surfaces (not blank walls, sky or an out-of-focus "
             "scene) a few metres away";
    case VoStatus::kNoParallax:
      return "Translate the rig as well as rotating it (a few centimetres between frames), so "
             "that the camera's view changes with depth";
    case VoStatus::kLost:
      return "Move the rig more slowly (a few degrees between frames) so that features can be "
             "tracked from frame to frame";
    default:
      return "Record at least two readable images";
  }
}

// The metric camera's poses of its best board in the frames the visual odometry localised.
CameraBoardPoses LocalisedBoardPoses(const CameraBoardPoses& metric,
                                     const VisualOdometryResult& vo, int* board) {
  std::map<std::string, int> localised;
  for (size_t i = 0; i < vo.frame_ids.size(); ++i) {
    if (vo.localised[i]) localised[vo.frame_ids[i]] = static_cast<int>(i);
  }
  *board = BestBoard(metric, localised);
  CameraBoardPoses common;
  common.camera_name = metric.camera_name;
  for (const BoardPose& p : metric.poses) {
    if (p.board_id == *board && p.IsUsable() && localised.count(p.frame_id)) {
      common.poses.push_back(p);
    }
  }
  return common;
}

// Takes the scaled estimate into the pair's report as T_a_b (inverted when the visual
// camera is a), with the VO scale in the message.
void AdoptScaledEstimate(const ScaledEstimationResult& r, bool vo_is_a,
                         const std::string& metric_name, const std::string& vo_name,
                         ModelReport* m) {
  if (r.IsUsable()) {
    m->scale = r.scale;
    m->sigma_scale = r.sigma_scale;
  }
  EstimationResult e = r.result;
  e.message += ". Scale of " + vo_name + "'s visual odometry: " +
               (r.IsUsable() ? std::to_string(r.scale) + " m per VO unit (sigma " +
                                   std::to_string(r.sigma_scale) + ")"
                             : std::string("not determined"));
  if (vo_is_a) {
    // The estimator's T_m_v is T_b_a; the pair wants T_a_b.
    if (e.IsUsable()) e.cov = InverseCovariance(e.T_a_b, e.cov);
    e.T_a_b = e.T_a_b.Inverse();
    e.T_a_b_closed_form = e.T_a_b_closed_form.Inverse();
    e.message += " (estimated as T_" + metric_name + "_" + vo_name + ", inverted)";
  }
  SetEstimate(std::move(e), m);
}

// Table I on the VO camera's motions brought to metres by the estimated scale.
TableIPrediction PredictScaledModelC(std::vector<MotionPair> motions, double scale,
                                     const Rigid3& T_m_v) {
  for (MotionPair& mp : motions) {
    mp.b.pose.translation *= scale;
    mp.b.cov.block<3, 3>(3, 3) *= scale * scale;
    mp.b.cov.block<3, 3>(0, 3) *= scale;
    mp.b.cov.block<3, 3>(3, 0) *= scale;
  }
  return PredictModelC(motions, T_m_v);
}

}  // namespace

ModelReport RunModelCVisual(const CameraState& ca, const CameraState& cb,
                            const CalibrateOptions& options) {
  ModelReport m;
  m.model = ExtrinsicModel::kC;
  m.method = "maximum likelihood on board odometry and monocular visual odometry, scale estimated";
  const std::string name_a = ca.poses->camera_name, name_b = cb.poses->camera_name;
  m.odometry = std::string(ca.vo ? "visual" : "board") + " (" + name_a + "), " +
               (cb.vo ? "visual" : "board") + " (" + name_b + ")";
  if (ca.vo && cb.vo) {
    m.status = ModelStatus::kNotApplicable;
    m.reason = "both cameras' motions come from monocular visual odometry, each with an unknown "
               "scale: metric extrinsics need one camera of the pair to see a board";
    return m;
  }
  const bool vo_is_a = ca.vo != nullptr;
  const CameraState& metric = vo_is_a ? cb : ca;
  const CameraState& visual = vo_is_a ? ca : cb;
  const VisualOdometryResult& vo = *visual.vo;
  const std::string vo_name = visual.poses->camera_name;
  if (!vo.IsUsable()) {
    m.status = ModelStatus::kUnobservable;
    m.reason = "no relative motions of " + vo_name + ": visual odometry " +
               VoStatusName(vo.status) + ": " + vo.message + ". " + VoAdvice(vo);
    return m;
  }
  int board = -1;
  const CameraBoardPoses common = LocalisedBoardPoses(*metric.poses, vo, &board);
  if (static_cast<int>(common.poses.size()) < kMinMotions + 1) {
    m.status = ModelStatus::kNotApplicable;
    m.reason = "fewer than 3 frames with a board pose in " + common.camera_name +
               " and a visual-odometry pose in " + vo_name + ": no relative motions";
    return m;
  }
  const CameraMotions board_motions = ComputeBoardOdometry(common, board, options.odometry_options,
                                                           metric.intrinsics_cov);
  VoMotionsOptions vo_options;
  vo_options.scale_sigma = kVoScalePriorSigma;
  const CameraMotions vo_motions = VisualOdometryMotions(vo, board_motions.frame_pairs, vo_options);
  m.num_measurements = static_cast<int>(board_motions.motions.size());
  if (vo_motions.motions.size() != board_motions.motions.size() ||
      m.num_measurements < kMinMotions) {
    m.status = ModelStatus::kNotApplicable;
    m.reason = "fewer than 2 relative motions seen by both cameras";
    return m;
  }
  std::vector<MotionPair> motions;
  std::vector<std::string> names;
  for (int k = 0; k < m.num_measurements; ++k) {
    MotionPair mp;
    mp.a = board_motions.motions[k];
    mp.b = vo_motions.motions[k];
    mp.from = k;
    mp.to = k;
    motions.push_back(mp);
    names.push_back(board_motions.frame_pairs[k].first + "->" + board_motions.frame_pairs[k].second);
    m.theta.push_back(RotationAngle(mp.a.pose));
  }
  MotionJointCovariance joint;
  joint.a = board_motions.joint_cov;
  joint.b = vo_motions.joint_cov;
  const ScaledEstimationResult r =
      EstimateModelCWithScale(motions, options.estimator_options, joint);
  const Rigid3 T_m_v = r.result.IsUsable() ? r.result.T_a_b : r.result.T_a_b_closed_form;
  AdoptScaledEstimate(r, vo_is_a, common.camera_name, vo_name, &m);
  ListRejected(names, &m);
  ApplyConsistencyGate(options, &m);
  if (std::isfinite(r.scale) && r.scale > 0.0) {
    m.prediction = PredictScaledModelC(motions, r.scale, T_m_v);
  }
  return m;
}

}  // namespace rigcal::internal
