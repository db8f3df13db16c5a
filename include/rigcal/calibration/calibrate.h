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
#include "rigcal/camera/camera.h"
#include "rigcal/data/observation.h"
#include "rigcal/estimation/estimator_options.h"
#include "rigcal/io/camchain_yaml.h"
#include "rigcal/odometry/visual_odometry.h"
#include "rigcal/pose/board_odometry.h"
#include "rigcal/pose/board_pose.h"
#include "rigcal/pose/intrinsics_calibration.h"
#include "rigcal/calibration/calibration_report.h"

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
