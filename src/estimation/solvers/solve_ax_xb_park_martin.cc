#include "rigcal/estimation/solvers/solve_ax_xb_park_martin.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "rigcal/geometry/rotation.h"
#include "rigcal/util/error.h"
#include "solvers/kronecker_rotation.h"

namespace rigcal {
namespace {

// Beyond this angle (rad) the sign of LogSO3's axis may flip under noise.
constexpr double kAmbiguousAngle = 2.5;
// Procrustes matrix of the rotation vectors counts as rank < 2 below this singular-value ratio.
constexpr double kRankTolerance = 1e-3;
// If no motion rotates by more than this (rad), the rotation vectors are taken as noise.
constexpr double kNoRotation = 1e-2;
// Relative weight of the translation term when it is used.
constexpr double kTranslationWeight = 1e-2;

// Sign-free first estimate: null vector of the stacked (I (x) R_A - R_B^T (x) I).
Eigen::Matrix3d KroneckerRotation(const std::vector<Rigid3>& M_a, const std::vector<Rigid3>& M_b) {
  Eigen::Matrix<double, 9, 9> normal = Eigen::Matrix<double, 9, 9>::Zero();
  for (size_t i = 0; i < M_a.size(); ++i) {
    const Eigen::Matrix<double, 9, 9> k =
        internal::KronLeft(M_a[i].RotationMatrix()) - internal::KronRight(M_b[i].RotationMatrix());
    normal += k.transpose() * k;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eig(normal);
  return internal::RotationFromNullVector(eig.eigenvectors().col(0));
}

}  // namespace

int SolveAxXbParkMartin(const std::vector<Rigid3>& M_a, const std::vector<Rigid3>& M_b,
                        std::vector<Rigid3>* T_a_b) {
  RIGCAL_CHECK(T_a_b != nullptr);
  T_a_b->clear();
  const size_t n = M_a.size();
  if (n == 0 || n != M_b.size()) return 0;

  std::vector<Eigen::Vector3d> alpha(n), beta(n);
  bool any_ambiguous = false;
  for (size_t i = 0; i < n; ++i) {
    alpha[i] = LogSO3(M_a[i].RotationMatrix());
    beta[i] = LogSO3(M_b[i].RotationMatrix());
    any_ambiguous |= alpha[i].norm() > kAmbiguousAngle && beta[i].norm() > kAmbiguousAngle;
  }
  if (any_ambiguous) {
    const Eigen::Matrix3d R0 = KroneckerRotation(M_a, M_b);
    for (size_t i = 0; i < n; ++i) {
      if (alpha[i].norm() > kAmbiguousAngle && beta[i].norm() > kAmbiguousAngle &&
          alpha[i].dot(R0 * beta[i]) < 0.0) {
        beta[i] = -beta[i];
      }
    }
  }
  // Procrustes: R_X = argmin sum |alpha - R beta|^2 = U diag(1, 1, det) V^T of sum alpha beta^T.
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < n; ++i) m += alpha[i] * beta[i].transpose();
  // No rotation (all below kNoRotation): the rotation vectors are noise; R_X t_B = t_A holds
  // exactly then, so the translations decide R_X. One axis: the rotation vectors leave R_X
  // free about it; a small multiple of the translation term (t_A ~ R_X t_B up to
  // (R_A - I) t_X, biased) fixes that direction roughly. Either way: a start for ML.
  double max_angle = 0.0;
  for (const auto& a : alpha) max_angle = std::max(max_angle, a.norm());
  Eigen::Matrix3d mt = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < n; ++i) mt += M_a[i].translation * M_b[i].translation.transpose();
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(m).singularValues();
  const double mt_norm = Eigen::JacobiSVD<Eigen::Matrix3d>(mt).singularValues()(0);
  if (max_angle < kNoRotation) {
    m = mt;
  } else if (sv(1) < kRankTolerance * sv(0) && mt_norm > 0.0) {
    m += (kTranslationWeight * sv(0) / mt_norm) * mt;
  }
  const Eigen::Matrix3d R_x = ProjectToSO3(m);

  Eigen::MatrixXd a(3 * n, 3);
  Eigen::VectorXd rhs(3 * n);
  for (size_t i = 0; i < n; ++i) {
    a.block<3, 3>(3 * i, 0) = M_a[i].RotationMatrix() - Eigen::Matrix3d::Identity();
    rhs.segment<3>(3 * i) = R_x * M_b[i].translation - M_a[i].translation;
  }
  const Eigen::Vector3d t = a.colPivHouseholderQr().solve(rhs);
  if (!t.allFinite() || !R_x.allFinite()) return 0;
  T_a_b->push_back(Rigid3(R_x, t));
  return 1;
}

}  // namespace rigcal
