// The closed loop of seed Section III: the wrench-based ball locator
// (eqs. 17-18), the disturbance observer (eqs. 14-16), the sampled
// controller on the 3- and 6-DoF paper studies, noise, model mismatch, the
// closed-loop return map, and the allocation-free controller step.
#include "model/control/closed_loop.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include <Eigen/Eigenvalues>

#include "cli/study.h"
#include "closed_loop_support.h"
#include "model/analysis/return_map.h"
#include "model/control/closed_loop_metrics.h"
#include "model/control/contact_locator.h"
#include "model/control/disturbance_observer.h"
#include "model/control/lag_filter.h"
#include "model/simulation/simulator.h"
#include "model/system/dynamics.h"
#include "test_support.h"

// Counts heap allocations of the whole test binary (the controller step
// must make none). The replacements forward to malloc/free, which GCC
// flags as a mismatch it cannot see through.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace dribble {
namespace {

using testing::kRoundOff;
using testing::kUlpRoundOff;

using ClosedLoopRun = ClosedLoopTrial;
using testing::LoadShippedStudy;
using testing::RunClosedLoop;

// ---------------------------------------------------------------- eqs. 17-18
// The ball located from a wrench (ContactLocator): its fixed-point iteration
// stops at 1e-15 relative (model/control/contact_locator.cpp); the positions
// rebuilt from force and moment are held to 1 nm, a bound with margin, not
// derived.
constexpr double kLocatedPosition_m = 1e-9;
// The closed-loop studies start 5 cm off the set-point (their initial_state):
// the first period's lateral error is that offset, held to 1 nm (not derived).
constexpr double kStartOffsetAgreement_m = 1e-9;

// A contact built by hand: ball centre b in the hand frame, deflection d,
// K(a) from the cantilever formula, friction and slope force that tilt the
// force away from x_H. The wrench on the finger acts at r_C = b - r x_H.
TEST(ContactLocator, RecoversContactPointAndBallCentreFromAnExactWrench) {
  FingerParams finger;
  finger.mount_dx = 0.004;
  finger.mount_dz = 0.02;
  const double ei = FlexuralRigidity(finger);
  const double r = 0.1194;
  const ContactLocator locator(finger, ei, r);
  for (const double a : {0.05, 0.12, 0.165}) {
    for (const double y : {-0.015, 0.0, 0.01}) {
      const double d = 0.012;
      const double k = 3.0 * ei / (a * a * a);  // cantilever, independent of the model code
      const Eigen::Vector3d centre(finger.mount_dx + r - d, y, finger.mount_dz + a);
      const Eigen::Vector3d contact = centre - Eigen::Vector3d(r, 0.0, 0.0);
      // Force on the ball: normal k d along +x_H, friction (y_H, z_H), slope force along z_H.
      const Eigen::Vector3d on_ball(k * d, 7.5, -12.0 + 1.5 * k * d * d / a);
      const Eigen::Vector3d force = -on_ball;  // on the finger
      const Eigen::Vector3d moment = contact.cross(force);
      const ContactLocation loc = locator.Locate(force, moment);
      ASSERT_TRUE(loc.valid);
      EXPECT_NEAR((loc.contact_point - contact).norm(), 0.0, kLocatedPosition_m)
          << "a " << a << " y " << y;
      EXPECT_NEAR((loc.ball_center - centre).norm(), 0.0, kLocatedPosition_m)
          << "a " << a << " y " << y;
      EXPECT_NEAR(loc.arc_length, a, kLocatedPosition_m);
      EXPECT_NEAR(loc.deflection, d, kRoundOff);
    }
  }
}

// For a frictionless normal contact the seed's own eq. (18), r_B = r_C0 +
// F/|F| (-r + |F|/K) with r_C0 on the undeflected surface, gives the same.
TEST(ContactLocator, AgreesWithSeedEquation18ForANormalContact) {
  FingerParams finger;
  const double ei = FlexuralRigidity(finger), r = 0.1194, a = 0.14, d = 0.01;
  const double k = 3.0 * ei / (a * a * a);
  const Eigen::Vector3d centre(r - d, 0.004, a);
  const Eigen::Vector3d force(-k * d, 0.0, 0.0);
  const Eigen::Vector3d moment = (centre - Eigen::Vector3d(r, 0, 0)).cross(force);
  const Eigen::Vector3d undeflected_point(0.0, 0.004, a);  // eq. (17) on x_H = dx = 0
  const Eigen::Vector3d seed = undeflected_point + force / force.norm() * (-r + force.norm() / k);
  const ContactLocation loc = ContactLocator(finger, ei, r).Locate(force, moment);
  EXPECT_NEAR((loc.ball_center - seed).norm(), 0.0, kRoundOff);
}

// The plant's sensor model produces exactly such a wrench (load, noise off).
TEST(ContactLocator, LocatesTheSimulatedBallFromThePlantsSensorWrench) {
  Study study = LoadShippedStudy("paper_6dof_closed_loop.json");
  study.model.controller.sensor.load_mass = 0.0;
  const DribbleModel model(study.model, study.initial_state.position);
  std::vector<double> x = model.MakeState(study.initial_state);
  const StateLayout& L = model.layout();
  // Tilt the hand and press the ball into the finger, sliding.
  x[L.servo_position[kHandBeta]] = 0.05;
  x[L.servo_position[kHandGamma]] = -0.03;
  x[L.servo_position[kHandPhi]] = 0.1;
  const double t = 0.2;
  const PhysicalState<double> s = Unpack(model, t, x.data());
  const Eigen::Vector3d in_hand(study.model.ball.radius - 0.01, 0.005, 0.13);
  const Eigen::Vector3d centre = s.hand.position + s.hand.rotation * in_hand;
  for (int i = 0; i < 3; ++i) x[L.position[i]] = centre[i];
  x[L.velocity[0]] = 0.3;
  x[L.velocity[1]] = -0.2;
  x[L.angular_velocity[2]] = 4.0;
  // Bristles deflected as in steady sliding along z_H, s = g / sigma0
  // (seed eq. 5 at ds/dt = 0): friction of about mu_c F_n tilts the force.
  // At s = 0 only the damping terms (sigma1 + sigma2) |v| would act,
  // 0.23 F_n per m/s of slip with the defaults.
  const LuGreParams& friction = study.model.finger.friction;
  x[L.finger_bristle[1]] = friction.mu_c / friction.sigma0;
  ContactMode mode;
  mode.finger = true;
  WristSensor sensor(model);
  const ControllerMeasurement m = sensor.Measure(t, mode, x.data());
  const ContactLocator locator(study.model.finger, FlexuralRigidity(study.model.finger),
                               study.model.ball.radius);
  const ContactLocation loc = locator.Locate(m.force, m.torque);
  ASSERT_TRUE(loc.valid);
  EXPECT_GT(std::abs(m.force.z()), 1.0);  // friction does tilt the force
  EXPECT_NEAR((loc.ball_center - in_hand).norm(), 0.0, kLocatedPosition_m);
  const Eigen::Vector3d world =
      m.hand_position + HandRotation(Vec3<double>(m.hand_angles)) * loc.ball_center;
  EXPECT_NEAR((world - centre).norm(), 0.0, kLocatedPosition_m);
}

// ------------------------------------------------------------ eqs. 14-16

// A hand that starts a constant acceleration a0 the model does not know:
// the estimate's error is exactly -a0 (1 - T/tau)^k, i.e. a first-order lag
// of time constant -T / ln(1 - T/tau) ~ tau.
TEST(DisturbanceObserver, ConvergesWithTheDesignedTimeConstant) {
  const double dt = 1e-3, tau = 5e-3;
  DisturbanceObserver dob(tau, dt);
  const Eigen::Vector3d a0(0.0, 2.0, -15.0);
  dob.Reset(Eigen::Vector3d::Zero());
  double first_below_e = -1.0;
  for (int k = 0; k < 60; ++k) {
    const Eigen::Vector3d v = a0 * (k * dt);  // measured velocity of the hand
    const Eigen::Vector3d a_hat = dob.Update(v, Eigen::Vector3d::Zero());
    const double expected_error = std::pow(1.0 - dt / tau, k);
    EXPECT_NEAR((a_hat - a0).norm() / a0.norm(), expected_error, kRoundOff) << k;
    if (first_below_e < 0.0 && (a_hat - a0).norm() < a0.norm() / M_E) first_below_e = k * dt;
  }
  // The sampled lag's time constant -T / ln(1 - T/tau) is 4.48 ms for
  // tau = 5 ms at T = 1 ms: 10.4 % short of tau.
  constexpr double kSampledLagDeviation = 0.11;
  const double time_constant = -dt / std::log(1.0 - dt / tau);
  EXPECT_NEAR(time_constant, tau, kSampledLagDeviation * tau);
  EXPECT_NEAR(first_below_e, tau, dt);
}

// With the model acceleration known, a sine profile is tracked with no lag
// beyond the trapezoidal rule's O(T^2).
TEST(DisturbanceObserver, KnownModelAccelerationIsReproduced) {
  const double dt = 1e-3, w = 2.0 * M_PI / 0.45, amp = 0.1;
  DisturbanceObserver dob(5e-3, dt);
  dob.Reset(Eigen::Vector3d(0.0, 0.0, amp * w));
  double worst = 0.0;
  for (int k = 0; k < 900; ++k) {
    const double t = k * dt;
    const Eigen::Vector3d v(0.0, 0.0, amp * w * std::cos(w * t));
    const Eigen::Vector3d a(0.0, 0.0, -amp * w * w * std::sin(w * t));
    const Eigen::Vector3d a_next(0.0, 0.0, -amp * w * w * std::sin(w * (t + dt)));
    const Eigen::Vector3d a_hat = dob.Update(v, a, a_next);
    if (k > 50) worst = std::max(worst, (a_hat - a).norm());
  }
  // The trapezoid's local error (a'' T^3 / 12 per step) over tau/T steps.
  EXPECT_LT(worst, amp * std::pow(w, 4) * dt * dt * 5.0);
}

TEST(LagFilter, FirstOrderStageIsTheExactSampledLag) {
  const double dt = 1e-3, tau = 2.5e-3;
  LagFilter<1, 1> pt1(tau, dt);
  // 20 recursions of one multiply-add against exp(): ~10 ulps.
  for (int k = 1; k <= 20; ++k) {
    const double y = pt1.Update(Eigen::Matrix<double, 1, 1>(1.0))[0];
    EXPECT_NEAR(y, 1.0 - std::exp(-k * dt / tau), 10.0 * kUlpRoundOff);
  }
  LagFilter<2, 3> pt3(tau, dt);
  for (int k = 0; k < 400; ++k) pt3.Update(Eigen::Vector2d(2.0, -1.0));
  EXPECT_NEAR(pt3.output()[0], 2.0, kRoundOff);  // unit DC gain
  EXPECT_NEAR(pt3.output()[1], -1.0, kRoundOff);
}

// ------------------------------------------------- load compensation (10.3)

// Per-sample variance gain of the PT2 on white noise, an independent closed
// form: two equal stages y += alpha (u - y) have the impulse response
// h_k = alpha^2 (k + 1) q^k (q = 1 - alpha), so sum h_k^2 = alpha^4 (1 + q^2)
// / (1 - q^2)^3.
double Pt2NoiseGain(double time_constant, double sample_time) {
  const double alpha = 1.0 - std::exp(-sample_time / time_constant);
  const double x = (1.0 - alpha) * (1.0 - alpha);
  return std::sqrt(std::pow(alpha, 4) * (1.0 + x) / std::pow(1.0 - x, 3));
}

// The 3-DoF study's loop with the ball out of the finger's reach for two
// periods (it bounces on the floor 0.5 m along the strip, beyond the tip),
// the hand at its nominal lateral place and untilted: the wrist measures
// only the load's weight and inertia (and noise), so the compensated wrench
// is the compensation's error.
ClosedLoopRun RunInFreeFlight(double force_noise, double torque_noise) {
  Study study = LoadShippedStudy("paper_3dof_closed_loop.json");
  ControllerParams& c = study.model.controller;
  c.track_ball = false;
  c.radial = PidGains{};
  c.sensor.force_noise = force_noise;
  c.sensor.torque_noise = torque_noise;
  c.sensor.seed = 7;
  study.initial_state.position.y() = 0.5;
  study.simulate.max_periods_without_hand_contact = 3;
  return RunClosedLoop(study, 2);
}

// Noise-free, the compensated wrench is the load mass times the disturbance
// observer's error alone. For the sine the observer's model acceleration is
// exact and its trapezoidal propagation errs by T^3 a'' / 12 per sample,
// which its correction (factor 1 - T/tau_d per sample) sums to
// |a_hat - a| <= T^2 A Omega^4 / 12 (3.2e-4 m/s^2); the PT2 (unit DC gain,
// positive impulse response) does not enlarge a bound: m_L times that,
// 1.108e-4 N, is reached where |a''| peaks (measured 1.11e-4 N).
// Subtracting the unfiltered load from the filtered wrench instead left the
// PT2's lag of the load's inertial force, m_L A Omega^3 x 0.31 ms: measured
// 0.030 N, and 0.87 N in the first samples, where the PT2 of the raw wrench
// starts at zero against the load's 3.4 N weight.
TEST(LoadCompensation, CompensatedWrenchInFreeFlightIsTheObserversErrorAlone) {
  const ClosedLoopRun run = RunInFreeFlight(0.0, 0.0);
  ASSERT_TRUE(run.result.status.ok()) << run.result.status.message;
  const Study study = LoadShippedStudy("paper_3dof_closed_loop.json");
  const double amplitude = study.model.hand.trajectory.sine.amplitude;
  const double omega = 2.0 * M_PI / study.model.hand.trajectory.sine.period;
  const double dt = study.model.controller.sample_time;
  const WristSensorParams& load = study.model.controller.sensor;
  const double force_bound =
      load.load_mass * dt * dt * amplitude * std::pow(omega, 4) / 12.0 + 1e-12;
  const double torque_bound = load.load_center.norm() * force_bound + 1e-12;
  ASSERT_EQ(run.log.size(), 900u);
  for (const ControllerSample& s : run.log) {
    ASSERT_EQ(s.true_contact.force.norm(), 0.0) << "the ball touched the finger at " << s.t;
    EXPECT_LT(s.signals.compensated_wrench.head<3>().cwiseAbs().maxCoeff(), force_bound) << s.t;
    EXPECT_LT(s.signals.compensated_wrench.tail<3>().cwiseAbs().maxCoeff(), torque_bound) << s.t;
    EXPECT_FALSE(s.signals.in_contact) << s.t;
  }
}

// With sensor noise (0.1 N, 5 mN m per component and sample) what is left
// is the PT2's output of that noise: per component a standard deviation
// sigma g, g = Pt2NoiseGain (0.78 at tau = 0.5 ms, 1 kHz). Every sample
// within 5 sigma g (a Gaussian leaves it once in 1.7e6 samples; 5400 here),
// and the spread over the 2 x 450 samples within 10 % of sigma g (its
// sampling error is ~2 % for about 1000 independent samples per axis group).
TEST(LoadCompensation, CompensatedWrenchInFreeFlightIsTheFilteredNoise) {
  const double force_noise = 0.1, torque_noise = 0.005;
  const ClosedLoopRun run = RunInFreeFlight(force_noise, torque_noise);
  ASSERT_TRUE(run.result.status.ok()) << run.result.status.message;
  const Study study = LoadShippedStudy("paper_3dof_closed_loop.json");
  const double gain = Pt2NoiseGain(study.model.controller.wrench_filter_time_constant,
                                   study.model.controller.sample_time);
  double force_square = 0.0, torque_square = 0.0;
  for (const ControllerSample& s : run.log) {
    const Eigen::Matrix<double, 6, 1>& w = s.signals.compensated_wrench;
    EXPECT_LT(w.head<3>().cwiseAbs().maxCoeff(), 5.0 * force_noise * gain) << s.t;
    EXPECT_LT(w.tail<3>().cwiseAbs().maxCoeff(), 5.0 * torque_noise * gain) << s.t;
    force_square += w.head<3>().squaredNorm();
    torque_square += w.tail<3>().squaredNorm();
  }
  const double samples = 3.0 * run.log.size();
  // Five times the ~2 % sampling error of the RMS over ~1000 independent samples.
  constexpr double kNoiseSampling = 0.1;
  EXPECT_NEAR(std::sqrt(force_square / samples), force_noise * gain,
              kNoiseSampling * force_noise * gain);
  EXPECT_NEAR(std::sqrt(torque_square / samples), torque_noise * gain,
              kNoiseSampling * torque_noise * gain);
}

// ---------------------------------------------------------------- the paper

// Seed Fig. 11: from a 5 cm offset along the finger the 3-DoF ball goes to
// the set-point, the vertical cycle is periodic, and the observer converges
// within two cycles although it starts 5 cm off.
TEST(ClosedLoop3Dof, BallConvergesToTheSetPointAndTheObserverInTwoCycles) {
  const Study study = LoadShippedStudy("paper_3dof_closed_loop.json");
  const ClosedLoopRun run = RunClosedLoop(study, 16);
  ASSERT_TRUE(run.result.status.ok()) << run.result.status.message;
  ASSERT_EQ(run.periods.size(), 16u);
  EXPECT_NEAR(run.periods[0].lateral_error_start, 0.05, kStartOffsetAgreement_m);
  // Below 1 mm from cycle 10 on (measured 0.29 mm at cycle 8, 0.065 mm at
  // 10; the steady error is asserted by SettlesWithinATenthOfAMillimetre).
  EXPECT_GT(run.periods[2].lateral_error_start, 5e-3);  // it does start far off
  for (int c = 10; c < 16; ++c) EXPECT_LT(run.periods[c].lateral_error_start, 1e-3) << c;
  // Observer: 50 mm wrong at the start; from cycle 2 on its largest error
  // over a whole cycle (apex, floor bounce included) stays below 10 mm and
  // its lateral error below 3 mm.
  EXPECT_GT(run.periods[0].max_estimate_error, 0.049);
  for (std::size_t c = 2; c < 16; ++c) EXPECT_LT(run.periods[c].max_estimate_error, 0.010) << c;
  for (const ControllerSample& s : run.log) {
    if (s.t < 2 * 0.45) continue;
    ASSERT_LT(std::abs(s.signals.ball_estimate.y() - s.true_ball.y()), 3e-3) << s.t;
  }
  // Vertical cycle periodic: the last cycles' apex heights agree, to 0.1 mm
  // and 0.1 ms (a bound, not derived).
  constexpr double kPeriodicAgreement = 1e-4;
  const std::size_t n = run.plant.size();
  ASSERT_GE(n, 16u);
  EXPECT_NEAR(run.plant[n - 1].apex_height, run.plant[n - 2].apex_height, kPeriodicAgreement);
  EXPECT_NEAR(run.plant[n - 1].contact_time_hand, run.plant[n - 2].contact_time_hand,
              kPeriodicAgreement);
}

// Seed Fig. 11: "the ball is stabilized at zero". From the 50 mm start the
// lateral error shrinks by about half a cycle (the lateral loop's
// multipliers 0.48 and -0.44, docs/controller.md 10.9), so 30 cycles leave the
// transient far below the bound. Over the last 5 cycles every sample of the
// true ball in the run's own log lies within 0.1 mm (issue 14) of the
// set-point horizontally (measured 0.0026 mm; 0.87 mm before the load was
// compensated ahead of the PT2, docs/controller.md 10.3).
TEST(ClosedLoop3Dof, SettlesWithinATenthOfAMillimetre) {
  const Study study = LoadShippedStudy("paper_3dof_closed_loop.json");
  constexpr int kCycles = 30, kLast = 5;
  const ClosedLoopRun run = RunClosedLoop(study, kCycles);
  ASSERT_TRUE(run.result.status.ok()) << run.result.status.message;
  const double period = study.model.hand.trajectory.sine.period;
  const double steady_from = study.initial_state.time + (kCycles - kLast) * period;
  double worst = 0.0;
  int samples = 0;
  for (const ControllerSample& s : run.log) {
    if (s.t < steady_from) continue;
    worst = std::max(worst, (s.true_ball.head<2>() - study.model.controller.setpoint).norm());
    ++samples;
  }
  EXPECT_GE(samples, kLast * 450 - 1);  // 1 kHz over 5 periods of 0.45 s
  EXPECT_LE(worst, 0.1e-3);
}

// Seed Figs. 12-13: all three axes stable from a perturbed start; the peak
// contact force along the finger normal of this study is reported.
TEST(ClosedLoop6Dof, StableInAllAxesWithThePeakNormalForceReported) {
  const Study study = LoadShippedStudy("paper_6dof_closed_loop.json");
  const ClosedLoopRun run = RunClosedLoop(study, 16);
  ASSERT_TRUE(run.result.status.ok()) << run.result.status.message;
  EXPECT_NEAR(run.periods[0].lateral_error_start, 0.05, kStartOffsetAgreement_m);
  for (int c = 11; c < 16; ++c) EXPECT_LT(run.periods[c].lateral_error_start, 1.5e-3) << c;
  for (std::size_t c = 2; c < 16; ++c) EXPECT_LT(run.periods[c].max_estimate_error, 0.012) << c;
  // Periodic to 1 mm in apex height (a bound, not derived).
  constexpr double kPeriodicAgreement6Dof_m = 1e-3;
  const std::size_t n = run.plant.size();
  EXPECT_NEAR(run.plant[n - 1].apex_height, run.plant[n - 2].apex_height, kPeriodicAgreement6Dof_m);
  // The study's 8 kN/m finger (K = 3 E I / a^3) meets the ball at ~3 m/s
  // relative speed: F ~ v sqrt(K m) = 3 sqrt(8e3 * 0.6) ~ 200 N; the seed's
  // 20 N needs a softer finger and a gentler cycle
  // (paper_6dof_closed_loop_gentle.json, tests/gentle_dribble_test.cpp).
  const double peak = run.periods[n - 1].peak_normal_force;
  EXPECT_GT(peak, 100.0);
  EXPECT_LT(peak, 250.0);
  // The raw sensor sees the load's weight and inertia on top; after the
  // PT2 and the compensation the peak is within 5 % of the true one.
  constexpr double kCompensatedPeak = 0.05;
  EXPECT_NEAR(run.periods[n - 1].peak_filtered_normal_force, peak, kCompensatedPeak * peak);
}

TEST(ClosedLoop3Dof, StaysStableFor200CyclesWithSensorNoise) {
  Study study = LoadShippedStudy("paper_3dof_closed_loop.json");
  // White noise of a small 6-axis F/T sensor (ATI Mini45-class resolution
  // 1/16 N, 1/750 N m): 0.1 N and 5 mN m per component and sample.
  study.model.controller.sensor.force_noise = 0.1;
  study.model.controller.sensor.torque_noise = 0.005;
  study.model.controller.sensor.seed = 7;
  const ClosedLoopRun run = RunClosedLoop(study, 200);
  ASSERT_TRUE(run.result.status.ok()) << run.result.status.message;
  double worst_late = 0.0;
  for (std::size_t c = 50; c < run.periods.size(); ++c) {
    worst_late = std::max(worst_late, run.periods[c].lateral_error_start);
  }
  // Noise-free the error settles at 0.003 mm; with noise it wanders by a few
  // millimetres (measured up to 5.3 mm from cycle 50 to 200), never near
  // the 20 mm between the contact point and the finger tip.
  EXPECT_LT(worst_late, 10e-3);
}

// The controller's finger 20 % too stiff (eq. 18 underestimates the
// deflection) and the floor's restitution 5 % too low in its predictor: the
// loop still converges, to a biased but bounded error.
TEST(ClosedLoop3Dof, ToleratesModelMismatch) {
  Study study = LoadShippedStudy("paper_3dof_closed_loop.json");
  study.model.controller.model.finger_stiffness_factor = 1.2;
  study.model.controller.model.restitution_factor = 0.95;
  const ClosedLoopRun run = RunClosedLoop(study, 20);
  ASSERT_TRUE(run.result.status.ok()) << run.result.status.message;
  EXPECT_LT(run.periods.back().lateral_error_start, 3e-3);
}

// The closed-loop return map: forward-simulated onto the orbit, then one
// finite-difference monodromy (2 x 57 period simulations) whose multipliers
// are all inside the unit circle.
TEST(ClosedLoop3Dof, MultipliersOfTheClosedLoopOrbitAreInsideTheUnitCircle) {
  const Study study = LoadShippedStudy("paper_3dof_closed_loop.json");
  const DribbleModel model(study.model, study.initial_state.position);
  const std::vector<double> x0 = model.MakeState(study.initial_state);
  ReturnMap map(model, study.solver, ReturnMapOptions(), x0);
  EXPECT_TRUE(map.closed_loop());
  EXPECT_EQ(map.monodromy_method(), MonodromyMethod::kFiniteDifference);
  EXPECT_EQ(map.dimension(), 11 + Controller::kStateSize);
  SimulationStatus status;
  const std::vector<Eigen::VectorXd> transient = map.Iterate(map.Reduce(x0), 30, &status);
  ASSERT_TRUE(status.ok()) << status.message;
  const Eigen::VectorXd y = transient.back();
  const MapEvaluation eval = map.Evaluate(y, MapOutputs::Monodromy());
  ASSERT_TRUE(eval.ok()) << eval.status.message;
  // Close to the orbit: the lateral error is down to its bias, the rest of
  // the state repeats to the transient's remaining decay.
  EXPECT_LT((eval.image - y).norm(), 2e-3);
  const Eigen::VectorXcd multipliers = eval.monodromy.eigenvalues();
  const double radius = multipliers.cwiseAbs().maxCoeff();
  EXPECT_LT(radius, 1.0);
  EXPECT_GT(radius, 0.3);  // not a degenerate map (measured 0.72: the vertical pair)
}

// A restitution mismatch that would ask the predictor for e > 1 is a study
// error (validate, exit 2), not a failure at run time.
TEST(ControllerParams, RestitutionMismatchAboveOneIsReported) {
  Study study = LoadShippedStudy("paper_3dof_closed_loop.json");
  study.model.controller.model.restitution_factor = 2.0;
  const ValidationReport report = Validate(study.model);
  ASSERT_FALSE(report.ok());
  EXPECT_EQ(report.problems().front().path, "controller.model.restitution_factor");
  study.model.controller.model.restitution_factor = 1.2;  // 0.76 * 1.2 = 0.91: fine
  EXPECT_TRUE(Validate(study.model).ok()) << Validate(study.model).ToString();
}

// ---------------------------------------------------------- real-time use

TEST(Controller, StepAllocatesNoMemory) {
  const Study study = LoadShippedStudy("paper_6dof_closed_loop.json");
  const ControllerPlantModel plant = MakeControllerPlantModel(study.model);
  Controller controller(study.model.controller, plant);
  ControllerMeasurement m;
  m.hand_position = Eigen::Vector3d(0.0, -0.15, 0.9);
  controller.Reset(m, Eigen::Vector3d(0.0, 0.0, 0.6), Eigen::Vector3d(0.0, 0.0, -3.0));
  const long before = g_allocations.load();
  double checksum = 0.0;
  for (int k = 0; k < 2000; ++k) {
    m.t = k * 1e-3;
    // Alternate flight and a pressing contact so every branch runs.
    const bool contact = (k / 25) % 2 == 1;
    m.force = contact ? Eigen::Vector3d(-120.0, 2.0, -4.0) : Eigen::Vector3d(3.4, 0.0, 0.0);
    m.torque = Eigen::Vector3d(0.0, -18.0, 0.3);
    checksum += controller.Step(m).sum();
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(checksum));
}

}  // namespace
}  // namespace dribble
