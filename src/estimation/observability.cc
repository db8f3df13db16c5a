#include "observability.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rigcal/geometry/rotation.h"

namespace rigcal::internal {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

std::string Sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1e", x);
  return buf;
}

std::string Deg(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f deg", rad * kRadToDeg);
  return buf;
}

struct Part {
  std::string text;
  Eigen::Vector3d dir;
  double weight;
  bool is_translation;
};

// Describes one eigenvector of the normalised information (6 or 12 entries, then scalars).
std::string DescribeDirection(ModelKind kind, const Eigen::VectorXd& v,
                              const Eigen::Vector3d& dominant_axis,
                              const std::vector<ScalarUnknown>& scalars) {
  std::vector<Part> parts;
  const char* names[2] = {"T_a_b", "T_w_v"};
  const int num_se3 = static_cast<int>(v.size() - scalars.size()) / 6;
  for (size_t j = 0; j < scalars.size(); ++j) {
    const double w = v(6 * num_se3 + j);
    parts.push_back({scalars[j].name, Eigen::Vector3d::Zero(), w * w, false});
  }
  for (int u = 0; u < num_se3; ++u) {
    const Eigen::Vector3d rot = v.segment<3>(6 * u), trans = v.segment<3>(6 * u + 3);
    parts.push_back({std::string("rotation of ") + names[u] + " about " + FormatAxis(rot), rot,
                     rot.squaredNorm(), false});
    parts.push_back({std::string("translation of ") + names[u] + " along " + FormatAxis(trans),
                     trans, trans.squaredNorm(), true});
  }
  std::sort(parts.begin(), parts.end(),
            [](const Part& a, const Part& b) { return a.weight > b.weight; });
  std::string out;
  for (size_t i = 0; i < parts.size(); ++i) {
    const Part& p = parts[i];
    if (i > 0 && p.weight < 0.15) break;
    std::string text = p.text;
    const bool along_axis = dominant_axis.squaredNorm() > 0.0 && p.is_translation &&
                            std::abs(p.dir.normalized().dot(dominant_axis)) > 0.9;
    if (along_axis && p.text.find("T_a_b") != std::string::npos) {
      text = "translation of T_a_b along the rotation axis " + FormatAxis(dominant_axis) +
             " of camera a";
      if (kind == ModelKind::kC)
        text = "translation along the rotation axis " + FormatAxis(dominant_axis) + " of camera a";
    }
    if (!out.empty()) out += ", coupled with ";
    out += text;
  }
  return out;
}

}  // namespace

const char* ModelName(ModelKind kind) {
  switch (kind) {
    case ModelKind::kA:
      return "A";
    case ModelKind::kB:
      return "B";
    case ModelKind::kC:
      return "C";
  }
  return "?";
}

std::vector<Eigen::Vector3d> DataRotations(ModelKind kind, const std::vector<Rigid3>& camera_a) {
  std::vector<Eigen::Vector3d> out;
  if (kind == ModelKind::kC) {
    for (const Rigid3& m : camera_a) out.push_back(LogSO3(m.RotationMatrix()));
    return out;
  }
  const size_t n = camera_a.size();
  for (size_t i = 0; i + 1 < n; ++i) {
    const size_t j_end = n <= 200 ? n : i + 2;
    for (size_t j = i + 1; j < j_end; ++j) {
      out.push_back(
          LogSO3((camera_a[i].rotation.conjugate() * camera_a[j].rotation).toRotationMatrix()));
    }
  }
  return out;
}

namespace {

// Theta statistics and the dominant axis (sign-free scatter of the rotation vectors).
void FillThetaStatistics(const std::vector<Eigen::Vector3d>& rotations, ObservabilityDiagnosis* d) {
  if (rotations.empty()) return;
  std::vector<double> theta;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& w : rotations) {
    theta.push_back(w.norm());
    scatter += w * w.transpose();
  }
  std::sort(theta.begin(), theta.end());
  d->theta_min = theta.front();
  d->theta_max = theta.back();
  const size_t m = theta.size();
  d->theta_median = m % 2 ? theta[m / 2] : 0.5 * (theta[m / 2 - 1] + theta[m / 2]);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  const Eigen::Vector3d ev = eig.eigenvalues();
  if (ev(2) > 0.0 && ev(1) < 1e-2 * ev(2)) d->dominant_axis = eig.eigenvectors().col(2);
}

// S F S / n with S the RMS measurement sigmas (rotation, translation) per tangent entry
// (scalars: the translation sigma over ScalarUnknown::length).
Eigen::MatrixXd NormalisedInformation(const Eigen::MatrixXd& fisher, const NuisanceModel& model,
                                      const std::vector<int>& active,
                                      const std::vector<ScalarUnknown>& scalars) {
  double var_rot = 0.0, var_trans = 0.0;
  for (int k : active) {
    var_rot += (model.cov_a[k].topLeftCorner<3, 3>().trace() +
                model.cov_b[k].topLeftCorner<3, 3>().trace()) /
               6.0;
    var_trans += (model.cov_a[k].bottomRightCorner<3, 3>().trace() +
                  model.cov_b[k].bottomRightCorner<3, 3>().trace()) /
                 6.0;
  }
  const double n = std::max<size_t>(active.size(), 1);
  const int dim = static_cast<int>(fisher.rows());
  Eigen::VectorXd s(dim);
  const int num_se3_entries = dim - static_cast<int>(scalars.size());
  for (int i = 0; i < dim; ++i) {
    if (i >= num_se3_entries) {
      s(i) = std::sqrt(var_trans / n) / scalars[i - num_se3_entries].length;
      continue;
    }
    s(i) = std::sqrt(((i % 6) < 3 ? var_rot : var_trans) / n);
  }
  const Eigen::MatrixXd fn = s.asDiagonal() * fisher * s.asDiagonal() / n;
  return 0.5 * (fn + fn.transpose());
}

