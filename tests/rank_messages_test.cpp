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
  options.first = {"model.hand.trajectory.amplitude", 0.10, 0.13, 5, false, {}};
  options.chunk_size = 2;  // chunks {0, 1}, {2, 3}, {4}: rank 0 gets 0 and 2
  SweepProblem problem;
  problem.base = testing::PaperModel(1);
  problem.start.state = testing::PaperInitialState();
  const SweepResult whole = RunSweep(problem, options);
  SweepResult merged;
  for (int rank = 0; rank < 2; ++rank) {
    SweepOptions share_options = options;
    share_options.rank = rank;
    share_options.ranks = 2;
    const SweepResult share = SolveSweepPoints(problem, share_options);
    EXPECT_EQ(share.points_done, rank == 0 ? 3 : 2);
    if (rank == 0) {
      merged = share;
    } else {
      MergeSweepShare(EncodeSweepShare(share, share_options), &merged);
    }
  }
  FinishSweep(problem, options, &merged);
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

TEST(RankMessages, StartOutcomesRoundTripBitForBit) {
  StartOutcome o;
  o.start = 3;
  o.has_best = true;
  o.best.sequence = 17;
  o.best.design = {0.04, std::nextafter(0.00234, 1.0)};
  o.best.evaluation.outcome = EvaluationOutcome::kOk;
  o.best.evaluation.message = "fine";
  o.best.evaluation.metrics = {{"apex_height", 0.827},
                               {"stress_safety_factor", std::numeric_limits<double>::infinity()},
                               {"odd", std::numeric_limits<double>::quiet_NaN()}};
  o.best.objective = -2.0727900000000001;
  o.best.constraints = {-3.5, std::nextafter(0.0, -1.0)};
  o.best.max_violation = 1e-300;
  o.best.feasible = true;
  o.best.replayed = true;
  o.best.wall_time_s = 0.5;
  o.evaluations = 42;
  o.replayed = 7;
  o.failed = 1;
  o.interrupted = true;
  o.ok = true;
  o.status = "XTOL_REACHED";
  o.wall_time_s = 1.25;
  const IndexedStarts back = DecodeStartOutcomes(EncodeStartOutcomes({{2, o}, {5, {}}}));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].first, 2);
  EXPECT_EQ(back[1].first, 5);
  EXPECT_FALSE(back[1].second.has_best);
  const StartOutcome& b = back[0].second;
  EXPECT_EQ(b.start, 3);
  EXPECT_TRUE(b.has_best);
  EXPECT_EQ(b.best.sequence, 17);
  EXPECT_EQ(b.best.design, o.best.design);
  EXPECT_EQ(b.best.evaluation.outcome, EvaluationOutcome::kOk);
  EXPECT_EQ(b.best.evaluation.message, "fine");
  ASSERT_EQ(b.best.evaluation.metrics.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(b.best.evaluation.metrics[i].first, o.best.evaluation.metrics[i].first);
    EXPECT_TRUE(SameBits(b.best.evaluation.metrics[i].second, o.best.evaluation.metrics[i].second))
        << i;
  }
  EXPECT_EQ(b.best.objective, o.best.objective);
  ASSERT_EQ(b.best.constraints.size(), 2u);
  EXPECT_TRUE(SameBits(b.best.constraints[1], o.best.constraints[1]));
  EXPECT_EQ(b.best.max_violation, 1e-300);
  EXPECT_TRUE(b.best.feasible);
  EXPECT_TRUE(b.best.replayed);
  EXPECT_EQ(b.best.wall_time_s, 0.5);
  EXPECT_EQ(b.evaluations, 42);
  EXPECT_EQ(b.replayed, 7);
  EXPECT_EQ(b.failed, 1);
  EXPECT_TRUE(b.interrupted);
  EXPECT_TRUE(b.ok);
  EXPECT_EQ(b.status, "XTOL_REACHED");
  EXPECT_EQ(b.wall_time_s, 1.25);
}

TEST(RankMessages, RobustnessSamplesRoundTripBitForBitWithTheirIndices) {
  DesignEvaluation ok;
  ok.metrics = {{"spectral_radius", std::nextafter(0.7, 1.0)},
                {"odd", std::numeric_limits<double>::quiet_NaN()}};
  DesignEvaluation lost;
  lost.outcome = EvaluationOutcome::kBallLost;
  lost.message = "the ball fell off";
  const IndexedSamples back = DecodeSamples(EncodeSamples({{3, ok}, {0, lost}}));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].first, 3);
  EXPECT_EQ(back[1].first, 0);
  ASSERT_EQ(back[0].second.metrics.size(), 2u);
  EXPECT_EQ(back[0].second.metrics[0], ok.metrics[0]);
  EXPECT_TRUE(SameBits(back[0].second.metrics[1].second, ok.metrics[1].second));
  EXPECT_EQ(back[1].second.outcome, EvaluationOutcome::kBallLost);
  EXPECT_EQ(back[1].second.message, lost.message);
  const std::string bytes = EncodeSamples({{1, ok}});
  EXPECT_THROW(DecodeSamples(bytes + "x"), std::runtime_error);
}

TEST(RankMessages, ATruncatedMessageIsAnErrorNotACrash) {
  const std::string bytes = EncodeStartOutcomes({{0, StartOutcome{}}});
  EXPECT_THROW(DecodeStartOutcomes(bytes.substr(0, bytes.size() - 3)), std::runtime_error);
  SweepResult merged;
  merged.points.resize(2);
  EXPECT_THROW(MergeSweepShare(bytes.substr(0, 5), &merged), std::runtime_error);
}

}  // namespace
}  // namespace dribble
