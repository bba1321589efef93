// Parameter sweeps: thread-count independence, and that a reported period
// doubling is one the forward simulation shows.
#include <gtest/gtest.h>

#include <cmath>

#include "model/analysis/parameter_sweep.h"
#include "model/system/parameter_path.h"
#include "test_support.h"

namespace dribble {
namespace {

SweepResult Sweep(const SweepOptions& options) {
  SweepProblem problem;
  problem.base = testing::PaperModel(1);
  problem.start.state = testing::PaperInitialState();
  return RunSweep(problem, options);
}

TEST(ParameterSweep, ParallelSweepIsBitIdenticalToTheSerialSweep) {
  SweepOptions options;
  options.first = {"model.finger.youngs_modulus", 5e10, 3e11, 6, true, {}};
  options.second = SweepAxis{"model.hand.trajectory.period", 0.43, 0.47, 3, false, {}};
  options.chunk_size = 2;
  options.threads = 1;
  const SweepResult serial = Sweep(options);
  options.threads = 2;
  const SweepResult parallel = Sweep(options);
  ASSERT_EQ(serial.points.size(), 18u);
  ASSERT_EQ(parallel.points.size(), serial.points.size());
  int converged = 0;
  for (std::size_t i = 0; i < serial.points.size(); ++i) {
    const SweepPoint& a = serial.points[i];
    const SweepPoint& b = parallel.points[i];
    EXPECT_EQ(a.status, b.status);
    converged += a.ok();
    ASSERT_EQ(a.fixed_point.size(), b.fixed_point.size());
    for (int k = 0; k < a.fixed_point.size(); ++k) EXPECT_EQ(a.fixed_point[k], b.fixed_point[k]);
    ASSERT_EQ(a.multipliers.size(), b.multipliers.size());
    for (std::size_t k = 0; k < a.multipliers.size(); ++k)
      EXPECT_EQ(a.multipliers[k], b.multipliers[k]);
    EXPECT_EQ(a.metrics.peak_power, b.metrics.peak_power);
    EXPECT_EQ(a.metrics.contact_time_hand, b.metrics.contact_time_hand);
  }
  EXPECT_EQ(converged, 18);
  ASSERT_EQ(serial.bifurcations.size(), parallel.bifurcations.size());
  ASSERT_EQ(serial.stable_intervals.size(), parallel.stable_intervals.size());
}

// The state at every period start of a forward simulation after a transient.
std::vector<Eigen::Vector2d> PeriodStarts(double amplitude, int transient, int periods) {
  ModelParams p = testing::PaperModel(1);
  p.hand.trajectory.sine.amplitude = amplitude;
  const DribbleModel model(p);
  HybridSimulator sim(model, testing::TightSolver(1e-10));
  PeriodMetricsRecorder metrics(model);
  SimulationOptions options;
  options.periods = transient + periods;
  const SimulationResult r =
      sim.Run(MakeHybridState(model, testing::PaperInitialState()), options, &metrics);
  EXPECT_TRUE(r.status.ok()) << r.status.message;
  std::vector<Eigen::Vector2d> starts;
  for (std::size_t k = transient; k < metrics.periods().size(); ++k) {
    starts.emplace_back(metrics.periods()[k].ball_height_start,
                        metrics.periods()[k].ball_velocity_start);
  }
  return starts;
}

TEST(ParameterSweep, AReportedPeriodDoublingIsSeenInTheForwardSimulation) {
  SweepOptions options;
  options.first = {"model.hand.trajectory.amplitude", 0.10, 0.16, 7, false, {}};
  const SweepResult sweep = Sweep(options);
  ASSERT_EQ(sweep.bifurcations.size(), 1u);
  const Bifurcation& pd = sweep.bifurcations.front();
  EXPECT_EQ(pd.kind, "period_doubling");
  EXPECT_TRUE(pd.stable_below);
  constexpr double kBracketedMultiplier = 0.05;                   // a bound, not derived
  EXPECT_NEAR(pd.multiplier.real(), -1.0, kBracketedMultiplier);  // the bisection brackets |m| = 1
  EXPECT_GT(pd.first, 0.12);
  EXPECT_LT(pd.first, 0.15);
  ASSERT_FALSE(sweep.stable_intervals.empty());
  EXPECT_NEAR(sweep.stable_intervals.front().from, 0.10, testing::kRoundOff);

  // Before: the motion settles on one state per period. After: it alternates
  // between two (period 2), and they differ clearly.
  const auto before = PeriodStarts(pd.first - 0.01, 150, 4);
  for (std::size_t k = 1; k < before.size(); ++k) {
    EXPECT_LT((before[k] - before[k - 1]).norm(), 1e-6) << "period-1 before the doubling";
  }
  const auto after = PeriodStarts(pd.first + 0.01, 150, 4);
  ASSERT_EQ(after.size(), 4u);
  EXPECT_LT((after[2] - after[0]).norm(), 1e-6) << "period 2 after the doubling";
  EXPECT_LT((after[3] - after[1]).norm(), 1e-6);
  EXPECT_GT((after[1] - after[0]).norm(), 1e-3) << "not period 1";
}

TEST(ParameterSweep, UnknownParameterPathIsRejectedWithTheKnownOnes) {
  SweepOptions options;
  options.first = {"model.finger.stiffnes", 1.0, 2.0, 3, false, {}};
  const ValidationReport report = Validate(options, testing::PaperModel(1));
  ASSERT_FALSE(report.ok());
  EXPECT_EQ(report.problems().front().path, "sweep.param");
  EXPECT_NE(report.problems().front().message.find("finger.thickness"), std::string::npos);
  ModelParams p;
  EXPECT_EQ(FindParameter(&p, "model.finger.thickness"), &p.finger.thickness);
  EXPECT_EQ(FindParameter(&p, "finger.youngs_modulus"), &p.finger.material.youngs_modulus);
}

}  // namespace
}  // namespace dribble
