#include "vo_geometry.h"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

namespace rigcal::vo {

bool TriangulateLinear(const std::vector<Rigid3>& cam_from_world,
                       const std::vector<Eigen::Vector2d>& normalized, Eigen::Vector3d* point) {
  const int n = static_cast<int>(cam_from_world.size());
  if (n < 2 || normalized.size() != cam_from_world.size()) return false;
  Eigen::MatrixXd a(2 * n, 4);
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix<double, 3, 4> p = cam_from_world[i].ToMatrix3x4();
    a.row(2 * i) = normalized[i].x() * p.row(2) - p.row(0);
    a.row(2 * i + 1) = normalized[i].y() * p.row(2) - p.row(1);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  const Eigen::Vector4d x = svd.matrixV().col(3);
  if (!(std::abs(x[3]) > 1e-12 * x.head<3>().norm())) return false;
  *point = x.head<3>() / x[3];
  return point->allFinite();
}

double RayAngle(const Rigid3& pose_a, const Eigen::Vector2d& a, const Rigid3& pose_b,
                const Eigen::Vector2d& b) {
  const Eigen::Vector3d ray_a = pose_a.rotation.conjugate() * a.homogeneous();
  const Eigen::Vector3d ray_b = pose_b.rotation.conjugate() * b.homogeneous();
  return std::atan2(ray_a.cross(ray_b).norm(), ray_a.dot(ray_b));
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  double median = values[mid];
  if (values.size() % 2 == 0) {
    median = 0.5 * (median + *std::max_element(values.begin(), values.begin() + mid));
  }
  return median;
}

}  // namespace rigcal::vo
