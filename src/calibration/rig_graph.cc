#include "rig_graph.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <queue>
#include <set>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include "trust_gates.h"
#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/calibration/calibration_report.h"
#include "rigcal/rig/rig_bundle_adjustment.h"
#include "rigcal/util/option_names.h"

namespace rigcal::internal {

SourcedTransform Compose(const SourcedTransform& x, const SourcedTransform& y) {
  SourcedTransform out;
  out.T = x.T * y.T;
  out.J = x.J;
  const Matrix6d ad = Adjoint(x.T);
  for (const auto& [source, j] : y.J) {
    const Eigen::MatrixXd moved = ad * j;
    auto it = out.J.find(source);
    if (it == out.J.end()) {
      out.J.emplace(source, moved);
    } else {
      it->second += moved;
    }
  }
  return out;
}

SourcedTransform Inverse(const SourcedTransform& x) {
  SourcedTransform out;
  out.T = x.T.Inverse();
  const Matrix6d ad = -Adjoint(out.T);
  for (const auto& [source, j] : x.J) out.J.emplace(source, ad * j);
  return out;
}

Eigen::MatrixXd CrossCovariance(const SourcedTransform& x, const SourcedTransform& y,
                                const std::vector<Eigen::MatrixXd>& source_cov) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(6, 6);
  for (const auto& [source, jx] : x.J) {
    auto it = y.J.find(source);
    if (it != y.J.end()) c += jx * source_cov.at(source) * it->second.transpose();
  }
  return c;
}

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct UnionFind {
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int x) { return parent[x] == x ? x : parent[x] = Find(parent[x]); }
  bool Join(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return false;
    parent[std::max(a, b)] = std::min(a, b);
    return true;
  }
  std::vector<int> parent;
};

std::vector<int> ByWeight(const std::vector<double>& weights) {
  std::vector<int> order(weights.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int x, int y) { return weights[x] < weights[y]; });
  return order;
}

}  // namespace

std::vector<bool> SpanningForest(int n, const std::vector<std::pair<int, int>>& edges,
                                 const std::vector<double>& weights) {
  std::vector<bool> in(edges.size(), false);
  UnionFind uf(n);
  for (int k : ByWeight(weights)) {
    if (std::isfinite(weights[k]) && uf.Join(edges[k].first, edges[k].second)) in[k] = true;
  }
  return in;
}

std::vector<std::vector<int>> FundamentalCycles(int n, const std::vector<std::pair<int, int>>& edges,
                                                const std::vector<double>& weights,
                                                const std::vector<bool>& in_forest,
                                                std::vector<int>* closing) {
  std::vector<std::vector<int>> adjacent(n);
  for (size_t k = 0; k < edges.size(); ++k) {
    if (!in_forest[k]) continue;
    adjacent[edges[k].first].push_back(edges[k].second);
    adjacent[edges[k].second].push_back(edges[k].first);
  }
  std::vector<std::vector<int>> cycles;
  closing->clear();
  for (size_t k = 0; k < edges.size(); ++k) {
    if (in_forest[k] || !std::isfinite(weights[k])) continue;
    const auto [from, to] = edges[k];
    // Breadth-first path from -> to in the forest.
    std::vector<int> previous(n, -2);
    std::queue<int> queue;
    previous[from] = -1;
    queue.push(from);
    while (!queue.empty() && previous[to] == -2) {
      const int u = queue.front();
      queue.pop();
      for (int v : adjacent[u]) {
        if (previous[v] != -2) continue;
        previous[v] = u;
        queue.push(v);
      }
    }
    if (previous[to] == -2) continue;
    std::vector<int> path;
    for (int v = to; v != -1; v = previous[v]) path.push_back(v);
    std::reverse(path.begin(), path.end());
    cycles.push_back(path);
    closing->push_back(static_cast<int>(k));
  }
  return cycles;
}

namespace {

// Frame id -> board ids with a usable pose.
std::map<std::string, std::set<int>> BoardsByFrame(const CameraBoardPoses& poses) {
  std::map<std::string, std::set<int>> out;
  for (const BoardPose& p : poses.poses) {
    if (p.IsUsable()) out[p.frame_id].insert(p.board_id);
  }
  return out;
}

}  // namespace

