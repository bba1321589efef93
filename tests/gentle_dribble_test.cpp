// Issue 5, the seed's 6-DoF result at its force level: "stable in all three
// axes from a perturbed start; the peak contact force along the finger
// normal ... about 20 N" (seed Section IV-C, Fig. 13), on
// studies/paper_6dof_closed_loop_gentle.json (its notes give every value's
// reason; docs/controller.md 10.9 the measured figures).
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>

#include "closed_loop_support.h"
#include "model/physics/finger.h"
#include "tolerances.h"

namespace dribble {
namespace {

using ClosedLoopRun = ClosedLoopTrial;
using testing::LoadShippedStudy;
using testing::RunClosedLoop;

constexpr int kCycles = 20;

// Relative speed of ball and finger at the last sample before the finger
// touches in cycle `c` (ball up plus hand down, world z), or NaN.
double TouchDownSpeed(const ClosedLoopRun& run, int c, double period) {
  for (std::size_t k = 1; k < run.log.size(); ++k) {
    const ControllerSample& s = run.log[k];
    if (s.t < c * period || s.t >= (c + 1) * period) continue;
    if (s.true_contact.force.norm() > 0.0 && run.log[k - 1].true_contact.force.norm() == 0.0) {
      const ControllerSample& before = run.log[k - 1];
      return before.true_ball_velocity.z() - before.measurement.hand_velocity.z();
    }
  }
  return std::nan("");
}

class GentleDribble6Dof : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    study_ = new Study(LoadShippedStudy("paper_6dof_closed_loop_gentle.json"));
    run_ = new ClosedLoopRun(RunClosedLoop(*study_, kCycles));
  }
  static void TearDownTestSuite() {
    delete run_;
    delete study_;
    run_ = nullptr;
    study_ = nullptr;
  }
  static Study* study_;
  static ClosedLoopRun* run_;
};
Study* GentleDribble6Dof::study_ = nullptr;
ClosedLoopRun* GentleDribble6Dof::run_ = nullptr;

// The study starts 5 cm off the set-point (its initial_state): the first
// period's lateral error is that offset, held to 1 nm (not derived).
constexpr double kStartOffsetAgreement_m = 1e-9;
// Periodic to 1 mm and 1 ms over the last two cycles (a bound, not derived).
constexpr double kPeriodicAgreement = 1e-3;

TEST_F(GentleDribble6Dof, RunCompletesFromThePerturbedStart) {
  ASSERT_TRUE(run_->result.status.ok()) << run_->result.status.message;
  ASSERT_EQ(run_->periods.size(), static_cast<std::size_t>(kCycles));
  // The same perturbed start as paper_6dof_closed_loop.json: 5 cm off the
  // set-point, the observer 5 cm off the ball.
  EXPECT_NEAR(run_->periods[0].lateral_error_start, 0.05, kStartOffsetAgreement_m);
  EXPECT_GT(run_->periods[0].max_estimate_error, 0.049);
  // The finger of the study: K = 3 E I / a^3 = 1.215 kN/m, in the range
  // where a 20 N peak needs a relative speed below 1 m/s, and linear beam
  // theory holds at 20 N (d/a = 0.11, limit 0.15).
  const FingerParams& f = study_->model.finger;
  const double k = CantileverStiffness(FlexuralRigidity(f), f.contact_position);
  // The study's K = 3 E I / a^3 = 1.215 kN/m quoted to 3 digits (+-5 N/m).
  constexpr double kQuotedStiffness_N_per_m = 5.0;
  EXPECT_NEAR(k, 1215.0, kQuotedStiffness_N_per_m);
  for (const PeriodMetrics& p : run_->plant) {
    EXPECT_FALSE(p.linear_theory_exceeded) << "deflection ratio " << p.deflection_ratio;
  }
}

// "About 20 N": the short elastic impact F ~ v_rel sqrt(K m) (a mass m
// meeting a spring K at v_rel: the peak of its half sine), with v_rel =
// 0.74 m/s at touch-down, gives 20.0 N. Every
// cycle stays in 20 N +- 25 % (measured 15.8-22.6 N: the first contacts
// are tilted by up to 0.1 rad and the vertical orbit, multiplier 0.83,
// takes a few cycles to settle). Once settled, the peak agrees with the
// estimate of its own cycle to 10 % (measured: v_rel 0.71-0.76 m/s, the
// peak 0.05-2.4 % above v_rel sqrt(K m); gravity pulls the ball off the
// finger, the hand accelerates into it, and the two nearly cancel).
TEST_F(GentleDribble6Dof, PeakNormalForceIsAboutTwentyNewtons) {
  ASSERT_EQ(run_->periods.size(), static_cast<std::size_t>(kCycles));
  for (int c = 0; c < kCycles; ++c) {
    const double peak = run_->periods[c].peak_normal_force;
    EXPECT_GT(peak, 15.0) << "cycle " << c;
    EXPECT_LT(peak, 25.0) << "cycle " << c;
  }
  const FingerParams& f = study_->model.finger;
  const double k = CantileverStiffness(FlexuralRigidity(f), f.contact_position);
  const double m = study_->model.ball.mass;
  const double period = study_->model.hand.trajectory.sine.period;
  for (int c = 10; c < kCycles; ++c) {
    // Measured 0.74 m/s at touch-down; F ~ v sqrt(K m) to 10 % (linear
    // spring, rigid ball). Bounds, not derived.
    constexpr double kTouchDownSpeedSpread_mps = 0.05, kPeakForceEstimate = 0.10;
    const double v_rel = TouchDownSpeed(*run_, c, period);
    ASSERT_TRUE(std::isfinite(v_rel)) << "no touch-down in cycle " << c;
    EXPECT_NEAR(v_rel, 0.74, kTouchDownSpeedSpread_mps) << "cycle " << c;
    const double estimate = v_rel * std::sqrt(k * m);
    EXPECT_NEAR(run_->periods[c].peak_normal_force, estimate, kPeakForceEstimate * estimate)
        << "cycle " << c;
  }
}

