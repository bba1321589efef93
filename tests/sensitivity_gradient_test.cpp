// Sensitivity gradients of the design problem (CVODES parameter
// sensitivities, the orbit tangent, metrics along it) against central
// differences of whole evaluations, and Ipopt with them against Ipopt with
// finite differences on the default study.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "optim/optimizer.h"
#include "paper_optimisation.h"
#include "tolerances.h"

namespace dribble {
namespace {

// Tight integration (rtol 1e-11) and Newton (1e-12) make the full finite
// differences' noise ~1e-11 / h = 1e-8 relative; both gradients then carry
// only their O(h^2) = 1e-6 truncation, with different constants.
testing::PaperOptimisation TightPaper(int dof = 1) {
  testing::PaperOptimisation paper;
  paper.base = testing::PaperModel(dof);
  paper.settings.solver = testing::TightSolver(1e-11);
  paper.settings.orbit.tolerance = 1e-12;
  return paper;
}

double RelativeDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double diff = 0.0, norm = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    diff += (a[i] - b[i]) * (a[i] - b[i]);
    norm += b[i] * b[i];
  }
  return std::sqrt(diff / norm);
}

void ExpectGradientEqualsFiniteDifferences(int dof) {
  const testing::PaperOptimisation paper = TightPaper(dof);
  DesignProblem problem = paper.Problem();
  const int n = problem.NumVariables(), m = problem.NumConstraints();
  const std::vector<double> u = problem.space().ToScaled(problem.space().Initial());
  const ProblemEvaluation centre = problem.Evaluate(u);
  ASSERT_TRUE(centre.evaluation.ok()) << centre.evaluation.message;
  const double h = 1e-3;
  const ProblemGradient g = problem.Gradient(u, centre, h);
  ASSERT_TRUE(g.ok) << g.message;
  ASSERT_EQ(static_cast<int>(g.objective.size()), n);
  ASSERT_EQ(static_cast<int>(g.constraints.size()), n * m);
  std::vector<double> fd_objective(n), fd_constraints(n * m);
  for (int i = 0; i < n; ++i) {
    std::vector<double> up = u, down = u;
    up[i] += h;
    down[i] -= h;
    const ProblemEvaluation a = problem.Evaluate(up);
    const ProblemEvaluation b = problem.Evaluate(down);
    ASSERT_TRUE(a.evaluation.ok() && b.evaluation.ok());
    fd_objective[i] = (a.objective - b.objective) / (2 * h);
    for (int j = 0; j < m; ++j) {
      fd_constraints[j * n + i] = (a.constraints[j] - b.constraints[j]) / (2 * h);
    }
  }
  EXPECT_LT(RelativeDifference(g.objective, fd_objective), 1e-5)
      << g.objective[0] << " " << g.objective[1] << " " << g.objective[2] << " vs "
      << fd_objective[0] << " " << fd_objective[1] << " " << fd_objective[2];
  for (int j = 0; j < m; ++j) {
    const std::vector<double> row(g.constraints.begin() + j * n,
                                  g.constraints.begin() + (j + 1) * n);
    const std::vector<double> fd_row(fd_constraints.begin() + j * n,
                                     fd_constraints.begin() + (j + 1) * n);
    EXPECT_LT(RelativeDifference(row, fd_row), 1e-5)
        << problem.constraint_labels()[j].text << ": sensitivity vs fd " << row[0] << " "
        << fd_row[0];
  }
  // The stencil points are not design evaluations.
  EXPECT_EQ(problem.history().size(), static_cast<std::size_t>(1 + 2 * n));
}

TEST(SensitivityGradient, EqualsFiniteDifferencesOfWholeEvaluations) {
  ExpectGradientEqualsFiniteDifferences(1);
}

// 6-DoF: LuGre bristles in both contacts, and the orbit's tangent on
// Newton's free coordinates (the lateral position pinned, the neutral
// directions dropped).
TEST(SensitivityGradient, EqualsFiniteDifferencesOfWholeEvaluationsInSixDof) {
  ExpectGradientEqualsFiniteDifferences(6);
}

}  // namespace
}  // namespace dribble

namespace dribble {
namespace {

TEST(SensitivityGradient, NotOfferedForAVariableThatMovesTheHandPeriod) {
  testing::PaperOptimisation paper;
  EXPECT_TRUE(paper.Problem().has_sensitivity_gradient());
  paper.variables.push_back(
      {"period", "model.hand.trajectory.period", 0.40, 0.50, false, std::nan("")});
  EXPECT_FALSE(paper.Problem().has_sensitivity_gradient());
  OptimizerOptions options;
  options.backend = "ipopt";
  options.gradient = GradientMethod::kSensitivity;
  DesignProblem problem = paper.Problem();
  EXPECT_THROW(Optimize(problem, options, paper.settings.solver.rtol), std::invalid_argument);
}

// Ipopt on the default study with either gradient: the same optimum within
// the metrics' noise at rtol 1e-8 (the NLopt/Ipopt comparison's 1e-5 on f),
// and the sensitivity run journals fewer evaluations (no stencil points).
TEST(SensitivityGradient, IpoptReachesTheFiniteDifferenceOptimum) {
  const testing::PaperOptimisation paper;
  OptimizerOptions fd;
  fd.backend = "ipopt";
  fd.gradient = GradientMethod::kFiniteDifference;
  OptimizerOptions sensitivity = fd;
  sensitivity.gradient = GradientMethod::kSensitivity;
  DesignProblem p1 = paper.Problem();
  const OptimizationResult a = Optimize(p1, fd, paper.settings.solver.rtol);
  DesignProblem p2 = paper.Problem();
  const OptimizationResult b = Optimize(p2, sensitivity, paper.settings.solver.rtol);
  ASSERT_TRUE(a.feasible) << a.message;
  ASSERT_TRUE(b.feasible) << b.message;
  std::printf(
      "fd: f %.10g, %ld evaluations, %.2f s; sensitivity: f %.10g, %ld evaluations, %.2f s\n",
      a.objective, a.evaluations, a.wall_time_s, b.objective, b.evaluations, b.wall_time_s);
  // As in optimization_test.cpp: 1e3 rtol (the study's 1e-8) relative on f,
  // the contact position to 0.1 mm (bounds, not derived).
  constexpr double kObjectiveAgreement = 1e3 * testing::kStudyRtol;
  constexpr double kIdentifiedContactPosition_m = 1e-4;
  EXPECT_NEAR(a.objective, b.objective, kObjectiveAgreement * std::abs(a.objective));
  EXPECT_NEAR(a.design[2], b.design[2], kIdentifiedContactPosition_m);
  EXPECT_LT(b.evaluations, a.evaluations);
}

}  // namespace
}  // namespace dribble
