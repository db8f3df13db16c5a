// Helpers of the pose tests: synthetic board views through a Camera with
// Gaussian pixel noise, and the EuRoC (yac) AprilGrid CSV reader.
#pragma once

#include <string>

#include "rigcal/board/board.h"
#include "rigcal/camera/camera.h"
#include "rigcal/data/observation.h"
#include "rigcal/geometry/rigid3.h"
#include "rigcal/util/random.h"

namespace rigcal::testing {

// A T_cam_board looking at the board's centre from `distance` (m, +-20%),
// viewing direction within `max_tilt` (rad) of the board normal, random roll;
// the board's front (+z) faces the camera (Kalibr convention).
Rigid3 RandomViewOfBoard(const Board& board, Random& rng, double distance, double max_tilt);

// Projects every board corner through `camera` (those in front and inside the
// image by 1 px) and adds N(0, sigma_px^2) noise per axis; sigma_px is stored
// in each corner.
BoardObservation ProjectBoard(const Camera& camera, const Board& board, const Rigid3& T_cam_board,
                              double sigma_px, Random& rng);

// A view with at least `min_corners` corners visible (retries RandomViewOfBoard).
Rigid3 RandomVisibleView(const Camera& camera, const Board& board, Random& rng, double distance,
                         double max_tilt, int min_corners);

// Mirrors the corner ids of a checkerboard observation row-wise (row r ->
// rows - 1 - r): the corner order a detector produces when it takes the board
// for its mirror image. Points in the board frame are updated accordingly.
BoardObservation MirrorCheckerboard(const Board& board, const BoardObservation& observation);

// Reads the euroc_cam_april CSV folder of one camera (one file per frame,
// columns ts, tag_rows, tag_cols, tag_size, tag_spacing, kp_x, kp_y, p_x, p_y,
// p_z, tag_id, corner_idx); corner id = 4 tag_id + corner_idx.
CameraObservations ReadEurocAprilCsvFolder(const std::string& dir, const std::string& name,
                                           int width, int height);

// The shared data folder (../shared/data) or "" when it is absent.
std::string SharedDataDir();

}  // namespace rigcal::testing