// Stable in all three axes: the lateral error (x and y) falls below 1 mm
// by cycle 8 (measured 22 mm at cycle 2, 1.9 mm at 4, 0.09 mm at 6, then
// down to a 0.004 mm bias), and the vertical cycle repeats (apex and
// hand-contact time).
TEST_F(GentleDribble6Dof, LateralErrorBelowOneMillimetreFromCycleEight) {
  ASSERT_EQ(run_->periods.size(), static_cast<std::size_t>(kCycles));
  EXPECT_GT(run_->periods[2].lateral_error_start, 5e-3);  // it does start far off
  for (int c = 8; c < kCycles; ++c) EXPECT_LT(run_->periods[c].lateral_error_start, 1e-3) << c;
  for (int c = 15; c < kCycles; ++c) EXPECT_LT(run_->periods[c].lateral_error_start, 0.2e-3) << c;
  const std::size_t n = run_->plant.size();
  ASSERT_GE(n, 3u);
  EXPECT_NEAR(run_->plant[n - 1].apex_height, run_->plant[n - 2].apex_height, kPeriodicAgreement);
  EXPECT_NEAR(run_->plant[n - 1].contact_time_hand, run_->plant[n - 2].contact_time_hand,
              kPeriodicAgreement);
  for (const ClosedLoopPeriodMetrics& p : run_->periods) {
    EXPECT_LT(p.max_abs_beta, study_->model.controller.max_tilt);
    EXPECT_LT(p.max_abs_gamma, study_->model.controller.max_tilt);
  }
}

// The observer, 50 mm off at the start: from cycle 2 on its largest error
// over a whole cycle stays below 3 mm (measured <= 2.0 mm, <= 0.42 mm from
// cycle 4), and at every cycle's end below 1 mm (measured <= 0.24 mm).
TEST_F(GentleDribble6Dof, ObserverConverges) {
  ASSERT_EQ(run_->periods.size(), static_cast<std::size_t>(kCycles));
  for (int c = 2; c < kCycles; ++c) EXPECT_LT(run_->periods[c].max_estimate_error, 3e-3) << c;
  for (int c = 4; c < kCycles; ++c) EXPECT_LT(run_->periods[c].max_estimate_error, 1e-3) << c;
  for (int c = 0; c < kCycles; ++c) EXPECT_LT(run_->periods[c].estimate_error_end, 1e-3) << c;
}

// With sensor noise (0.1 N and 5 mN m per component, the 3-DoF noise
// test's values) the study's own settings lose the ball within a few
// cycles: the located point's error is about lever x noise / force, 1 mm at
// 15 N. A wider boundary layer (10 mm: lower linear observer gains, the
// vertical F_n/K is 6.6x noisier than with the 8 kN/m finger), a 1 ms PT2
// and location above 12 N trade the noise-free precision (a 4.2 mm
// vertical estimate error at the floor bounce) for survival: measured 40
// cycles, lateral error <= 3.3 mm from cycle 10, peaks 13.4-24.6 N (100
// cycles with this seed, lateral error <= 8.7 mm; 40 with seeds 1, 3, 11,
// <= 11.0, 8.6, 4.1 mm).
TEST(GentleDribble6DofWithNoise, NoiseTolerantObserverSettingsKeepTheBall) {
  Study study = LoadShippedStudy("paper_6dof_closed_loop_gentle.json");
  ControllerParams& c = study.model.controller;
  c.sensor.force_noise = 0.1;
  c.sensor.torque_noise = 0.005;
  c.sensor.seed = 7;
  c.observer_boundary_layer = 0.01;
  c.wrench_filter_time_constant = 1e-3;
  c.location_force_threshold = 12.0;
  const int cycles = 40;
  const ClosedLoopRun run = RunClosedLoop(study, cycles);
  ASSERT_TRUE(run.result.status.ok()) << run.result.status.message;
  ASSERT_EQ(run.periods.size(), static_cast<std::size_t>(cycles));
  for (int k = 10; k < cycles; ++k) EXPECT_LT(run.periods[k].lateral_error_start, 10e-3) << k;
  for (int k = 0; k < cycles; ++k) {
    EXPECT_GT(run.periods[k].peak_normal_force, 10.0) << k;
    EXPECT_LT(run.periods[k].peak_normal_force, 30.0) << k;
  }
}

}  // namespace
}  // namespace dribble
