#include "format_util.h"

#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/report/results_writer.h"

namespace rigcal::internal {

ModelFigures FiguresOf(const ModelReport& m) {
  ModelFigures f;
  if (m.status == ModelStatus::kNotApplicable) return f;
  // Table I at an estimate the gates rejected (or never made) is no prediction.
  if (m.status != ModelStatus::kInconsistent && m.prediction.sigma_xi_norm > 0.0) {
    f.sigma_xi_pred_mm = 1e3 * m.prediction.sigma_xi_norm;
  }
  if (m.status == ModelStatus::kInconsistent && m.consistency.dof > 0) {
    f.chi2_per_dof = m.consistency.chi2 / m.consistency.dof;  // the evidence against it
  }
  if (m.status != ModelStatus::kOk) return f;
  const Rigid3 T = ToCnCnm1(m.estimate);
  const Matrix6d cov = ToCnCnm1Covariance(m.estimate);
  const Eigen::Matrix3d cov_t = TranslationCovariance(T, cov);
  f.t_mm = 1e3 * T.translation;
  f.rot_deg = kRadToDeg * LogSO3(T.RotationMatrix());
  f.angle_deg = kRadToDeg * RotationAngle(T);
  for (int i = 0; i < 3; ++i) {
    f.sigma_t_mm(i) = 1e3 * std::sqrt(cov_t(i, i));
    f.sigma_rot_deg(i) = kRadToDeg * std::sqrt(cov(i, i));
  }
  f.xi_mm = 1e3 * m.estimate.xi_norm;
  f.sigma_xi_est_mm = 1e3 * m.estimate.sigma_xi_norm;
  f.chi2_per_dof = m.estimate.chi2_per_dof;
  return f;
}

RigCameraFigures FiguresOf(const RigCameraPose& c) {
  RigCameraFigures f;
  const Rigid3 T_ref_cam = c.T_cam_ref.Inverse();
  f.position_mm = 1e3 * T_ref_cam.translation;
  f.sigma_position_mm =
      1e3 * std::sqrt(TranslationCovariance(T_ref_cam, InverseCovariance(c.T_cam_ref, c.cov)).trace());
  f.sigma_rot_deg = kRadToDeg * std::sqrt(c.cov.topLeftCorner<3, 3>().trace());
  return f;
}

}  // namespace rigcal::internal
