// The reprojection of a board corner into one camera, for Ceres: rigcal's
// reprojection functor (camera/reprojection_error.h) with one transform,
//   r = ( Model::Project(intrinsics, T_cam_board * point_in_board) - pixel ) / sigma_px,
// parameter blocks intrinsics[Model::kNumParams] (constant for pose-only
// refinement) and cam_from_board[7] (T_cam_board, with Se3LeftManifold).
#pragma once

#include "rigcal/camera/reprojection_error.h"

namespace rigcal {

template <typename CameraModel>
using BoardReprojectionError = ReprojectionError<CameraModel, 1>;

}  // namespace rigcal