void CountCovisibility(const std::vector<CameraState>& cameras, Eigen::MatrixXi* any_board,
                       Eigen::MatrixXi* common_board) {
  const int n = static_cast<int>(cameras.size());
  std::vector<std::map<std::string, std::set<int>>> frames(n);
  for (int i = 0; i < n; ++i) {
    if (cameras[i].poses != nullptr && cameras[i].vo == nullptr) {
      frames[i] = BoardsByFrame(*cameras[i].poses);
    }
  }
  any_board->setZero(n, n);
  common_board->setZero(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = i; j < n; ++j) {
      int any = 0, common = 0;
      for (const auto& [frame, boards] : frames[i]) {
        auto it = frames[j].find(frame);
        if (it == frames[j].end()) continue;
        ++any;
        for (int b : boards) {
          if (it->second.count(b)) {
            ++common;
            break;
          }
        }
      }
      (*any_board)(i, j) = (*any_board)(j, i) = any;
      (*common_board)(i, j) = (*common_board)(j, i) = common;
    }
  }
}

std::vector<std::pair<int, int>> CandidatePairs(const Eigen::MatrixXi& common_board,
                                                int max_partners) {
  const int n = static_cast<int>(common_board.rows());
  // Per camera its partners ranked by common-board frames (ties: the lower index first).
  std::vector<std::set<int>> best(n);
  for (int a = 0; a < n; ++a) {
    std::vector<int> partners;
    for (int b = 0; b < n; ++b) {
      if (b != a && common_board(a, b) >= 2) partners.push_back(b);
    }
    std::stable_sort(partners.begin(), partners.end(),
                     [&](int x, int y) { return common_board(a, x) > common_board(a, y); });
    if (static_cast<int>(partners.size()) > max_partners) partners.resize(max_partners);
    best[a].insert(partners.begin(), partners.end());
  }
  std::vector<std::pair<int, int>> pairs;
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (b == a + 1 || (n >= 3 && (best[a].count(b) || best[b].count(a)))) {
        pairs.emplace_back(a, b);
      }
    }
  }
  return pairs;
}

