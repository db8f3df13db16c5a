#include "rigcal/estimation/marginal_covariance.h"

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace rigcal::internal {

bool ReducedInformation(const ceres::CRSMatrix& jacobian, int kept_begin, int kept_size,
                        int eliminated_begin, int num_blocks, int block_size,
                        Eigen::MatrixXd* info) {
  const int f = kept_size, b = block_size;
  if (f <= 0 || b <= 0 || num_blocks < 0) return false;
  const int eliminated_end = eliminated_begin + num_blocks * b;
  Eigen::MatrixXd h_ff = Eigen::MatrixXd::Zero(f, f);
  std::vector<Eigen::MatrixXd> h_fk(num_blocks, Eigen::MatrixXd::Zero(f, b));
  std::vector<Eigen::MatrixXd> h_kk(num_blocks, Eigen::MatrixXd::Zero(b, b));
  Eigen::VectorXd row_f(f), row_k(b);
  for (int r = 0; r < jacobian.num_rows; ++r) {
    row_f.setZero();
    row_k.setZero();
    int k = -1;
    for (int i = jacobian.rows[r]; i < jacobian.rows[r + 1]; ++i) {
      const int col = jacobian.cols[i];
      if (col >= kept_begin && col < kept_begin + f) {
        row_f(col - kept_begin) = jacobian.values[i];
        continue;
      }
      if (col < eliminated_begin || col >= eliminated_end) return false;
      const int block = (col - eliminated_begin) / b;
      if (k >= 0 && block != k) return false;
      k = block;
      row_k(col - eliminated_begin - b * k) = jacobian.values[i];
    }
    h_ff.noalias() += row_f * row_f.transpose();
    if (k < 0) continue;
    h_fk[k].noalias() += row_f * row_k.transpose();
    h_kk[k].noalias() += row_k * row_k.transpose();
  }
  for (int k = 0; k < num_blocks; ++k) {
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(h_kk[k]);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) return false;
    h_ff.noalias() -= h_fk[k] * ldlt.solve(h_fk[k].transpose());
  }
  *info = 0.5 * (h_ff + h_ff.transpose());
  return true;
}

bool MarginalCovarianceOfFirstBlock(const ceres::CRSMatrix& jacobian, int first_size,
                                    int block_size, Eigen::MatrixXd* cov) {
  const int f = first_size, b = block_size;
  if (f <= 0 || b <= 0 || jacobian.num_cols < f || (jacobian.num_cols - f) % b != 0) return false;
  Eigen::MatrixXd s;
  if (!ReducedInformation(jacobian, 0, f, f, (jacobian.num_cols - f) / b, b, &s)) return false;
  const Eigen::VectorXd d = s.diagonal();
  if (!(d.minCoeff() > 0.0) || !d.allFinite()) return false;
  const Eigen::VectorXd inv_sqrt = d.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd scaled = inv_sqrt.asDiagonal() * s * inv_sqrt.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scaled);
  if (eig.info() != Eigen::Success) return false;
  const Eigen::VectorXd lambda = eig.eigenvalues();  // increasing
  if (!(lambda(0) > 1e-14 * lambda(f - 1))) return false;
  const Eigen::MatrixXd& v = eig.eigenvectors();
  *cov = inv_sqrt.asDiagonal() * (v * lambda.cwiseInverse().asDiagonal() * v.transpose()) *
         inv_sqrt.asDiagonal();
  *cov = 0.5 * (*cov + cov->transpose());
  return true;
}

}  // namespace rigcal::internal
