#include "rigcal/simulation/monte_carlo.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>

#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/uncertainty/table1_prediction.h"
#include "rigcal/util/error.h"
#include "rigcal/util/parallel.h"

namespace rigcal {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU time of the calling thread, s: per-method timings stay meaningful on a loaded machine.
double ThreadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// What one method gave on one trial.
struct MethodOutcome {
  bool failed = true;
  bool unobservable = false;
  bool weak = false;
  double sq_xi = 0.0, sq_trans = 0.0, sq_rot = 0.0;
  int iterations = 0;
  double seconds = 0.0;
};

// One model on one trial: the bound and prediction (method independent), then the methods.
struct ModelOutcome {
  double crb_xi = 0.0, crb_trans = 0.0, crb_rot = 0.0;  // variances
  double table1_xi = 0.0;                               // variance, PredictModelX's combination
  double table1_mean_xi = 0.0;  // variance, mean per-measurement variance / N
  MethodOutcome ml;
  std::vector<MethodOutcome> peers;  // in the order of the model's peers
};

struct TrialOutcome {
  std::vector<ModelOutcome> models;  // options.models order
  double seconds = 0.0;
};

void Score(const Rigid3& estimate, const Rigid3& truth, MethodOutcome* out) {
  if (!estimate.rotation.coeffs().allFinite() || !estimate.translation.allFinite()) {
    out->failed = true;
    return;
  }
  out->failed = false;
  const double dxi = estimate.translation.norm() - truth.translation.norm();
  out->sq_xi = dxi * dxi;
  out->sq_trans = (estimate.translation - truth.translation).squaredNorm();
  const double dr = RotationDistance(estimate, truth);
  out->sq_rot = dr * dr;
}

void FillBound(const Matrix6d& crb, const Rigid3& truth, ModelOutcome* out) {
  if (!crb.allFinite()) {
    out->crb_xi = out->crb_trans = out->crb_rot = std::numeric_limits<double>::infinity();
    return;
  }
  const double s = SigmaTranslationNorm(truth, crb);
  out->crb_xi = s * s;
  out->crb_trans = TranslationCovariance(truth, crb).trace();
  out->crb_rot = crb.topLeftCorner<3, 3>().trace();
}

double Square(double x) { return x * x; }

// The two readings of Table I for N measurements (see monte_carlo.h): rigcal's
// inverse-variance combination, and the mean per-measurement variance over N.
void FillTable1(const TableIPrediction& p, ModelOutcome* out) {
  out->table1_xi = Square(p.sigma_xi_norm);
  double sum = 0.0;
  for (double s : p.per_measurement_sigma) sum += s * s;
  const double n = std::max<size_t>(p.per_measurement_sigma.size(), 1);
  out->table1_mean_xi = sum / (n * n);
}

// Per-thread buffers reused from trial to trial (see fast_ml.cc's Workspace: fresh memory's
// page faults dominate on some VMs).
struct Buffers {
  PaperTruth truth;
  std::vector<PosePair> pairs, clean_pairs;
  std::vector<MotionPair> motions, clean_motions;
  FastMlProblem problem, clean;
};

Buffers& ThreadBuffers() {
  thread_local Buffers buffers;
  return buffers;
}

class TrialRunner {
 public:
  TrialRunner(const SimulationOptions& options, const std::vector<PeerSolver>& peers)
      : options_(options) {
    for (MlModel m : options.models) {
      std::vector<const PeerSolver*> list;
      for (const PeerSolver& p : peers) {
        if (p.model == m) list.push_back(&p);
      }
      peers_.push_back(list);
    }
  }

  const std::vector<std::vector<const PeerSolver*>>& peers() const { return peers_; }

