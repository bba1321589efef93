// The metric table (optim/metric_table.h) is the one place a metric's name,
// unit and accessor are written: these tests hold each accessor to the
// quantity its name promises, computed here independently.
#include "optim/metric_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "model/analysis/floquet.h"
#include "model/control/closed_loop_metrics.h"
#include "model/core/check.h"
#include "model/physics/finger.h"
#include "model/simulation/period_metrics.h"
#include "tolerances.h"

namespace dribble {
namespace {

using testing::kRelativeRoundOff;

std::map<std::string, double> AsMap(const MetricValues& values) {
  std::map<std::string, double> out;
  for (const auto& [name, value] : values) EXPECT_TRUE(out.emplace(name, value).second) << name;
  return out;
}

// A strip with every property the metrics read set to a distinct value.
FingerParams SampleFinger() {
  FingerParams f;
  f.width = 0.03;
  f.thickness = 2e-3;
  f.length = 0.2;
  f.contact_position = 0.12;
  f.material.youngs_modulus = 70e9;
  f.material.density = 2700.0;
  f.material.yield_strength = 250e6;
  f.material.fatigue_strength = 95e6;
  return f;
}

// A period whose quantities are all different, so that an accessor reading
// the wrong member shows.
PeriodMetrics SamplePeriod() {
  PeriodMetrics m;
  m.contact_time_hand = 0.031;
  m.contact_time_floor = 0.007;
  m.peak_power = 41.0;
  m.energy_per_cycle = 0.53;
  m.peak_finger_energy = 0.21;
  m.peak_hand_force = 87.0;
  m.peak_floor_force = 1210.0;
  m.apex_height = 0.62;
  m.peak_deflection = 0.011;
  m.deflection_ratio = 0.092;
  m.max_stress = 38e6;
  m.stress_safety_factor = 250e6 / 38e6;
  return m;
}

TEST(MetricTable, EachPeriodMetricReadsTheQuantityItsNameSays) {
  const FingerParams f = SampleFinger();
  const PeriodMetrics m = SamplePeriod();
  const auto values = AsMap(MetricValuesOf(MetricSource::kPeriod, {&f, &m, nullptr, nullptr}));
  const std::map<std::string, double> expected = {
      {"contact_time_hand", 0.031},
      {"contact_time_floor", 0.007},
      {"peak_power", 41.0},
      {"energy_per_cycle", 0.53},
      {"peak_finger_energy", 0.21},
      {"peak_hand_force", 87.0},
      {"peak_floor_force", 1210.0},
      {"apex_height", 0.62},
      {"peak_deflection", 0.011},
      {"deflection_ratio", 0.092},
      {"max_stress", 38e6},
      {"stress_safety_factor", 250e6 / 38e6},
      {"fatigue_safety_factor", 95e6 / 38e6},  // endurance limit over peak stress
      {"clamp_moment", 87.0 * 0.12},           // peak force times the lever arm a
  };
  EXPECT_EQ(values, expected);
}

TEST(MetricTable, AMetricThePeriodDoesNotHaveIsLeftOutNotMadeUp) {
  FingerParams f = SampleFinger();
  f.material.fatigue_strength = 0.0;  // unknown endurance limit
  PeriodMetrics m = SamplePeriod();
  m.apex_height = std::numeric_limits<double>::quiet_NaN();          // no apex
  m.stress_safety_factor = std::numeric_limits<double>::infinity();  // no stress
  const auto values = AsMap(MetricValuesOf(MetricSource::kPeriod, {&f, &m, nullptr, nullptr}));
  EXPECT_EQ(values.count("apex_height"), 0u);
  EXPECT_EQ(values.count("stress_safety_factor"), 0u);
  EXPECT_EQ(values.count("fatigue_safety_factor"), 0u);
  EXPECT_EQ(values.count("peak_power"), 1u);
}

TEST(MetricTable, FingerMetricsAreTheStripsClosedForms) {
  const FingerParams f = SampleFinger();
  const auto values = AsMap(MetricValuesOf(MetricSource::kFinger, {&f, nullptr, nullptr, nullptr}));
  ASSERT_EQ(values.size(), 3u);
  const double area_moment = f.width * std::pow(f.thickness, 3) / 12.0;
  const double rigidity = f.material.youngs_modulus * area_moment;
  const double mass_per_length = f.material.density * f.width * f.thickness;
  // Cantilever tip load at a: k = 3 E I / a^3 (Timoshenko & Gere 1961).
  const double a = f.contact_position;
  // First clamped-free mode: f1 = (beta1 L)^2 / (2 pi) sqrt(E I / (rho A L^4))
  // (Blevins 1979), beta1 L the first root of cos x cosh x = -1, found here
  // by Newton's method.
  double x = 1.9;
  for (int i = 0; i < 20; ++i) {
    x -= (std::cos(x) * std::cosh(x) + 1.0) /
         (std::cos(x) * std::sinh(x) - std::sin(x) * std::cosh(x));
  }
  const double f1 =
      x * x / (2.0 * M_PI) * std::sqrt(rigidity / (mass_per_length * std::pow(f.length, 4)));
  EXPECT_NEAR(values.at("finger_mass"), mass_per_length * f.length,
              kRelativeRoundOff * mass_per_length * f.length);
  EXPECT_NEAR(values.at("stiffness_at_contact"), 3.0 * rigidity / (a * a * a),
              kRelativeRoundOff * 3.0 * rigidity / (a * a * a));
  // The code's root is written to 11 significant digits (5e-12 relative),
  // squared in f1: 1e-11, taken as 1e-10.
  EXPECT_NEAR(values.at("first_natural_frequency"), f1, 1e-10 * f1);
}

TEST(MetricTable, OrbitAndClosedLoopMetricsReadTheirOwnInputs) {
  FloquetAnalysis floquet;
  floquet.spectral_radius = 0.43;
  EXPECT_EQ(AsMap(MetricValuesOf(MetricSource::kOrbit, {nullptr, nullptr, &floquet, nullptr})),
            (std::map<std::string, double>{{"spectral_radius", 0.43}}));

  ClosedLoopSummary s;
  s.lateral_convergence_rate = 0.61;
  s.steady_lateral_error = 4e-4;
  s.observer_max_error = 3e-3;
  s.observer_end_error = 1e-3;
  s.peak_finger_force = 95.0;
  s.cycles_to_1mm = 6.5;
  s.ball_lost = true;
  s.lost_cycle = 9;
  const std::map<std::string, double> expected = {
      {"lateral_convergence_rate", 0.61},
      {"steady_lateral_error", 4e-4},
      {"observer_max_error", 3e-3},
      {"observer_end_error", 1e-3},
      {"peak_finger_force", 95.0},
      {"cycles_to_1mm", 6.5},
      {"ball_lost", 1.0},
      {"ball_lost_cycle", 9.0},
  };
  EXPECT_EQ(AsMap(MetricValuesOf(MetricSource::kClosedLoop, {nullptr, nullptr, nullptr, &s})),
            expected);
  s.ball_lost = false;  // a kept ball has no lost cycle
  EXPECT_EQ(AsMap(MetricValuesOf(MetricSource::kClosedLoop, {nullptr, nullptr, nullptr, &s}))
                .count("ball_lost_cycle"),
            0u);
}

// The report shows each metric in its display unit: that unit must be the
// SI unit scaled by its factor, so a table row cannot print milliseconds
// scaled as seconds.
TEST(MetricTable, EachDisplayUnitIsItsSiUnitScaled) {
  const std::map<std::pair<std::string, std::string>, double> conversions = {
      {{"s", "ms"}, 1e3}, {{"m", "mm"}, 1e3}, {{"Pa", "MPa"}, 1e-6}, {{"kg", "g"}, 1e3}};
  for (const MetricInfo& metric : MetricTable()) {
    const std::string si = metric.unit, shown = metric.display.name;
    const double factor = si == shown ? 1.0 : conversions.at({si, shown});
    EXPECT_EQ(metric.display.factor, factor) << metric.name;
    // Only an aggregate, computed over samples, has no accessor.
    EXPECT_EQ(metric.value == nullptr, metric.source == MetricSource::kAggregate) << metric.name;
  }
}

TEST(MetricTable, ASourceCalledWithoutItsInputsIsAnInternalError) {
  EXPECT_THROW(MetricValuesOf(MetricSource::kPeriod, {}), InternalError);
  EXPECT_THROW(MetricValuesOf(MetricSource::kAggregate, {}), InternalError);
}

}  // namespace
}  // namespace dribble
