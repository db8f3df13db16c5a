#include "pair_models.h"

#include <algorithm>
#include <map>
#include <set>

#include "rigcal/estimation/model_ax_b.h"
#include "rigcal/estimation/model_ax_xb.h"
#include "rigcal/estimation/model_ax_yb.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/pose/frame_sync.h"
#include "rigcal/uncertainty/table1_prediction.h"

namespace rigcal::internal {
namespace {

// Frames (ids) in which camera `c` has a usable pose of each board.
std::map<int, std::set<std::string>> UsableFramesByBoard(const CameraBoardPoses& c) {
  std::map<int, std::set<std::string>> frames;
  for (const BoardPose& p : c.poses) {
    if (p.IsUsable()) frames[p.board_id].insert(p.frame_id);
  }
  return frames;
}

int CountCommon(const std::set<std::string>& x, const std::set<std::string>& y) {
  int n = 0;
  for (const auto& f : x) n += y.count(f) > 0;
  return n;
}

ModelStatus StatusOf(const EstimationResult& e) {
  switch (e.status) {
    case EstimationStatus::kOk:
      return ModelStatus::kOk;
    case EstimationStatus::kUnobservable:
      return ModelStatus::kUnobservable;
    case EstimationStatus::kFailed:
      return ModelStatus::kFailed;
  }
  return ModelStatus::kFailed;
}

// The reason line of an unusable estimate: its diagnosis and advice.
std::string ReasonOf(const EstimationResult& e) {
  std::string r;
  for (const auto& d : e.observability.directions) r += (r.empty() ? "" : "; ") + d;
  if (r.empty()) r = e.message;
  if (!e.observability.advice.empty()) r += ". " + e.observability.advice;
  return r;
}

// Minimum number of measurements each model needs before it is attempted.
constexpr int kMinPosePairs = 1;
constexpr int kMinPosePairsB = 2;
constexpr int kMinMotions = 2;

ModelReport RunModelA(const CameraBoardPoses& a, const CameraBoardPoses& b,
                      const CalibrateOptions& options) {
  ModelReport m;
  m.model = 'A';
  const auto fa = UsableFramesByBoard(a), fb = UsableFramesByBoard(b);
  std::vector<PosePair> pairs;
  for (const auto& [board, frames] : fa) {
    if (fb.count(board) == 0) continue;
    std::vector<PosePair> p = MakePosePairs(a, board, b, board);
    pairs.insert(pairs.end(), p.begin(), p.end());
  }
  m.num_measurements = static_cast<int>(pairs.size());
  if (static_cast<int>(pairs.size()) < kMinPosePairs) {
    m.status = ModelStatus::kNotApplicable;
    m.reason = "the two cameras never see the same board in the same frame";
    return m;
  }
  m.estimate = EstimateModelA(pairs, options.estimator_options);
  m.status = StatusOf(m.estimate);
  if (m.status != ModelStatus::kOk) m.reason = ReasonOf(m.estimate);
  const Rigid3 X = m.estimate.IsUsable() ? m.estimate.T_a_b : m.estimate.T_a_b_closed_form;
  m.prediction = PredictModelA(pairs, X);
  return m;
}

ModelReport RunModelB(const CameraBoardPoses& a, const CameraBoardPoses& b,
                      const CalibrateOptions& options) {
  ModelReport m;
  m.model = 'B';
  const auto fa = UsableFramesByBoard(a), fb = UsableFramesByBoard(b);
  // The pair of different boards (a sees p, b sees q) with the most common frames.
  int best_p = -1, best_q = -1, best_n = 0;
  for (const auto& [p, frames_p] : fa) {
    for (const auto& [q, frames_q] : fb) {
      if (p == q) continue;
      const int n = CountCommon(frames_p, frames_q);
      if (n > best_n) best_p = p, best_q = q, best_n = n;
    }
  }
  if (best_n < kMinPosePairsB) {
    m.status = ModelStatus::kNotApplicable;
    m.reason = best_n == 0 ? "the cameras never see two different boards in the same frame"
                           : "only one frame in which each camera sees its own board";
    m.num_measurements = best_n;
    return m;
  }
  const std::vector<PosePair> pairs = MakePosePairs(a, best_p, b, best_q);
  m.num_measurements = static_cast<int>(pairs.size());
  m.estimate = EstimateModelB(pairs, options.estimator_options);
  m.status = StatusOf(m.estimate);
  if (m.status != ModelStatus::kOk) m.reason = ReasonOf(m.estimate);
  const Rigid3 X = m.estimate.IsUsable() ? m.estimate.T_a_b : m.estimate.T_a_b_closed_form;
  m.prediction = PredictModelB(pairs, X, m.estimate.T_w_v);
  m.theta = m.prediction.theta;
  return m;
}

ModelReport RunModelC(const CameraBoardPoses& a, const CameraBoardPoses& b,
                      const CalibrateOptions& options) {
  ModelReport m;
  m.model = 'C';
  const auto fa = UsableFramesByBoard(a), fb = UsableFramesByBoard(b);
  // The boards (any, equal or not) with the most frames seen by both cameras.
  int best_p = -1, best_q = -1, best_n = 0;
  for (const auto& [p, frames_p] : fa) {
    for (const auto& [q, frames_q] : fb) {
      const int n = CountCommon(frames_p, frames_q);
      if (n > best_n) best_p = p, best_q = q, best_n = n;
    }
  }
  if (best_n < kMinMotions + 1) {
    m.status = ModelStatus::kNotApplicable;
    m.reason = "fewer than 3 frames with board poses in both cameras: no relative motions";
    return m;
  }
  const ModelCInput in = MakeMotionPairs(a, best_p, b, best_q, options.odometry_options);
  m.num_measurements = static_cast<int>(in.motions.size());
  for (const MotionPair& mp : in.motions) m.theta.push_back(RotationAngle(mp.a.pose));
  if (m.num_measurements < kMinMotions) {
    m.status = ModelStatus::kNotApplicable;
    m.reason = "fewer than 2 relative motions";
    return m;
  }
  m.estimate = EstimateModelC(in.motions, options.estimator_options, in.joint);
  m.status = StatusOf(m.estimate);
  if (m.status != ModelStatus::kOk) m.reason = ReasonOf(m.estimate);
  const Rigid3 X = m.estimate.IsUsable() ? m.estimate.T_a_b : m.estimate.T_a_b_closed_form;
  m.prediction = PredictModelC(in.motions, X);
  return m;
}

}  // namespace

PairReport CalibratePair(const TargetSet& /*targets*/, const CameraBoardPoses& a,
                         const CameraBoardPoses& b, int index_a, int index_b,
                         const CalibrateOptions& options) {
  PairReport pair;
  pair.camera_a = index_a;
  pair.camera_b = index_b;
  pair.models = {RunModelA(a, b, options), RunModelB(a, b, options), RunModelC(a, b, options)};
  Recommend(options, &pair);
  return pair;
}

}  // namespace rigcal::internal
