// Machine-readable outputs of `rigcal calibrate` (README, "Conventions"):
//  - results.json: cameras (intrinsics, reprojection RMS) and, per camera
//    pair, every model's status, T (4x4, T_cn_cnm1), cov (6x6 over
//    [omega; v] of a left perturbation of T_cn_cnm1, rad and m),
//    sigma_rot_deg (3), sigma_trans_m (3, of T's translation vector),
//    xi_norm_m, sigma_xi_norm_m {estimator, predicted}, the number of
//    measurements, chi2 per dof, rejected measurements and the observability
//    diagnosis; and the recommended model.
//    The rig: reference camera, every camera's T_cam_ref with the joint covariance, the
//    camera graph (edges, models, weights, co-visibility) and the cycle checks.
//  - camchain.yaml: Kalibr format, extrinsics from the rig (T_cn_cnm1 chained in camera
//    order) with cam_overlaps.
//  - the OpenCV-style stereo file (cv::FileStorage YAML): R, T (T_cam1_cam0,
//    as cv::stereoCalibrate returns), K1, D1, K2, D2, image size.
// Non-finite numbers (unobservable directions) are written as JSON null.
// Output is deterministic: the same report gives byte-identical files.
#pragma once

#include <optional>
#include <string>

#include "rigcal/io/camchain_yaml.h"
#include "rigcal/calibration/calibration_report.h"

namespace rigcal {

// results.json content.
std::string ResultsJsonString(const CalibrationReport& report);

// Camchain of the rig's extrinsics (two cameras: the pair's recommended model); a camera
// that is not connected, or whose predecessor is not, gets no T_cn_cnm1. cam_overlaps lists
// the cameras that see a board in the same frames.
Camchain CamchainFromReport(const CalibrationReport& report);

// OpenCV-style stereo calibration of pair `pair_index` (cameras a -> b):
// R and T map camera a's points into camera b (T_cn_cnm1), as
// cv::stereoCalibrate: the pair's recommended model with two cameras, the rig's transform
// with three or more. Throws CheckError when there is none.
std::string StereoFileString(const CalibrationReport& report, int pair_index);

}  // namespace rigcal
