// Covariance of the rig unknowns by the Schur complement of the Gauss-Newton information over
// the board poses, and the observability diagnosis of each T_camk_cam0.
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include <ceres/crs_matrix.h>

#include "rig_problem.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/geometry/se3_manifold.h"
#include "rigcal/estimation/marginal_covariance.h"

namespace rigcal::internal {
namespace {

// Inverse of a symmetric positive semi-definite matrix after Jacobi scaling; false when the
// scaled matrix's eigenvalue ratio is below 1e-12 (singular information).
bool InvertInformation(const Eigen::MatrixXd& info, Eigen::MatrixXd* inverse) {
  const int n = static_cast<int>(info.rows());
  Eigen::VectorXd scale(n);
  for (int i = 0; i < n; ++i) {
    if (!(info(i, i) > 0.0)) return false;
    scale(i) = 1.0 / std::sqrt(info(i, i));
  }
  const Eigen::MatrixXd scaled = scale.asDiagonal() * info * scale.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scaled);
  const Eigen::VectorXd values = eig.eigenvalues();
  if (!(values.minCoeff() > 1e-12 * values.maxCoeff())) return false;
  *inverse = scale.asDiagonal() * eig.eigenvectors() * values.cwiseInverse().asDiagonal() *
             eig.eigenvectors().transpose() * scale.asDiagonal();
  return true;
}

}  // namespace

RigInformation ComputeRigInformation(RigProblemData& data) {
  RigInformation out;
  Se3LeftManifold manifold;
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  AddRigResiduals(data, 0.0, &manifold, &problem);

  // Column order: active poses, then extrinsics k >= 1, free boards, free intrinsics.
  const std::vector<bool> poses = ActivePoses(data);
  const std::vector<bool> cameras = ActiveCameras(data);
  const std::vector<bool> boards = ActiveBoards(data);
  std::vector<double*> blocks;
  int num_pose_blocks = 0;
  for (size_t i = 0; i < data.poses.size(); ++i) {
    if (!poses[i]) continue;
    blocks.push_back(data.poses[i].data());
    ++num_pose_blocks;
  }
  int offset = 0;
  out.extrinsic_offset.assign(data.num_cameras, -1);
  out.board_offset.assign(data.T_ref_board.size(), -1);
  out.intrinsics_offset.assign(data.num_cameras, -1);
  for (int k = 1; k < data.num_cameras; ++k) {
    if (!cameras[k]) continue;
    blocks.push_back(data.T_cam_cam0[k].data());
    out.extrinsic_offset[k] = offset;
    offset += 6;
  }
  for (size_t b = 0; b < data.T_ref_board.size(); ++b) {
    if (!boards[b]) continue;
    blocks.push_back(data.T_ref_board[b].data());
    out.board_offset[b] = offset;
    offset += 6;
  }
  for (int k = 0; k < data.num_cameras; ++k) {
    if (!cameras[k] || !data.refine_intrinsics[k]) continue;
    blocks.push_back(data.cameras[k].params.data());
    out.intrinsics_offset[k] = offset;
    offset += static_cast<int>(data.cameras[k].params.size());
  }
  const int m = offset;
  const int p = 6 * num_pose_blocks;
  if (m == 0) {
    out.message = "no extrinsic, board or intrinsic unknowns";
    return out;
  }

  ceres::Problem::EvaluateOptions evaluate_options;
  evaluate_options.parameter_blocks = blocks;
  evaluate_options.apply_loss_function = false;
  ceres::CRSMatrix crs;
  if (!problem.Evaluate(evaluate_options, nullptr, nullptr, nullptr, &crs) ||
      crs.num_cols != p + m) {
    out.message = "the Jacobian could not be evaluated";
    return out;
  }
  // Schur complement over the 6x6 pose blocks (each residual touches one pose), row by row.
  Eigen::MatrixXd info;
  if (!ReducedInformation(crs, p, m, 0, num_pose_blocks, 6, &info)) {
    out.message = "a board pose is not determined by its corners";
    return out;
  }
  out.info = info;  // symmetric: ReducedInformation returns it so
  if (!InvertInformation(out.info, &out.cov)) {
    out.message = "the information of the extrinsics, boards and intrinsics is singular";
    return out;
  }
  out.ok = true;
  return out;
}

