// The options of Calibrate (calibrate.h), with the enums they choose between
// and each enum's Name/Parse pair. CalibrationReport keeps the options a run
// was made with, resolved (calibration_report.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rigcal/camera/camera.h"
#include "rigcal/estimation/estimator_options.h"
#include "rigcal/estimation/extrinsic_model.h"
#include "rigcal/io/camchain_yaml.h"
#include "rigcal/odometry/visual_odometry.h"
#include "rigcal/pose/board_odometry.h"
#include "rigcal/pose/board_pose.h"
#include "rigcal/pose/model_selection.h"
#include "rigcal/pose/intrinsics_calibration.h"

namespace rigcal {

// Where a camera's relative motions for Model C come from (--odometry).
enum class OdometrySource {
  kAuto,    // board odometry; monocular visual odometry for a camera in which no board is found
  kBoard,   // board odometry only (a camera that sees no board is an input error)
  kVisual,  // visual odometry for every camera that sees a board in fewer than 3 frames
};
// "auto", "board", "visual", and back (nullopt for any other text).
const char* OdometrySourceName(OdometrySource source);
std::optional<OdometrySource> ParseOdometrySource(const std::string& name);

// How a board id that two cameras see in the same frames is read (--board-copies).
enum class BoardCopies {
  kAuto,       // one physical board, unless the data say otherwise: when Model A is
               // inconsistent and Model B on "camera b's copy is another board" passes the
               // consistency test, the two are taken for two prints with the same tag ids
  kShared,     // always one physical board (no test)
  kPerCamera,  // each camera sees its own print: a board id seen by both cameras of a pair
               // is two boards (Model A does not apply, Model B does)
};
// "auto", "shared", "per-camera", and back (nullopt for any other text).
const char* BoardCopiesName(BoardCopies copies);
std::optional<BoardCopies> ParseBoardCopies(const std::string& name);

struct CalibrateOptions {
  // None: every applicable model, recommendation by the numbers (auto).
  // A model: estimate every applicable model, but recommend (and write to
  // camchain.yaml) only this one.
  std::optional<ExtrinsicModel> model;
  // Camera model per camera: one entry applies to all cameras. Ignored for
  // cameras whose intrinsics are given.
  std::vector<CameraModelId> camera_models = {CameraModelId::kPinholeRadtan};
  // `--models auto`: choose each calibrated camera's model by cross-validation
  // (pose/model_selection.h) instead of camera_models.
  bool select_camera_models = false;
  ModelSelectionOptions model_selection_options;
  // Known intrinsics (camchain.yaml), one camera per dataset camera in order.
  std::optional<Camchain> intrinsics;
  std::string intrinsics_file;  // for messages
  IntrinsicsCalibrationOptions intrinsics_options;
  BoardPoseOptions pose_options;
  BoardOdometryOptions odometry_options;
  EstimatorOptions estimator_options;
  OdometrySource odometry = OdometrySource::kAuto;
  VisualOdometryOptions visual_odometry_options;
  // Refine Models A and B by a pixel-level joint bundle adjustment of both
  // cameras (intrinsics refined when calibrated). Off: pose-level only.
  bool pixel_level = true;
  // Table I and the estimator's sigma of |xi| "disagree" beyond this ratio.
  double prediction_disagreement_factor = 2.0;
  // A model whose chi2 per degree of freedom exceeds this has its sigmas
  // inflated by sqrt(chi2/dof) when models are compared (> 1).
  double chi2_inflation_threshold = 1.5;
  // Level of the consistency gate's chi-square test (its false-alarm probability per
  // model, in (0, 0.5)): a model whose residuals exceed the (1 - alpha) quantile is
  // `inconsistent` and never recommended.
  double consistency_alpha = 1e-3;
  // A model that fails the test with chi2/dof up to this is kept (flagged: its sigmas are
  // underestimated); beyond it, it is `inconsistent` (> 1). See ConsistencyTest.
  double consistency_max_variance_factor = 50.0;
  BoardCopies board_copies = BoardCopies::kAuto;
  // Threads (0: all cores) over the cameras (intrinsics, board poses), the board poses of a
  // camera, the camera pairs and the models of a pair. The report is byte-identical for any
  // count: each task writes only its own results, and every Ceres solve runs on one thread.
  int num_threads = 0;
  // Progress of the camera and model stages on stderr (rigcal/util/progress.h).
  bool show_progress = false;

  // Throws InputError naming the option and the broken constraint.
  void Check() const;
};

}  // namespace rigcal
