#pragma once
/// Ipopt adapter: gradients of f and g by central differences in the scaled
/// design (one-sided at the bounds) or from parameter sensitivities
/// (DesignProblem::Gradient, the same step along the orbit tangent),
/// limited-memory Hessian. A failed
/// evaluation returns false to Ipopt, which then cuts the step.
#include <string>
#include <vector>

#include "optim/design_problem.h"

namespace dribble {

struct IpoptRun {
  std::string status;  ///< Ipopt's return status
  bool ok = false;
  std::vector<double> u;
};

IpoptRun RunIpopt(DesignProblem& problem, const std::vector<double>& u0, int max_iterations,
                  double tolerance, double fd_step, bool sensitivity_gradient = false);

}  // namespace dribble
