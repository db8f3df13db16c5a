// `rigcal simulate`'s engine: the paper's Monte Carlo (Section V, Fig. 4) over a sweep of
// rotation magnitudes theta, for Models A, B and C, with the Cramer-Rao bound and the paper's
// Table I prediction beside the measured errors.
//
// For every theta and trial: a ground truth and trajectory (paper_scenario.h, one per trial,
// shared by the three models), independent noisy measurements for each model, and the
// maximum-likelihood estimate of each model (fast_ml.h: the cost of EstimateModelA/B/C,
// started at the truth as the paper does, or at rigcal's closed form). Per theta and model:
//  - rmse_xi_norm:     RMSE of |xi_est| - |xi| (the paper's metric), m;
//  - rmse_translation: RMSE of |t_est - t| over the translation of T_a_b, m;
//  - rmse_rotation:    RMSE of the rotation error angle of T_a_b, rad;
//  - sqrt_crb_*:       the same quantities predicted by the Cramer-Rao bound at the truth:
//                      sqrt(mean over trials of the bound's variance of |xi| (first order,
//                      SigmaTranslationNorm), of the trace of the translation covariance, of the
//                      trace of the rotation block); an efficient estimator has rmse = sqrt_crb;
//  - table1_sigma_xi_norm: the paper's Table I (uncertainty/table1_prediction.h, evaluated on
//                      the noise-free measurements and the true extrinsics), as rigcal's
//                      reporter combines it: S = mean_i(S_i) / N over the N measurements (the
//                      reading of the reference row); sqrt(mean over trials of S);
//                      +inf in a degeneration zone of the formula;
//  - table1_mean_sigma_xi_norm: the simulator's own evaluation of the same reading (kept as a
//                      cross-check of the reporter's; the two agree);
//  - failed: trials whose solve did not converge within max_iterations or returned a non-finite
//    estimate (left out of the RMSE: e.g. Model B at theta = 180 deg with axes perpendicular to
//    xi, where the cost is flat along xi); unobservable / weak (over all trials): the normalised
//    Fisher information at the final estimate has an eigenvalue below FastMlOptions'
//    thresholds (ObservabilityDiagnosis' definition); converged ones stay in the RMSE.
// Optional peer solvers (e.g. OpenCV's hand-eye methods, opencv_hand_eye.h) run on exactly the
// same noisy measurements and get the same error columns.
//
// Determinism: trial (theta index i, trial j) draws its truth from Random(TrialSeed(seed, i, j))
// and model m's noise from Random(TrialSeed(seed, i, j) mixed with m), whatever the number of
// threads and whichever models are enabled; per-trial outcomes are reduced in trial order, so
// SimulationCsv is byte-identical for any thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "rigcal/data/measurements.h"
#include "rigcal/simulation/fast_ml.h"
#include "rigcal/simulation/paper_scenario.h"

namespace rigcal {

enum class SimulationInit {
  kTruth,       // the paper's choice: start every solve at the ground truth
  kClosedForm,  // start at rigcal's closed form (SolveAxB, SolveAxYbShah, SolveAxXbParkMartin)
};

// "truth" or "closed-form".
const char* SimulationInitName(SimulationInit init);

struct SimulationOptions {
  // The paper's setup; scenario.theta is replaced by each value of `thetas`.
  PaperScenario scenario;
  // Rotation magnitudes swept, rad, each in [0, pi]. Default: 5 deg, then 10 to 180 deg in
  // steps of 10 (19 values).
  std::vector<double> thetas = DefaultThetas();
  int trials = 1000;  // per theta
  uint64_t seed = 1;
  int threads = 0;  // 0: std::thread::hardware_concurrency()
  std::vector<MlModel> models = {MlModel::kA, MlModel::kB, MlModel::kC};
  SimulationInit init = SimulationInit::kTruth;
  FastMlOptions solver;

  static std::vector<double> DefaultThetas();
  // Throws CheckError naming the field, its value and the broken constraint.
  void Check() const;
};

// A comparison method run on the same trials. `solve` gets the trial's noisy measurements
// (Models A and B: `pairs`; Model C: `motions`; the other is empty) and writes T_a_b; it
// returns false (or throws) on failure. Must be safe to call from several threads at once.
struct PeerSolver {
  std::string name;  // CSV `method`, e.g. "opencv_park"
  MlModel model = MlModel::kC;
  std::function<bool(const std::vector<PosePair>& pairs, const std::vector<MotionPair>& motions,
                     Rigid3* T_a_b)>
      solve;
};

// One CSV row: one theta, one model, one method.
struct SimulationRow {
  double theta = 0.0;  // rad
  MlModel model = MlModel::kA;
  std::string method;  // "rigcal_ml" or a peer's name
  bool is_peer = false;
  int trials = 0;
  int failed = 0;
  int unobservable = 0;                    // rigcal_ml only
  int weak = 0;                            // rigcal_ml only
  double rmse_xi_norm = 0.0;               // m
  double rmse_translation = 0.0;           // m
  double rmse_rotation = 0.0;              // rad
  double sqrt_crb_xi_norm = 0.0;           // m
  double sqrt_crb_translation = 0.0;       // m
  double sqrt_crb_rotation = 0.0;          // rad
  double table1_sigma_xi_norm = 0.0;       // m
  double table1_mean_sigma_xi_norm = 0.0;  // m
  double mean_iterations = 0.0;            // rigcal_ml only: linearisations per solve
};

struct SimulationResult {
  SimulationOptions options;
  // Theta-major; per theta the models in options.models order, rigcal_ml first, then the
  // peers of that model in the given order.
  std::vector<SimulationRow> rows;
  // Timing (varies run to run; not in the CSV).
  int threads_used = 0;
  double wall_seconds = 0.0;
  // Thread CPU seconds summed over trials and threads: in each method's solves (rigcal_ml per
  // model under "rigcal_ml A" etc.), and in the whole per-trial work (data, solves, CRB,
  // Table I). wall_seconds is the elapsed time of the whole run.
  std::vector<std::pair<std::string, double>> solve_seconds;
  double trial_seconds = 0.0;

  // The row of (theta index, model, method); throws CheckError if absent.
  const SimulationRow& Row(int theta_index, MlModel model,
                           const std::string& method = "rigcal_ml") const;
};

// Derives the seed of trial `trial` at theta index `theta_index` (SplitMix64 of the three).
uint64_t TrialSeed(uint64_t seed, int theta_index, int trial);

// Runs the sweep on options.threads threads (util/parallel.h; results do not depend on the
// count). Throws CheckError if options.Check() fails.
SimulationResult RunSimulation(const SimulationOptions& options,
                               const std::vector<PeerSolver>& peers = {});

// CSV text (header line, then one line per row):
//   theta_deg,theta_rad,model,method,trials,failed_fraction,unobservable_fraction,
//   weak_fraction,rmse_xi_norm_m,sqrt_crb_xi_norm_m,table1_sigma_xi_norm_m,
//   table1_mean_sigma_xi_norm_m,rmse_translation_m,sqrt_crb_translation_m,rmse_rotation_rad,
//   sqrt_crb_rotation_rad,mean_iterations
// Numbers with %.9g; "inf"/"nan" as such; fields that do not apply to a peer are empty.
std::string SimulationCsv(const SimulationResult& result);

}  // namespace rigcal
