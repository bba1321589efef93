// The messages MPI ranks send rank 0 round-trip exactly, NaN and infinities
// included, and a sweep merged from two shares is the whole sweep.
#include "cli/rank_messages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "test_support.h"

namespace dribble {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(RankMessages, TwoSweepSharesMergeIntoTheSingleProcessPoints) {
  SweepOptions options;
  options.first = {"model.hand.trajectory.amplitude", 0.10, 0.13, 5, false};
  options.chunk_size = 2;  // chunks {0, 1}, {2, 3}, {4}: rank 0 gets 0 and 2
  const ModelParams model = testing::PaperModel(1);
  const InitialState initial = testing::PaperInitialState();
  const SweepResult whole =
      RunSweep(model, initial, SolverParams{}, ReturnMapOptions{}, OrbitOptions{}, options);
  SweepResult merged;
  for (int rank = 0; rank < 2; ++rank) {
    SweepOptions share_options = options;
    share_options.rank = rank;
    share_options.ranks = 2;
    const SweepResult share = SolveSweepPoints(model, initial, SolverParams{}, ReturnMapOptions{},
                                               OrbitOptions{}, share_options);
    EXPECT_EQ(share.points_done, rank == 0 ? 3 : 2);
    if (rank == 0) {
      merged = share;
    } else {
      MergeSweepShare(EncodeSweepShare(share, share_options), &merged);
    }
  }
  FinishSweep(model, initial, SolverParams{}, ReturnMapOptions{}, OrbitOptions{}, options, &merged);
  EXPECT_EQ(merged.points_done, 5);
  ASSERT_EQ(merged.points.size(), whole.points.size());
  for (std::size_t i = 0; i < whole.points.size(); ++i) {
    const SweepPoint& a = whole.points[i];
    const SweepPoint& b = merged.points[i];
    EXPECT_EQ(a.status, b.status) << i;
    EXPECT_EQ(a.first_index, b.first_index);
    EXPECT_EQ(a.fixed_point, b.fixed_point) << i;
    EXPECT_EQ(a.multipliers, b.multipliers) << i;
    EXPECT_EQ(a.metrics.state_start, b.metrics.state_start) << i;
    EXPECT_TRUE(SameBits(a.metrics.apex_height, b.metrics.apex_height)) << i;
    EXPECT_TRUE(SameBits(a.metrics.stress_safety_factor, b.metrics.stress_safety_factor)) << i;
    EXPECT_EQ(a.metrics.peak_power, b.metrics.peak_power) << i;
  }
  ASSERT_EQ(merged.stable_intervals.size(), whole.stable_intervals.size());
  ASSERT_EQ(merged.bifurcations.size(), whole.bifurcations.size());
  for (std::size_t i = 0; i < whole.bifurcations.size(); ++i) {
    EXPECT_EQ(merged.bifurcations[i].first, whole.bifurcations[i].first);
    EXPECT_EQ(merged.bifurcations[i].multiplier, whole.bifurcations[i].multiplier);
  }
  EXPECT_EQ(merged.coordinates, whole.coordinates);
}

TEST(RankMessages, OptimizationRunsRoundTripBitForBit) {
  OptimizationResult r;
  r.termination = "converged";
  r.message = "xtol reached";
  r.feasible = true;
  r.names = {"width", "thickness"};
  r.design = {0.04, std::nextafter(0.00234, 1.0)};
  r.evaluation.outcome = "ok";
  r.evaluation.metrics = {{"apex_height", 0.827},
                          {"stress_safety_factor", std::numeric_limits<double>::infinity()},
                          {"odd", std::numeric_limits<double>::quiet_NaN()}};
  r.objective = -2.0727900000000001;
  ConstraintReport c;
  c.label = "spectral_radius <= 0.9";
  c.metric = "spectral_radius";
  c.value = 0.72446291647056141;
  c.bound = 0.9;
  c.g = -3.5;
  c.active = true;
  r.constraints = {c};
  r.evaluations = 42;
  r.replayed = 7;
  r.failed = 1;
  r.wall_time_s = 1.25;
  r.backend = "LN_COBYLA";
  const IndexedRuns back = DecodeOptimizationRuns(EncodeOptimizationRuns({{2, r}, {5, {}}}));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].first, 2);
  EXPECT_EQ(back[1].first, 5);
  const OptimizationResult& b = back[0].second;
  EXPECT_EQ(b.termination, r.termination);
  EXPECT_EQ(b.message, r.message);
  EXPECT_TRUE(b.feasible);
  EXPECT_EQ(b.names, r.names);
  EXPECT_EQ(b.design, r.design);
  ASSERT_EQ(b.evaluation.metrics.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(b.evaluation.metrics[i].first, r.evaluation.metrics[i].first);
    EXPECT_TRUE(SameBits(b.evaluation.metrics[i].second, r.evaluation.metrics[i].second)) << i;
  }
  EXPECT_EQ(b.objective, r.objective);
  ASSERT_EQ(b.constraints.size(), 1u);
  EXPECT_EQ(b.constraints[0].label, c.label);
  EXPECT_EQ(b.constraints[0].value, c.value);
  EXPECT_EQ(b.constraints[0].g, c.g);
  EXPECT_TRUE(b.constraints[0].active);
  EXPECT_EQ(b.evaluations, 42);
  EXPECT_EQ(b.replayed, 7);
  EXPECT_EQ(b.failed, 1);
  EXPECT_EQ(b.wall_time_s, 1.25);
  EXPECT_EQ(b.backend, r.backend);
}

TEST(RankMessages, ATruncatedMessageIsAnErrorNotACrash) {
  const std::string bytes = EncodeOptimizationRuns({{0, OptimizationResult{}}});
  EXPECT_THROW(DecodeOptimizationRuns(bytes.substr(0, bytes.size() - 3)), std::runtime_error);
  SweepResult merged;
  merged.points.resize(2);
  EXPECT_THROW(MergeSweepShare(bytes.substr(0, 5), &merged), std::runtime_error);
}

}  // namespace
}  // namespace dribble