namespace {

// What the graph stage works on: the edges with their estimates.
struct Graph {
  int n = 0;
  std::vector<std::pair<int, int>> ends;  // per edge (a, b), a < b
  std::vector<double> weights;            // s_t, or inf without a model
  std::vector<const ModelReport*> model;  // the recommended model, or nullptr
};

// The edge's estimate as the transform mapping its other end into camera `to`.
Rigid3 EdgeTransform(const Graph& g, int k, int to) {
  const Rigid3& T_a_b = g.model[k]->estimate.T_a_b;
  return to == g.ends[k].first ? T_a_b : T_a_b.Inverse();
}

// The same with the edge's error as source `source` (covariance: the estimate's, on T_a_b).
SourcedTransform EdgeSourced(const Graph& g, int k, int to, int source) {
  SourcedTransform e;
  e.T = g.model[k]->estimate.T_a_b;
  e.J.emplace(source, Eigen::MatrixXd::Identity(6, 6));
  return to == g.ends[k].first ? e : Inverse(e);
}

std::string CamName(const CalibrationReport& report, int i) { return report.cameras.at(i).name; }

RigEdgeReport MakeEdge(const CalibrationReport& report, int pair_index) {
  const PairReport& p = report.pairs[pair_index];
  RigEdgeReport e;
  e.camera_a = p.camera_a;
  e.camera_b = p.camera_b;
  e.pair = pair_index;
  e.model = p.recommended;
  const ModelReport* m = p.Recommended();
  if (m != nullptr) {
    const EstimationResult& est = m->estimate;
    const double st = std::sqrt(TranslationCovariance(est.T_a_b, est.cov).trace());
    e.sigma_t_m = std::isfinite(st) ? st : kInf;
    e.sigma_rot_deg = std::sqrt(est.cov.topLeftCorner<3, 3>().trace()) * kRadToDeg;
    e.predicted_sigma_xi_m = m->prediction.sigma_xi_norm;
  }
  return e;
}

// Initial T_cam_root per camera by breadth-first search over the forest from each tree's
// lowest camera; root[i] names that camera.
void InitialTransforms(const Graph& g, const std::vector<bool>& in_forest, std::vector<Rigid3>* T,
                       std::vector<int>* root) {
  T->assign(g.n, Rigid3::Identity());
  root->assign(g.n, -1);
  for (int r = 0; r < g.n; ++r) {
    if ((*root)[r] >= 0) continue;
    (*root)[r] = r;
    std::queue<int> queue;
    queue.push(r);
    while (!queue.empty()) {
      const int u = queue.front();
      queue.pop();
      for (size_t k = 0; k < g.ends.size(); ++k) {
        if (!in_forest[k]) continue;
        const auto [a, b] = g.ends[k];
        if (a != u && b != u) continue;
        const int v = a == u ? b : a;
        if ((*root)[v] >= 0) continue;
        (*root)[v] = r;
        (*T)[v] = EdgeTransform(g, static_cast<int>(k), v) * (*T)[u];
        queue.push(v);
      }
    }
  }
}

// A joint pixel-level adjustment of cameras linked by board views.
struct Joint {
  std::vector<int> members;  // camera indices, the lowest first (the adjustment's camera 0)
  RigBundleAdjustmentResult result;
  int source = -1;  // error source of its extrinsics
};

// Runs the joint adjustment of `members`; returns whether it is usable, with `why` when not.
bool RunJoint(const CalibrationInput& input, const std::vector<CameraState>& cameras,
              const std::vector<Rigid3>& T_init, const std::vector<double>& camera_rms,
              bool rigid_evidence, Joint* joint, std::string* why) {
  std::vector<Camera> cams;
  std::vector<CameraObservations> obs;
  RigBundleAdjustmentOptions ro;
  RigInitialGuess guess;
  const Rigid3 T_root_inv = T_init[joint->members[0]].Inverse();
  for (int m : joint->members) {
    cams.push_back(*cameras[m].camera);
    obs.push_back(*cameras[m].observations);
    ro.refine_intrinsics.push_back(!cameras[m].intrinsics_given);
    guess.T_cam_cam0.push_back(T_init[m] * T_root_inv);
    guess.board_poses.push_back(cameras[m].poses);
  }
  // Static boards fixed to each other when a pair's Model B says so (boards seen by different
  // cameras in the same frames then link them); else each board's pose per frame.
  std::vector<BoardTopology> topologies = {BoardTopology::kIndependent};
  if (rigid_evidence && input.targets.NumBoards() > 1) {
    topologies = {BoardTopology::kRigid, BoardTopology::kIndependent};
  }
  for (BoardTopology topology : topologies) {
    ro.board_topology = topology;
    joint->result = RunRigBundleAdjustment(cams, obs, input.targets, guess, ro);
    const RigBundleAdjustmentResult& r = joint->result;
    if (!r.IsUsable()) {
      *why = r.message;
      continue;
    }
    // The rig model must fit about as well as each camera's own board poses do.
    std::string misfit;
    for (size_t i = 0; i < joint->members.size(); ++i) {
      const double own = camera_rms[joint->members[i]];
      if (r.cameras[i].rms_px > 1.5 * std::max(own, 0.05) + 0.05) {
        char buf[160];
        std::snprintf(buf, sizeof(buf), "%s's RMS is %.2f px in the joint adjustment, %.2f px alone",
                      r.cameras[i].camera_name.c_str(), r.cameras[i].rms_px, own);
        misfit += (misfit.empty() ? "" : "; ") + std::string(buf);
      }
    }
    if (misfit.empty()) return true;
    *why = std::string("boards ") + BoardTopologyName(topology) + ": " + misfit;
  }
  return false;
}

std::string JointSummary(const CalibrationReport& report, const Joint& j) {
  std::string names;
  for (int m : j.members) names += (names.empty() ? "" : ", ") + CamName(report, m);
  const RigBundleAdjustmentResult& r = j.result;
  bool refined = false;
  for (const RigCameraResult& c : r.cameras) refined |= c.intrinsics_refined;
  char buf[320];
  std::snprintf(buf, sizeof(buf),
                "%s: %d frames, %d corners (%d rejected), RMS %.3f px, chi2/dof %.2f, boards "
                "%s, intrinsics %s",
                names.c_str(), r.num_frames_used, r.num_corners_used, r.num_corners_rejected,
                r.rms_px, r.chi2_per_dof, r.boards.empty() ? "independent" : "rigid",
                refined ? "refined" : "fixed");
  return buf;
}

// Why camera k is not connected, and what data would connect it.
std::string Disconnected(const CalibrationReport& report, int k) {
  const RigReport& rig = report.rig;
  std::string s = CamName(report, k) + " is not connected to the reference " +
                  CamName(report, rig.reference_camera) + ":";
  bool any = false;
  for (const PairReport& p : report.pairs) {
    if (p.camera_a != k && p.camera_b != k) continue;
    const int other = p.camera_a == k ? p.camera_b : p.camera_a;
    if (!rig.cameras[other].connected) continue;
    std::string cause = p.recommendation;
    for (const ModelReport& m : p.models) {
      if (m.status != ModelStatus::kNotApplicable && !m.reason.empty()) {
        cause = std::string("Model ") + ExtrinsicModelName(m.model) + " " + ModelStatusName(m.status) + ": " + m.reason;
        break;
      }
    }
    s += std::string(any ? ";" : "") + " with " + CamName(report, other) + " no model is usable (" +
         cause + ")";
    any = true;
  }
  int shared = 0;
  for (int j = 0; j < report.rig.covisibility.rows(); ++j) {
    if (j != k && rig.cameras[j].connected) shared += rig.covisibility(k, j);
  }
  if (!any) s += " no pair with a connected camera could be estimated";
  s += "; it sees a board in " + std::to_string(rig.covisibility(k, k)) +
       " frames and shares one with a connected camera in " + std::to_string(shared) +
       ". To connect it, record frames in which it "
       "and a connected camera see the same board (Model A), or move the rig with rotations "
       "about at least two axes while it sees a static board or, with " +
       OptionName("CalibrateOptions::odometry") + " auto, a textured scene (Models B and C)";
  return s;
}

// Each fundamental cycle of the initialisation forest, composed from the pairs' estimates.
void CheckCycles(const Graph& g, const std::vector<bool>& in_forest, RigReport* rig) {
  std::vector<int> closing;
  const std::vector<std::vector<int>> cycles =
      FundamentalCycles(g.n, g.ends, g.weights, in_forest, &closing);
  std::map<std::pair<int, int>, int> edge_of;
  for (size_t k = 0; k < g.ends.size(); ++k) {
    if (g.model[k] != nullptr) edge_of[g.ends[k]] = static_cast<int>(k);
  }
  const double threshold = ChiSquareQuantile(6, 0.0027);
  for (size_t c = 0; c < cycles.size(); ++c) {
    const std::vector<int>& nodes = cycles[c];
    std::vector<Eigen::MatrixXd> cov;
    SourcedTransform T;  // maps c0 into c0
    for (size_t i = 0; i < nodes.size(); ++i) {
      const int u = nodes[i], v = nodes[(i + 1) % nodes.size()];
      const int k = i + 1 == nodes.size() ? closing[c] : edge_of.at({std::min(u, v), std::max(u, v)});
      T = Compose(T, EdgeSourced(g, k, u, static_cast<int>(cov.size())));
      cov.push_back(g.model[k]->estimate.cov);
    }
    const Eigen::MatrixXd C = CrossCovariance(T, T, cov);
    const Vector6d xi = LogSE3(T.T);
    RigCycleReport r;
    r.cameras = nodes;
    r.rotation_deg = xi.head<3>().norm() * kRadToDeg;
    r.translation_m = T.T.translation.norm();
    r.sigma_rotation_deg = std::sqrt(C.topLeftCorner(3, 3).trace()) * kRadToDeg;
    r.sigma_translation_m = std::sqrt(TranslationCovariance(T.T, Matrix6d(C)).trace());
    r.mahalanobis2 = xi.dot(Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(C).solve(
        Eigen::VectorXd(xi)));
    r.threshold = threshold;
    r.flagged = !(r.mahalanobis2 <= threshold);
    rig->cycles.push_back(r);
  }
}

// The graph stage of a rig of three or more cameras, step by step (BuildGraphRig below).
class GraphRig {
 public:
  GraphRig(const CalibrationInput& input, const CalibrateOptions& options,
           const std::vector<CameraState>& cameras, const std::vector<bool>& uses_vo,
           CalibrationReport* report)
      : input_(input), options_(options), cameras_(cameras), uses_vo_(uses_vo), report_(*report),
        rig_(report->rig), joint_of_(cameras.size(), -1), T_(cameras.size()) {
    g_.n = static_cast<int>(cameras.size());
    for (const RigEdgeReport& e : rig_.edges) {
      g_.ends.emplace_back(e.camera_a, e.camera_b);
      g_.weights.push_back(e.model ? e.sigma_t_m : kInf);
      g_.model.push_back(report_.pairs[e.pair].Recommended());
    }
  }

