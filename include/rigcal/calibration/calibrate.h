// The calibration pipeline behind `rigcal calibrate`: from every camera's
// board observations to a CalibrationReport with, for every camera pair
// cam(n-1) -> cam(n) (and, with three or more cameras, every other pair that sees a
// common board), each of the paper's models that the data allows:
//   Model A (AX=B):  frames where both cameras see one common board;
//   Model B (AX=YB): frames where each camera sees its own (static) board;
//   Model C (AX=XB): both cameras' relative motions: board odometry, or for a
//                    camera that sees no board its monocular visual odometry
//                    (odometry/visual_odometry.h), whose unknown scale is then
//                    estimated with the extrinsics (estimation/model_ax_xb_scaled.h).
// Each applicable model is estimated by maximum likelihood, its Table I
// prediction evaluated on the same data, and one model is recommended. The rig as
// a whole (CalibrationReport::rig): one camera, intrinsics only; two, the pair's
// recommendation; three or more, the camera graph of those pairs, a joint
// pixel-level adjustment of the cameras linked by board views, cameras linked only
// by motions attached through their best pair, and the cycle checks
// (src/calibration/rig_graph.h).
//
// One call, no hidden state: Calibrate(input, options) -> report.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rigcal/board/board.h"
#include "rigcal/calibration/calibrate_options.h"
#include "rigcal/calibration/calibration_report.h"
#include "rigcal/data/observation.h"

namespace rigcal {

struct CalibrationInput {
  std::string dataset;       // for the report
  std::string target_file;   // for the report
  TargetSet targets;
  // One per camera, in camera order (cam0, cam1, ...); width/height set.
  std::vector<CameraObservations> cameras;
  // Notes from earlier stages (skipped images, frames only some cameras have).
  std::vector<std::string> warnings;
  // Each camera's images (frame ids and paths, in frame order), for visual
  // odometry; empty when calibrating from observations (--observations).
  struct CameraImages {
    std::vector<std::string> frame_ids;
    std::vector<std::string> paths;
  };
  std::vector<CameraImages> images;
};

// Runs intrinsics (or takes the given ones), board poses (or visual
// odometry, see OdometrySource), every model for every pair above, and the rig. Throws InputError for unusable input (no cameras, a camera that never
// saw a board when visual odometry is off or impossible: no given intrinsics
// or no images, given intrinsics whose
// resolution disagrees with the images, fewer cameras in the camchain than
// in the dataset). Data that cannot determine the extrinsics is reported in
// the result (pairs without a recommendation), not thrown.
CalibrationReport Calibrate(const CalibrationInput& input, const CalibrateOptions& options);

}  // namespace rigcal
