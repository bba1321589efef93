// The slip speeds of the shipped 3- and 6-DoF dribbles against the speed
// range over which the default LuGre parameters keep the effective friction
// coefficient in the measured rubber-on-hardwood band (docs/model.md 3.3;
// the band itself: tests/lugre_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "closed_loop_support.h"
#include "model/simulation/trajectory_recorder.h"
#include "model/system/dynamics.h"
#include "test_support.h"

namespace dribble {
namespace {

// The speed range over which the defaults keep the steady coefficient in
// the measured band (docs/model.md 3.3; tests/lugre_test.cpp checks it).
constexpr double kSlipSpeedRange = 6.0;  // [m/s]

// Slip speed of the ball's contact point at the floor and along the finger
// at each recorded instant, from the state alone (docs/model.md 3.3:
// v + w x r_c minus the surface's velocity, in the tangent plane).
struct SlipSpeeds {
  double floor = 0.0, finger = 0.0;  // largest over the run [m/s]
};

SlipSpeeds LargestSlip(const Study& study, const std::vector<TrajectorySample>& samples) {
  const double r = study.model.ball.radius;
  SlipSpeeds out;
  for (const TrajectorySample& s : samples) {
    const PhysicalState<double>& p = s.state;
    if (s.mode.floor) {
      const double vx = p.velocity.x() - r * p.angular_velocity.y();
      const double vy = p.velocity.y() + r * p.angular_velocity.x();
      out.floor = std::max(out.floor, std::hypot(vx, vy));
    }
    if (s.mode.finger) {
      const Mat3<double>& R = p.hand.rotation;
      const Vec3<double> x_h = R.col(0);
      const Vec3<double> surface(study.model.finger.mount_dx, s.contact.ball_in_hand.y(),
                                 s.contact.ball_in_hand.z());
      const Vec3<double> v_surface = p.hand.velocity + p.hand.angular_velocity.cross(R * surface);
      const Vec3<double> slip =
          p.velocity + p.angular_velocity.cross(Vec3<double>(-r * x_h)) - v_surface;
      out.finger = std::max(out.finger, std::hypot(R.col(1).dot(slip), R.col(2).dot(slip)));
    }
  }
  return out;
}

// The slip speeds of the shipped 3- and 6-DoF dribbles, over the first
// cycles (the closed loop's largest slips come in its transient from 5 cm
// off: measured 0.13-0.15 m/s at the floor, 0.07-0.08 m/s on the finger;
// the open-loop orbits do not slip): inside the band's speed range.
TEST(FrictionSlip, ShippedDribblesSlipInsideTheBandsSpeedRange) {
  for (const char* name : {"paper_3dof.json", "paper_6dof.json", "paper_3dof_closed_loop.json",
                           "paper_6dof_closed_loop.json", "paper_6dof_closed_loop_gentle.json"}) {
    const Study study = testing::LoadShippedStudy(name);
    const DribbleModel model(study.model, study.initial_state.position);
    HybridSimulator simulator(model, study.solver);
    const HybridState start = MakeHybridState(model, study.initial_state);
    ClosedLoop loop(model);
    loop.Reset(start.t, start.x, start.mode);
    SimulationOptions options = study.simulate;
    options.periods = 4;
    TrajectoryRecorder recorder(model, 5e-5);  // >= 240 samples per floor contact
    RunWiring wiring;
    wiring.observer = &recorder;
    if (study.model.controller.enabled) wiring.sampled = &loop;
    const SimulationResult result = simulator.Run(start, options, wiring);
    ASSERT_TRUE(result.status.ok()) << name << ": " << result.status.message;
    const SlipSpeeds slip = LargestSlip(study, recorder.samples());
    std::printf("%s: largest slip %.4f m/s at the floor, %.4f m/s on the finger\n", name,
                slip.floor, slip.finger);
    EXPECT_LT(slip.floor, kSlipSpeedRange) << name;
    EXPECT_LT(slip.finger, kSlipSpeedRange) << name;
    // The speeds the studies' own dribble reaches: well below 1 m/s.
    EXPECT_LT(std::max(slip.floor, slip.finger), 0.5) << name;
  }
}

// The lightly damped bristles of the defaults made ERKStep's first step
// after a finger lift-off 1.7e-13 s here (a spinning 6-DoF ball on a foam
// finger), which the guard watch bisected to the rounding of the deflection
// guard and took for a touch-down at the lift-off instant; the finger then
// pulled the ball (F_n down to -150 N) and it rolled 1 m away. Every
// lift-off must open the contact for good: no touch-down at its instant,
// and no pulling finger.
TEST(FrictionSlip, ALiftOffAfterASpinningContactIsNotTakenForATouchDown) {
  ModelParams p = testing::PaperModel(6);
  p.finger.damping = 200.0;
  p.finger.slope_force = true;
  InitialState init = testing::PaperInitialState();
  init.position.y() = 0.02;
  init.angular_velocity = {3.0, 1.0, 2.0};
  const DribbleModel model(p, Eigen::Vector3d(0, 0, 0));
  for (const IntegrationMethod method : {IntegrationMethod::kErk, IntegrationMethod::kAdams}) {
    SolverParams solver = testing::TightSolver(1e-10);
    solver.method = method;
    HybridSimulator simulator(model, solver);
    TrajectoryRecorder recorder(model, 1e-3);
    SimulationOptions options;
    options.periods = 3;
    const SimulationResult r = simulator.Run(MakeHybridState(model, init), options, &recorder);
    ASSERT_TRUE(r.status.ok()) << ToString(method) << ": " << r.status.message;
    const std::vector<EventRecord>& events = recorder.events();
    for (std::size_t k = 1; k < events.size(); ++k) {
      const bool reopened = events[k - 1].action == EventAction::kLiftoff &&
                            events[k - 1].at_finger &&
                            events[k].action == EventAction::kTouchdown && events[k].at_finger;
      EXPECT_FALSE(reopened && events[k].t - events[k - 1].t < 1e-9)
          << ToString(method) << ": touch-down at the lift-off at t = " << events[k].t;
    }
    for (const TrajectorySample& s : recorder.samples()) {
      if (!s.mode.finger) continue;
      EXPECT_GE(s.contact.finger_normal_force, -1e-6) << ToString(method) << " " << s.t;
    }
  }
}

}  // namespace
}  // namespace dribble