  void Solve(std::vector<bool>* intrinsics_adopted) {
    in_forest_ = SpanningForest(g_.n, g_.ends, g_.weights);
    for (size_t k = 0; k < rig_.edges.size(); ++k) rig_.edges[k].in_tree = in_forest_[k];
    InitialTransforms(g_, in_forest_, &T_init_, &tree_root_);
    for (const std::vector<int>& group : LinkedGroups()) RunGroup(group);
    MarkAttachments();
    ComposeFromReference();
    FillPoses();
    for (int i = 0; i < g_.n; ++i) {
      if (!rig_.cameras[i].connected) rig_.diagnosis.push_back(Disconnected(report_, i));
    }
    CheckCycles(g_, in_forest_, &rig_);
    AdoptJointIntrinsics(intrinsics_adopted);
    char buf[96];
    std::snprintf(buf, sizeof(buf), "camera graph over %d cameras: ", g_.n);
    rig_.method = std::string(buf) +
                  (rig_.joint_run ? "joint pixel-level adjustment of the cameras linked by board "
                                    "views, the others attached through their best pair"
                                  : "cameras joined through their best pairs (spanning tree)");
  }

 private:
  // Cameras linked by board views (a pair with Model A or B usable), two or more per group;
  // rigid_evidence_ marks the cameras of pairs whose Model B (static boards) is usable.
  std::vector<std::vector<int>> LinkedGroups() {
    UnionFind linked(g_.n);
    rigid_evidence_.assign(g_.n, false);
    for (const PairReport& p : report_.pairs) {
      if (uses_vo_[p.camera_a] || uses_vo_[p.camera_b] || !p.board_copies.empty()) continue;
      const ModelReport* a = p.Model(ExtrinsicModel::kA);
      const ModelReport* b = p.Model(ExtrinsicModel::kB);
      const bool a_ok = a != nullptr && a->status == ModelStatus::kOk;
      const bool b_ok = b != nullptr && b->status == ModelStatus::kOk;
      if (!a_ok && !b_ok) continue;
      linked.Join(p.camera_a, p.camera_b);
      if (b_ok) rigid_evidence_[p.camera_a] = rigid_evidence_[p.camera_b] = true;
    }
    std::map<int, std::vector<int>> groups;
    for (int i = 0; i < g_.n; ++i) groups[linked.Find(i)].push_back(i);
    std::vector<std::vector<int>> out;
    for (auto& [root, members] : groups) {
      if (members.size() >= 2) out.push_back(std::move(members));
    }
    return out;
  }

