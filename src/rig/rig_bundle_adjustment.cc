#include "rigcal/rig/rig_bundle_adjustment.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <queue>
#include <set>
#include <tuple>

#include <Eigen/QR>

#include <ceres/loss_function.h>
#include <ceres/solver.h>

#include "rig_problem.h"
#include "rigcal/geometry/se3_manifold.h"
#include "rigcal/data/frame_sync.h"
#include "rigcal/estimation/solver_termination.h"
#include "rigcal/camera/reprojection_error.h"
#include "rigcal/rig/cost_functions/rig_reprojection_cost.h"

namespace rigcal {
namespace internal {

int RigView::NumUsedCorners() const {
  int n = 0;
  for (const RigCorner& c : corners) n += c.used ? 1 : 0;
  return n;
}

Rigid3 RigProblemData::CamFromBoard(const RigView& view) const {
  Rigid3 T = UnpackRigid3(T_cam_cam0[view.camera].data()) * UnpackRigid3(poses[view.pose].data());
  if (topology == BoardTopology::kRigid) T = T * UnpackRigid3(T_ref_board[view.board].data());
  return T;
}

Eigen::Vector2d RigProblemData::Residual(const RigView& view, const RigCorner& corner) const {
  Eigen::Vector2d pixel;
  if (!cameras[view.camera].Project(CamFromBoard(view) * corner.point_in_board, &pixel)) {
    return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  return pixel - corner.pixel;
}

std::vector<bool> ActivePoses(const RigProblemData& data) {
  std::vector<bool> active(data.poses.size(), false);
  for (const RigView& v : data.views) {
    if (v.used) active[v.pose] = true;
  }
  return active;
}

std::vector<bool> ActiveCameras(const RigProblemData& data) {
  std::vector<bool> active(data.num_cameras, false);
  for (const RigView& v : data.views) {
    if (v.used) active[v.camera] = true;
  }
  return active;
}

std::vector<bool> ActiveBoards(const RigProblemData& data) {
  std::vector<bool> active(data.T_ref_board.size(), false);
  for (const RigView& v : data.views) {
    if (v.used && data.board_estimated[v.board]) active[v.board] = true;
  }
  return active;
}

int RigProblemData::NumFreeParameters() const {
  int n = 0;
  const std::vector<bool> p = ActivePoses(*this), c = ActiveCameras(*this), b = ActiveBoards(*this);
  n += 6 * static_cast<int>(std::count(p.begin(), p.end(), true));
  n += 6 * static_cast<int>(std::count(b.begin(), b.end(), true));
  for (int k = 0; k < num_cameras; ++k) {
    if (!c[k]) continue;
    if (k > 0) n += 6;
    if (refine_intrinsics[k]) n += static_cast<int>(cameras[k].params.size());
  }
  return n;
}

int RigProblemData::NumUsedCorners() const {
  int n = 0;
  for (const RigView& v : views) n += v.used ? v.NumUsedCorners() : 0;
  return n;
}

int AddRigResiduals(RigProblemData& data, double huber_loss_px, ceres::Manifold* se3_manifold,
                    ceres::Problem* problem) {
  int count = 0;
  const bool rigid = data.topology == BoardTopology::kRigid;
  for (const RigView& view : data.views) {
    if (!view.used) continue;
    const int k = view.camera;
    const bool with_extrinsic = k != 0;
    const bool with_board = rigid && data.board_estimated[view.board];
    double* intrinsics = data.cameras[k].params.data();
    double* extrinsic = data.T_cam_cam0[k].data();
    double* pose = data.poses[view.pose].data();
    double* board = data.T_ref_board[view.board].data();
    for (const RigCorner& corner : view.corners) {
      if (!corner.used) continue;
      const double sigma = data.CornerSigma(view, corner);
      ceres::LossFunction* loss =
          huber_loss_px > 0.0 ? new ceres::HuberLoss(huber_loss_px / sigma) : nullptr;
      VisitCameraModel(data.cameras[k].model_id, [&](auto model) {
        using Model = decltype(model);
        const Eigen::Vector2d& u = corner.pixel;
        const Eigen::Vector3d& p = corner.point_in_board;
        if (!with_extrinsic && !with_board) {
          problem->AddResidualBlock(RigReprojectionCost<Model, 1>::Create(u, p, sigma), loss,
                                    intrinsics, pose);
        } else if (with_extrinsic && !with_board) {
          problem->AddResidualBlock(RigReprojectionCost<Model, 2>::Create(u, p, sigma), loss,
                                    intrinsics, extrinsic, pose);
        } else if (!with_extrinsic && with_board) {
          problem->AddResidualBlock(RigReprojectionCost<Model, 2>::Create(u, p, sigma), loss,
                                    intrinsics, pose, board);
        } else {
          problem->AddResidualBlock(RigReprojectionCost<Model, 3>::Create(u, p, sigma), loss,
                                    intrinsics, extrinsic, pose, board);
        }
      });
      ++count;
    }
    problem->SetManifold(pose, se3_manifold);
    if (with_extrinsic) problem->SetManifold(extrinsic, se3_manifold);
    if (with_board) problem->SetManifold(board, se3_manifold);
    if (!data.refine_intrinsics[k]) {
      problem->SetParameterBlockConstant(intrinsics);
    } else {
      SetCameraModelBounds(problem, data.cameras[k].model_id, intrinsics);
    }
  }
  return count;
}

}  // namespace internal

namespace {

using internal::RigCorner;
using internal::RigProblemData;
using internal::RigView;

// Per-board-index estimate of T_cam0_board in one frame from the best view (most corners).
std::map<int, Rigid3> FrameBoardPoses(const RigProblemData& data, int frame) {
  std::map<int, std::pair<int, Rigid3>> best;
  for (const RigView& v : data.views) {
    if (!v.used || v.frame != frame) continue;
    const int n = v.NumUsedCorners();
    auto it = best.find(v.board);
    if (it != best.end() && it->second.first >= n) continue;
    best[v.board] = {n, UnpackRigid3(data.T_cam_cam0[v.camera].data()).Inverse() *
                            v.T_cam_board_pnp};
  }
  std::map<int, Rigid3> out;
  for (const auto& [b, entry] : best) out[b] = entry.second;
  return out;
}

// kRigid: initial T_ref_board of boards without a given one, by breadth-first search from the
// reference over boards seen in the same frames. Returns the names of unreachable boards.
std::string InitializeBoards(const TargetSet& targets, const RigInitialGuess& initial,
                             RigProblemData* data) {
  const int num_boards = targets.NumBoards();
  std::vector<bool> known(num_boards, false);
  known[data->reference_board] = true;
  for (int b = 0; b < num_boards; ++b) {
    auto it = initial.T_ref_board.find(targets.board(b).id());
    if (it != initial.T_ref_board.end() && b != data->reference_board) {
      data->T_ref_board[b] = PackRigid3(it->second);
      known[b] = true;
    }
  }
  std::vector<std::map<int, Rigid3>> per_frame(data->frame_ids.size());
  for (size_t f = 0; f < per_frame.size(); ++f) per_frame[f] = FrameBoardPoses(*data, f);
  for (bool progress = true; progress;) {
    progress = false;
    for (int b = 0; b < num_boards; ++b) {
      if (known[b]) continue;
      std::vector<Rigid3> estimates;
      for (const auto& frame : per_frame) {
        auto it_b = frame.find(b);
        if (it_b == frame.end()) continue;
        for (const auto& [other, T_cam0_other] : frame) {
          if (!known[other]) continue;
          estimates.push_back(UnpackRigid3(data->T_ref_board[other].data()) *
                              T_cam0_other.Inverse() * it_b->second);
          break;
        }
      }
      if (estimates.empty()) continue;
      data->T_ref_board[b] = PackRigid3(MeanSE3(estimates));
      known[b] = true;
      progress = true;
    }
  }
  std::string missing;
  for (int b = 0; b < num_boards; ++b) {
    bool observed = false;
    for (const RigView& v : data->views) observed = observed || (v.used && v.board == b);
    if (observed && !known[b]) missing += (missing.empty() ? "" : ", ") +
                                          std::to_string(targets.board(b).id());
  }
  return missing;
}


std::vector<bool> ExpandRefineFlags(const std::vector<bool>& flags, int num_cameras) {
  if (flags.empty()) return std::vector<bool>(num_cameras, false);
  if (flags.size() == 1) return std::vector<bool>(num_cameras, flags[0]);
  RIGCAL_CHECK_EQ(static_cast<int>(flags.size()), num_cameras)
      << "RigBundleAdjustmentOptions::refine_intrinsics needs 0, 1 or one entry per camera";
  return flags;
}

// The problem's cameras, flags, initial extrinsics and its frame table (frame ids in natural
// order; returns the index of each id).
std::map<std::string, int> InitializeProblem(const std::vector<Camera>& cameras,
                                             const std::vector<CameraObservations>& observations,
                                             const TargetSet& targets,
                                             const RigInitialGuess& initial,
                                             const RigBundleAdjustmentOptions& options,
                                             RigProblemData* data) {
  const int n = static_cast<int>(cameras.size());
  data->num_cameras = n;
  data->topology = options.board_topology;
  data->noise_model = options.noise_model;
  data->cameras = cameras;
  data->refine_intrinsics = ExpandRefineFlags(options.refine_intrinsics, n);
  for (const Board& board : targets.boards()) data->board_ids.push_back(board.id());
  data->T_cam_cam0.resize(n);
  for (int k = 0; k < n; ++k) {
    data->T_cam_cam0[k] = PackRigid3(k == 0 ? Rigid3::Identity() : initial.T_cam_cam0[k]);
  }
  // The frame table of the pose level (data/frame_sync.h): every camera's frame ids, once,
  // in natural order.
  data->frame_ids = SynchronizeFrames(observations).frame_ids;
  std::map<std::string, int> frame_index;
  for (size_t f = 0; f < data->frame_ids.size(); ++f) frame_index[data->frame_ids[f]] = f;
  return frame_index;
}

// Camera k's usable views (a known board, enough corners, a usable initial pose; the others
// go to `rejected` with the reason) and its initial pixel sigma.
void AddCameraViews(int k, const CameraObservations& observations,
                    const TargetSet& targets, const RigInitialGuess& initial,
                    const RigBundleAdjustmentOptions& options,
                    const std::map<std::string, int>& frame_index, RigProblemData* data,
                    std::vector<RigRejectedView>* rejected) {
  const CameraBoardPoses& poses = *initial.board_poses[k];
  std::vector<double> rms;
  for (const FrameObservations& f : observations.frames) {
    for (const BoardObservation& b : f.result.boards) {
      RigRejectedView reject{k, f.frame_id, b.board_id, "", 0.0};
      int board_index = -1;
      for (int i = 0; i < targets.NumBoards(); ++i) {
        if (targets.board(i).id() == b.board_id) board_index = i;
      }
      if (board_index < 0) {
        reject.reason = "board id not in the target set";
        rejected->push_back(reject);
        continue;
      }
      if (b.NumCorners() < options.min_corners_per_view) {
        reject.reason = "too few corners (" + std::to_string(b.NumCorners()) + " < " +
                        std::to_string(options.min_corners_per_view) + ")";
        rejected->push_back(reject);
        continue;
      }
      const BoardPose* pose = poses.Find(f.frame_id, b.board_id);
      if (pose == nullptr || !pose->HasPose() || pose->quality == BoardPoseQuality::kFlipped) {
        reject.reason = std::string("initial pose: ") +
                        (pose ? BoardPoseQualityName(pose->quality) : "missing");
        rejected->push_back(reject);
        continue;
      }
      RigView view;
      view.camera = k;
      view.frame = frame_index.at(f.frame_id);
      view.board = board_index;
      view.T_cam_board_pnp = pose->T_cam_board;
      for (const CornerObservation& c : b.corners) {
        view.corners.push_back({c.pixel, c.point_in_board, c.sigma_px, true});
      }
      data->views.push_back(view);
      rms.push_back(pose->rms_px);
    }
  }
  double mean_square = 0.0;
  for (double r : rms) mean_square += r * r;
  data->sigma_px.push_back(rms.empty() ? options.fixed_sigma_px
                                       : std::sqrt(mean_square / rms.size()));
  if (options.noise_model == PixelNoiseModel::kFixed) data->sigma_px[k] = options.fixed_sigma_px;
  data->sigma_px[k] = std::max({data->sigma_px[k], options.min_residual_sigma_px, 1e-6});
}

// The reference board (the one cam0 sees most, else the most seen, unless the options name
// one) and, for rigid boards, the others' initial transforms. An error message, or "".
std::string ChooseReferenceBoard(const TargetSet& targets, const RigInitialGuess& initial,
                                 const RigBundleAdjustmentOptions& options, RigProblemData* data) {
  const int num_boards = targets.NumBoards();
  std::vector<int> corners_per_board(num_boards, 0), cam0_corners(num_boards, 0);
  for (const RigView& v : data->views) {
    corners_per_board[v.board] += v.NumUsedCorners();
    if (v.camera == 0) cam0_corners[v.board] += v.NumUsedCorners();
  }
  const std::vector<int>& ranking =
      *std::max_element(cam0_corners.begin(), cam0_corners.end()) > 0 ? cam0_corners
                                                                       : corners_per_board;
  data->reference_board =
      static_cast<int>(std::max_element(ranking.begin(), ranking.end()) - ranking.begin());
  if (options.reference_board_id >= 0) {
    data->reference_board = -1;
    for (int i = 0; i < num_boards; ++i) {
      if (targets.board(i).id() == options.reference_board_id) data->reference_board = i;
    }
    if (data->reference_board < 0) {
      return "reference board " + std::to_string(options.reference_board_id) +
             " is not in the target set";
    }
  }
  data->T_ref_board.assign(num_boards, PackRigid3(Rigid3::Identity()));
  data->board_estimated.assign(num_boards, false);
  if (data->topology == BoardTopology::kRigid) {
    for (int b = 0; b < num_boards; ++b) {
      data->board_estimated[b] = b != data->reference_board && corners_per_board[b] > 0;
    }
    const std::string missing = InitializeBoards(targets, initial, data);
    if (!missing.empty()) {
      return "board(s) " + missing + " never seen in a frame together with the reference board "
             "(directly or through other boards): their board-to-board transform is unknown";
    }
  }
  return "";
}

// One pose block per frame (rigid boards) or per frame and board (independent boards), each
// started from the caller's T_cam0_board when given, else from its best-covered view.
void InitializePoses(const TargetSet& targets, const RigInitialGuess& initial,
                     RigProblemData* data) {
  std::map<std::pair<int, int>, int> pose_of;
  for (RigView& v : data->views) {
    const int group = data->topology == BoardTopology::kRigid ? data->reference_board : v.board;
    auto [it, inserted] =
        pose_of.insert({{v.frame, group}, static_cast<int>(data->poses.size())});
    if (inserted) {
      data->poses.push_back(PackRigid3(Rigid3::Identity()));
      data->pose_frame.push_back(v.frame);
      data->pose_board.push_back(group);
    }
    v.pose = it->second;
  }
  for (size_t i = 0; i < data->poses.size(); ++i) {
    const int f = data->pose_frame[i];
    const std::map<int, Rigid3> board_poses = FrameBoardPoses(*data, f);
    int best = -1, best_corners = -1;
    for (const RigView& v : data->views) {
      if (v.pose != static_cast<int>(i) || v.NumUsedCorners() <= best_corners) continue;
      best = v.board;
      best_corners = v.NumUsedCorners();
    }
    Rigid3 T_cam0_board = board_poses.at(best);
    for (int b = 0; b < targets.NumBoards(); ++b) {
      auto it = initial.T_cam0_board.find({data->frame_ids[f], targets.board(b).id()});
      if (it == initial.T_cam0_board.end() || board_poses.count(b) == 0) continue;
      if (data->topology == BoardTopology::kIndependent && b != data->pose_board[i]) continue;
      best = b;
      T_cam0_board = it->second;
      break;
    }
    Rigid3 T_cam0_ref = T_cam0_board;
    if (data->topology == BoardTopology::kRigid) {
      T_cam0_ref = T_cam0_board * UnpackRigid3(data->T_ref_board[best].data()).Inverse();
    }
    data->poses[i] = PackRigid3(T_cam0_ref);
  }
}

// Views, initial single-view poses, reference board, pose blocks and initial values.
std::string SetUp(const std::vector<Camera>& cameras,
                  const std::vector<CameraObservations>& observations, const TargetSet& targets,
                  const RigInitialGuess& initial, const RigBundleAdjustmentOptions& options,
                  RigProblemData* data, std::vector<RigRejectedView>* rejected) {
  const std::map<std::string, int> frame_index =
      InitializeProblem(cameras, observations, targets, initial, options, data);
  for (int k = 0; k < static_cast<int>(cameras.size()); ++k) {
    AddCameraViews(k, observations[k], targets, initial, options, frame_index, data,
                   rejected);
  }
  if (data->views.empty()) return "no usable view (every view was rejected)";
  const std::string problem = ChooseReferenceBoard(targets, initial, options, data);
  if (!problem.empty()) return problem;
  InitializePoses(targets, initial, data);
  return "";
}

ceres::Solver::Summary Solve(RigProblemData* data, const RigBundleAdjustmentOptions& options) {
  Se3LeftManifold manifold;
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  internal::AddRigResiduals(*data, options.huber_loss_px, &manifold, &problem);

  ceres::Solver::Options solver_options;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.gradient_tolerance = options.gradient_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  solver_options.num_threads = options.num_threads;
  solver_options.logging_type = ceres::SILENT;
  // The reduced system (intrinsics, extrinsics, board transforms) is small and dense:
  // Eigen's dense Cholesky on it gives the same bits in every run, where SuiteSparse's,
  // through BLAS kernels that depend on memory alignment, did not.
  solver_options.linear_solver_type = ceres::DENSE_SCHUR;
  solver_options.dense_linear_algebra_library_type = ceres::EIGEN;
  // Poses are eliminated first; every other block gets a group of its own, in the rig's
  // order (camera by camera: intrinsics, extrinsics; then the boards). Ceres orders the
  // blocks of one group (and GetParameterBlocks lists them) by address, which changes with
  // the heap's layout and made the last digits differ from run to run.
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  std::vector<double*> blocks;
  problem.GetParameterBlocks(&blocks);
  const std::set<double*> in_problem(blocks.begin(), blocks.end());
  for (internal::Block7& p : data->poses) {
    if (in_problem.count(p.data())) ordering->AddElementToGroup(p.data(), 0);
  }
  std::vector<double*> rig_blocks;
  for (int k = 0; k < data->num_cameras; ++k) {
    rig_blocks.push_back(data->cameras[k].params.data());
    rig_blocks.push_back(data->T_cam_cam0[k].data());
  }
  for (internal::Block7& b : data->T_ref_board) rig_blocks.push_back(b.data());
  int group = 1;
  for (double* block : rig_blocks) {
    if (in_problem.count(block)) ordering->AddElementToGroup(block, group++);
  }
  RIGCAL_CHECK_EQ(ordering->NumElements(), static_cast<int>(blocks.size()))
      << "rig bundle adjustment: a parameter block is missing from the ordering";
  solver_options.linear_solver_ordering = ordering;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  return summary;
}

// kResiduals: sigma per camera from the residuals (see the options' comment).
void EstimateSigma(const RigBundleAdjustmentOptions& options, RigProblemData* data) {
  if (options.noise_model != PixelNoiseModel::kResiduals) return;
  std::vector<double> ss(data->num_cameras, 0.0);
  std::vector<int> count(data->num_cameras, 0);
  for (const RigView& v : data->views) {
    if (!v.used) continue;
    for (const RigCorner& c : v.corners) {
      if (!c.used) continue;
      const Eigen::Vector2d r = data->Residual(v, c);
      if (!r.allFinite()) continue;
      ss[v.camera] += r.squaredNorm();
      ++count[v.camera];
    }
  }
  double total_ss = 0.0;
  int total = 0;
  for (int k = 0; k < data->num_cameras; ++k) {
    total_ss += ss[k];
    total += count[k];
  }
  const int dof = 2 * total - data->NumFreeParameters();
  if (dof <= 0) return;
  for (int k = 0; k < data->num_cameras; ++k) {
    double s = std::sqrt(total_ss / dof);
    if (options.per_camera_sigma && count[k] > 0) {
      s = std::sqrt(ss[k] / (2.0 * count[k]) * (2.0 * total) / dof);
    }
    data->sigma_px[k] = std::max({s, options.min_residual_sigma_px, 1e-9});
  }
}

// One outlier round: whole views by RMS, then single corners by their chi2(2). Returns the
// number of corners removed (views included).
int RejectOutliers(const RigBundleAdjustmentOptions& options, int total_corners,
                   RigProblemData* data, std::vector<RigRejectedView>* rejected,
                   int* corners_rejected) {
  std::vector<double> rms(data->views.size(), 0.0);
  std::vector<double> used_rms;
  for (size_t i = 0; i < data->views.size(); ++i) {
    const RigView& v = data->views[i];
    if (!v.used) continue;
    double ss = 0.0;
    int n = 0;
    for (const RigCorner& c : v.corners) {
      if (!c.used) continue;
      const Eigen::Vector2d r = data->Residual(v, c);
      ss += r.allFinite() ? r.squaredNorm() : 1e6;
      ++n;
    }
    rms[i] = std::sqrt(ss / std::max(1, n));
    used_rms.push_back(rms[i]);
  }
  int removed = 0;
  if (used_rms.empty()) return 0;
  std::nth_element(used_rms.begin(), used_rms.begin() + used_rms.size() / 2, used_rms.end());
  const double view_threshold = std::max(options.view_outlier_min_rms_px,
                                         options.view_outlier_rms_factor *
                                             used_rms[used_rms.size() / 2]);
  for (size_t i = 0; i < data->views.size(); ++i) {
    RigView& v = data->views[i];
    if (!v.used || !(rms[i] > view_threshold)) continue;
    char reason[96];
    std::snprintf(reason, sizeof(reason), "RMS %.2f px > %.2f px (outlier view)", rms[i],
                  view_threshold);
    rejected->push_back({v.camera, data->frame_ids[v.frame], data->board_ids[v.board], reason, rms[i]});
    v.used = false;
    removed += v.NumUsedCorners();
  }
  // Corners.
  // The level per corner, at most 0.1 / corners: a hundred thousand good corners hold a few
  // beyond 1e-5 by chance, and each would cost a rejection round (a full solve).
  const double threshold = -2.0 * std::log(std::min(options.outlier_probability,
                                                    0.1 / std::max(total_corners, 1)));
  std::vector<std::tuple<double, int, int>> candidates;
  for (size_t i = 0; i < data->views.size(); ++i) {
    const RigView& v = data->views[i];
    if (!v.used) continue;
    for (size_t j = 0; j < v.corners.size(); ++j) {
      const RigCorner& c = v.corners[j];
      if (!c.used) continue;
      const Eigen::Vector2d r = data->Residual(v, c);
      const double chi2 = r.allFinite() ? r.squaredNorm() / std::pow(data->CornerSigma(v, c), 2)
                                        : std::numeric_limits<double>::infinity();
      if (chi2 > threshold) candidates.emplace_back(chi2, i, j);
    }
  }
  std::sort(candidates.rbegin(), candidates.rend());
  const int budget = static_cast<int>(options.max_outlier_fraction * total_corners) -
                     *corners_rejected;
  for (int i = 0; i < std::min<int>(budget, candidates.size()); ++i) {
    RigView& v = data->views[std::get<1>(candidates[i])];
    v.corners[std::get<2>(candidates[i])].used = false;
    ++*corners_rejected;
    ++removed;
  }
  // Views left with too few corners.
  for (RigView& v : data->views) {
    if (v.used && v.NumUsedCorners() < options.min_corners_per_view) {
      v.used = false;
      rejected->push_back({v.camera, data->frame_ids[v.frame], data->board_ids[v.board],
                           "too few corners after outlier rejection", 0.0});
    }
  }
  return removed;
}


// Solves, re-estimates the pixel sigmas (kResiduals) and rejects outliers, round after round,
// until no corner is rejected or the rounds run out. Returns the last solve's summary.
ceres::Solver::Summary SolveWithRejection(const RigBundleAdjustmentOptions& options,
                                          RigProblemData* data,
                                          RigBundleAdjustmentResult* result) {
  const int n = static_cast<int>(data->cameras.size());
  const int total_corners = data->NumUsedCorners();
  int corners_rejected = 0;
  ceres::Solver::Summary summary;
  for (int round = 0;; ++round) {
    summary = Solve(data, options);
    result->iterations += static_cast<int>(summary.iterations.size());
    if (!summary.IsSolutionUsable()) break;
    if (options.noise_model == PixelNoiseModel::kResiduals) {
      const std::vector<double> before = data->sigma_px;
      EstimateSigma(options, data);
      bool changed = false;
      for (int k = 0; k < n; ++k) changed |= std::abs(data->sigma_px[k] / before[k] - 1.0) > 0.02;
      if (changed && n > 1 && options.per_camera_sigma) {
        summary = Solve(data, options);
        result->iterations += static_cast<int>(summary.iterations.size());
        EstimateSigma(options, data);
      }
    }
    if (!options.reject_outliers || round >= options.max_rejection_rounds) break;
    if (RejectOutliers(options, total_corners, data, &result->rejected_views,
                       &corners_rejected) == 0) {
      break;
    }
  }
  return summary;
}

// The solved problem's figures: per camera its views, corners, RMS and estimates; chi2 and
// dof; the frames used and their poses; the board-to-board transforms of rigid boards.
void CollectStatistics(const std::vector<CameraObservations>& observations,
                       const TargetSet& targets, const RigProblemData& data,
                       RigBundleAdjustmentResult* result) {
  const int n = static_cast<int>(data.cameras.size());
  result->cameras.resize(n);
  std::vector<double> ss(n, 0.0);
  std::set<int> frames_used;
  for (const RigView& v : data.views) {
    RigCameraResult& cam = result->cameras[v.camera];
    for (const RigCorner& c : v.corners) {
      if (!v.used) break;
      if (!c.used) {
        ++cam.num_corners_rejected;
        continue;
      }
      const Eigen::Vector2d r = data.Residual(v, c);
      ss[v.camera] += r.squaredNorm();
      result->chi2 += r.squaredNorm() / std::pow(data.CornerSigma(v, c), 2);
      ++cam.num_corners;
    }
    if (v.used) {
      ++cam.num_views;
      frames_used.insert(v.frame);
    }
  }
  double total_ss = 0.0;
  for (int k = 0; k < n; ++k) {
    RigCameraResult& cam = result->cameras[k];
    cam.camera_name = observations[k].camera_name;
    cam.camera = data.cameras[k];
    cam.intrinsics_refined = data.refine_intrinsics[k];
    cam.T_cam_cam0 = UnpackRigid3(data.T_cam_cam0[k].data());
    cam.sigma_px = data.sigma_px[k];
    cam.rms_px = cam.num_corners > 0 ? std::sqrt(ss[k] / cam.num_corners) : 0.0;
    total_ss += ss[k];
    result->num_corners_used += cam.num_corners;
    result->num_corners_rejected += cam.num_corners_rejected;
  }
  result->rms_px =
      result->num_corners_used > 0 ? std::sqrt(total_ss / result->num_corners_used) : 0;
  result->dof = 2 * result->num_corners_used - data.NumFreeParameters();
  result->chi2_per_dof = result->dof > 0 ? result->chi2 / result->dof : 0.0;
  for (int f : frames_used) result->used_frames.push_back(data.frame_ids[f]);
  result->num_frames_used = static_cast<int>(frames_used.size());
  for (size_t i = 0; i < data.poses.size(); ++i) {
    int corners = 0;
    for (const RigView& v : data.views) {
      if (v.used && v.pose == static_cast<int>(i)) corners += v.NumUsedCorners();
    }
    if (corners == 0) continue;
    result->frame_poses.push_back({data.frame_ids[data.pose_frame[i]],
                                   targets.board(data.pose_board[i]).id(),
                                   UnpackRigid3(data.poses[i].data()), corners});
  }
  if (data.topology == BoardTopology::kRigid) {
    const std::vector<bool> active_boards = internal::ActiveBoards(data);
    for (int pass = 0; pass < 2; ++pass) {
      for (int b = 0; b < targets.NumBoards(); ++b) {
        if ((pass == 0) != (b == data.reference_board)) continue;
        if (b != data.reference_board && !active_boards[b]) continue;
        RigBoardResult board;
        board.board_id = targets.board(b).id();
        board.T_ref_board = UnpackRigid3(data.T_ref_board[b].data());
        result->boards.push_back(board);
      }
    }
  }
}

// Marginal information of T_camk_cam0 at offset `o` of `info` (the pseudo-inverse of the
// rest when it is singular).
Matrix6d MarginalInformation(const Eigen::MatrixXd& info, int o) {
  const int m = static_cast<int>(info.rows());
  std::vector<int> rest;
  for (int i = 0; i < m; ++i) {
    if (i < o || i >= o + 6) rest.push_back(i);
  }
  Eigen::MatrixXd mrr(rest.size(), rest.size()), mkr(6, rest.size());
  for (size_t i = 0; i < rest.size(); ++i) {
    for (size_t j = 0; j < rest.size(); ++j) mrr(i, j) = info(rest[i], rest[j]);
    for (int j = 0; j < 6; ++j) mkr(j, i) = info(o + j, rest[i]);
  }
  Matrix6d fk = info.block<6, 6>(o, o);
  if (!rest.empty()) {
    fk -= mkr * Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(mrr).solve(
                    Eigen::MatrixXd(mkr.transpose()));
  }
  return fk;
}

// Observability of every camera's extrinsics and, when the information is regular, the
// covariances of extrinsics, intrinsics and rigid boards. Sets result->status to
// kUnobservable (and returns why) when some direction is not determined.
std::string AddObservabilityAndCovariance(const RigBundleAdjustmentOptions& options,
                                          const TargetSet& targets, RigProblemData& data,
                                          RigBundleAdjustmentResult* result) {
  const int n = static_cast<int>(data.cameras.size());
  const std::vector<bool> active_cameras = internal::ActiveCameras(data);
  std::string problems;
  for (int k = 1; k < n; ++k) {
    if (!active_cameras[k]) {
      result->status = EstimationStatus::kUnobservable;
      problems += "camera " + std::to_string(k) + " has no usable view; ";
      result->cameras[k].observability.directions.push_back(
          "unobservable: all of T_cam" + std::to_string(k) + "_cam0: the camera has no usable view");
    }
  }
  if (!options.compute_covariance) return problems;
  const internal::RigInformation info = internal::ComputeRigInformation(data);
  if (!info.ok) {
    result->status = EstimationStatus::kUnobservable;
    problems += info.message + "; ";
  }
  const int m = static_cast<int>(info.info.rows());
  for (int k = 1; k < n && m > 0; ++k) {
    const int o = info.extrinsic_offset[k];
    if (o < 0) continue;
    RigCameraResult& cam = result->cameras[k];
    cam.observability = internal::DiagnoseCamera(data, k, MarginalInformation(info.info, o),
                                                 options, &cam.view_sigma_rot,
                                                 &cam.view_sigma_trans);
    if (cam.observability.num_unobservable > 0) {
      result->status = EstimationStatus::kUnobservable;
      problems += "T_cam" + std::to_string(k) + "_cam0 has unobservable directions; ";
    }
  }
  if (!info.ok) return problems;
  result->extrinsics_cov = Eigen::MatrixXd::Zero(6 * (n - 1), 6 * (n - 1));
  for (int a = 1; a < n; ++a) {
    for (int b = 1; b < n; ++b) {
      const int oa = info.extrinsic_offset[a], ob = info.extrinsic_offset[b];
      if (oa < 0 || ob < 0) continue;
      result->extrinsics_cov.block<6, 6>(6 * (a - 1), 6 * (b - 1)) = info.cov.block<6, 6>(oa, ob);
    }
    if (info.extrinsic_offset[a] >= 0) {
      result->cameras[a].cov =
          info.cov.block<6, 6>(info.extrinsic_offset[a], info.extrinsic_offset[a]);
    }
  }
  for (int k = 0; k < n; ++k) {
    const int o = info.intrinsics_offset[k];
    const int p = static_cast<int>(data.cameras[k].params.size());
    if (o >= 0) result->cameras[k].intrinsics_cov = info.cov.block(o, o, p, p);
  }
  for (RigBoardResult& board : result->boards) {
    for (int b = 0; b < targets.NumBoards(); ++b) {
      const int o = info.board_offset[b];
      if (targets.board(b).id() == board.board_id && o >= 0) board.cov = info.cov.block<6, 6>(o, o);
    }
  }
  return problems;
}

}  // namespace

RigBundleAdjustmentResult RunRigBundleAdjustment(
    const std::vector<Camera>& cameras, const std::vector<CameraObservations>& observations,
    const TargetSet& targets, const RigInitialGuess& initial,
    const RigBundleAdjustmentOptions& options) {
  options.Check();
  const auto start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(cameras.size());
  RIGCAL_CHECK_GE(n, 1);
  RIGCAL_CHECK_EQ(observations.size(), cameras.size());
  RIGCAL_CHECK_EQ(static_cast<int>(initial.T_cam_cam0.size()), n)
      << "RigInitialGuess::T_cam_cam0 needs one entry per camera";
  RIGCAL_CHECK_EQ(static_cast<int>(initial.board_poses.size()), n)
      << "RigInitialGuess::board_poses needs one entry per camera";
  for (const CameraBoardPoses* p : initial.board_poses) RIGCAL_CHECK(p != nullptr);
  RIGCAL_CHECK(!targets.empty());
  for (const Camera& camera : cameras) camera.Check();

  RigBundleAdjustmentResult result;
  RigProblemData data;
  const std::string problem =
      SetUp(cameras, observations, targets, initial, options, &data, &result.rejected_views);
  if (!problem.empty()) {
    result.message = problem;
    return result;
  }
  const ceres::Solver::Summary summary = SolveWithRejection(options, &data, &result);
  result.termination = SolverTermination(summary);
  result.reference_board_id = targets.board(data.reference_board).id();
  if (!summary.IsSolutionUsable()) {
    result.message = "the adjustment failed: " + summary.message;
    return result;
  }
  CollectStatistics(observations, targets, data, &result);
  result.status = EstimationStatus::kOk;
  const std::string problems = AddObservabilityAndCovariance(options, targets, data, &result);
  if (result.status != EstimationStatus::kOk) {
    for (RigCameraResult& cam : result.cameras) {
      cam.cov.setConstant(std::numeric_limits<double>::quiet_NaN());
      cam.intrinsics_cov.resize(0, 0);
    }
    result.extrinsics_cov.resize(0, 0);
  }
  result.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  char buf[160];
  std::snprintf(buf, sizeof(buf), "%d cameras, %d frames, %d corners, RMS %.3f px, chi2/dof %.2f",
                n, result.num_frames_used, result.num_corners_used, result.rms_px,
                result.chi2_per_dof);
  result.message = problems.empty() ? std::string(buf) : problems + buf;
  return result;
}

}  // namespace rigcal
