// Placing a section in flight on a periodic orbit (model/analysis/
// flight_section.h): kept when far enough from every contact event, else
// moved to the middle of the longest flight phase, where the ball flies
// ballistically from the contact that ends before it.
#include "model/analysis/flight_section.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/analysis/periodic_orbit.h"
#include "test_support.h"

namespace dribble {
namespace {

using testing::IntegrationTolerance;
using testing::kStudyRtol;

// The paper-like 1-DoF orbit at t = 0, in flight with the ball falling.
struct Orbit {
  ModelParams params = testing::PaperModel(1);
  DribbleModel model{params};
  SolverParams solver;
  HybridState start;
  Orbit() {
    const InitialState guess = testing::PaperInitialState();
    ReturnMapOptions options;
    ReturnMap map(model, solver, options, model.MakeState(guess));
    const PeriodicOrbit orbit = FindPeriodicOrbit(map, map.StartPoint(), OrbitOptions{});
    EXPECT_TRUE(orbit.ok()) << orbit.message;
    start.t = 0.0;
    start.x = map.Expand(orbit.fixed_point);
    start.mode = model.ModeAt(0.0, start.x);
  }
};

class Changes : public SimulationObserver {
 public:
  void OnEvent(const EventRecord& e) override {
    if (e.mode_before != e.mode_after) events.push_back(e);
  }
  std::vector<EventRecord> events;
};

TEST(FlightSection, AStartFarEnoughFromEveryEventIsKept) {
  const Orbit o;
  const FlightSection s = PlaceSectionInFlight(o.model, o.solver, o.start, 0.05);
  ASSERT_TRUE(s.ok) << s.message;
  EXPECT_FALSE(s.moved);
  EXPECT_EQ(s.state.time, 0.0);
  EXPECT_EQ(s.state.position.z(), o.start.x[o.model.layout().position[2]]);
  EXPECT_GE(s.event_distance_s, 0.05 * o.model.period());
}

TEST(FlightSection, TooCloseAStartMovesToTheMiddleOfTheLongestFlight) {
  const Orbit o;
  const double period = o.model.period();
  // 20 % of a period: t = 0 is nearer an event than that.
  const FlightSection s = PlaceSectionInFlight(o.model, o.solver, o.start, 0.20);
  ASSERT_TRUE(s.ok) << s.message;
  ASSERT_TRUE(s.moved);
  EXPECT_GE(s.event_distance_s, 0.20 * period);
  // The flight phase that holds the new time, from the event log.
  HybridSimulator sim(o.model, o.solver);
  SimulationOptions one;
  one.periods = 1;
  Changes log;
  ASSERT_TRUE(sim.Run(o.start, one, StartModeAsGiven(&log)).status.ok());
  const EventRecord* begin = nullptr;
  double end = 0.0;
  for (std::size_t k = 0; k < log.events.size(); ++k) {
    const EventRecord& e = log.events[k];
    if (e.t < s.state.time && !e.mode_after.floor && !e.mode_after.finger) {
      begin = &e;
      end = k + 1 < log.events.size() ? log.events[k + 1].t : log.events[0].t + period;
    }
  }
  ASSERT_NE(begin, nullptr);
  // The middle of that phase, half of it from either end. The two runs
  // start from different states of the orbit, so their event times agree
  // to the integration error: rtol 1e-8 on times of order T = 0.45 s.
  constexpr double kEventTimeTol = kStudyRtol * 0.45;
  EXPECT_NEAR(s.state.time, 0.5 * (begin->t + end), kEventTimeTol);
  EXPECT_NEAR(s.event_distance_s, 0.5 * (end - begin->t), kEventTimeTol);
  // Ballistic flight back to that lift-off: z(t) = z_m + v_m dt - g dt^2 / 2
  // must meet the contact that ended there: the floor (z = r) or the
  // finger's surface z0 + A sin(2 pi t / T + phi) - dx, less r.
  const double dt = begin->t - s.state.time, g = o.params.gravity, r = o.params.ball.radius;
  const double z = s.state.position.z() + s.state.velocity.z() * dt - 0.5 * g * dt * dt;
  const SineTrajectory& h = o.params.hand.trajectory.sine;
  const double contact =
      begin->mode_before.floor
          ? r
          : h.center + h.amplitude * std::sin(2 * M_PI * begin->t / h.period + h.phase) -
                o.params.finger.mount_dx - r;
  // Event location and the interpolant are good to the solver's tolerances
  // (atol 1e-10 m); 1e-6 m leaves room for the dense output's error.
  EXPECT_NEAR(z, contact, IntegrationTolerance(kStudyRtol));
}

TEST(FlightSection, NoFlightPhaseLongEnoughIsReported) {
  const Orbit o;
  const FlightSection s = PlaceSectionInFlight(o.model, o.solver, o.start, 0.45);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.message.find("the longest flight phase lasts"), std::string::npos) << s.message;
}

}  // namespace
}  // namespace dribble
