// How a Ceres solve ended, in the one spelling every estimator reports (results.json's
// `termination`): "converged", "no convergence (iteration limit)", or "failed: <Ceres'
// message>". "closed form" is the estimators' own word when no solve ran.
#pragma once

#include <string>

#include <ceres/solver.h>

namespace rigcal {

std::string SolverTermination(const ceres::Solver::Summary& summary);

}  // namespace rigcal