  TrialOutcome Run(int theta_index, int trial) const {
    const double t0 = ThreadCpuSeconds();
    PaperScenario scenario = options_.scenario;
    scenario.theta = options_.thetas[theta_index];
    const uint64_t trial_seed = TrialSeed(options_.seed, theta_index, trial);
    Random truth_rng(trial_seed);
    Buffers& buf = ThreadBuffers();
    MakePaperTruth(scenario, truth_rng, &buf.truth);
    const PaperTruth& truth = buf.truth;
    TrialOutcome outcome;
    for (size_t mi = 0; mi < options_.models.size(); ++mi) {
      const MlModel model = options_.models[mi];
      Random noise(SplitMix64(trial_seed ^ (0x5bd1e995ULL * (static_cast<uint64_t>(model) + 1))));
      outcome.models.push_back(RunModel(model, scenario, truth, noise, peers_[mi]));
    }
    outcome.seconds = ThreadCpuSeconds() - t0;
    return outcome;
  }

 private:
  ModelOutcome RunModel(MlModel model, const PaperScenario& scenario, const PaperTruth& truth,
                        Random& noise, const std::vector<const PeerSolver*>& peers) const {
    ModelOutcome out;
    Buffers& buf = ThreadBuffers();
    std::vector<PosePair>& pairs = buf.pairs;
    std::vector<PosePair>& clean_pairs = buf.clean_pairs;
    std::vector<MotionPair>& motions = buf.motions;
    std::vector<MotionPair>& clean_motions = buf.clean_motions;
    FastMlProblem& problem = buf.problem;
    FastMlProblem& clean = buf.clean;
    pairs.clear();
    motions.clear();
    switch (model) {
      case MlModel::kA:
        MakeModelAPairs(truth, scenario, &noise, &pairs);
        MakeModelAPairs(truth, scenario, nullptr, &clean_pairs);
        FillTable1(PredictModelA(clean_pairs, truth.T_a_b), &out);
        break;
      case MlModel::kB:
        MakeModelBPairs(truth, scenario, &noise, &pairs);
        MakeModelBPairs(truth, scenario, nullptr, &clean_pairs);
        FillTable1(PredictModelB(clean_pairs, truth.T_a_b, truth.T_w_v), &out);
        break;
      case MlModel::kC:
        MakeModelCMotions(truth, scenario, &noise, &motions);
        MakeModelCMotions(truth, scenario, nullptr, &clean_motions);
        FillTable1(PredictModelC(clean_motions, truth.T_a_b), &out);
        break;
    }
    if (model == MlModel::kC) {
      MakeFastMlProblem(motions, &problem);
      MakeFastMlProblem(clean_motions, &clean);
    } else {
      MakeFastMlProblem(model, pairs, &problem);
      MakeFastMlProblem(model, clean_pairs, &clean);
    }
    FillBound(FastCramerRaoBound(clean, truth.T_a_b, truth.T_w_v), truth.T_a_b, &out);

    const double t0 = ThreadCpuSeconds();
    Rigid3 x0 = truth.T_a_b, y0 = truth.T_w_v;
    bool start_ok = true;
    if (options_.init == SimulationInit::kClosedForm) {
      start_ok = FastMlClosedForm(problem, &x0, &y0);
    }
    if (start_ok) {
      const FastMlResult r = SolveFastMl(problem, x0, y0, options_.solver);
      out.ml.iterations = r.iterations;
      out.ml.unobservable = r.unobservable;
      out.ml.weak = r.weak;
      if (r.converged) Score(r.T_a_b, truth.T_a_b, &out.ml);
    }
    out.ml.seconds = ThreadCpuSeconds() - t0;

    for (const PeerSolver* peer : peers) {
      MethodOutcome m;
      const double tp = ThreadCpuSeconds();
      Rigid3 estimate;
      bool ok = false;
      try {
        ok = peer->solve(pairs, motions, &estimate);
      } catch (const std::exception&) {
        ok = false;
      }
      m.seconds = ThreadCpuSeconds() - tp;
      if (ok) Score(estimate, truth.T_a_b, &m);
      out.peers.push_back(m);
    }
    return out;
  }

