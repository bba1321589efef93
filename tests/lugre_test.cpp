// LuGre friction: the steady-state Stribeck curve, a ball that lands with
// back-spin and ends rolling, and the defaults against the measured band.
#include "model/physics/lugre.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "model/system/dynamics.h"
#include "test_support.h"

namespace dribble {
namespace {

using testing::kRoundOff;
using testing::kUlpRoundOff;

// The friction coefficient after sliding at constant slip v_r from s = 0:
// the bristle law (seed eq. 5) by classic RK4 with `steps` steps per
// relaxation time g / (sigma0 |v_r|), over `relaxation_times` of them.
Vec2<double> SteadySlidingCoefficient(const LuGreParams& p, const Vec2<double>& v_r, int steps,
                                      int relaxation_times) {
  const double speed = v_r.norm();
  const double h = StribeckCoefficient(p, speed) / (p.sigma0 * speed) / steps;
  Vec2<double> s = Vec2<double>::Zero();
  for (int k = 0; k < steps * relaxation_times; ++k) {
    const Vec2<double> k1 = BristleRate(p, s, v_r);
    const Vec2<double> k2 = BristleRate(p, Vec2<double>(s + 0.5 * h * k1), v_r);
    const Vec2<double> k3 = BristleRate(p, Vec2<double>(s + 0.5 * h * k2), v_r);
    const Vec2<double> k4 = BristleRate(p, Vec2<double>(s + h * k3), v_r);
    s += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return FrictionCoefficient(p, s, BristleRate(p, s, v_r), v_r);
}

TEST(LuGre, SteadySlidingCoefficientIsStribeckPlusViscous) {
  LuGreParams p;
  p.v_s = 0.1;
  p.alpha = 2.0;
  for (double v : {-2.0, -0.3, -0.05, 0.02, 0.1, 0.7, 3.0}) {
    // Integrate ds/dt = v - sigma0 |v| s / g(v) at constant slip until steady
    // (time constant g / (sigma0 |v|)); classic RK4 with 2000 steps per
    // time constant over 30 time constants.
    const Vec2<double> v_r(v, 0.0);
    const Vec2<double> mu = SteadySlidingCoefficient(p, v_r, 2000, 30);
    const double expected = StribeckCoefficient(p, std::abs(v)) * (v > 0 ? 1 : -1) + p.sigma2 * v;
    // The friction opposes the slip: mu = -(g sgn v + sigma2 v). The slip
    // regularisation shifts the steady bristle by eps / |v| relative (eps =
    // 1e-9 m/s); RK4 adds < 1e-12.
    constexpr double kRk4Error = 1e-12;  // the bound of the comment above
    const double tolerance = 2.0 * kSlipSpeedRegularisation / std::abs(v) + kRk4Error;
    EXPECT_NEAR(mu.x(), -expected, tolerance) << "v = " << v;
    EXPECT_NEAR(SteadyStateFrictionCoefficient(p, v), expected, kUlpRoundOff);
    EXPECT_NEAR(mu.y(), 0.0, kUlpRoundOff);
  }
}

TEST(LuGre, BallLandingWithBackSpinEndsRolling) {
  // 3-DoF ball resting on the floor (static penetration), sliding forward at
  // 1 m/s with back-spin. Friction at the contact point conserves the angular
  // momentum about it, L = I w_x - m r v_y, so rolling (v_y = -r w_x) ends at
  // v_y = (m r v0 - I w0) / (I / r + m r).
  ModelParams p = testing::PaperModel(3);
  testing::RemoveHand(&p);
  const double m = p.ball.mass, r = p.ball.radius, I = p.ball.inertia;
  InitialState init;
  init.position = {0, 0, r - m * p.gravity / p.floor.contact.stiffness};
  init.velocity = {0, 1.0, 0};
  init.angular_velocity = {4.0, 0, 0};  // slip v_y + r w_x = 1.48 m/s
  const DribbleModel model(p, Eigen::Vector3d(0, 0, 0));
  HybridSimulator sim(model, testing::TightSolver(1e-9));
  const SimulationResult result =
      sim.Run(MakeHybridState(model, init), testing::FloorOnlyOptions(4));
  ASSERT_TRUE(result.status.ok()) << result.status.message;
  EXPECT_TRUE(result.final_state.mode.floor);
  const PhysicalState<double> s = Unpack(model, result.final_state.t, result.final_state.x.data());
  const double slip = s.velocity.y() + r * s.angular_velocity.x();
  EXPECT_LT(std::abs(slip), 1e-4);
  const double expected = (m * r * 1.0 - I * 4.0) / (I / r + m * r);
  // The viscous bristle terms act for the few ms of the transient only: 1 %.
  constexpr double kBristleTransient = 0.01;
  EXPECT_NEAR(s.velocity.y(), expected, kBristleTransient * std::abs(expected));
}

// The band the defaults are chosen for (docs/model.md 3.3): the friction
// measured for rubber on finished sports hardwood, 0.5-1.0, over slips of
// 0 ... 6 m/s, which holds the 5.94 m/s of the FIBA drop test (the ball's
// speed at the floor from 1.8 m).
constexpr double kBandLow = 0.5;
constexpr double kBandHigh = 1.0;
constexpr double kSlipSpeedRange = 6.0;  // [m/s]

// Steady sliding at constant speed v > 0, an independent closed form:
// ds/dt = 0 in seed eq. 5 gives s = g(v) / sigma0, so eq. 6 gives
// mu = sigma0 s + sigma2 v = g(v) + sigma2 v with g of seed eq. 7.
double SteadyMu(const LuGreParams& p, double v) {
  return p.mu_c + (p.mu_s - p.mu_c) * std::exp(-std::pow(v / p.v_s, p.alpha)) + p.sigma2 * v;
}

TEST(LuGreDefaults, EffectiveCoefficientStaysInTheMeasuredBandOverDribbleSlipSpeeds) {
  const LuGreParams p;  // the defaults
  double low = 1e9, high = -1e9;
  constexpr int kPoints = 60000;  // 0.1 mm/s apart: far finer than v_s = 0.1 m/s
  for (int i = 0; i <= kPoints; ++i) {
    const double mu = SteadyMu(p, kSlipSpeedRange * i / kPoints);
    low = std::min(low, mu);
    high = std::max(high, mu);
  }
  EXPECT_GE(low, kBandLow);
  EXPECT_LE(high, kBandHigh);
  // The model's own bristle law, integrated at constant slip until steady,
  // gives the same curve, so it is in the band too.
  for (const double v : {1e-3, 0.05, 0.35, 1.0, 3.0, kSlipSpeedRange}) {
    const double mu = -SteadySlidingCoefficient(p, Vec2<double>(v, 0.0), 200, 40).x();
    // exp(-40) of the transient is left, and the slip regularisation moves
    // the steady bristle by eps / v relative (eps = 1e-9 m/s).
    EXPECT_NEAR(mu, SteadyMu(p, v), kRoundOff + 2.0 * kSlipSpeedRegularisation / v) << v;
    EXPECT_GE(mu, kBandLow) << v;
    EXPECT_LE(mu, kBandHigh) << v;
  }
}

// The power the law dissipates per unit load, -mu.v, less the rate of the
// bristles' stored energy V = sigma0 |s|^2 / 2, is |v| g |w|^2 + (sigma1 +
// sigma2) |v|^2 - sigma1 |v| (v.w) with w = sigma0 s / g(|v|), and |w| <=
// mu_s / mu_c (|s| <= mu_s / sigma0 is invariant): the law never returns
// more than it stored when sigma1 + sigma2 >= sigma1 mu_s / mu_c
// (docs/model.md 3.3).
TEST(LuGreDefaults, AreDissipative) {
  const LuGreParams p;
  EXPECT_GE(p.sigma2, p.sigma1 * (p.mu_s - p.mu_c) / p.mu_c);
}

}  // namespace
}  // namespace dribble
