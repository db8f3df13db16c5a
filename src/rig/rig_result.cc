// RigBundleAdjustmentOptions::Check, names, and the result's Pair() and BriefReport().
#include <cmath>
#include <cstdio>
#include <sstream>

#include "rig_problem.h"
#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/rig/rig_bundle_adjustment.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

void Require(bool ok, const std::string& field, double value, const std::string& constraint) {
  if (ok) return;
  std::ostringstream s;
  s << "RigBundleAdjustmentOptions::" << field << " = " << value << ": must be " << constraint;
  throw InputError("", field, s.str());
}

constexpr double kRadToDeg = 180.0 / M_PI;

}  // namespace

const char* BoardTopologyName(BoardTopology topology) {
  return topology == BoardTopology::kRigid ? "rigid" : "independent";
}

void RigBundleAdjustmentOptions::Check() const {
  Require(fixed_sigma_px > 0.0 && std::isfinite(fixed_sigma_px), "fixed_sigma_px", fixed_sigma_px,
          "finite and > 0");
  Require(min_residual_sigma_px >= 0.0 && std::isfinite(min_residual_sigma_px),
          "min_residual_sigma_px", min_residual_sigma_px, "finite and >= 0");
  Require(huber_loss_px >= 0.0 && std::isfinite(huber_loss_px), "huber_loss_px", huber_loss_px,
          ">= 0 (0: no robust loss)");
  Require(outlier_probability > 0.0 && outlier_probability < 1.0, "outlier_probability",
          outlier_probability, "in (0, 1)");
  Require(max_outlier_fraction >= 0.0 && max_outlier_fraction < 1.0, "max_outlier_fraction",
          max_outlier_fraction, "in [0, 1)");
  Require(view_outlier_rms_factor > 1.0, "view_outlier_rms_factor", view_outlier_rms_factor,
          "> 1");
  Require(view_outlier_min_rms_px > 0.0, "view_outlier_min_rms_px", view_outlier_min_rms_px,
          "> 0");
  Require(max_rejection_rounds >= 0, "max_rejection_rounds", max_rejection_rounds, ">= 0");
  Require(min_corners_per_view >= 4, "min_corners_per_view", min_corners_per_view, ">= 4");
  Require(max_iterations >= 1, "max_iterations", max_iterations, ">= 1");
  Require(function_tolerance >= 0.0, "function_tolerance", function_tolerance, ">= 0");
  Require(gradient_tolerance >= 0.0, "gradient_tolerance", gradient_tolerance, ">= 0");
  Require(parameter_tolerance >= 0.0, "parameter_tolerance", parameter_tolerance, ">= 0");
  Require(num_threads >= 1, "num_threads", num_threads, ">= 1");
  Require(unobservable_eigenvalue >= 0.0, "unobservable_eigenvalue", unobservable_eigenvalue,
          ">= 0");
  Require(weak_eigenvalue >= unobservable_eigenvalue, "weak_eigenvalue", weak_eigenvalue,
          ">= unobservable_eigenvalue");
}

