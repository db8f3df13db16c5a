// Marginal information and covariance of some parameters of a least-squares problem whose
// other parameter blocks are independent of each other given those (a camera's intrinsics
// and its views' poses; a rig's extrinsics and its frames' board poses), from the problem's
// sparse Jacobian: the Schur complement of J^T J, accumulated row by row. O(rows) time, and
// memory for one small block per eliminated block: neither J^T J nor a dense copy of J is
// formed.
#pragma once

#include <ceres/crs_matrix.h>

#include <Eigen/Core>

namespace rigcal::internal {

// Columns of `jacobian`: [kept_begin, kept_begin + kept_size) are kept, and
// [eliminated_begin, eliminated_begin + num_blocks * block_size) are blocks of `block_size`
// columns to eliminate; every row touches at most one of those blocks, and no other column.
// *info = H_kk - sum_b H_kb H_bb^-1 H_bk (unit-variance residuals). False when a row breaks
// the structure or some H_bb is singular.
bool ReducedInformation(const ceres::CRSMatrix& jacobian, int kept_begin, int kept_size,
                        int eliminated_begin, int num_blocks, int block_size,
                        Eigen::MatrixXd* info);

// The covariance of the first `first_size` columns, the rest being blocks of `block_size`:
// the inverse of ReducedInformation. False when that is singular: a Jacobi-scaled
// eigenvalue below 1e-14 of the largest (what the data cannot determine).
bool MarginalCovarianceOfFirstBlock(const ceres::CRSMatrix& jacobian, int first_size,
                                    int block_size, Eigen::MatrixXd* cov);

}  // namespace rigcal::internal