  // One joint adjustment; its extrinsics become an error source, or a note says why not.
  void RunGroup(const std::vector<int>& members) {
    std::vector<double> camera_rms(g_.n);
    for (int i = 0; i < g_.n; ++i) camera_rms[i] = report_.cameras[i].reprojection_rms_px;
    bool same_tree = true, rigid = false;
    for (int m : members) {
      same_tree &= tree_root_[m] == tree_root_[members[0]];
      rigid |= rigid_evidence_[m];
    }
    Joint joint;
    joint.members = members;
    std::string why = "its cameras are not connected by estimated pairs";
    if (!same_tree ||
        !RunJoint(input_, cameras_, T_init_, camera_rms, rigid, &joint, &why)) {
      std::string names;
      for (int m : members) names += (names.empty() ? "" : ", ") + CamName(report_, m);
      rig_.notes.push_back("joint adjustment of " + names + " not used (" + why +
                           "): these cameras are joined through their pairs' estimates");
      return;
    }
    rig_.joint_run = true;
    rig_.joint_summary += (rig_.joint_summary.empty() ? "" : "; ") + JointSummary(report_, joint);
    for (const RigRejectedView& v : joint.result.rejected_views) {
      rig_.joint_rejected_views.push_back(CamName(report_, members[v.camera]) + " " + v.frame_id +
                                          ": board " + std::to_string(v.board_id) + ", " +
                                          v.reason);
    }
    joint.source = static_cast<int>(source_cov_.size());
    source_cov_.push_back(joint.result.extrinsics_cov);
    for (int m : members) joint_of_[m] = static_cast<int>(joints_.size());
    joints_.push_back(std::move(joint));
  }

