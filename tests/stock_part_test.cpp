// Choosing the stock part (optim/stock_part.h) with an analytic dribble:
// the candidates' dimensions, the choice of the feasible part with the best
// objective, and none when no candidate meets the constraints. Also the
// optimiser's count of failed evaluations near the optimum.
#include "optim/stock_part.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/physics/finger.h"
#include "model/physics/material.h"
#include "optim/optimizer.h"
#include "tolerances.h"

namespace dribble {
namespace {

// The impact of a ball of mass m at speed v on a spring K: peak force
// v sqrt(K m), deflection F / K; the objective minimises the force.
constexpr double kSpeed = 2.0, kMass = 0.6;

DesignEvaluation Analytic(const ModelParams& p) {
  const double k = CantileverStiffness(FlexuralRigidity(p.finger), p.finger.contact_position);
  const double force = kSpeed * std::sqrt(k * kMass);
  DesignEvaluation e;
  e.metrics = {{"peak_hand_force", force},
               {"deflection_ratio", force / k / p.finger.contact_position}};
  return e;
}

ObjectiveSpec DeflectionLimited(double limit) {
  ObjectiveSpec spec;
  spec.terms = {{"peak_hand_force", 1.0, 100.0, false}};
  MetricConstraint c;
  c.metric = "deflection_ratio";
  c.upper = limit;
  c.scale = 0.01;
  spec.constraints = {c};
  return spec;
}

ModelParams Design(double width, double thickness) {
  ModelParams p;
  p.finger.material = *FindMaterial("C75S");
  p.finger.width = width;
  p.finger.thickness = thickness;
  p.finger.contact_position = 0.165;
  return p;
}

double DeflectionRatio(double width, double thickness) {
  return Analytic(Design(width, thickness)).Metric("deflection_ratio");
}

TEST(StockPart, CandidatesAreNearbyGaugesWithGridWidthsAndTheStiffnessKeepingOnes) {
  StockSearchOptions o;
  o.gauges = FindStockGauges("C75S")->thicknesses;
  o.width_lower = 0.01;
  o.width_upper = 0.06;
  const FingerParams f = Design(0.04209, 2.226e-3).finger;
  const auto dims = StockCandidateDimensions(f, o);
  const std::vector<double> gauges = NearbyGauges(f.thickness, o.gauges);
  for (const auto& [b, h] : dims) {
    EXPECT_NE(std::find(gauges.begin(), gauges.end(), h), gauges.end()) << h;
    constexpr double kOnGrid = 1e-6;  // of a grid step; round-off is ~1e-13
    const double k = b / o.width_grid;
    EXPECT_NEAR(k, std::round(k), kOnGrid) << b;  // on the 0.5 mm grid
  }
  // At each gauge, the widths next to the design's 42.09 mm and those
  // bracketing b (h / h_g)^3, whose E b h^3 brackets the design's.
  for (double h : gauges) {
    const double matching = f.width * std::pow(f.thickness / h, 3);
    bool below = false, above = false;
    for (const auto& [b, hg] : dims) {
      if (hg != h) continue;
      below = below || (b <= matching && b > matching - o.width_grid);
      above = above || (b >= matching && b < matching + o.width_grid);
    }
    if (matching - o.width_grid >= o.width_lower && matching + o.width_grid <= o.width_upper) {
      EXPECT_TRUE(below && above) << h;
    }
  }
  // 1.80 mm would need 79.6 mm: outside the width bounds, not tried.
  for (const auto& [b, h] : dims) EXPECT_LE(b, o.width_upper + 1e-12);
}

TEST(StockPart, TheFeasiblePartWithTheLowestObjectiveIsChosen) {
  StockSearchOptions o;
  o.gauges = {2.0e-3, 2.5e-3};
  o.width_upper = 0.05;
  // d/a = v sqrt(m / K) / a: 0.127 for the design, 0.150 at 2.0 mm (too
  // soft for 0.13 at any width up to 50 mm), below 0.13 at 2.5 mm.
  const double limit = 0.13;
  const ObjectiveSpec spec = DeflectionLimited(limit);
  const StockChoice choice = ChooseStockPart(Design(0.042, 2.226e-3), spec, o, Analytic);
  ASSERT_TRUE(choice.ok());
  const StockCandidate& chosen = choice.candidates[static_cast<std::size_t>(choice.chosen)];
  EXPECT_DOUBLE_EQ(chosen.thickness, 2.5e-3);
  // The tolerance: the optimiser's 1e-6 of the constraint's scale 0.01.
  EXPECT_LE(DeflectionRatio(chosen.width, chosen.thickness), limit + 1e-6 * 0.01);
  for (const StockCandidate& c : choice.candidates) {
    // Feasible exactly when the closed form says so.
    EXPECT_EQ(c.feasible, DeflectionRatio(c.width, c.thickness) <= limit + 1e-6 * 0.01)
        << c.width << " x " << c.thickness;
    if (c.feasible) {
      EXPECT_GE(c.objective, chosen.objective);
    }
  }
  // The softest feasible strip has the lowest force: the width that keeps
  // the design's stiffness at 2.5 mm, 29.5 mm (E b h^3 within a grid step).
  EXPECT_NEAR(chosen.width, 0.042 * std::pow(2.226 / 2.5, 3), o.width_grid);
}

TEST(StockPart, WhenNoCandidateMeetsTheConstraintsNoneIsChosen) {
  StockSearchOptions o;
  o.gauges = {1.0e-3};
  o.width_upper = 0.05;
  const StockChoice choice =
      ChooseStockPart(Design(0.042, 2.226e-3), DeflectionLimited(0.15), o, Analytic);
  EXPECT_FALSE(choice.ok());
  ASSERT_FALSE(choice.candidates.empty());
  for (const StockCandidate& c : choice.candidates) {
    EXPECT_FALSE(c.feasible);
    ASSERT_EQ(c.constraints.size(), 1u);
    EXPECT_GT(c.constraints[0], 0.0);  // g > 0: violated
  }
}

TEST(FailureSummary, CountsByReasonAndThoseNearTheOptimum) {
  ModelParams base;
  std::vector<DesignVariable> variables = {{"width", "model.finger.width", 0.01, 0.06, false, NAN}};
  const DesignSpace space(variables, base);
  OptimizationResult r;
  r.design = {0.040};
  // Scaled: 0.6 at the optimum; 0.6 +- 0.004 is near (radius 0.01), 0.7 far.
  r.failures = {{"ball_lost", {0.0402}}, {"not_converged", {0.045}}, {"ball_lost", {0.0398}}};
  const FailureSummary s = SummariseFailures(r, space, 0.01);
  ASSERT_EQ(s.by_reason.size(), 2u);
  EXPECT_EQ(s.by_reason[0], (std::pair<std::string, long>{"ball_lost", 2}));
  EXPECT_EQ(s.by_reason[1], (std::pair<std::string, long>{"not_converged", 1}));
  EXPECT_EQ(s.near_optimum, 2);
}

}  // namespace
}  // namespace dribble
