// Everything `rigcal calibrate` found, as plain data: the reporter's only
// input (console summary, results.json, camchain.yaml, the OpenCV stereo file
// and report.html are all written from this struct).
//
// Frames: pair i relates camera a = cam(i) and camera b = cam(i+1). The
// estimators return T_a_b (maps points of camera b into camera a); files
// written for users carry Kalibr's T_cn_cnm1 = T_b_a = T_a_b^-1
// (CONVENTIONS.md), with the covariance transported accordingly.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rigcal/camera/camera.h"
#include "rigcal/estimation/estimation_result.h"
#include "rigcal/odometry/visual_odometry.h"
#include "rigcal/uncertainty/table1_prediction.h"

namespace rigcal {

// Why a model has no estimate, or what its estimate is worth.
enum class ModelStatus {
  kOk,             // estimated; the covariance is trustworthy
  kNotApplicable,  // the data has no measurements of this model's kind
  kUnobservable,   // measurements exist but cannot determine the extrinsics
  kFailed,         // the estimator failed (see reason)
};
// "ok", "not_applicable", "unobservable", "failed" (results.json strings).
const char* ModelStatusName(ModelStatus status);

struct ModelReport {
  char model = 'A';  // 'A' (AX=B), 'B' (AX=YB) or 'C' (AX=XB)
  ModelStatus status = ModelStatus::kNotApplicable;
  std::string reason;          // why not applicable / unobservable / failed; empty when ok
  EstimationResult estimate;   // valid unless kNotApplicable
  TableIPrediction prediction; // the paper's Table I on the same data
  int num_measurements = 0;    // pose pairs (A, B) or motions (C) given to the estimator
  // Rotation magnitudes of the data (rad): C the motions of camera a, B the rotations of
  // camera a's board poses relative to their mean; empty for A.
  std::vector<double> theta;
  // Models A and B are refined at pixel level (a joint bundle adjustment of both cameras'
  // corners, intrinsics refined when they were calibrated): the two cameras as adjusted
  // and their reprojection RMS. Empty when the estimate is pose-level only.
  std::vector<Camera> adjusted_cameras;
  std::vector<double> adjusted_rms_px;
  std::vector<Eigen::MatrixXd> adjusted_intrinsics_cov;
  // How the estimate was made, e.g. "pixel-level bundle adjustment".
  std::string method;
  // Model C with a camera on monocular visual odometry: the estimated scale of that
  // camera's odometry (metres per VO unit) and its standard deviation; NaN otherwise.
  double scale = std::numeric_limits<double>::quiet_NaN();
  double sigma_scale = std::numeric_limits<double>::quiet_NaN();
  // Where each camera's motions came from, e.g. "board (cam0), visual (cam1)"; Model C only.
  std::string odometry;
  // Frames the estimate left out as outliers, "frame: reason" (pose level: the measurements
  // the chi-square test rejected; pixel level: the views the bundle adjustment rejected,
  // naming the camera, "a" or "b", and the board).
  std::vector<std::string> rejected_frames;
};

// A camera's monocular visual odometry (cameras that see no board, Model C).
struct VisualOdometryReport {
  std::string status;   // VoStatusName: "ok", "no_texture", "no_parallax", "lost", ...
  std::string message;  // one sentence: what happened, with the figures that decided
  VoTrackStats stats;
  std::vector<std::string> skipped_images;  // "path: reason"
};

struct CameraReport {
  std::string name;       // "cam0", or the dataset's name ("left")
  Camera camera;          // intrinsics used (given or calibrated)
  bool intrinsics_given = false;
  // Standard deviations of the calibrated parameters (storage order); empty when given.
  std::vector<double> params_sigma;
  double reprojection_rms_px = 0.0;
  int num_images = 0;          // images of this camera in the dataset
  int num_frames_used = 0;     // frames whose board poses were used
  int num_corners = 0;         // corners used
  std::vector<std::string> rejected_frames;  // "frame: reason"
  // Where the camera's relative motions for Model C come from: "board" (its board poses) or
  // "visual" (monocular visual odometry on its images; `vo` then holds the figures).
  std::string odometry = "board";
  VisualOdometryReport vo;
  // For the plots: reprojection residuals (px) and observed corner pixels (subsampled).
  std::vector<Eigen::Vector2d> residuals;
  std::vector<Eigen::Vector2d> corner_pixels;
};

struct PairReport {
  int camera_a = 0;  // cam(n-1)
  int camera_b = 1;  // cam(n)
  std::vector<ModelReport> models;  // A, B, C in that order
  char recommended = 0;             // 'A', 'B', 'C', or 0 when no model is usable
  std::string recommendation;       // one or two sentences: why
  // Where Table I and the estimator's sigma part by more than 2x, and why.
  std::vector<std::string> notes;

  const ModelReport* Model(char m) const;
  const ModelReport* Recommended() const { return recommended ? Model(recommended) : nullptr; }
};

struct StageTimes {
  double detection_s = 0.0;
  double intrinsics_s = 0.0;
  double extrinsics_s = 0.0;
  double report_s = 0.0;
};

struct CalibrationReport {
  std::string dataset;      // dataset folder or observations folder
  std::string target_file;  // target.yaml used
  std::vector<CameraReport> cameras;
  std::vector<PairReport> pairs;  // pairs[i]: cam(i) -> cam(i+1)
  std::vector<std::string> warnings;  // skipped files, frames only some cameras have, ...
  StageTimes times;

  // True when every pair has a recommended model.
  bool AllPairsCalibrated() const;
};

}  // namespace rigcal