  // The most informative edges joining the parts (joint groups, single cameras).
  void MarkAttachments() {
    UnionFind parts(g_.n);
    for (int i = 0; i < g_.n; ++i) {
      if (joint_of_[i] >= 0) parts.Join(i, joints_[joint_of_[i]].members[0]);
    }
    for (int k : ByWeight(g_.weights)) {
      if (std::isfinite(g_.weights[k]) && parts.Join(g_.ends[k].first, g_.ends[k].second)) {
        rig_.edges[k].attaches = true;
      }
    }
  }

  // T_cam_root of `cam`'s joint group, its error the group's source.
  SourcedTransform MemberTransform(int cam) const {
    SourcedTransform s;
    const Joint& j = joints_[joint_of_[cam]];
    const int i = static_cast<int>(std::find(j.members.begin(), j.members.end(), cam) -
                                   j.members.begin());
    if (i == 0) return s;
    s.T = j.result.cameras[i].T_cam_cam0;
    Eigen::MatrixXd select = Eigen::MatrixXd::Zero(6, 6 * (j.members.size() - 1));
    select.block(0, 6 * (i - 1), 6, 6).setIdentity();
    s.J.emplace(j.source, select);
    return s;
  }

  // T_[cam] is known: the rest of its joint group follows.
  void Settle(int cam) {
    if (joint_of_[cam] < 0) return;
    const SourcedTransform T_root_ref = Compose(Inverse(MemberTransform(cam)), *T_[cam]);
    for (int m : joints_[joint_of_[cam]].members) {
      if (m == cam) continue;
      T_[m] = Compose(MemberTransform(m), T_root_ref);
      rig_.cameras[m].via = "joint adjustment";
    }
    rig_.cameras[cam].via = cam == rig_.reference_camera ? "reference" : "joint adjustment";
  }

  // T_cam_ref with its error sources for every camera reachable from the reference through
  // joint groups and attaching edges.
  void ComposeFromReference() {
    T_[rig_.reference_camera] = SourcedTransform();
    rig_.cameras[rig_.reference_camera].via = "reference";
    Settle(rig_.reference_camera);
    for (bool progress = true; progress;) {
      progress = false;
      for (size_t k = 0; k < rig_.edges.size(); ++k) {
        if (!rig_.edges[k].attaches) continue;
        const auto [a, b] = g_.ends[k];
        if (T_[a].has_value() == T_[b].has_value()) continue;
        const int known = T_[a] ? a : b, unknown = T_[a] ? b : a;
        const int source = static_cast<int>(source_cov_.size());
        source_cov_.push_back(g_.model[k]->estimate.cov);
        T_[unknown] =
            Compose(EdgeSourced(g_, static_cast<int>(k), unknown, source), *T_[known]);
        Settle(unknown);
        rig_.cameras[unknown].via = CamName(report_, known) + " -> " + CamName(report_, unknown) +
                                    " (Model " + std::string(ExtrinsicModelName(*rig_.edges[k].model)) + ")" +
                                    (joint_of_[unknown] >= 0 ? ", then the joint adjustment" : "");
        progress = true;
      }
    }
  }

