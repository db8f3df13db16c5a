// Per camera pair: which models the data allows, their estimates and
// predictions, and the recommendation (private to the calibration module).
#pragma once

#include "rigcal/calibration/calibrate.h"
#include "rigcal/data/frame_sync.h"
#include "rigcal/util/progress.h"
#include "rigcal/pose/board_pose.h"
#include "rigcal/calibration/calibration_report.h"

namespace rigcal::internal {

// One camera's state, built once by Calibrate from that camera's data alone: its camera
// (intrinsics), their covariance, its views (observations), its board poses and, on visual
// odometry, its odometry. Every model of every pair and the joint rig problem read the
// cameras through it; none estimates a camera's poses or intrinsics again (the pixel-level
// adjustments refine intrinsics inside their own problems and report them).
struct CameraState {
  int index = 0;                          // in the report's cameras
  const Camera* camera = nullptr;         // intrinsics used for the poses
  const CameraObservations* observations = nullptr;
  const CameraBoardPoses* poses = nullptr;
  // The rig's frame table (SynchronizeFrames of every camera's observations), the
  // same for all cameras: PosePair::frame and MotionPair::from/to index it.
  const FrameSynchronization* frames = nullptr;
  // Covariance of calibrated intrinsics; empty when they were given (exact).
  // Model C's motion covariances then include the intrinsics error that all
  // frames of a camera share; Models A and B refine the intrinsics at pixel level.
  Eigen::MatrixXd intrinsics_cov;
  bool intrinsics_given = false;
  // The camera's monocular visual odometry when its Model C motions come from
  // it (CameraReport::odometry == "visual"), else nullptr.
  const VisualOdometryResult* vo = nullptr;
};

// Fewest relative motions Model C is attempted with (board or visual odometry).
constexpr int kMinMotions = 2;

// Models A, B and C for cameras a and b.
PairReport CalibratePair(const TargetSet& targets, const CameraState& a, const CameraState& b,
                         const CalibrateOptions& options, Progress* progress = nullptr);

// Model C when camera a's or b's motions come from visual odometry
// (visual_model_c.cc): the board camera's odometry against the VO camera's,
// with the VO's scale estimated (EstimateModelCWithScale).
ModelReport RunModelCVisual(const CameraState& a, const CameraState& b,
                            const CalibrateOptions& options);

// Shared by the models (pair_models.cc):
// Stores an estimate in `m` with its status and, when it is not usable, the
// diagnosis; returns the extrinsics to evaluate Table I at (the estimate, or
// its closed-form start when the estimate is unusable).
Rigid3 SetEstimate(EstimationResult estimate, ModelReport* m);
// "name: outlier (chi2 ...)" in m->rejected_frames for each measurement the
// estimator rejected; `names[k]` names measurement k.
void ListRejected(const std::vector<std::string>& names, ModelReport* m);

// The board id that both cameras see (usable poses) in the most common frames, or -1.
int SharedBoard(const CameraState& a, const CameraState& b);

// Camera b with its view of board `board_id` relabelled as a second print of that board
// (new id copy_id, added to `targets`): what Model B needs when each camera faces its own
// print of one board. Owns the relabelled data; `camera` points into it.
struct BoardCopySplit {
  BoardCopySplit(const TargetSet& original, const CameraState& b, int board_id);
  BoardCopySplit(const BoardCopySplit&) = delete;
  BoardCopySplit& operator=(const BoardCopySplit&) = delete;

  int copy_id = -1;
  TargetSet targets;
  CameraObservations observations;
  CameraBoardPoses poses;
  CameraState camera;
};

// What the pair's tests found, for the diagnoses of its inconsistent models: camera b's
// view of a shared board treated as a second print (Model B on it), and Model A with
// camera b's frames shifted (synchronisation).
struct PairEvidence {
  bool copies_tested = false;
  ModelStatus copies_model_b_status = ModelStatus::kNotApplicable;
  double copies_model_b_chi2_per_dof = 0.0;
  std::string synchronisation;  // the shift that fits, as a sentence; empty when none
};

// SynchronisationEvidence (diagnosis.cc): Model A on the shared board with camera b's frames
// shifted by -2..2 places; the shift that makes the residuals fit, as a sentence, or empty.
std::string SynchronisationEvidence(const CameraState& a, const CameraState& b, int board,
                                    const CalibrateOptions& options, double chi2_per_dof);

// Fills m->diagnosis for an inconsistent model (diagnosis.cc): the likely causes, those the
// data support first (each with its test's figures), then the others of the list: two boards
// with the same ids, a board that moved, unsynchronised cameras, wrong intrinsics.
void Diagnose(const TargetSet& targets, const CameraState& a, const CameraState& b,
              const CalibrateOptions& options, const PairEvidence& evidence, ModelReport* m);

// Chooses the recommended model of `pair` (fills recommended, recommendation, notes).
void Recommend(const CalibrateOptions& options, PairReport* pair);

}  // namespace rigcal::internal
