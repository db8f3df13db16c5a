// The marginal covariance of one parameter block of a least-squares problem whose other
// blocks are independent of each other (a camera's intrinsics and its views' poses), from
// the problem's sparse Jacobian: the inverse of the Schur complement of J^T J.
#pragma once

#include <ceres/crs_matrix.h>

#include <Eigen/Core>

namespace rigcal::internal {

// `jacobian`'s columns: the kept block (its first `first_size` columns), then blocks of
// `block_size` columns each; every row touches at most one of those trailing blocks.
// Computes S = H_ff - sum_k H_fk H_kk^-1 H_kf over the blocks k and *cov = S^-1 (unit-variance
// residuals). False when S, or some H_kk, is singular: a Jacobi-scaled eigenvalue below
// 1e-14 of the largest (what the data cannot determine), or a row touches two trailing blocks.
// O(rows): each row adds to its own block's sums only.
bool MarginalCovarianceOfFirstBlock(const ceres::CRSMatrix& jacobian, int first_size,
                                    int block_size, Eigen::MatrixXd* cov);

}  // namespace rigcal::internal
