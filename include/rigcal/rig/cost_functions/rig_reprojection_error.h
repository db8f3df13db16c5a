// The reprojection of a board corner into camera k of a rig, for Ceres: rigcal's reprojection
// functor (camera/reprojection_error.h) with a chain of 1 to 3 rigid transforms.
//
// Residual (2-vector, dimensionless: pixels divided by sigma_px):
//   r = ( Model::Project(intrinsics, T_1 * ... * T_n * point_in_board) - pixel ) / sigma_px
// with the chain that the rig bundle adjustment (rig_bundle_adjustment.h) uses:
//   n = 1:  T_cam0_ref                                     camera 0, reference board
//   n = 2:  T_camk_cam0 * T_cam0_ref                       camera k, reference board
//           T_cam0_ref * T_ref_board                       camera 0, another board
//   n = 3:  T_camk_cam0 * T_cam0_ref * T_ref_board         camera k, another board
// (n = 1 is BoardReprojectionError, pose/reprojection_error.h.)
//
// Parameter blocks, in this order:
//   intrinsics[Model::kNumParams]  the model's parameters in its storage order
//                                  (e.g. [fx, fy, cx, cy, k1, k2, p1, p2]); constant when
//                                  the intrinsics are fixed.
//   n transform blocks [7]         T_1, ..., T_n, each [qx, qy, qz, qw, tx, ty, tz] (Eigen
//                                  quaternion order, then metres): the block of
//                                  geometry/se3_manifold.h; with Se3LeftManifold Ceres'
//                                  tangent is the left perturbation [omega; v] of
//                                  README, "Conventions".
// When the point falls behind the camera (z <= 0) the functor returns false and Ceres rejects
// the step.
#pragma once

#include "rigcal/camera/reprojection_error.h"

namespace rigcal {

template <typename CameraModel, int kNumTransforms>
using RigReprojectionError = ReprojectionError<CameraModel, kNumTransforms>;

}  // namespace rigcal