  // Per camera T_cam_ref and its covariance; the joint covariance when all are connected.
  void FillPoses() {
    for (int i = 0; i < g_.n; ++i) {
      RigCameraPose& c = rig_.cameras[i];
      c.connected = T_[i].has_value();
      if (!c.connected) continue;
      c.T_cam_ref = T_[i]->T;
      c.cov = CrossCovariance(*T_[i], *T_[i], source_cov_);
    }
    if (!rig_.AllConnected()) return;
    std::vector<int> others;
    for (int i = 0; i < g_.n; ++i) {
      if (i != rig_.reference_camera) others.push_back(i);
    }
    rig_.cov = Eigen::MatrixXd::Zero(6 * others.size(), 6 * others.size());
    for (size_t x = 0; x < others.size(); ++x) {
      for (size_t y = 0; y < others.size(); ++y) {
        rig_.cov.block(6 * x, 6 * y, 6, 6) =
            CrossCovariance(*T_[others[x]], *T_[others[y]], source_cov_);
      }
    }
  }

  // The joint adjustment's intrinsics are the ones consistent with the rig written.
  void AdoptJointIntrinsics(std::vector<bool>* adopted) {
    for (const Joint& j : joints_) {
      for (size_t i = 0; i < j.members.size(); ++i) {
        const RigCameraResult& r = j.result.cameras[i];
        if (!r.intrinsics_refined) continue;
        CameraReport& cam = report_.cameras[j.members[i]];
        cam.camera = r.camera;
        cam.reprojection_rms_px = r.rms_px;
        cam.params_sigma.clear();
        for (int p = 0; p < r.intrinsics_cov.rows(); ++p) {
          cam.params_sigma.push_back(std::sqrt(r.intrinsics_cov(p, p)));
        }
        (*adopted)[j.members[i]] = true;
      }
    }
  }

  const CalibrationInput& input_;
  const CalibrateOptions& options_;
  const std::vector<CameraState>& cameras_;
  const std::vector<bool>& uses_vo_;
  CalibrationReport& report_;
  RigReport& rig_;
  Graph g_;
  std::vector<bool> in_forest_, rigid_evidence_;
  std::vector<Rigid3> T_init_;
  std::vector<int> tree_root_;
  std::vector<Joint> joints_;
  std::vector<int> joint_of_;                  // camera -> index into joints_, or -1
  std::vector<Eigen::MatrixXd> source_cov_;    // error sources: joint groups, attaching edges
  std::vector<std::optional<SourcedTransform>> T_;  // T_cam_ref, once reached
};

}  // namespace

void BuildRig(const CalibrationInput& input, const CalibrateOptions& options,
              const std::vector<CameraState>& cameras, const std::vector<bool>& uses_vo,
              const Eigen::MatrixXi& any_board, const Eigen::MatrixXi& common_board,
              CalibrationReport* report, std::vector<bool>* intrinsics_adopted) {
  const int n = static_cast<int>(cameras.size());
  RigReport& rig = report->rig;
  rig = RigReport();
  intrinsics_adopted->assign(n, false);
  rig.covisibility = common_board;
  rig.cameras.assign(n, RigCameraPose());
  rig.cameras[0].connected = true;
  rig.cameras[0].via = "reference";
  for (size_t k = 0; k < report->pairs.size(); ++k) {
    const PairReport& p = report->pairs[k];
    rig.edges.push_back(MakeEdge(*report, static_cast<int>(k)));
    rig.edges.back().covisible_frames = any_board(p.camera_a, p.camera_b);
    rig.edges.back().common_board_frames = common_board(p.camera_a, p.camera_b);
  }
  if (n == 1) {
    rig.method = "one camera: intrinsics only";
    return;
  }
  if (n == 2) {
    rig.method = "two cameras: the pair's recommended model";
    const ModelReport* m = report->pairs.empty() ? nullptr : report->pairs[0].Recommended();
    if (m == nullptr) return;
    rig.edges[0].in_tree = rig.edges[0].attaches = true;
    RigCameraPose& c = rig.cameras[1];
    c.connected = true;
    c.T_cam_ref = ToCnCnm1(m->estimate);
    c.cov = ToCnCnm1Covariance(m->estimate);
    c.via = CamName(*report, 0) + " -> " + CamName(*report, 1) + " (Model " +
            ExtrinsicModelName(m->model) + ")";
    rig.cov = c.cov;
    return;
  }
  GraphRig(input, options, cameras, uses_vo, report).Solve(intrinsics_adopted);
}

}  // namespace rigcal::internal
