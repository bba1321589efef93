// The return map: sensitivity monodromy (with saltation matrices) against
// finite differences, the error evolution against the multipliers, and the
// neutral directions of the 6-DoF orbit.
#include <gtest/gtest.h>

#include <cmath>

#include "model/analysis/error_evolution.h"
#include "model/analysis/floquet.h"
#include "model/analysis/periodic_orbit.h"
#include "test_support.h"

namespace dribble {
namespace {

using testing::kUlpRoundOff;

struct OrbitCase {
  ModelParams params;
  InitialState initial = testing::PaperInitialState();
  double section_time = 0.0;
  int transient = 0;
};

PeriodicOrbit SolveOrbit(const DribbleModel& model, const SolverParams& solver, const OrbitCase& c,
                         ReturnMap** map_out = nullptr) {
  static thread_local std::unique_ptr<ReturnMap> map;
  ReturnMapOptions options;
  options.section_time = c.section_time;
  const std::vector<double> x0 = model.MakeState(c.initial);
  map = std::make_unique<ReturnMap>(model, solver, options, x0);
  OrbitOptions orbit_options;
  orbit_options.transient_periods = c.transient;
  PeriodicOrbit orbit = FindPeriodicOrbit(*map, map->Reduce(x0), orbit_options);
  if (map_out) *map_out = map.get();
  return orbit;
}

// Sensitivity monodromy (rtol 1e-10) vs central differences of the map at
// rtol 1e-12 with the derived step rtol^(1/3) = 1e-4: their errors are
// ~1e-9 and ~h^2 + rtol/h ~ 1e-8, so 1e-6 relative has margin.
void ExpectMonodromiesAgree(const OrbitCase& c) {
  const DribbleModel model(c.params, c.initial.position);
  const PeriodicOrbit orbit = SolveOrbit(model, testing::TightSolver(1e-10), c);
  ASSERT_TRUE(orbit.ok()) << ToString(orbit.status) << ": " << orbit.message;
  ReturnMapOptions fd_options;
  fd_options.section_time = c.section_time;
  fd_options.method = MonodromyMethod::kFiniteDifference;
  ReturnMap fd_map(model, testing::TightSolver(1e-12), fd_options, model.MakeState(c.initial));
  const MapEvaluation fd = fd_map.Evaluate(orbit.fixed_point, MapOutputs::Monodromy());
  ASSERT_TRUE(fd.ok()) << fd.status.message;
  const double relative = (fd.monodromy - orbit.monodromy).norm() / orbit.monodromy.norm();
  EXPECT_LT(relative, 1e-6) << "sensitivity:\n" << orbit.monodromy << "\nfd:\n" << fd.monodromy;
}

TEST(ReturnMap, SensitivityMonodromyEqualsFiniteDifferencesOnTheDefaultOrbit) {
  OrbitCase c;
  c.params = testing::PaperModel(1);
  ExpectMonodromiesAgree(c);
}

TEST(ReturnMap, SensitivityMonodromyEqualsFiniteDifferencesWithAKelvinVoigtFloor) {
  // The floor force jumps by D v at touch-down: the saltation matrix is not I.
  OrbitCase c;
  c.params = testing::PaperModel(1);
  c.params.floor.contact.law = NormalContactLaw::kKelvinVoigt;
  c.params.floor.contact.damping = 25.0;  // e = 0.78, like the HC default
  c.transient = 30;
  ExpectMonodromiesAgree(c);
}

TEST(ReturnMap, SensitivityMonodromyEqualsFiniteDifferencesWhenTheBallRunsOffTheTip) {
  // Forward simulation does not settle here from the default start (the
  // first tip exits cost energy and the returns meet the strip further
  // out); Newton shooting finds the orbit directly.
  OrbitCase c;
  c.params = testing::TipExitModel();
  const DribbleModel model(c.params, c.initial.position);
  const PeriodicOrbit orbit = SolveOrbit(model, testing::TightSolver(1e-10), c);
  ASSERT_TRUE(orbit.ok()) << ToString(orbit.status) << ": " << orbit.message;
  // On the orbit the ball leaves past the tip once a period.
  HybridSimulator sim(model, testing::TightSolver(1e-10));
  testing::EventLog log;
  SimulationOptions options;
  options.periods = 1;
  HybridState start;
  start.x = model.MakeState(c.initial);
  start.x[0] = orbit.fixed_point[0];
  start.x[1] = orbit.fixed_point[1];
  ASSERT_TRUE(sim.Run(start, options, &log).status.ok());
  int tip_exits = 0;
  for (const EventRecord& e : log.events) tip_exits += e.action == EventAction::kTipExit;
  EXPECT_EQ(tip_exits, 1);
  ExpectMonodromiesAgree(c);
}

TEST(ReturnMap, ErrorEvolutionContractsAtTheSpectralRadius) {
  // From a small perturbation, ||y_k - y*|| shrinks per period by the modulus
  // of the dominant multiplier pair (complex: the error rotates while it
  // shrinks, so the ratio is taken over many periods).
  OrbitCase c;
  c.params = testing::PaperModel(1);
  const DribbleModel model(c.params, c.initial.position);
  ReturnMap* map = nullptr;
  const PeriodicOrbit orbit = SolveOrbit(model, testing::TightSolver(1e-10), c, &map);
  ASSERT_TRUE(orbit.ok());
  const Eigen::Vector2d delta(1e-4, -2e-4);
  // The ratio over 40 periods of a rotating error against |multiplier|: 5 %
  // (a bound, not derived).
  constexpr double kObservedRatio = 0.05;
  const ErrorEvolution evolution = ComputeErrorEvolution(*map, orbit.fixed_point, delta, 40);
  ASSERT_TRUE(evolution.status.ok()) << evolution.status.message;
  ASSERT_EQ(evolution.errors.size(), 41u);
  EXPECT_NEAR(evolution.errors[0], delta.norm(), kUlpRoundOff);
  EXPECT_NEAR(evolution.observed_ratio, orbit.floquet.spectral_radius,
              kObservedRatio * orbit.floquet.spectral_radius);
  EXPECT_TRUE(orbit.floquet.stable);
}

TEST(ReturnMap, SixDofOrbitReportsNeutralSymmetriesAndTheOneDofVerticalMultipliers) {
  OrbitCase one;
  one.params = testing::PaperModel(1);
  const DribbleModel model1(one.params);
  const PeriodicOrbit orbit1 = SolveOrbit(model1, testing::TightSolver(1e-10), one);
  ASSERT_TRUE(orbit1.ok());

  OrbitCase six;
  six.params = testing::PaperModel(6);
  const DribbleModel model6(six.params, Eigen::Vector3d(0, 0, 0));
  const PeriodicOrbit orbit6 = SolveOrbit(model6, testing::TightSolver(1e-10), six);
  ASSERT_TRUE(orbit6.ok()) << orbit6.message;
  // Neutral: translation across the strip (x), the family of orbits along it
  // (y: a different contact position is another periodic orbit) and spin
  // about the vertical (no torsional friction).
  ASSERT_EQ(orbit6.floquet.neutral.size(), 3u);
  std::vector<std::string> meanings;
  for (const auto& n : orbit6.floquet.neutral) meanings.push_back(n.meaning);
  auto has = [&](const std::string& text) {
    for (const auto& m : meanings) {
      if (m.find(text) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(has("across the finger")) << ::testing::PrintToString(meanings);
  EXPECT_TRUE(has("along the finger")) << ::testing::PrintToString(meanings);
  EXPECT_TRUE(has("spin about the vertical")) << ::testing::PrintToString(meanings);
  // The vertical pair is the 1-DoF pair: at the symmetric orbit the lateral
  // perturbations do not feed back into the vertical motion to first order.
  constexpr double kMultiplierAgreement = 1e-6;  // a bound, not derived
  const auto& m1 = orbit1.floquet.multipliers;
  ASSERT_EQ(m1.size(), 2u);
  for (const auto& target : m1) {
    double best = 1e9;
    for (const auto& m : orbit6.floquet.multipliers) best = std::min(best, std::abs(m - target));
    EXPECT_LT(best, kMultiplierAgreement) << "1-DoF multiplier " << target;
  }
  EXPECT_NEAR(orbit6.floquet.spectral_radius, orbit1.floquet.spectral_radius, kMultiplierAgreement);
}

}  // namespace
}  // namespace dribble