ObservabilityDiagnosis DiagnoseInformation(const Matrix6d& info, double s_rot, double s_trans,
                                           int num_views, const std::string& name,
                                           double unobservable, double weak) {
  ObservabilityDiagnosis d;
  d.unobservable_threshold = unobservable;
  d.weak_threshold = weak;
  Vector6d s;
  s << Eigen::Vector3d::Constant(s_rot), Eigen::Vector3d::Constant(s_trans);
  const Matrix6d normalised =
      s.asDiagonal() * info * s.asDiagonal() / std::max(1, num_views);
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(0.5 * (normalised + normalised.transpose()));
  d.eigenvalues = eig.eigenvalues();
  d.eigenvectors = eig.eigenvectors();
  for (int i = 0; i < 6; ++i) {
    const double value = d.eigenvalues(i);
    if (!(value < weak)) continue;
    const bool is_unobservable = !(value >= unobservable);
    (is_unobservable ? d.num_unobservable : d.num_weak)++;
    const Eigen::Vector3d rot = d.eigenvectors.col(i).head<3>();
    const Eigen::Vector3d trans = d.eigenvectors.col(i).tail<3>();
    std::string text = rot.squaredNorm() >= trans.squaredNorm()
                           ? "rotation of " + name + " about " + FormatAxis(rot)
                           : "translation of " + name + " along " + FormatAxis(trans);
    const double minor = std::min(rot.squaredNorm(), trans.squaredNorm());
    if (minor > 0.15) {
      text += rot.squaredNorm() >= trans.squaredNorm()
                  ? ", coupled with translation along " + FormatAxis(trans)
                  : ", coupled with rotation about " + FormatAxis(rot);
    }
    char value_text[48];
    std::snprintf(value_text, sizeof(value_text), " (eigenvalue %.1e)", value);
    d.directions.push_back(std::string(is_unobservable ? "unobservable: " : "weak: ") + text +
                           value_text);
  }
  if (d.num_unobservable + d.num_weak > 0) {
    d.advice = "add frames in which both cameras see a board, with the board (or the rig) "
               "rotated about at least two different axes and at varied distances";
  }
  return d;
}

ObservabilityDiagnosis DiagnoseCamera(const RigProblemData& data, int camera,
                                      const Matrix6d& info,
                                      const RigBundleAdjustmentOptions& options,
                                      double* view_sigma_rot, double* view_sigma_trans) {
  double var_rot = 0.0, var_trans = 0.0;
  int num_views = 0;
  std::vector<int> frames;
  for (const RigView& view : data.views) {
    if (view.camera != camera || !view.used) continue;
    const Rigid3 T = data.CamFromBoard(view);
    Matrix6d h = Matrix6d::Zero();
    for (const RigCorner& corner : view.corners) {
      if (!corner.used) continue;
      const Eigen::Vector3d p = T * corner.point_in_board;
      Eigen::Vector2d pixel;
      Eigen::Matrix<double, 2, 3> d_pixel;
      if (!data.cameras[camera].Project(p, &pixel, &d_pixel)) continue;
      Eigen::Matrix<double, 3, 6> d_point;
      d_point << -Hat(p), Eigen::Matrix3d::Identity();
      const Eigen::Matrix<double, 2, 6> j = d_pixel * d_point / data.CornerSigma(view, corner);
      h += j.transpose() * j;
    }
    Eigen::Matrix<double, 6, 6> cov;
    Eigen::MatrixXd inverse;
    if (!InvertInformation(h, &inverse)) continue;
    cov = inverse;
    var_rot += cov.topLeftCorner<3, 3>().trace() / 3.0;
    var_trans += cov.bottomRightCorner<3, 3>().trace() / 3.0;
    ++num_views;
    frames.push_back(data.pose_frame[view.pose]);
  }
  const double s_rot = num_views > 0 ? std::sqrt(var_rot / num_views) : 1.0;
  const double s_trans = num_views > 0 ? std::sqrt(var_trans / num_views) : 1.0;
  *view_sigma_rot = s_rot;
  *view_sigma_trans = s_trans;
  ObservabilityDiagnosis d =
      DiagnoseInformation(info, s_rot, s_trans, num_views, "T_cam" + std::to_string(camera) +
                                                               "_cam0",
                          options.unobservable_eigenvalue, options.weak_eigenvalue);

  // Rotation angles between the reference-board poses (camera 0's frame) of this camera's
  // views: all pairs up to 200 views, else consecutive ones.
  std::vector<Eigen::Matrix3d> rotations;
  for (const RigView& view : data.views) {
    if (view.camera == camera && view.used) {
      rotations.push_back(UnpackRigid3(data.poses[view.pose].data()).RotationMatrix());
    }
  }
  std::vector<double> angles;
  const size_t n = rotations.size();
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      if (n > 200 && j != i + 1) break;
      angles.push_back(RotationAngle(Eigen::Matrix3d(rotations[i].transpose() * rotations[j])));
    }
  }
  if (!angles.empty()) {
    std::sort(angles.begin(), angles.end());
    d.theta_min = angles.front();
    d.theta_median = angles[angles.size() / 2];
    d.theta_max = angles.back();
  }
  return d;
}

}  // namespace rigcal::internal
