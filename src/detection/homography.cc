#include "homography.h"

#include <cmath>

#include <Eigen/Dense>

namespace rigcal::internal {
namespace {

// Similarity (scale s, offset -s * mean) that moves the points' weighted
// centroid to 0 and their weighted mean distance to sqrt(2).
void Normalizer(const Eigen::Vector2d* pts, const double* w, int n, double* s, Eigen::Vector2d* mean) {
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  double sw = 0.0;
  for (int i = 0; i < n; ++i) {
    const double wi = w ? w[i] : 1.0;
    m += wi * pts[i];
    sw += wi;
  }
  m /= sw;
  double dist = 0.0;
  for (int i = 0; i < n; ++i) dist += (w ? w[i] : 1.0) * (pts[i] - m).norm();
  dist /= sw;
  *s = dist > 1e-12 ? std::sqrt(2.0) / dist : 1.0;
  *mean = m;
}

}  // namespace

bool FitHomography(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to,
                   Homography* h) {
  if (from.size() != to.size()) return false;
  return FitHomography(from.data(), to.data(), nullptr, static_cast<int>(from.size()), h);
}

bool FitHomography(const Eigen::Vector2d* from, const Eigen::Vector2d* to, const double* weights, int n,
                   Homography* h) {
  if (n < 4) return false;
  double sa, sb;
  Eigen::Vector2d ma, mb;
  Normalizer(from, weights, n, &sa, &ma);
  Normalizer(to, weights, n, &sb, &mb);
  // Normal equations of the DLT rows r1 = (0, -p, qy p), r2 = (p, 0, -qx p)
  // (p = (px, py, 1), q normalised): in 3x3 blocks
  //   [ S  0  -Sx ; 0  S  -Sy ; -Sx  -Sy  Sr ]
  // with S = sum w p p^T, Sx = sum w qx p p^T, Sy = sum w qy p p^T and
  // Sr = sum w |q|^2 p p^T.
  double s[4][6] = {};  // S, Sx, Sy, Sr; entries xx, xy, x, yy, y, 1
  for (int i = 0; i < n; ++i) {
    const double w = weights ? weights[i] : 1.0;
    const double px = sa * (from[i].x() - ma.x()), py = sa * (from[i].y() - ma.y());
    const double qx = sb * (to[i].x() - mb.x()), qy = sb * (to[i].y() - mb.y());
    const double pp[6] = {px * px, px * py, px, py * py, py, 1.0};
    const double f[4] = {w, w * qx, w * qy, w * (qx * qx + qy * qy)};
    for (int b = 0; b < 4; ++b)
      for (int e = 0; e < 6; ++e) s[b][e] += f[b] * pp[e];
  }
  auto block = [&](int b) {
    Eigen::Matrix3d m;
    m << s[b][0], s[b][1], s[b][2], s[b][1], s[b][3], s[b][4], s[b][2], s[b][4], s[b][5];
    return m;
  };
  Eigen::Matrix<double, 9, 9> ata = Eigen::Matrix<double, 9, 9>::Zero();
  ata.block<3, 3>(0, 0) = block(0);
  ata.block<3, 3>(3, 3) = block(0);
  ata.block<3, 3>(0, 6) = -block(1);
  ata.block<3, 3>(6, 0) = -block(1);
  ata.block<3, 3>(3, 6) = -block(2);
  ata.block<3, 3>(6, 3) = -block(2);
  ata.block<3, 3>(6, 6) = block(3);
  // In normalised coordinates H(2, 2) (the image of the centroid) is far from
  // 0, so fixing it to 1 leaves an 8x8 linear system (Cholesky); the
  // smallest eigenvector (the classic DLT) only when that fails.
  Eigen::Matrix<double, 9, 1> v;
  const Eigen::LLT<Eigen::Matrix<double, 8, 8>> llt(ata.topLeftCorner<8, 8>());
  const Eigen::Matrix<double, 8, 1> x = llt.solve(-ata.topRightCorner<8, 1>());
  if (llt.info() == Eigen::Success && x.allFinite() && x.cwiseAbs().maxCoeff() < 1e6) {
    v.head<8>() = x;
    v[8] = 1.0;
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eig(ata);
    if (eig.info() != Eigen::Success) return false;
    v = eig.eigenvectors().col(0);
  }
  Eigen::Matrix3d hn;
  hn << v(0), v(1), v(2), v(3), v(4), v(5), v(6), v(7), v(8);
  Eigen::Matrix3d ta, tb_inv;
  ta << sa, 0, -sa * ma.x(), 0, sa, -sa * ma.y(), 0, 0, 1;
  tb_inv << 1 / sb, 0, mb.x(), 0, 1 / sb, mb.y(), 0, 0, 1;
  *h = tb_inv * hn * ta;
  if (!h->allFinite() || std::abs(h->determinant()) < 1e-15 * std::pow(h->norm(), 3)) return false;
  *h /= h->norm();
  return h->allFinite();
}

}  // namespace rigcal::internal
