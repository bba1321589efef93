// Event sections of the return map (ball apex, finger touch-down) on the
// paper's 1-DoF orbit (studies/paper_1dof.json = testing::PaperModel()):
// the same non-trivial Floquet multipliers as the stroboscopic map, the
// projected sensitivity monodromy against finite differences, and the fixed
// point against the stroboscopic orbit's own apex and touch-down.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "model/analysis/periodic_orbit.h"
#include "test_support.h"

namespace dribble {

// gtest names the parameter in test listings and failures.
void PrintTo(PoincareSection section, std::ostream* os) { *os << ToString(section); }

namespace {

using testing::IntegrationTolerance;
using testing::kTightSolverRtol;

struct SolvedOrbit {
  std::unique_ptr<ReturnMap> map;  // owns its solver; the orbit's coordinates are its
  PeriodicOrbit orbit;
};

// Multipliers of two monodromies, each from sensitivities at rtol 1e-10
// (kTightSolverRtol): held to 1e4 rtol, a bound with margin, not derived.
constexpr double kMultiplierAgreement = 1e-6;

SolvedOrbit Solve(const DribbleModel& model, PoincareSection section, double rtol,
                  MonodromyMethod method = MonodromyMethod::kSensitivity) {
  ReturnMapOptions options;
  options.section = section;
  options.method = method;
  SolvedOrbit out;
  out.map = std::make_unique<ReturnMap>(model, testing::TightSolver(rtol), options,
                                        model.MakeState(testing::PaperInitialState()));
  out.orbit = FindPeriodicOrbit(*out.map, out.map->StartPoint(), OrbitOptions{});
  return out;
}

// Largest distance from a multiplier of `a` to the nearest of `b`.
double MultiplierMismatch(const std::vector<std::complex<double>>& a,
                          const std::vector<std::complex<double>>& b) {
  double worst = 0.0;
  for (const auto& m : a) {
    double best = 1e300;
    for (const auto& n : b) best = std::min(best, std::abs(m - n));
    worst = std::max(worst, best);
  }
  return worst;
}

class EventSectionTest : public ::testing::TestWithParam<PoincareSection> {
 protected:
  EventSectionTest() : model_(testing::PaperModel(1), testing::PaperInitialState().position) {}
  DribbleModel model_;
};

// In the extended autonomous system (z, v_z, t mod T) the orbit's multipliers
// are 1 (along the flow) and the pair of the map; the stroboscopic section
// {t = 0 mod T} and the event section {g = 0} each remove the trivial one,
// so both 2 x 2 monodromies ((ball_z, ball_vz) and (remaining coordinate,
// hand_phase_time)) have the same two multipliers.
TEST_P(EventSectionTest, NonTrivialMultipliersEqualTheStroboscopicMapsMultipliers) {
  const SolvedOrbit time = Solve(model_, PoincareSection::kTime, 1e-10);
  const SolvedOrbit event = Solve(model_, GetParam(), 1e-10);
  ASSERT_TRUE(time.orbit.ok()) << time.orbit.message;
  ASSERT_TRUE(event.orbit.ok()) << ToString(event.orbit.status) << ": " << event.orbit.message;
  ASSERT_EQ(event.map->dimension(), 2);
  EXPECT_EQ(event.map->coordinate_names().back(), "hand_phase_time");
  ASSERT_EQ(event.orbit.floquet.multipliers.size(), 2u);
  const double mismatch =
      MultiplierMismatch(event.orbit.floquet.multipliers, time.orbit.floquet.multipliers);
  EXPECT_LT(mismatch, kMultiplierAgreement)
      << ::testing::PrintToString(event.orbit.floquet.multipliers) << " vs "
      << ::testing::PrintToString(time.orbit.floquet.multipliers);
  EXPECT_NEAR(event.orbit.floquet.spectral_radius, time.orbit.floquet.spectral_radius,
              kMultiplierAgreement);
  EXPECT_TRUE(event.orbit.floquet.neutral.empty());
  std::printf("[ measured ] %s: multipliers differ by %.3g from the stroboscopic map's\n",
              ToString(GetParam()).c_str(), mismatch);
}

// The projected sensitivity monodromy (rtol 1e-10) against central
// differences of the section map at rtol 1e-12. The section maps bend more
// than the stroboscopic one (the apex lies inside the finger contact), so
// the step is 1e-5, not rtol^(1/3) = 1e-4: measured, the difference falls as
// h^2 from 2.1e-3 (apex) / 9.2e-5 (touch-down) at h = 1e-3 to 1.6e-7 / 1.8e-7
// at 1e-5, where the integration noise rtol / h = 1e-7 takes over.
TEST_P(EventSectionTest, SensitivityMonodromyEqualsFiniteDifferences) {
  const SolvedOrbit event = Solve(model_, GetParam(), 1e-10);
  ASSERT_TRUE(event.orbit.ok()) << event.orbit.message;
  ReturnMapOptions fd_options;
  fd_options.section = GetParam();
  fd_options.method = MonodromyMethod::kFiniteDifference;
  fd_options.fd_relative_step = 1e-5;
  ReturnMap fd_map(model_, testing::TightSolver(1e-12), fd_options,
                   model_.MakeState(testing::PaperInitialState()));
  const MapEvaluation fd = fd_map.Evaluate(event.orbit.fixed_point, MapOutputs::Monodromy());
  ASSERT_TRUE(fd.ok()) << fd.status.message;
  const double relative =
      (fd.monodromy - event.orbit.monodromy).norm() / event.orbit.monodromy.norm();
  EXPECT_LT(relative, 1e-6) << "sensitivity:\n"
                            << event.orbit.monodromy << "\nfd:\n"
                            << fd.monodromy;
  std::printf("[ measured ] %s: |M_fd - M_sens| / |M_sens| = %.3g\n", ToString(GetParam()).c_str(),
              relative);
}

INSTANTIATE_TEST_SUITE_P(ApexAndTouchdown, EventSectionTest,
                         ::testing::Values(PoincareSection::kApex, PoincareSection::kTouchdown),
                         [](const ::testing::TestParamInfo<PoincareSection>& param) {
                           return ToString(param.param);
                         });

TEST(EventSection, ApexFixedPointHasZeroVerticalVelocityAndTheStroboscopicOrbitsApexHeight) {
  const DribbleModel model(testing::PaperModel(1), testing::PaperInitialState().position);
  const SolvedOrbit time = Solve(model, PoincareSection::kTime, 1e-10);
  const SolvedOrbit apex = Solve(model, PoincareSection::kApex, 1e-10);
  ASSERT_TRUE(time.orbit.ok() && apex.orbit.ok()) << apex.orbit.message;
  const std::vector<double> x = apex.map->Expand(apex.orbit.fixed_point);
  const StateLayout& L = model.layout();
  EXPECT_EQ(x[L.velocity[2]], 0.0);  // set by the section, exactly
  // The stroboscopic orbit's apex_height is the largest z over its period
  // (located in each step by a parabola through the dense output): the
  // same point to the integration accuracy (10 rtol).
  const double z_apex = apex.orbit.fixed_point[0];
  EXPECT_NEAR(z_apex, time.orbit.metrics.apex_height, 10.0 * kTightSolverRtol);
  // And the section orbit's own metrics are those of the same cycle.
  EXPECT_NEAR(apex.orbit.metrics.apex_height, time.orbit.metrics.apex_height,
              IntegrationTolerance(kTightSolverRtol));
  EXPECT_NEAR(apex.orbit.metrics.contact_time_hand, time.orbit.metrics.contact_time_hand,
              IntegrationTolerance(kTightSolverRtol));
  std::printf("[ measured ] apex z %.12f, stroboscopic apex_height %.12f (difference %.3g m)\n",
              z_apex, time.orbit.metrics.apex_height, z_apex - time.orbit.metrics.apex_height);
}

TEST(EventSection, TouchdownFixedPointIsTheStroboscopicOrbitsTouchdown) {
  const DribbleModel model(testing::PaperModel(1), testing::PaperInitialState().position);
  const SolvedOrbit time = Solve(model, PoincareSection::kTime, 1e-10);
  const SolvedOrbit touchdown = Solve(model, PoincareSection::kTouchdown, 1e-10);
  ASSERT_TRUE(time.orbit.ok() && touchdown.orbit.ok()) << touchdown.orbit.message;
  // One period of the stroboscopic orbit, its finger touch-down logged.
  HybridSimulator sim(model, testing::TightSolver(1e-10));
  testing::EventLog log;
  SimulationOptions options;
  options.periods = 1;
  ASSERT_TRUE(sim.Run(HybridState{0.0, time.map->Expand(time.orbit.fixed_point), {}}, options, &log)
                  .status.ok());
  const EventRecord* event = nullptr;
  for (const EventRecord& e : log.events) {
    if (e.guard == Guard::kFingerDeflection && e.action == EventAction::kTouchdown) event = &e;
  }
  ASSERT_NE(event, nullptr);
  const StateLayout& L = model.layout();
  const double period = model.period();
  const double phase = touchdown.orbit.fixed_point[1];
  EXPECT_NEAR(std::remainder(phase - event->t, period), 0.0,
              IntegrationTolerance(kTightSolverRtol));
  // The touch-down speed: 10x the bound of the times and heights.
  EXPECT_NEAR(touchdown.orbit.fixed_point[0], event->state[L.velocity[2]],
              10.0 * IntegrationTolerance(kTightSolverRtol));
  // On the section d_H = 0: the eliminated ball_z puts the ball on the strip.
  const std::vector<double> x = touchdown.map->Expand(touchdown.orbit.fixed_point);
  std::vector<double> g(kNumGuards);
  EvaluateGuards(model, ContactMode{false, true}, phase, x.data(), g.data());
  EXPECT_LT(std::abs(g[static_cast<int>(Guard::kFingerDeflection)]), 1e-15);
  EXPECT_NEAR(x[L.position[2]], event->state[L.position[2]],
              IntegrationTolerance(kTightSolverRtol));
  std::printf(
      "[ measured ] touch-down phase %.3g s, v_z %.3g m/s, z %.3g m from the "
      "stroboscopic orbit's touch-down\n",
      std::remainder(phase - event->t, period),
      touchdown.orbit.fixed_point[0] - event->state[L.velocity[2]],
      x[L.position[2]] - event->state[L.position[2]]);
}

TEST(EventSection, SixDofApexSectionKeepsTheNeutralDirectionsAndTheStroboscopicMultipliers) {
  // The apex lies inside the finger contact: the finger's bristles are map
  // coordinates there (11 = 9 + 2 bristles - v_z + phase), and the lift-off
  // resets them (zero multipliers). The rest is the stroboscopic spectrum.
  const DribbleModel model(testing::PaperModel(6), Eigen::Vector3d(0, 0, 0));
  const SolvedOrbit time = Solve(model, PoincareSection::kTime, 1e-10);
  const SolvedOrbit apex = Solve(model, PoincareSection::kApex, 1e-10);
  ASSERT_TRUE(time.orbit.ok() && apex.orbit.ok()) << apex.orbit.message;
  EXPECT_EQ(apex.map->dimension(), 11);
  EXPECT_EQ(apex.orbit.floquet.neutral.size(), 3u);
  std::vector<std::complex<double>> nonzero;
  for (const auto& m : apex.orbit.floquet.multipliers) {
    if (std::abs(m) > 1e-3) nonzero.push_back(m);
  }
  // 3 neutral, the vertical pair, and the spin with the lateral velocity
  // twice, two multipliers each (0.048 and -0.042 with the friction
  // defaults of docs/model.md 3.3; the second was ~1e-7 with the previous,
  // ten times more damped bristles).
  ASSERT_EQ(nonzero.size(), 9u) << ::testing::PrintToString(apex.orbit.floquet.multipliers);
  const double mismatch = MultiplierMismatch(nonzero, time.orbit.floquet.multipliers);
  EXPECT_LT(mismatch, kMultiplierAgreement);
  EXPECT_NEAR(apex.orbit.floquet.spectral_radius, time.orbit.floquet.spectral_radius,
              kMultiplierAgreement);
  std::printf("[ measured ] 6-DoF apex: non-zero multipliers differ by %.3g\n", mismatch);
}

TEST(EventSection, ASectionThatIsNeverReachedIsATypedFailure) {
  // The hand out of reach: no finger touch-down ever.
  ModelParams params = testing::PaperModel(1);
  testing::RemoveHand(&params);
  const DribbleModel model(params, testing::PaperInitialState().position);
  HybridSimulator sim(model, testing::TightSolver(1e-8));
  RunWiring wiring;
  wiring.stop_at_section = SectionStop{Guard::kFingerDeflection, EventAction::kTouchdown};
  const SimulationResult r = sim.Run(MakeHybridState(model, testing::PaperInitialState()),
                                     testing::FloorOnlyOptions(2), wiring);
  EXPECT_EQ(r.status.outcome, SimulationOutcome::kSectionNotReached) << r.status.message;
  EXPECT_FALSE(r.reached_section);
  ReturnMapOptions map_options;
  map_options.section = PoincareSection::kTouchdown;
  try {
    ReturnMap map(model, testing::TightSolver(1e-8), map_options,
                  model.MakeState(testing::PaperInitialState()));
    ADD_FAILURE() << "expected the constructor to throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("does not reach the section"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(PoincareSectionFromString("peak"), std::invalid_argument);
}

}  // namespace
}  // namespace dribble
