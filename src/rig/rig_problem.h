// Private: the data of one rig bundle adjustment (views, corners, parameter blocks) shared by
// rig_bundle_adjustment.cc (solve, outliers) and rig_information.cc (covariance, diagnosis).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <ceres/manifold.h>
#include <ceres/problem.h>

#include "rigcal/camera/camera.h"
#include "rigcal/geometry/rigid3.h"
#include "rigcal/rig/rig_bundle_adjustment.h"

namespace rigcal::internal {

struct RigCorner {
  Eigen::Vector2d pixel;
  Eigen::Vector3d point_in_board;
  double detector_sigma_px = 0.1;
  bool used = true;
};

// One camera's observation of one board in one frame.
struct RigView {
  int camera = 0;
  int frame = 0;  // index into RigProblemData::frame_ids
  int board = 0;  // index into targets.boards()
  int pose = -1;  // index into RigProblemData::poses
  std::vector<RigCorner> corners;
  bool used = true;
  Rigid3 T_cam_board_pnp;  // initial single-view pose (EstimateBoardPose)
  int NumUsedCorners() const;
};

using Block7 = std::array<double, 7>;

struct RigProblemData {
  int num_cameras = 0;
  BoardTopology topology = BoardTopology::kRigid;
  int reference_board = 0;  // index into targets.boards()
  std::vector<int> board_ids;  // per board index: Board::id()
  std::vector<std::string> frame_ids;
  std::vector<RigView> views;
  std::vector<bool> refine_intrinsics;  // per camera
  // Parameter blocks.
  std::vector<Camera> cameras;           // params are the intrinsics blocks
  std::vector<Block7> T_cam_cam0;        // per camera (0: identity, constant)
  std::vector<Block7> T_ref_board;       // per board index (reference: identity, constant)
  std::vector<bool> board_estimated;     // per board index: T_ref_board is a free block
  std::vector<Block7> poses;             // T_cam0_ref per (frame[, board])
  std::vector<int> pose_frame;           // pose -> frame index
  std::vector<int> pose_board;           // pose -> board index (reference for kRigid)
  // Weights: sigma per camera (kResiduals, kFixed) or each corner's detector sigma.
  PixelNoiseModel noise_model = PixelNoiseModel::kResiduals;
  std::vector<double> sigma_px;  // per camera

  double CornerSigma(const RigView& view, const RigCorner& corner) const {
    return noise_model == PixelNoiseModel::kDetectorSigma ? corner.detector_sigma_px
                                                          : sigma_px[view.camera];
  }
  // T_camk_board of a view at the current parameters.
  Rigid3 CamFromBoard(const RigView& view) const;
  // Reprojection error (pixels) of a corner at the current parameters; NaN behind the camera.
  Eigen::Vector2d Residual(const RigView& view, const RigCorner& corner) const;
  // Number of free tangent parameters (6 per pose, extrinsic, board; intrinsics when free).
  int NumFreeParameters() const;
  int NumUsedCorners() const;
};

// Adds one RigReprojectionError per used corner of every used view to `problem` (residuals
// whitened by CornerSigma; Huber loss of huber_loss_px pixels when > 0), with the blocks'
// manifolds and constant flags. Returns the number of residual blocks.
int AddRigResiduals(RigProblemData& data, double huber_loss_px, ceres::Manifold* se3_manifold,
                    ceres::Problem* problem);

// Pose blocks that have at least one used view.
std::vector<bool> ActivePoses(const RigProblemData& data);
// Cameras that have at least one used view.
std::vector<bool> ActiveCameras(const RigProblemData& data);
// Boards (index) whose T_ref_board is free and used by some view.
std::vector<bool> ActiveBoards(const RigProblemData& data);

// What rig_information.cc computes.
struct RigInformation {
  bool ok = false;          // covariance computed (information invertible)
  std::string message;      // why not
  Eigen::MatrixXd cov;      // over [extrinsics k>=1; free boards; free intrinsics]
  Eigen::MatrixXd info;     // same ordering, marginal over the poses
  std::vector<int> extrinsic_offset;  // per camera: offset in `cov`, -1 for camera 0
  std::vector<int> board_offset;      // per board: offset, -1 when not estimated
  std::vector<int> intrinsics_offset; // per camera: offset, -1 when fixed
};

// Builds J (whitened residuals of the used corners, no robust loss) over the tangents, and
// returns the marginal information and covariance of the non-pose unknowns.
RigInformation ComputeRigInformation(RigProblemData& data);

// Observability diagnosis of one T_camk_cam0 from its 6x6 marginal information (see
// RigCameraResult::observability); fills view_sigma_rot/trans of `camera_result`.
ObservabilityDiagnosis DiagnoseCamera(const RigProblemData& data, int camera,
                                      const Matrix6d& info, const RigBundleAdjustmentOptions& options,
                                      double* view_sigma_rot, double* view_sigma_trans);

// The same from a 6x6 information with given normalisation (used by Pair()).
ObservabilityDiagnosis DiagnoseInformation(const Matrix6d& info, double s_rot, double s_trans,
                                           int num_views, const std::string& name,
                                           double unobservable, double weak);

}  // namespace rigcal::internal
