// Camera-model selection by cross-validation (`rigcal calibrate --models auto`).
//
// Each candidate model is calibrated (CalibrateIntrinsics) on all frames, and
// K times on all frames but one fold (frame k goes to fold k mod K), each fold
// starting from the fit on all frames. Each
// held-out board view is then localised with the fold's intrinsics held fixed
// (planar PnP and a pose refinement) and its corners' residuals kept. A
// model's score is the RMS of those held-out residuals over the views every
// fitted candidate localised (so the scores compare the same corners).
//
// Training RMS always falls as parameters are added; the held-out RMS rises
// again once a model fits noise, and stays high when a model is too simple
// for the lens. The rule: a candidate is rejected when its held-out RMS is
// more than `tolerance` (relative) above the best one's; of the rest the one
// with the fewest parameters is chosen, ties going to the lower score.
#pragma once

#include <string>
#include <vector>

#include "rigcal/camera/camera.h"
#include "rigcal/data/observation.h"
#include "rigcal/pose/intrinsics_calibration.h"

namespace rigcal {

// The candidates of `--models auto`, simplest first: ds-none, eucm-none (6
// parameters), pinhole-radtan, pinhole-equi (8), pinhole-radtan5 (9),
// pinhole-rational (12).
std::vector<CameraModelId> DefaultModelCandidates();

struct ModelSelectionOptions {
  std::vector<CameraModelId> candidates = DefaultModelCandidates();
  int folds = 4;             // >= 2
  double tolerance = 0.02;   // relative excess of held-out RMS that rejects a model
  // Cameras with fewer frames are not cross-validated: `fallback` is used.
  int min_frames = 8;
  CameraModelId fallback = CameraModelId::kPinholeRadtan;
  // Candidates are fitted in parallel on this many threads (each fit on one; the result
  // does not depend on it).
  int num_threads = 1;
};

struct ModelCandidateResult {
  CameraModelId model = CameraModelId::kPinholeRadtan;
  int num_params = 0;
  bool fitted = false;        // calibrated on all frames and on every fold
  double rms_px = -1.0;       // training RMS on all frames (px), -1 when not fitted
  double heldout_rms_px = -1.0;  // the score (px), -1 when not fitted
  int heldout_corners = 0;
  // "chosen", "rejected: ...", "not needed: ..." or "failed: ...".
  std::string verdict;
};

struct ModelSelectionResult {
  bool cross_validated = false;  // false: too few frames, or no candidate fitted
  CameraModelId chosen = CameraModelId::kPinholeRadtan;
  std::vector<ModelCandidateResult> candidates;  // in the order of the options
  std::string summary;  // one sentence: what was chosen and why
};

// Runs the selection on `observations` (one camera). `intrinsics_options` are
// those of the final calibration; covariances are not computed for the folds.
ModelSelectionResult SelectCameraModel(const CameraObservations& observations,
                                       const IntrinsicsCalibrationOptions& intrinsics_options,
                                       const ModelSelectionOptions& options = {});

}  // namespace rigcal
