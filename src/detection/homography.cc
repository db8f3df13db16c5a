#include "homography.h"

#include <cmath>

#include <Eigen/Dense>

namespace rigcal::internal {
namespace {

// Similarity that moves the points' centroid to 0 and their mean distance to sqrt(2).
Eigen::Matrix3d Normalizer(const std::vector<Eigen::Vector2d>& pts) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  double dist = 0.0;
  for (const auto& p : pts) dist += (p - mean).norm();
  dist /= static_cast<double>(pts.size());
  const double s = dist > 1e-12 ? std::sqrt(2.0) / dist : 1.0;
  Eigen::Matrix3d t;
  t << s, 0, -s * mean.x(), 0, s, -s * mean.y(), 0, 0, 1;
  return t;
}

}  // namespace

bool FitHomography(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to,
                   Homography* h) {
  const int n = static_cast<int>(from.size());
  if (n < 4 || static_cast<int>(to.size()) != n) return false;
  const Eigen::Matrix3d ta = Normalizer(from), tb = Normalizer(to);
  Eigen::MatrixXd a(2 * n, 9);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = ta * Eigen::Vector3d(from[i].x(), from[i].y(), 1.0);
    const Eigen::Vector3d q = tb * Eigen::Vector3d(to[i].x(), to[i].y(), 1.0);
    a.row(2 * i) << 0, 0, 0, -p.x(), -p.y(), -1, q.y() * p.x(), q.y() * p.y(), q.y();
    a.row(2 * i + 1) << p.x(), p.y(), 1, 0, 0, 0, -q.x() * p.x(), -q.x() * p.y(), -q.x();
  }
  Eigen::Matrix<double, 9, 9> ata = a.transpose() * a;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eig(ata);
  if (eig.info() != Eigen::Success) return false;
  const Eigen::Matrix<double, 9, 1> v = eig.eigenvectors().col(0);
  Eigen::Matrix3d hn;
  hn << v(0), v(1), v(2), v(3), v(4), v(5), v(6), v(7), v(8);
  *h = tb.inverse() * hn * ta;
  if (!h->allFinite() || std::abs(h->determinant()) < 1e-15) return false;
  *h /= h->norm();
  return h->allFinite();
}

}  // namespace rigcal::internal