// Counts the unobservable and weak eigenvalues; returns the number of unobservable
// directions that are (> 90%) translation. The last `num_scalars` entries are scalars.
int CountDirections(ObservabilityDiagnosis* d, int num_scalars) {
  int translation_null = 0;
  const int dim = static_cast<int>(d->eigenvalues.size());
  const int num_se3 = (dim - num_scalars) / 6;
  for (int i = 0; i < dim; ++i) {
    const double ev = d->eigenvalues(i);
    if (ev >= d->unobservable_threshold) {
      if (ev < d->weak_threshold) ++d->num_weak;
      continue;
    }
    ++d->num_unobservable;
    double trans = 0.0;
    for (int u = 0; u < num_se3; ++u) {
      trans += d->eigenvectors.col(i).segment<3>(6 * u + 3).squaredNorm();
    }
    if (trans > 0.9) ++translation_null;
  }
  return translation_null;
}

std::string Advice(ModelKind kind, const ObservabilityDiagnosis& d, bool no_rotation) {
  const std::string what = kind == ModelKind::kC ? "motions" : "poses";
  if (no_rotation) {
    return "Rotate the rig between views: the " + what +
           " need rotations of tens of degrees about at least two non-parallel axes" +
           (kind == ModelKind::kC ? " (Model C: the larger the better, > 60 deg ideally)." : ".");
  }
  if (d.dominant_axis.squaredNorm() > 0.0) {
    return "All rotations are about one axis " + FormatAxis(d.dominant_axis) +
           " (e.g. planar motion); add " + what +
           " that rotate about a second, non-parallel axis (tilt or roll the rig by 20 deg or "
           "more).";
  }
  if (d.theta_max < 20.0 / kRadToDeg) {
    return "The rotations are small (largest " + Deg(d.theta_max) +
           "); larger rotations about varied axes make the weak directions observable.";
  }
  return "Add " + what + " that vary the rig's orientation about different axes.";
}

// The scalar that makes up more than half of unit vector v (whose last `num_scalars` entries
// are the scalars), or -1: such a direction is named by the scalar alone.
int DominantScalar(const Eigen::VectorXd& v, int num_scalars) {
  for (int j = 0; j < num_scalars; ++j) {
    const double w = v(v.size() - num_scalars + j);
    if (w * w > 0.5) return j;
  }
  return -1;
}

}  // namespace

ObservabilityDiagnosis Diagnose(ModelKind kind, const Eigen::MatrixXd& fisher,
                                const NuisanceModel& model, const std::vector<int>& active,
                                const std::vector<Eigen::Vector3d>& rotations,
                                const EstimatorOptions& options,
                                const std::vector<ScalarUnknown>& scalars) {
  ObservabilityDiagnosis d;
  d.unobservable_threshold = options.unobservable_eigenvalue;
  d.weak_threshold = options.weak_eigenvalue;
  FillThetaStatistics(rotations, &d);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(
      NormalisedInformation(fisher, model, active, scalars));
  d.eigenvalues = eig.eigenvalues();
  d.eigenvectors = eig.eigenvectors();
  if (!d.eigenvalues.allFinite()) {
    d.num_unobservable = static_cast<int>(fisher.rows());
    d.directions.push_back("unobservable: the Fisher information is not finite");
    d.advice = "check the input poses and covariances";
    return d;
  }
  // Three unobservable translation directions: "all of xi" (and eta), said once.
  const int num_scalars = static_cast<int>(scalars.size());
  const bool no_rotation = CountDirections(&d, num_scalars) >= 3 && kind != ModelKind::kA;
  std::vector<bool> scalar_flagged(scalars.size(), false);
  if (no_rotation) {
    d.directions.push_back(
        kind == ModelKind::kC
            ? "unobservable: all of xi: the motions contain no rotation (largest " +
                  Deg(d.theta_max) + ")"
            : "unobservable: all of xi together with eta (the translations of T_a_b and T_w_v): "
              "the poses contain no rotation relative to each other (largest " +
                  Deg(d.theta_max) + ")");
  }
  for (int i = 0; i < d.eigenvalues.size(); ++i) {
    const double ev = d.eigenvalues(i);
    if (ev >= d.weak_threshold) break;
    const bool unobservable = ev < d.unobservable_threshold;
    const Eigen::VectorXd v = d.eigenvectors.col(i);
    const int scalar = DominantScalar(v, num_scalars);
    if (scalar >= 0) {
      scalar_flagged[scalar] = true;
      d.directions.push_back(std::string(unobservable ? "unobservable: " : "weak: ") +
                             scalars[scalar].name + scalars[scalar].reason +
                             " (normalised eigenvalue " + Sci(ev) + ")");
      continue;
    }
    if (no_rotation && unobservable) continue;
    d.directions.push_back(std::string(unobservable ? "unobservable: " : "weak: ") +
                           DescribeDirection(kind, v, d.dominant_axis, scalars) +
                           " (normalised eigenvalue " + Sci(ev) + ")");
  }
  // Advice for the SE(3) directions only if some of them are weak or unobservable.
  const int scalar_count =
      static_cast<int>(std::count(scalar_flagged.begin(), scalar_flagged.end(), true));
  if (d.num_unobservable + d.num_weak > scalar_count) d.advice = Advice(kind, d, no_rotation);
  for (int j = 0; j < num_scalars; ++j) {
    if (!scalar_flagged[j] || scalars[j].advice.empty()) continue;
    d.advice += (d.advice.empty() ? "" : " ") + scalars[j].advice;
  }
  return d;
}

}  // namespace rigcal::internal