  const SimulationOptions& options_;
  std::vector<std::vector<const PeerSolver*>> peers_;
};

// Reduces one method over the trials of one theta, in trial order.
void Reduce(const std::vector<const MethodOutcome*>& outcomes, SimulationRow* row) {
  row->trials = static_cast<int>(outcomes.size());
  double sq_xi = 0.0, sq_trans = 0.0, sq_rot = 0.0, iterations = 0.0;
  int ok = 0;
  for (const MethodOutcome* m : outcomes) {
    iterations += m->iterations;
    if (m->unobservable) ++row->unobservable;
    if (m->weak) ++row->weak;
    if (m->failed) {
      ++row->failed;
      continue;
    }
    ++ok;
    sq_xi += m->sq_xi;
    sq_trans += m->sq_trans;
    sq_rot += m->sq_rot;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  row->rmse_xi_norm = ok > 0 ? std::sqrt(sq_xi / ok) : nan;
  row->rmse_translation = ok > 0 ? std::sqrt(sq_trans / ok) : nan;
  row->rmse_rotation = ok > 0 ? std::sqrt(sq_rot / ok) : nan;
  row->mean_iterations = row->trials > 0 ? iterations / row->trials : 0.0;
}

std::string Num(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.9g", x);
  return buf;
}

}  // namespace

const char* SimulationInitName(SimulationInit init) {
  return init == SimulationInit::kClosedForm ? "closed-form" : "truth";
}

std::vector<double> SimulationOptions::DefaultThetas() {
  std::vector<double> t = {5.0 * M_PI / 180.0};
  for (int d = 10; d <= 180; d += 10) t.push_back(d * M_PI / 180.0);
  return t;
}

void SimulationOptions::Check() const {
  scenario.Check();
  solver.Check();
  RIGCAL_CHECK(!thetas.empty()) << "thetas is empty";
  for (double t : thetas) {
    RIGCAL_CHECK(t >= 0.0 && t <= M_PI) << "thetas: " << t << " rad is outside [0, pi]";
  }
  RIGCAL_CHECK(trials >= 1) << "trials = " << trials << " must be >= 1";
  RIGCAL_CHECK(threads >= 0) << "threads = " << threads << " must be >= 0";
  RIGCAL_CHECK(!models.empty()) << "models is empty";
  for (size_t i = 0; i < models.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      RIGCAL_CHECK(models[i] != models[j]) << "models: " << MlModelName(models[i]) << " twice";
    }
  }
}

const SimulationRow& SimulationResult::Row(int theta_index, MlModel model,
                                           const std::string& method) const {
  const double theta = options.thetas.at(theta_index);
  for (const SimulationRow& r : rows) {
    if (r.theta == theta && r.model == model && r.method == method) return r;
  }
  RIGCAL_CHECK(false) << "no row for theta index " << theta_index << ", model "
                      << MlModelName(model) << ", method " << method;
  return rows.front();
}

uint64_t TrialSeed(uint64_t seed, int theta_index, int trial) {
  uint64_t h = SplitMix64(seed);
  h = SplitMix64(h ^ (static_cast<uint64_t>(theta_index) + 0x632be59bd9b4e019ULL));
  return SplitMix64(h ^ (static_cast<uint64_t>(trial) * 0xd6e8feb86659fd93ULL + 1));
}

