// Private helpers of the pose module: planar PnP initialisation and the
// Ceres refinement of one board pose (shared by board_pose.cc and
// intrinsics_calibration.cc).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "rigcal/camera/camera.h"
#include "rigcal/data/observation.h"
#include "rigcal/geometry/rigid3.h"

namespace rigcal::internal {

// Planar PnP (OpenCV IPPE) on the corners undistorted to the normalised
// plane by `camera`; of IPPE's two solutions the one with the smaller
// reprojection error. Needs >= 4 corners that undistort and are not collinear
// (board z = 0 assumed). Returns false when that fails.
bool PlanarPnp(const Camera& camera, const std::vector<CornerObservation>& corners,
               Rigid3* T_cam_board);

// Levenberg-Marquardt (Ceres, DENSE_QR) on the pixel residuals, each divided
// by sigmas[i] (or 1 when `sigmas` is empty), with the intrinsics constant.
// Returns false when the solver reports failure or a corner ends behind the camera.
bool RefinePose(const Camera& camera, const std::vector<CornerObservation>& corners,
                const std::vector<double>& sigmas, int max_iterations, Rigid3* T_cam_board);

// Pixel residuals (projected - detected), 2N, and the 2N x 6 Jacobian with
// respect to the left perturbation of T_cam_board. Returns false when a
// corner is behind the camera.
bool ResidualsAndJacobian(const Camera& camera, const std::vector<CornerObservation>& corners,
                          const Rigid3& T_cam_board, Eigen::VectorXd* residuals,
                          Eigen::Matrix<double, Eigen::Dynamic, 6>* jacobian);

// Sign of the board's +z axis seen from the camera: +1 when it points away from
// the camera centre (towards +z of the camera frame along the line of sight), -1 when
// it points towards it.
int BoardNormalSign(const Rigid3& T_cam_board);

}  // namespace rigcal::internal
