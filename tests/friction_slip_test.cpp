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
    if (study.model.controller.enabled) options.sampled = &loop;
    TrajectoryRecorder recorder(model, 5e-5);  // >= 240 samples per floor contact
    const SimulationResult result = simulator.Run(start, options, &recorder);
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

}  // namespace
}  // namespace dribble
