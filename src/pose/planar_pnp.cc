#include "planar_pnp.h"

#include <cmath>
#include <limits>
#include <memory>

#include <ceres/ceres.h>
#include <opencv2/calib3d.hpp>

#include "rigcal/geometry/rotation.h"
#include "rigcal/geometry/se3_manifold.h"
#include "rigcal/pose/reprojection_error.h"

namespace rigcal::internal {

bool PlanarPnp(const Camera& camera, const std::vector<CornerObservation>& corners,
               Rigid3* T_cam_board) {
  std::vector<cv::Point3d> object_points;
  std::vector<cv::Point2d> image_points;
  for (const CornerObservation& corner : corners) {
    Eigen::Vector2d normalized;
    if (!camera.UnprojectToNormalized(corner.pixel, &normalized)) continue;
    object_points.emplace_back(corner.point_in_board.x(), corner.point_in_board.y(),
                               corner.point_in_board.z());
    image_points.emplace_back(normalized.x(), normalized.y());
  }
  if (object_points.size() < 4) return false;
  std::vector<cv::Mat> rvecs, tvecs;
  cv::Mat errors;
  int num_solutions = 0;
  try {
    num_solutions =
        cv::solvePnPGeneric(object_points, image_points, cv::Matx33d::eye(), cv::noArray(), rvecs,
                            tvecs, false, cv::SOLVEPNP_IPPE, cv::noArray(), cv::noArray(), errors);
  } catch (const cv::Exception&) {
    return false;  // degenerate (e.g. collinear) points
  }
  if (num_solutions < 1) return false;
  int best = 0;
  for (int i = 1; i < num_solutions; ++i) {
    if (errors.at<double>(i) < errors.at<double>(best)) best = i;
  }
  const cv::Mat& r = rvecs[best];
  const cv::Mat& t = tvecs[best];
  const Eigen::Vector3d omega(r.at<double>(0), r.at<double>(1), r.at<double>(2));
  const Eigen::Vector3d translation(t.at<double>(0), t.at<double>(1), t.at<double>(2));
  if (!omega.allFinite() || !translation.allFinite()) return false;
  *T_cam_board = Rigid3(ExpSO3(omega), translation);
  return true;
}

bool RefinePose(const Camera& camera, const std::vector<CornerObservation>& corners,
                const std::vector<double>& sigmas, int max_iterations, Rigid3* T_cam_board) {
  std::vector<double> intrinsics = camera.params;
  std::array<double, 7> pose = PackRigid3(*T_cam_board);
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  Se3LeftManifold manifold;
  VisitCameraModel(camera.model_id, [&](auto model) {
    using Model = decltype(model);
    for (size_t i = 0; i < corners.size(); ++i) {
      const double sigma = sigmas.empty() ? 1.0 : sigmas[i];
      problem.AddResidualBlock(BoardReprojectionError<Model>::Create(
                                   corners[i].pixel, corners[i].point_in_board, sigma),
                               nullptr, intrinsics.data(), pose.data());
    }
    return 0;
  });
  problem.SetParameterBlockConstant(intrinsics.data());
  problem.SetManifold(pose.data(), &manifold);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = max_iterations;
  options.function_tolerance = 1e-12;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable()) return false;
  *T_cam_board = UnpackRigid3(pose.data());
  for (const CornerObservation& corner : corners) {
    if (!((*T_cam_board * corner.point_in_board).z() > 0.0)) return false;
  }
  return true;
}

bool ResidualsAndJacobian(const Camera& camera, const std::vector<CornerObservation>& corners,
                          const Rigid3& T_cam_board, Eigen::VectorXd* residuals,
                          Eigen::Matrix<double, Eigen::Dynamic, 6>* jacobian) {
  const int n = static_cast<int>(corners.size());
  residuals->resize(2 * n);
  if (jacobian != nullptr) jacobian->resize(2 * n, 6);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = T_cam_board * corners[i].point_in_board;
    Eigen::Vector2d pixel;
    Eigen::Matrix<double, 2, 3> d_pixel_d_point;
    if (!camera.Project(p, &pixel, jacobian != nullptr ? &d_pixel_d_point : nullptr)) {
      return false;
    }
    residuals->segment<2>(2 * i) = pixel - corners[i].pixel;
    if (jacobian != nullptr) {
      // d (ExpSE3(delta) p) / d delta at 0 = [ -hat(p)  I ].
      jacobian->block<2, 3>(2 * i, 0) = -d_pixel_d_point * Hat(p);
      jacobian->block<2, 3>(2 * i, 3) = d_pixel_d_point;
    }
  }
  return true;
}

int BoardNormalSign(const Rigid3& T_cam_board) {
  const Eigen::Vector3d normal = T_cam_board.RotationMatrix().col(2);
  return normal.dot(T_cam_board.translation) > 0.0 ? 1 : -1;
}

}  // namespace rigcal::internal
