#include "rigcal/estimation/solvers/solve_ax_yb_shah.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "rigcal/util/error.h"
#include "solvers/kronecker_rotation.h"

namespace rigcal {

int SolveAxYbShah(const std::vector<Rigid3>& T_w_a, const std::vector<Rigid3>& T_v_b,
                  std::vector<Rigid3>* T_a_b, std::vector<Rigid3>* T_w_v) {
  RIGCAL_CHECK(T_a_b != nullptr && T_w_v != nullptr);
  T_a_b->clear();
  T_w_v->clear();
  const size_t n = T_w_a.size();
  if (n < 2 || n != T_v_b.size()) return 0;

  // Rotations: null vector of K = [I (x) R_A, -(R_B^T (x) I)], via the 18x18 normal matrix.
  Eigen::Matrix<double, 18, 18> normal = Eigen::Matrix<double, 18, 18>::Zero();
  for (size_t i = 0; i < n; ++i) {
    Eigen::Matrix<double, 9, 18> k;
    k.leftCols<9>() = internal::KronLeft(T_w_a[i].RotationMatrix());
    k.rightCols<9>() = -internal::KronRight(T_v_b[i].RotationMatrix());
    normal += k.transpose() * k;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 18, 18>> eig(normal);
  const Eigen::Matrix<double, 18, 1> v = eig.eigenvectors().col(0);
  // One common scale for both halves: fix its sign and size by R_X, then project each.
  Eigen::Matrix<double, 9, 1> vx = v.head<9>(), vy = v.tail<9>();
  const double det_x = Eigen::Map<const Eigen::Matrix3d>(vx.data()).determinant();
  if (det_x < 0.0) {
    vx = -vx;
    vy = -vy;
  }
  const Eigen::Matrix3d R_x = internal::RotationFromNullVector(vx);
  const Eigen::Matrix3d R_y = internal::RotationFromNullVector(vy);

  // Translations: [R_A  -I] [t_X; t_Y] = R_Y t_B - t_A, stacked.
  Eigen::MatrixXd a(3 * n, 6);
  Eigen::VectorXd rhs(3 * n);
  for (size_t i = 0; i < n; ++i) {
    a.block<3, 3>(3 * i, 0) = T_w_a[i].RotationMatrix();
    a.block<3, 3>(3 * i, 3) = -Eigen::Matrix3d::Identity();
    rhs.segment<3>(3 * i) = R_y * T_v_b[i].translation - T_w_a[i].translation;
  }
  const Eigen::VectorXd t = a.colPivHouseholderQr().solve(rhs);
  if (!t.allFinite() || !R_x.allFinite() || !R_y.allFinite()) return 0;
  T_a_b->push_back(Rigid3(R_x, Eigen::Vector3d(t.head<3>())));
  T_w_v->push_back(Rigid3(R_y, Eigen::Vector3d(t.tail<3>())));
  return 1;
}

}  // namespace rigcal
