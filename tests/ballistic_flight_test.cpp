// Free flight against the closed form: z(t) = z0 + v0 t - g t^2 / 2.
#include <gtest/gtest.h>

#include <cmath>

#include "model/system/dynamics.h"
#include "test_support.h"

namespace dribble {
namespace {

using testing::EventLog;
using testing::kRoundOff;

// 1e-8 relative is the global error of TightSolver()'s rtol 1e-10; event times are located
// by CVODES to ~1e-13 s, far below this.
constexpr double kRelTol = testing::IntegrationTolerance(testing::kTightSolverRtol);

TEST(BallisticFlight, ApexHeightAndFlightTimeMatchTheClosedForm) {
  ModelParams p = testing::PaperModel(1);
  testing::RemoveHand(&p);
  const double z0 = 2.0, v0 = 3.0, g = p.gravity, r = p.ball.radius;
  InitialState init;
  init.position = {0, 0, z0};
  init.velocity = {0, 0, v0};
  const DribbleModel model(p, init.position);
  HybridSimulator sim(model, testing::TightSolver());
  EventLog log;
  sim.Run(MakeHybridState(model, init), testing::FloorOnlyOptions(3), &log);

  const double apex_time = v0 / g;
  const double apex_height = z0 + v0 * v0 / (2 * g);
  const double touchdown_time = (v0 + std::sqrt(v0 * v0 + 2 * g * (z0 - r))) / g;
  ASSERT_GE(log.events.size(), 2u);
  const EventRecord& apex = log.events[0];
  EXPECT_EQ(apex.action, EventAction::kApex);
  EXPECT_NEAR(apex.t, apex_time, kRelTol * apex_time);
  const double z_apex = Unpack(model, apex.t, apex.state.data()).position.z();
  EXPECT_NEAR(z_apex, apex_height, kRelTol * apex_height);
  const EventRecord& touchdown = log.events[1];
  EXPECT_EQ(touchdown.action, EventAction::kTouchdown);
  EXPECT_NEAR(touchdown.t, touchdown_time, kRelTol * touchdown_time);
}

TEST(BallisticFlight, SixDofFlightWithSpinKeepsAParabolaAndConstantSpin) {
  ModelParams p = testing::PaperModel(6);
  testing::RemoveHand(&p);
  InitialState init;
  init.position = {0.0, 0.0, 3.0};
  init.velocity = {0.2, -0.1, 1.0};
  init.angular_velocity = {3.0, -2.0, 5.0};
  const DribbleModel model(p, Eigen::Vector3d(0, 0, 0));
  HybridSimulator sim(model, testing::TightSolver());
  EventLog log;
  sim.Run(MakeHybridState(model, init), testing::FloorOnlyOptions(2), &log);
  ASSERT_FALSE(log.events.empty());
  const EventRecord& apex = log.events[0];
  ASSERT_EQ(apex.action, EventAction::kApex);
  const PhysicalState<double> s = Unpack(model, apex.t, apex.state.data());
  const double t = apex.t;
  EXPECT_NEAR(t, 1.0 / p.gravity, kRelTol);
  EXPECT_NEAR(s.position.x(), 0.2 * t, kRelTol);
  EXPECT_NEAR(s.position.y(), -0.1 * t, kRelTol);
  // The spin has no torque in flight: its derivative is exactly 0.
  EXPECT_NEAR(s.angular_velocity.x(), 3.0, kRoundOff);
  EXPECT_NEAR(s.angular_velocity.z(), 5.0, kRoundOff);
  // Attitude after time t: rotation by |w| t about w (torque-free sphere).
  // 1 - |q . q_exact| ~ e^2 / 8 is second order in the attitude error e:
  // 1e-9 holds e to ~1e-4 rad (the global error of rtol 1e-10 is far below).
  constexpr double kAttitudeTolerance = 1e-9;
  const Eigen::Vector3d w(3.0, -2.0, 5.0);
  const Eigen::Quaterniond expected(Eigen::AngleAxisd(w.norm() * t, w.normalized()));
  const Eigen::Quaterniond q(s.quaternion[0], s.quaternion[1], s.quaternion[2], s.quaternion[3]);
  EXPECT_NEAR(std::abs(q.dot(expected)), 1.0, kAttitudeTolerance);
}

}  // namespace
}  // namespace dribble
