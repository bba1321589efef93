// The closed loop's exact servo (model/servo_track.h) and the fast path it
// allows (RunWiring::exact_servo): the closed-form servo against an
// independent integration of its ODE, and whole closed-loop runs against
// the reference path that integrates the servo and restarts CVODES at every
// sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "closed_loop_support.h"
#include "model/simulation/servo_track.h"
#include "model/system/state_layout.h"

namespace dribble {
namespace {

using ClosedLoopRun = ClosedLoopTrial;
using testing::LoadShippedStudy;
using testing::RunClosedLoop;

// q'' = w^2 (u - q) - 2 zeta w q' by classical RK4 at h = 1e-7 s: the local
// error (w h)^5 / 120 ~ 3e-25 and the round-off of 5e4 steps ~ 1e-14 of
// |q - u| are both far below the 1e-12 asserted.
std::array<double, 2> IntegrateServo(double frequency, double zeta, double u, double q,
                                     double q_dot, double duration) {
  const double w = 2.0 * M_PI * frequency;
  auto f = [&](const std::array<double, 2>& y) {
    return std::array<double, 2>{y[1], w * w * (u - y[0]) - 2.0 * zeta * w * y[1]};
  };
  const int n = static_cast<int>(std::lround(duration / 1e-7));
  const double h = duration / n;
  std::array<double, 2> y{q, q_dot};
  for (int i = 0; i < n; ++i) {
    const auto k1 = f(y);
    const auto k2 = f({y[0] + 0.5 * h * k1[0], y[1] + 0.5 * h * k1[1]});
    const auto k3 = f({y[0] + 0.5 * h * k2[0], y[1] + 0.5 * h * k2[1]});
    const auto k4 = f({y[0] + h * k3[0], y[1] + h * k3[1]});
    for (int j = 0; j < 2; ++j) y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
  }
  return y;
}

// Every branch of ServoTrack::Fill: under-damped (cos/sin), critical and
// 1e-7 off it (Taylor series), over-damped (cosh/sinh), and zeta 1.01,
// where the series serves the first millisecond and cosh/sinh the rest.
TEST(ServoTrack, EqualsAnIndependentIntegrationOfTheServoForEveryDamping) {
  StateLayoutSpec spec;  // 3-DoF with friction and the servo's y and beta
  spec.dof = 3;
  spec.floor_friction = spec.finger_friction = spec.commanded_hand = true;
  const StateLayout layout = MakeStateLayout(spec);
  for (const double zeta : {0.3, 1.0, 1.0 + 1e-7, 1.01, 1.5, 3.0}) {
    ServoParams servo;
    servo.frequency = 20.0;
    servo.damping = zeta;
    ServoTrack track(servo, layout);
    std::vector<double> x(layout.size, 0.0);
    const int y = kHandY, beta = kHandBeta;
    x[layout.servo_position[y]] = 0.01;
    x[layout.servo_rate[y]] = -0.2;
    x[layout.setpoint[y]] = 0.03;
    x[layout.servo_position[beta]] = -0.05;
    x[layout.servo_rate[beta]] = 0.7;
    x[layout.setpoint[beta]] = 0.02;
    const double t0 = 1.234;
    track.Reset(t0, x.data());
    for (const double tau : {0.0, 2e-4, 1e-3, 5e-3, 2e-2}) {
      std::vector<double> filled(layout.size, 0.0);
      track.Fill(t0 + tau, filled.data());
      for (const int k : {y, beta}) {
        const std::array<double, 2> ref =
            tau == 0.0 ? std::array<double, 2>{x[layout.servo_position[k]], x[layout.servo_rate[k]]}
                       : IntegrateServo(20.0, zeta, x[layout.setpoint[k]],
                                        x[layout.servo_position[k]], x[layout.servo_rate[k]], tau);
        // The RK4 reference's 1e-7 s steps: round-off only.
        EXPECT_NEAR(filled[layout.servo_position[k]], ref[0], testing::kRoundOff)
            << "zeta " << zeta << " tau " << tau << " coordinate " << k;
        EXPECT_NEAR(filled[layout.servo_rate[k]], ref[1],
                    100.0 * testing::kRoundOff)  // rates ~ w = 126 /s larger
            << "zeta " << zeta << " tau " << tau << " coordinate " << k;
        EXPECT_EQ(filled[layout.setpoint[k]], x[layout.setpoint[k]]);
      }
    }
    EXPECT_TRUE(track.IsServoEntry(layout.servo_rate[beta]));
    EXPECT_FALSE(track.IsServoEntry(layout.position[1]));
  }
}

// The largest differences between the fast path and the reference.
struct PathDifference {
  double ball = 0.0;          ///< true ball position at a sample [m]
  double estimate = 0.0;      ///< observer's ball estimate at a sample [m]
  double contact_time = 0.0;  ///< a cycle's finger or floor contact time [s]
  double peak_force = 0.0;    ///< a cycle's peak finger force, relative
  long fast_steps = 0, reference_steps = 0;
};

PathDifference CompareFastPathWithReference(const std::string& study_name, int cycles, double rtol,
                                            bool impedance_hand, IntegrationMethod method) {
  Study study = LoadShippedStudy(study_name);
  study.solver.method = method;
  if (impedance_hand) study.model.hand.model = HandModelType::kImpedance;
  study.solver.rtol = rtol;
  study.solver.atol = 1e-2 * rtol;
  study.solver.atol_bristle = 1e-3 * rtol;
  const ClosedLoopRun fast = RunClosedLoop(study, cycles, true);
  const ClosedLoopRun reference = RunClosedLoop(study, cycles, false);
  EXPECT_TRUE(fast.result.status.ok()) << fast.result.status.message;
  EXPECT_TRUE(reference.result.status.ok()) << reference.result.status.message;
  PathDifference d;
  EXPECT_EQ(fast.log.size(), reference.log.size());
  for (std::size_t k = 0; k < std::min(fast.log.size(), reference.log.size()); ++k) {
    EXPECT_DOUBLE_EQ(fast.log[k].t, reference.log[k].t);
    d.ball = std::max(d.ball, (fast.log[k].true_ball - reference.log[k].true_ball).norm());
    d.estimate = std::max(
        d.estimate,
        (fast.log[k].signals.ball_estimate - reference.log[k].signals.ball_estimate).norm());
  }
  EXPECT_EQ(fast.plant.size(), reference.plant.size());
  for (std::size_t c = 0; c < std::min(fast.plant.size(), reference.plant.size()); ++c) {
    const PeriodMetrics& a = fast.plant[c];
    const PeriodMetrics& b = reference.plant[c];
    EXPECT_EQ(a.hand_contacts, b.hand_contacts) << study_name << " cycle " << c;
    EXPECT_EQ(a.floor_contacts, b.floor_contacts) << study_name << " cycle " << c;
    d.contact_time = std::max({d.contact_time, std::abs(a.contact_time_hand - b.contact_time_hand),
                               std::abs(a.contact_time_floor - b.contact_time_floor)});
    d.peak_force = std::max(d.peak_force, std::abs(a.peak_hand_force / b.peak_hand_force - 1.0));
  }
  d.fast_steps = fast.result.stats.steps;
  d.reference_steps = reference.result.stats.steps;
  std::printf(
      "%s %s rtol %g: ball %.3g m, estimate %.3g m, contact time %.3g s, peak force %.3g; "
      "steps %ld vs %ld\n",
      study_name.c_str(), ToString(method).c_str(), rtol, d.ball, d.estimate, d.contact_time,
      d.peak_force, d.fast_steps, d.reference_steps);
  return d;
}

// The fast path and the reference integrate the same equations, so they may
// differ only by integration error, which falls with the tolerance. With
// CVODES it falls as rtol: ~100x from rtol 1e-8 to 1e-10 (measured 2.5e-6
// -> 2.0e-8 m in 3-DoF, 3.7e-6 -> 4.3e-8 m in 6-DoF). ERKStep's differences
// are 20-1000x smaller at the same rtol (7e-10 m against 2.5e-6 m at the
// first lift-off at 1e-8) and fall irregularly with it, as its step
// sequence through each contact changes: over 1e-8 -> 1e-10 measured 27x
// (3-DoF) and 24x (6-DoF) with the default friction, between 6x and 760x
// over other sigma1, sigma2, and 4400x / 3200x over 1e-8 -> 1e-12. A model
// difference (a wrong servo solution, a missed or misplaced touch-down)
// would not fall. Asserted: at least 30x with CVODES, 5x with ERKStep (the
// least measured), and at rtol 1e-10 the ball and estimate within 3e-7 m,
// contact times within 1e-8 s, peak finger forces within 1e-6 (each ~5x the
// measured value).
void ExpectFastPathConvergesToReference(const std::string& study_name, int cycles,
                                        IntegrationMethod method, bool impedance_hand = false) {
  const PathDifference loose =
      CompareFastPathWithReference(study_name, cycles, 1e-8, impedance_hand, method);
  const PathDifference tight =
      CompareFastPathWithReference(study_name, cycles, 1e-10, impedance_hand, method);
  // CVODES's difference falls ~100x over the two decades of rtol; ERKStep's
  // starts 50x smaller at rtol 1e-8 and falls less (measured: 17x with the
  // old friction defaults, 6-8x with the lightly damped bristles of
  // docs/model.md 3.3, whose ringing the looser step resolves already).
  const double falls_by = method == IntegrationMethod::kErk ? 5.0 : 30.0;
  EXPECT_LT(falls_by * tight.ball, loose.ball) << study_name;
  EXPECT_LT(falls_by * tight.estimate, loose.estimate) << study_name;
  EXPECT_LT(tight.ball, 3e-7) << study_name;
  EXPECT_LT(tight.estimate, 3e-7) << study_name;
  EXPECT_LT(tight.contact_time, 1e-8) << study_name;
  EXPECT_LT(tight.peak_force, 1e-6) << study_name;
  // The mechanism: the fast path neither stops at the samples in flight
  // nor restarts at them. CVODES restarts at order 1 at each (measured
  // 10-13x fewer steps on the fast path); ERKStep restarts at full order
  // but the reference still stops at every 1 ms sample (measured 3-5x).
  // An impedance hand restarts at every sample on both paths.
  if (!impedance_hand) {
    const double ratio = method == IntegrationMethod::kErk ? 2.0 : 5.0;
    EXPECT_LT(loose.fast_steps * ratio, loose.reference_steps) << study_name;
  }
}

const IntegrationMethod kBackEnds[] = {IntegrationMethod::kAdams, IntegrationMethod::kErk};

TEST(ExactServo, ThreeDofClosedLoopConvergesToTheIntegratedServoReference) {
  for (IntegrationMethod m : kBackEnds)
    ExpectFastPathConvergesToReference("paper_3dof_closed_loop.json", 4, m);
}

TEST(ExactServo, SixDofClosedLoopConvergesToTheIntegratedServoReference) {
  for (IntegrationMethod m : kBackEnds)
    ExpectFastPathConvergesToReference("paper_6dof_closed_loop.json", 3, m);
}

// An impedance hand keeps the stops and restarts at samples (its state
// follows the servo's command acceleration, which jumps there) but still
// takes the servo from its exact solution.
TEST(ExactServo, ImpedanceHandClosedLoopConvergesToTheIntegratedServoReference) {
  for (IntegrationMethod m : kBackEnds) {
    ExpectFastPathConvergesToReference("paper_3dof_closed_loop.json", 3, m, true);
  }
}

}  // namespace
}  // namespace dribble
