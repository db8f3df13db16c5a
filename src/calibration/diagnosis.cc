// Why a model's residuals reject the noise model: each classic cause of a bad calibration
// tested on the data where it can be (pair_models.h, Diagnose).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "pair_models.h"
#include "rigcal/estimation/model_ax_b.h"
#include "rigcal/estimation/model_ax_yb.h"
#include "rigcal/data/frame_sync.h"
#include "rigcal/util/option_names.h"
#include "trust_gates.h"

namespace rigcal::internal {
namespace {

template <typename... Args>
std::string Fmt(const char* format, Args... args) {
  char buf[512];
  std::snprintf(buf, sizeof(buf), format, args...);
  return buf;
}

// chi2 / dof of a usable estimate that also passes the test at `alpha`; NaN when unusable.
struct Fit {
  double chi2_per_dof = std::numeric_limits<double>::quiet_NaN();
  bool passes = false;
  int num_rejected = 0;
};

Fit FitOf(const EstimationResult& e, double alpha) {
  Fit f;
  if (!e.IsUsable() || e.dof <= 0) return f;
  f.chi2_per_dof = e.chi2 / e.dof;
  f.num_rejected = static_cast<int>(e.rejected.size());
  f.passes = e.chi2 <= ChiSquareQuantile(e.dof, alpha) && 3 * e.rejected.size() <= e.used.size() + e.rejected.size();
  return f;
}

// Camera b's poses with frame ids moved by `shift` places in b's own frame order: the pose
// b had at frame index j is labelled with the id of frame j - shift, so that Model A pairs
// a's frame k with b's frame k + shift.
CameraBoardPoses ShiftFrames(const CameraBoardPoses& b, const CameraObservations& obs,
                             int shift) {
  std::map<std::string, int> index;
  for (size_t j = 0; j < obs.frames.size(); ++j) index[obs.frames[j].frame_id] = static_cast<int>(j);
  CameraBoardPoses out;
  out.camera_name = b.camera_name;
  for (const BoardPose& p : b.poses) {
    auto it = index.find(p.frame_id);
    if (it == index.end()) continue;
    const int target = it->second - shift;
    if (target < 0 || target >= static_cast<int>(obs.frames.size())) continue;
    BoardPose q = p;
    q.frame_id = obs.frames[target].frame_id;
    out.poses.push_back(q);
  }
  return out;
}

}  // namespace

std::string SynchronisationEvidence(const CameraState& a, const CameraState& b, int board,
                                    const CalibrateOptions& options, double chi2_per_dof) {
  int best_shift = 0;
  Fit best;
  for (int shift : {-2, -1, 1, 2}) {
    const CameraBoardPoses shifted = ShiftFrames(*b.poses, *b.observations, shift);
    const std::vector<PosePair> pairs = MakePosePairs(*a.poses, board, shifted, board);
    if (pairs.size() < 3) continue;
    const Fit f = FitOf(EstimateModelA(pairs, options.estimator_options), options.consistency_alpha);
    if (std::isfinite(f.chi2_per_dof) &&
        (!std::isfinite(best.chi2_per_dof) || f.chi2_per_dof < best.chi2_per_dof)) {
      best = f;
      best_shift = shift;
    }
  }
  if (best_shift == 0 || !(best.passes || best.chi2_per_dof < 0.1 * chi2_per_dof)) return "";
  char buf[400];
  std::snprintf(buf, sizeof(buf),
                "unsynchronised cameras: %s's frames appear offset by %+d frame(s) from %s's; "
                "pairing %s's frame k with %s's frame k%+d gives chi2/dof %.3g instead of "
                "%.3g%s. Fix the timestamps (or the trigger) and calibrate again",
                b.observations->camera_name.c_str(), best_shift,
                a.observations->camera_name.c_str(), a.observations->camera_name.c_str(),
                b.observations->camera_name.c_str(), best_shift, best.chi2_per_dof, chi2_per_dof,
                best.passes ? ", which passes the test" : "");
  return buf;
}

namespace {

// Model B on the first k and the last n - k measurements: the split where both halves fit
// on their own, as a sentence; empty when there is none.
std::string MovedBoardEvidence(const std::vector<PosePair>& pairs,
                               const FrameSynchronization& frames,
                               const CalibrateOptions& options) {
  const int n = static_cast<int>(pairs.size());
  constexpr int kMinSide = 4;
  if (n < 2 * kMinSide) return "";
  const int step = std::max(1, (n - 2 * kMinSide) / 16);
  int best_k = -1;
  double best_score = std::numeric_limits<double>::infinity();
  Fit best_first, best_second;
  for (int k = kMinSide; k <= n - kMinSide; k += step) {
    const std::vector<PosePair> first(pairs.begin(), pairs.begin() + k);
    const std::vector<PosePair> second(pairs.begin() + k, pairs.end());
    const Fit f1 = FitOf(EstimateModelB(first, options.estimator_options), options.consistency_alpha);
    const Fit f2 = FitOf(EstimateModelB(second, options.estimator_options), options.consistency_alpha);
    if (!f1.passes || !f2.passes) continue;
    // The split that explains the most measurements, then the best fit.
    const double score = 1e6 * (f1.num_rejected + f2.num_rejected) + f1.chi2_per_dof * k +
                         f2.chi2_per_dof * (n - k);
    if (score < best_score) best_score = score, best_k = k, best_first = f1, best_second = f2;
  }
  if (best_k < 0) return "";
  const std::string& before = frames.frame_ids.at(pairs[best_k - 1].frame);
  const std::string& after = frames.frame_ids.at(pairs[best_k].frame);
  char buf[400];
  std::snprintf(buf, sizeof(buf),
                "a board that moved during the recording: between frames %s and %s; the "
                "frames before agree with each other (chi2/dof %.3g), so do the frames after "
                "(%.3g), but not with each other. Keep the boards still, or calibrate each "
                "part on its own",
                before.c_str(), after.c_str(), best_first.chi2_per_dof, best_second.chi2_per_dof);
  return buf;
}

// The given intrinsics' fit to each camera's own board views, when it is poor.
std::string IntrinsicsEvidence(const CameraState& a, const CameraState& b) {
  std::string out;
  for (const CameraState* c : {&a, &b}) {
    if (!c->intrinsics_given || c->vo) continue;
    const double ratio = RmsOverExpected(*c->observations, *c->poses);
    if (!(ratio > 3.0)) continue;
    out += (out.empty() ? "" : "; ") +
           Fmt("the given intrinsics of %s fit its own board views with RMS %.3f px, "
               "%.1f x what the detector's corner sigma predicts",
               c->observations->camera_name.c_str(), c->poses->RmsPx(), ratio);
  }
  return out.empty() ? ""
                     : "wrong intrinsics: " + out + ". Calibrate them with the rig data (leave out " +
                           OptionName("CalibrateOptions::intrinsics") + ") or give the right file";
}

}  // namespace

int SharedBoard(const CameraState& a, const CameraState& b) {
  std::map<int, std::set<std::string>> fa, fb;
  for (const BoardPose& p : a.poses->poses) {
    if (p.IsUsable()) fa[p.board_id].insert(p.frame_id);
  }
  for (const BoardPose& p : b.poses->poses) {
    if (p.IsUsable()) fb[p.board_id].insert(p.frame_id);
  }
  int best = -1, best_n = 0;
  for (const auto& [board, frames] : fa) {
    auto it = fb.find(board);
    if (it == fb.end()) continue;
    int n = 0;
    for (const std::string& f : frames) n += it->second.count(f) > 0;
    if (n > best_n) best = board, best_n = n;
  }
  return best;
}

BoardCopySplit::BoardCopySplit(const TargetSet& original, const CameraState& b, int board_id) {
  int max_id = 0;
  for (const Board& board : original.boards()) max_id = std::max(max_id, board.id());
  copy_id = max_id + 1;
  targets = original.WithCopy(board_id, copy_id);
  observations = *b.observations;
  for (FrameObservations& f : observations.frames) {
    for (BoardObservation& o : f.result.boards) {
      if (o.board_id == board_id) o.board_id = copy_id;
    }
  }
  poses = *b.poses;
  for (BoardPose& p : poses.poses) {
    if (p.board_id == board_id) p.board_id = copy_id;
  }
  camera = b;
  camera.observations = &observations;
  camera.poses = &poses;
}

namespace {

// What one check concluded: causes the data show (`found`) and causes it cannot rule out.
struct Causes {
  std::vector<std::string> found, others;
};

// 1. Two prints with the same ids (Model A: one board id seen by both cameras).
void CheckBoardCopies(const std::string& na, const std::string& nb, int shared,
                      const PairEvidence& evidence, Causes* c) {
  if (evidence.copies_tested && evidence.copies_model_b_status == ModelStatus::kOk) {
    c->found.push_back(Fmt("two boards with the same ids: %s and %s see board %d in the same "
                           "frames, but their poses fit two static prints (Model B with one "
                           "print per camera passes the test, chi2/dof %.3g), not one board",
                           na.c_str(), nb.c_str(), shared, evidence.copies_model_b_chi2_per_dof));
    c->found.back() += "; declare it with " + OptionName("CalibrateOptions::board_copies") +
                       " per-camera, or give each print its own tagIdOffset";
  } else {
    c->others.push_back("two boards with the same ids (if each camera faces its own print of "
                        "board " + std::to_string(shared) +
                        ", run with " + OptionName("CalibrateOptions::board_copies") + " per-camera" +
                        (evidence.copies_tested ? "; here Model B with one print per camera does "
                                                  "not fit either"
                                                : "") +
                        ")");
  }
}

// 2. A board that moved, for Model B: tested on the board pair it used (the different boards
// with the most common frames).
void CheckMovedBoard(const CameraState& a, const CameraState& b, const CalibrateOptions& options,
                     Causes* c) {
  const CameraBoardPoses& pa = *a.poses;
  const CameraBoardPoses& pb = *b.poses;
  int best_p = -1, best_q = -1;
  size_t best_n = 0;
  std::set<int> boards_a, boards_b;
  for (const BoardPose& p : pa.poses) boards_a.insert(p.board_id);
  for (const BoardPose& p : pb.poses) boards_b.insert(p.board_id);
  for (int p : boards_a) {
    for (int q : boards_b) {
      if (p == q) continue;
      const size_t n = MakePosePairs(pa, p, pb, q).size();
      if (n > best_n) best_n = n, best_p = p, best_q = q;
    }
  }
  const std::string moved =
      best_p < 0 ? ""
                 : MovedBoardEvidence(MakePosePairs(pa, best_p, pb, best_q, a.frames),
                                      *a.frames, options);
  if (!moved.empty()) {
    c->found.push_back(moved);
  } else {
    c->others.push_back("a board that moved during the recording");
  }
}

// 4. Wrong intrinsics.
void CheckIntrinsics(const CameraState& a, const CameraState& b, Causes* c) {
  const std::string intrinsics = IntrinsicsEvidence(a, b);
  if (!intrinsics.empty()) {
    c->found.push_back(intrinsics);
  } else if (a.intrinsics_given || b.intrinsics_given) {
    // Given intrinsics are never refined: a wrong file shows only here.
    c->found.push_back("wrong intrinsics: the given intrinsics (" + OptionName("CalibrateOptions::intrinsics") +
                       ") are held fixed, and an error in them (a focal length a few percent "
                       "off) biases every pose; calibrate them with the rig data (leave out " +
                       OptionName("CalibrateOptions::intrinsics") + ") to check");
  } else {
    c->others.push_back("wrong intrinsics (see each camera's intrinsics status)");
  }
}

}  // namespace

void Diagnose(const TargetSet& targets, const CameraState& a, const CameraState& b,
              const CalibrateOptions& options, const PairEvidence& evidence, ModelReport* m) {
  (void)targets;
  const std::string na = a.observations->camera_name, nb = b.observations->camera_name;
  Causes c;
  const int shared = SharedBoard(a, b);
  if (m->model == ExtrinsicModel::kA && shared >= 0) CheckBoardCopies(na, nb, shared, evidence, &c);
  // 2. A board that moved (Models B and C rely on static boards).
  if (m->model == ExtrinsicModel::kB) {
    CheckMovedBoard(a, b, options, &c);
  } else if (m->model == ExtrinsicModel::kC) {
    c.others.push_back("a board that moved during the recording");
  }
  // 3. Unsynchronised cameras (every model, when the rig moves between frames).
  const std::string& sync = evidence.synchronisation;
  if (!sync.empty()) {
    c.found.insert(c.found.begin(), m->model == ExtrinsicModel::kA ? sync : sync + " (found by Model A's test)");
  } else {
    c.others.push_back("unsynchronised cameras (frames with the same name taken at different "
                       "instants)");
  }
  CheckIntrinsics(a, b, &c);
  m->diagnosis = c.found;
  for (const std::string& o : c.others) m->diagnosis.push_back("possible: " + o);
  if (!c.found.empty()) m->reason += "; most likely: " + c.found.front();
}

}  // namespace rigcal::internal