SimulationResult RunSimulation(const SimulationOptions& options,
                               const std::vector<PeerSolver>& peers) {
  options.Check();
  const auto t0 = Clock::now();
  SimulationResult result;
  result.options = options;
  const int num_thetas = static_cast<int>(options.thetas.size());
  const int total = num_thetas * options.trials;
  const int threads = ThreadsFor(total, options.threads);
  result.threads_used = threads;

  const TrialRunner runner(options, peers);
  std::vector<TrialOutcome> outcomes(total);
  ParallelFor(total, threads, [&](int task) {
    outcomes[task] = runner.Run(task / options.trials, task % options.trials);
  });

  // Reduction in (theta, model, method, trial) order.
  std::vector<double> ml_seconds(options.models.size(), 0.0);
  std::vector<std::vector<double>> peer_seconds(options.models.size());
  for (size_t mi = 0; mi < options.models.size(); ++mi) {
    peer_seconds[mi].assign(runner.peers()[mi].size(), 0.0);
  }
  for (int ti = 0; ti < num_thetas; ++ti) {
    for (size_t mi = 0; mi < options.models.size(); ++mi) {
      SimulationRow base;
      base.theta = options.thetas[ti];
      base.model = options.models[mi];
      double crb_xi = 0.0, crb_trans = 0.0, crb_rot = 0.0, table1 = 0.0, table1_mean = 0.0;
      std::vector<const MethodOutcome*> ml;
      for (int j = 0; j < options.trials; ++j) {
        const ModelOutcome& m = outcomes[ti * options.trials + j].models[mi];
        crb_xi += m.crb_xi;
        crb_trans += m.crb_trans;
        crb_rot += m.crb_rot;
        table1 += m.table1_xi;
        table1_mean += m.table1_mean_xi;
        ml.push_back(&m.ml);
        ml_seconds[mi] += m.ml.seconds;
      }
      const double n = options.trials;
      base.sqrt_crb_xi_norm = std::sqrt(crb_xi / n);
      base.sqrt_crb_translation = std::sqrt(crb_trans / n);
      base.sqrt_crb_rotation = std::sqrt(crb_rot / n);
      base.table1_sigma_xi_norm = std::sqrt(table1 / n);
      base.table1_mean_sigma_xi_norm = std::sqrt(table1_mean / n);
      SimulationRow row = base;
      row.method = "rigcal_ml";
      Reduce(ml, &row);
      result.rows.push_back(row);
      for (size_t pi = 0; pi < runner.peers()[mi].size(); ++pi) {
        std::vector<const MethodOutcome*> po;
        for (int j = 0; j < options.trials; ++j) {
          const MethodOutcome& m = outcomes[ti * options.trials + j].models[mi].peers[pi];
          po.push_back(&m);
          peer_seconds[mi][pi] += m.seconds;
        }
        SimulationRow prow = base;
        prow.method = runner.peers()[mi][pi]->name;
        prow.is_peer = true;
        Reduce(po, &prow);
        result.rows.push_back(prow);
      }
    }
  }
  for (const TrialOutcome& o : outcomes) result.trial_seconds += o.seconds;
  for (size_t mi = 0; mi < options.models.size(); ++mi) {
    result.solve_seconds.emplace_back(std::string("rigcal_ml ") + MlModelName(options.models[mi]),
                                      ml_seconds[mi]);
    for (size_t pi = 0; pi < runner.peers()[mi].size(); ++pi) {
      result.solve_seconds.emplace_back(runner.peers()[mi][pi]->name, peer_seconds[mi][pi]);
    }
  }
  result.wall_seconds = Since(t0);
  return result;
}

std::string SimulationCsv(const SimulationResult& result) {
  std::string out =
      "theta_deg,theta_rad,model,method,trials,failed_fraction,unobservable_fraction,"
      "weak_fraction,rmse_xi_norm_m,sqrt_crb_xi_norm_m,table1_sigma_xi_norm_m,"
      "table1_mean_sigma_xi_norm_m,rmse_translation_m,sqrt_crb_translation_m,rmse_rotation_rad,"
      "sqrt_crb_rotation_rad,"
      "mean_iterations\n";
  for (const SimulationRow& r : result.rows) {
    const double n = std::max(r.trials, 1);
    out += Num(r.theta * 180.0 / M_PI) + "," + Num(r.theta) + "," + MlModelName(r.model) + "," +
           r.method + "," + std::to_string(r.trials) + "," + Num(r.failed / n) + "," +
           (r.is_peer ? "" : Num(r.unobservable / n)) + "," + (r.is_peer ? "" : Num(r.weak / n)) +
           "," + Num(r.rmse_xi_norm) + "," + Num(r.sqrt_crb_xi_norm) + "," +
           Num(r.table1_sigma_xi_norm) + "," + Num(r.table1_mean_sigma_xi_norm) + "," +
           Num(r.rmse_translation) + "," + Num(r.sqrt_crb_translation) + "," +
           Num(r.rmse_rotation) + "," + Num(r.sqrt_crb_rotation) + "," +
           (r.is_peer ? "" : Num(r.mean_iterations)) + "\n";
  }
  return out;
}

}  // namespace rigcal
