#include "rigcal/estimation/solvers/solve_ax_xb_scaled.h"

#include <Eigen/QR>
#include <cmath>

#include "rigcal/estimation/solvers/solve_ax_xb_park_martin.h"
#include "rigcal/util/error.h"

namespace rigcal {

int SolveAxXbScaled(const std::vector<Rigid3>& M_a, const std::vector<Rigid3>& M_b,
                    std::vector<Rigid3>* T_a_b, std::vector<double>* scale) {
  RIGCAL_CHECK(T_a_b != nullptr && scale != nullptr);
  T_a_b->clear();
  scale->clear();
  const size_t n = M_a.size();
  if (n == 0 || n != M_b.size()) return 0;
  std::vector<Rigid3> park_martin;
  if (SolveAxXbParkMartin(M_a, M_b, &park_martin) == 0) return 0;
  const Eigen::Matrix3d R_x = park_martin[0].RotationMatrix();

  Eigen::MatrixXd a(3 * n, 4);
  Eigen::VectorXd rhs(3 * n);
  for (size_t i = 0; i < n; ++i) {
    a.block<3, 3>(3 * i, 0) = M_a[i].RotationMatrix() - Eigen::Matrix3d::Identity();
    a.block<3, 1>(3 * i, 3) = -R_x * M_b[i].translation;
    rhs.segment<3>(3 * i) = -M_a[i].translation;
  }
  const Eigen::Vector4d x = a.colPivHouseholderQr().solve(rhs);
  if (!x.allFinite()) return 0;
  T_a_b->push_back(Rigid3(R_x, Eigen::Vector3d(x.head<3>())));
  scale->push_back(x(3));
  return 1;
}

}  // namespace rigcal
