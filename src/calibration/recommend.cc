// Model recommendation from the measured numbers, with the paper's rule of
// thumb (A where available; C when rotations exceed ~60 deg; B avoided) as
// context in the text.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pair_models.h"
#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/util/option_names.h"

namespace rigcal::internal {
namespace {

std::string Mm(double metres) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.3f mm", 1e3 * metres);
  return buf;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Candidate {
  ExtrinsicModel model;
  double sigma_t;    // standard deviation of the translation vector (sqrt trace), m
  double inflation;  // sqrt(chi2/dof) when applied, else 1
  bool weak;
};

// A usable model's case for being recommended: its translation sigma, inflated by its chi2
// when that exceeds the threshold, and whether it has a weak direction.
Candidate MakeCandidate(const CalibrateOptions& options, const ModelReport& m) {
  const EstimationResult& e = m.estimate;
  const double sigma_t = std::sqrt(TranslationCovariance(e.T_a_b, e.cov).trace());
  const double chi2 = e.chi2_per_dof;
  const double inflation =
      (std::isfinite(chi2) && chi2 > options.chi2_inflation_threshold) ? std::sqrt(chi2) : 1.0;
  return {m.model, sigma_t, inflation, e.observability.num_weak > 0};
}

// The pair's notes on a usable model: sigmas kept although the chi-square test failed within
// the variance factor, and Table I far from the estimator's covariance.
void AddModelNotes(const CalibrateOptions& options, const ModelReport& m, PairReport* pair) {
  const EstimationResult& e = m.estimate;
  if (m.consistency.noise_underestimated) {
    char buf[400];
    std::snprintf(buf, sizeof(buf),
                  "Model %s: chi2/dof %.3g fails the chi-square test at level %g, within the "
                  "variance factor %.0f that unmodelled per-view errors (lens model, board "
                  "flatness, timing jitter) explain: the estimate is kept, but its sigmas are "
                  "likely %.1fx too small.",
                  ExtrinsicModelName(m.model), m.consistency.chi2 / m.consistency.dof, m.consistency.alpha,
                  m.consistency.max_variance_factor,
                  std::sqrt(m.consistency.chi2 / m.consistency.dof));
    pair->notes.push_back(buf);
  }
  // Table I beside the estimator.
  const double pred = m.prediction.sigma_xi_norm, est = e.sigma_xi_norm;
  if (!(std::isfinite(pred) && std::isfinite(est) && pred > 0 && est > 0)) return;
  const double ratio = pred / est;
  if (ratio > options.prediction_disagreement_factor ||
      ratio < 1.0 / options.prediction_disagreement_factor) {
    char buf[512];
    std::snprintf(buf, sizeof(buf),
                  "Model %s: Table I (%s) predicts sigma|xi| = %s, the estimator's "
                  "covariance gives %s (ratio %.2f). Table I is a first-order, "
                  "correlation-free analysis%s; the estimator's covariance uses every "
                  "measurement's full 6x6 covariance.",
                  ExtrinsicModelName(m.model), m.prediction.equation.c_str(), Mm(pred).c_str(), Mm(est).c_str(),
                  ratio,
                  m.model == ExtrinsicModel::kA   ? " that also drops the direction noise of the translations"
                  : m.model == ExtrinsicModel::kC ? " whose triangle geometry assumes rotation axes "
                                     "perpendicular to xi"
                                   : " that also assumes Sigma_psi = Sigma_theta / 4");
    pair->notes.push_back(buf);
  }
}

// "A 0.027 mm, B 0.019 mm (inflated by chi2), ..." of the candidates.
std::string CandidateFigures(const std::vector<Candidate>& candidates) {
  std::string figures;
  for (const Candidate& c : candidates) {
    figures += (figures.empty() ? "" : ", ") + std::string(ExtrinsicModelName(c.model)) + " " +
               Mm(c.sigma_t * c.inflation) + (c.inflation > 1.0 ? " (inflated by chi2)" : "") +
               (c.weak ? " (weak direction)" : "");
  }
  return figures;
}

// The model --model asked for, when it is usable; otherwise why not.
void RecommendRequested(const CalibrateOptions& options, const std::string& figures,
                        PairReport* pair) {
  const ExtrinsicModel requested = *options.model;
  const ModelReport* m = pair->Model(requested);
  const std::string name = ExtrinsicModelName(requested);
  const std::string requested_by = OptionName("CalibrateOptions::model");
  if (m != nullptr && m->status == ModelStatus::kOk) {
    pair->recommended = requested;
    pair->recommendation = "Model " + name + " was requested (" + requested_by + ").";
  } else {
    pair->recommendation = "Model " + name +
                           " was requested (" + requested_by + ") but is " +
                           (m ? ModelStatusName(m->status) : "not available") +
                           (m && !m->reason.empty() ? ": " + m->reason : "");
  }
  if (!figures.empty()) pair->recommendation += " Translation sigmas: " + figures + ".";
}

// Trustworthy candidates (no weak direction) first, then the lowest sigma; null if none.
const Candidate* BestCandidate(const std::vector<Candidate>& candidates) {
  const Candidate* best = nullptr;
  for (const Candidate& c : candidates) {
    if (best == nullptr || (best->weak && !c.weak) ||
        (best->weak == c.weak && c.sigma_t * c.inflation < best->sigma_t * best->inflation)) {
      best = &c;
    }
  }
  return best;
}

// The paper's rule of thumb as context for the chosen model.
std::string RuleOfThumb(ExtrinsicModel model, const PairReport& pair) {
  if (model == ExtrinsicModel::kA) {
    return " This agrees with the paper's rule of thumb: Model A wherever a common board is seen.";
  }
  if (model == ExtrinsicModel::kC) {
    const ModelReport* c = pair.Model(ExtrinsicModel::kC);
    const double median_theta_deg =
        c && !c->theta.empty() ? Median(c->theta) * 180.0 / M_PI : 0.0;
    char buf[200];
    std::snprintf(buf, sizeof(buf),
                  " The paper expects Model C to beat Model A only for rotations above ~60 deg; "
                  "the median rotation of these motions is %.0f deg.",
                  median_theta_deg);
    return buf;
  }
  return " The paper advises against Model B where A or C can be used; here neither gave a "
         "usable estimate with a lower sigma.";
}

}  // namespace

void Recommend(const CalibrateOptions& options, PairReport* pair) {
  std::vector<Candidate> candidates;
  for (ModelReport& m : pair->models) {
    if (m.status != ModelStatus::kOk) continue;
    candidates.push_back(MakeCandidate(options, m));
    AddModelNotes(options, m, pair);
  }
  const std::string figures = CandidateFigures(candidates);
  if (options.model) {
    RecommendRequested(options, figures, pair);
    return;
  }
  const Candidate* best = BestCandidate(candidates);
  if (best == nullptr) {
    pair->recommendation = "no model is usable with this data; see each model's diagnosis.";
    return;
  }
  pair->recommended = best->model;
  pair->recommendation =
      std::string("lowest translation sigma among the usable models (s_t = sqrt(trace Cov(t)), "
                  "the total of the three sigma_trans, not the table's s|t|, the sigma of the "
                  "length |t|: ") +
      figures + ")." + RuleOfThumb(best->model, *pair);
}

}  // namespace rigcal::internal
