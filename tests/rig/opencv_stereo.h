// cv::stereoCalibrate on rigcal observations, for the rig tests and tools/bench/bench_rig.cc:
// per frame the corners of the first board that both cameras see (OpenCV needs the same points
// in both images), frames with at least min_common_corners of them, intrinsics from cv::calibrateCamera per camera, then the joint adjustment
// (CALIB_USE_INTRINSIC_GUESS, 4 distortion terms: CALIB_FIX_K3, as rigcal's pinhole-radtan).
#pragma once

#include <vector>

#include "rigcal/camera/camera.h"
#include "rigcal/data/observation.h"
#include "rigcal/geometry/rigid3.h"

namespace rigcal::testing {

struct OpenCvStereoResult {
  bool ok = false;
  double rms_px = 0.0;  // stereoCalibrate's return value: RMS over both cameras' corners
  Rigid3 T_cam1_cam0;   // OpenCV's R, T (maps cam0 points into cam1)
  Camera camera0, camera1;
  int num_frames = 0;
  double seconds = 0.0;  // calibrateCamera x 2 + stereoCalibrate
  double stereo_seconds = 0.0;  // stereoCalibrate alone
};

// `fix_intrinsics`: CALIB_FIX_INTRINSIC with `cam0`/`cam1` (no calibrateCamera).
OpenCvStereoResult RunOpenCvStereo(const CameraObservations& obs0, const CameraObservations& obs1,
                                   int min_common_corners, bool fix_intrinsics = false,
                                   const Camera* cam0 = nullptr, const Camera* cam1 = nullptr);

}  // namespace rigcal::testing
