#include "rigcal/estimation/solver_termination.h"

namespace rigcal {

std::string SolverTermination(const ceres::Solver::Summary& summary) {
  switch (summary.termination_type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS:
      return "converged";
    case ceres::NO_CONVERGENCE:
      return "no convergence (iteration limit)";
    default:
      return "failed: " + summary.message;
  }
}

}  // namespace rigcal
