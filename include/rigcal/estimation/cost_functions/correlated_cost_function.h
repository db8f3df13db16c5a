// Joint whitening of residual blocks whose noises are correlated (e.g. Model C motions that
// share a pose: consecutive-frame odometry, or a star from a common origin).
//
// Given K inner cost functions returning RAW (unwhitened) errors e_k, stacked
// e = [e_0; e_1; ...] (R rows), and W with W^T W = Sigma^-1 for the joint covariance Sigma
// of e (W = L^-1 with L L^T = Sigma, lower triangular), the residual is
//   r = W e,   so |r|^2 = e^T Sigma^-1 e,
// and d r / d p_g = sum over inner blocks k that use group parameter block g of
//   W[:, rows of k] * d e_k / d p_g.
// A single residual block: Ceres sees all parameters coupled (use a dense linear solver).
#pragma once

#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "rigcal/util/error.h"

namespace rigcal {

class CorrelatedCostFunction : public ceres::CostFunction {
 public:
  // inner[k]: raw cost function k (ownership taken). block_indices[k][j]: index into the
  // group's parameter blocks of inner k's j-th parameter block. block_sizes[g]: size of group
  // block g. whitening: R x R lower-triangular W, R = sum of the inner residual counts.
  CorrelatedCostFunction(std::vector<std::unique_ptr<ceres::CostFunction>> inner,
                         std::vector<std::vector<int>> block_indices,
                         const std::vector<int>& block_sizes, Eigen::MatrixXd whitening)
      : inner_(std::move(inner)),
        block_indices_(std::move(block_indices)),
        whitening_(std::move(whitening)) {
    RIGCAL_CHECK_EQ(inner_.size(), block_indices_.size());
    int rows = 0;
    for (size_t k = 0; k < inner_.size(); ++k) {
      row_offset_.push_back(rows);
      rows += inner_[k]->num_residuals();
      const auto& sizes = inner_[k]->parameter_block_sizes();
      RIGCAL_CHECK_EQ(sizes.size(), block_indices_[k].size());
      for (size_t j = 0; j < sizes.size(); ++j) {
        RIGCAL_CHECK_EQ(sizes[j], block_sizes.at(block_indices_[k][j]));
      }
    }
    RIGCAL_CHECK(whitening_.rows() == rows && whitening_.cols() == rows)
        << "whitening is " << whitening_.rows() << "x" << whitening_.cols() << ", need " << rows;
    set_num_residuals(rows);
    *mutable_parameter_block_sizes() = block_sizes;
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const int rows = num_residuals();
    const auto& group_sizes = parameter_block_sizes();
    Eigen::VectorXd raw(rows);
    if (jacobians != nullptr) {
      for (size_t g = 0; g < group_sizes.size(); ++g) {
        if (jacobians[g] != nullptr)
          Eigen::Map<RowMajor>(jacobians[g], rows, group_sizes[g]).setZero();
      }
    }
    for (size_t k = 0; k < inner_.size(); ++k) {
      const auto& sizes = inner_[k]->parameter_block_sizes();
      const int n = inner_[k]->num_residuals();
      const int r0 = row_offset_[k];
      std::vector<const double*> params(sizes.size());
      std::vector<RowMajor> jac(sizes.size());
      std::vector<double*> jac_ptrs(sizes.size(), nullptr);
      for (size_t j = 0; j < sizes.size(); ++j) {
        const int g = block_indices_[k][j];
        params[j] = parameters[g];
        if (jacobians != nullptr && jacobians[g] != nullptr) {
          jac[j].resize(n, sizes[j]);
          jac_ptrs[j] = jac[j].data();
        }
      }
      if (!inner_[k]->Evaluate(params.data(), raw.data() + r0,
                               jacobians != nullptr ? jac_ptrs.data() : nullptr)) {
        return false;
      }
      if (jacobians == nullptr) continue;
      // W is lower triangular: rows above r0 get nothing from block k.
      for (size_t j = 0; j < sizes.size(); ++j) {
        if (jac_ptrs[j] == nullptr) continue;
        const int g = block_indices_[k][j];
        Eigen::Map<RowMajor> out(jacobians[g], rows, group_sizes[g]);
        out.bottomRows(rows - r0).noalias() += whitening_.block(r0, r0, rows - r0, n) * jac[j];
      }
    }
    Eigen::Map<Eigen::VectorXd>(residuals, rows).noalias() =
        whitening_.triangularView<Eigen::Lower>() * raw;
    return true;
  }

 private:
  std::vector<std::unique_ptr<ceres::CostFunction>> inner_;
  std::vector<std::vector<int>> block_indices_;
  std::vector<int> row_offset_;
  Eigen::MatrixXd whitening_;
};

}  // namespace rigcal