EstimationResult RigBundleAdjustmentResult::Pair(int a, int b) const {
  const int n = static_cast<int>(cameras.size());
  RIGCAL_CHECK(a >= 0 && a < n && b >= 0 && b < n && a != b) << "cameras " << a << ", " << b;
  EstimationResult out;
  out.status = status;
  // T_a_b = T_cama_cam0 * T_camb_cam0^-1; left perturbations d_a, d_b of the two:
  // d = d_a - Ad(T_a_b) d_b.
  const Rigid3 T_a_0 = cameras[a].T_cam_cam0, T_b_0 = cameras[b].T_cam_cam0;
  out.T_a_b = T_a_0 * T_b_0.Inverse();
  out.T_a_b_closed_form = out.T_a_b;
  out.chi2 = chi2;
  out.dof = dof;
  out.chi2_per_dof = chi2_per_dof;
  out.iterations = iterations;
  out.termination = termination;
  out.xi_norm = out.T_a_b.translation.norm();
  const RigCameraResult& cb = cameras[b];
  const double unobservable = cb.observability.unobservable_threshold;
  const double weak = cb.observability.weak_threshold;
  if (status == EstimationStatus::kOk && extrinsics_cov.rows() == 6 * (n - 1)) {
    Eigen::MatrixXd j = Eigen::MatrixXd::Zero(6, 6 * (n - 1));
    if (a > 0) j.block<6, 6>(0, 6 * (a - 1)) = Matrix6d::Identity();
    j.block<6, 6>(0, 6 * (b - 1)) = -Adjoint(out.T_a_b);
    out.cov = j * extrinsics_cov * j.transpose();
    out.cov = 0.5 * (out.cov + out.cov.transpose()).eval();
    out.sigma_xi_norm = SigmaTranslationNorm(out.T_a_b, out.cov);
    out.observability = internal::DiagnoseInformation(
        out.cov.inverse(), cb.view_sigma_rot, cb.view_sigma_trans, cb.num_views,
        "T_cam" + std::to_string(a) + "_cam" + std::to_string(b), unobservable, weak);
    out.observability.theta_min = cb.observability.theta_min;
    out.observability.theta_median = cb.observability.theta_median;
    out.observability.theta_max = cb.observability.theta_max;
  } else {
    out.observability = a == 0 ? cb.observability : cameras[a].observability;
  }
  out.message = "rig bundle adjustment (pixel level), " + message;
  return out;
}

std::string RigBundleAdjustmentResult::BriefReport() const {
  std::ostringstream s;
  char buf[256];
  s << "rig bundle adjustment: " << EstimationStatusName(status) << " (" << termination << ", "
    << iterations << " iterations, " << solve_seconds << " s): " << message << "\n";
  for (size_t k = 0; k < cameras.size(); ++k) {
    const RigCameraResult& c = cameras[k];
    std::snprintf(buf, sizeof(buf),
                  "  cam%zu %s: %d views, %d corners (%d rejected), RMS %.4f px, sigma %.4f px%s\n",
                  k, c.camera_name.c_str(), c.num_views, c.num_corners, c.num_corners_rejected,
                  c.rms_px, c.sigma_px, c.intrinsics_refined ? ", intrinsics refined" : "");
    s << buf;
    if (k == 0) continue;
    const Eigen::Vector3d t = c.T_cam_cam0.translation;
    const Eigen::Vector3d r = LogSE3(c.T_cam_cam0).head<3>();
    std::snprintf(buf, sizeof(buf),
                  "    T_cam%zu_cam0: t = [%.5f %.5f %.5f] m, |t| = %.5f m, rotvec = [%.4f %.4f "
                  "%.4f] deg\n",
                  k, t.x(), t.y(), t.z(), t.norm(), r.x() * kRadToDeg, r.y() * kRadToDeg,
                  r.z() * kRadToDeg);
    s << buf;
    if (c.cov.allFinite()) {
      std::snprintf(buf, sizeof(buf),
                    "    sigma rot [%.4f %.4f %.4f] deg, trans [%.3f %.3f %.3f] mm\n",
                    std::sqrt(c.cov(0, 0)) * kRadToDeg, std::sqrt(c.cov(1, 1)) * kRadToDeg,
                    std::sqrt(c.cov(2, 2)) * kRadToDeg, std::sqrt(c.cov(3, 3)) * 1e3,
                    std::sqrt(c.cov(4, 4)) * 1e3, std::sqrt(c.cov(5, 5)) * 1e3);
      s << buf;
    }
    for (const std::string& d : c.observability.directions) s << "    " << d << "\n";
  }
  if (!rejected_views.empty()) s << "  " << rejected_views.size() << " views rejected\n";
  return s.str();
}

}  // namespace rigcal
