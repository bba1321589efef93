// The loop's guard watch sees every contact, whatever the integrator's step:
// a finger contact inside one ballistic step is found, and random states
// around the default and a stiff-finger orbit map over one period as an
// independent integration of the same equations does. The reference here is
// a fixed-step classical RK4 at h = 40 us with its own event location by
// bisection on re-steps, written in this test; only the model's equations
// (EvaluateDynamics), guards and their actions (system layer) are shared.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "model/simulation/simulator.h"
#include "model/system/dynamics.h"
#include "model/system/guards.h"
#include "tests/closed_loop_support.h"
#include "tolerances.h"

namespace dribble {
namespace {

using testing::UnitInLastDigit;

// A hybrid trajectory by fixed-step RK4: steps of h, guards checked at
// every step end, a crossing located by bisection on re-steps from the
// step's start to 1e-13 s, then the guards' actions as the simulator
// applies them.
class Rk4Reference {
 public:
  Rk4Reference(const DribbleModel& model, double h) : model_(model), h_(h) {}

  // The state after one hand period from (t0, x0), and the finger touch-down
  // times seen on the way.
  std::vector<double> MapOnePeriod(double t0, std::vector<double> x,
                                   std::vector<double>* finger_touchdowns) {
    ContactMode mode = model_.ModeAt(t0, x);
    double t = t0;
    const double t_end = t0 + model_.period();
    while (t < t_end - 1e-15) {
      const double h = std::min(h_, t_end - t);
      const std::vector<double> next = Step(mode, t, x, h);
      const std::array<int, kNumGuards> crossed = Crossed(mode, t, x, t + h, next);
      if (!Any(crossed)) {
        x = next;
        t += h;
        continue;
      }
      double lo = 0.0, hi = h;  // the earliest crossing lies in (lo, hi]
      while (hi - lo > 1e-13) {
        const double mid = 0.5 * (lo + hi);
        (Any(Crossed(mode, t, x, t + mid, Step(mode, t, x, mid))) ? hi : lo) = mid;
      }
      const std::vector<double> x_hit = Step(mode, t, x, hi);
      const std::array<int, kNumGuards> at = Crossed(mode, t, x, t + hi, x_hit);
      x = x_hit;
      t += hi;
      for (int k = 0; k < kNumGuards; ++k) {
        if (at[k] == 0) continue;
        const ContactMode before = mode;
        const EventOutcome out = ApplyGuard(model_, static_cast<Guard>(k), at[k], t, &mode, &x);
        if (out.applies && out.action == EventAction::kTouchdown && out.at_finger &&
            !before.finger && finger_touchdowns) {
          finger_touchdowns->push_back(t);
        }
      }
    }
    return x;
  }

 private:
  std::vector<double> Rate(const ContactMode& mode, double t, const std::vector<double>& x) const {
    std::vector<double> f(x.size());
    EvaluateDynamics(model_, mode, t, x.data(), f.data());
    return f;
  }
  std::vector<double> Step(const ContactMode& mode, double t, const std::vector<double>& x,
                           double h) const {
    auto add = [&](const std::vector<double>& a, const std::vector<double>& b, double s) {
      std::vector<double> r(a.size());
      for (std::size_t i = 0; i < a.size(); ++i) r[i] = a[i] + s * b[i];
      return r;
    };
    const auto k1 = Rate(mode, t, x);
    const auto k2 = Rate(mode, t + 0.5 * h, add(x, k1, 0.5 * h));
    const auto k3 = Rate(mode, t + 0.5 * h, add(x, k2, 0.5 * h));
    const auto k4 = Rate(mode, t + h, add(x, k3, h));
    std::vector<double> out(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      out[i] = x[i] + h * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0;
    }
    return out;
  }
  // Guards that changed sign from (t0, x0) to (t1, x1) in a direction they act in.
  std::array<int, kNumGuards> Crossed(const ContactMode& mode, double t0,
                                      const std::vector<double>& x0, double t1,
                                      const std::vector<double>& x1) const {
    std::array<double, kNumGuards> g0{}, g1{};
    EvaluateGuards(model_, mode, t0, x0.data(), g0.data());
    EvaluateGuards(model_, mode, t1, x1.data(), g1.data());
    const std::array<int, kNumGuards> dir = GuardDirections(model_, mode);
    std::array<int, kNumGuards> crossed{};
    for (int k = 0; k < kNumGuards; ++k) {
      if (dir[k] >= 0 && g0[k] < 0.0 && g1[k] >= 0.0) crossed[k] = +1;
      if (dir[k] <= 0 && g0[k] > 0.0 && g1[k] <= 0.0) crossed[k] = -1;
    }
    return crossed;
  }
  static bool Any(const std::array<int, kNumGuards>& a) {
    for (int v : a) {
      if (v != 0) return true;
    }
    return false;
  }

  const DribbleModel& model_;
  double h_;
};

// RK4's global error at h = 40 us over one period: ~h^4 x'''' T ~ 1e-9 m in
// the floor contact (omega = 261 rad/s, 12 ms): far below the 1e-6
// agreement asserted, which bounds dribble's integration error at the
// study's rtol 1e-8 (~1e-7 measured) with margin.
constexpr double kReferenceStep = 4e-5;
constexpr double kAgreement = 1e-6;  // [m], [m/s]: the issue's bound

// (z, vz) one hand period after (0, x0), by dribble's simulator (whatever
// the contact mode then); NaN when the run fails.
Eigen::Vector2d PeriodWithDribble(const DribbleModel& model, const SolverParams& solver,
                                  const std::vector<double>& x0) {
  HybridSimulator simulator(model, solver);
  SimulationOptions one;
  one.periods = 1;
  one.max_periods_without_hand_contact = 2;
  const SimulationResult r = simulator.Run({0.0, x0, model.ModeAt(0.0, x0)}, one);
  if (!r.status.ok()) return Eigen::Vector2d::Constant(NAN);
  const StateLayout& L = model.layout();
  return {r.final_state.x[L.position[2]], r.final_state.x[L.velocity[2]]};
}

TEST(GuardWatch, AFingerContactInsideOneBallisticStepIsFound) {
  // The state of issue 14: pure ballistic flight for CVODES's steps, while
  // the finger touches down at t = 0.13105 s (DOP853 at rtol 1e-11, and the
  // RK4 reference here).
  const Study study = testing::LoadShippedStudy("default.json");
  const DribbleModel model(study.model, study.initial_state.position);
  InitialState s = study.initial_state;
  s.position.z() = 0.3392608591687868;
  s.velocity.z() = 2.8913543102027637;
  const std::vector<double> x0 = model.MakeState(s);
  for (IntegrationMethod method : {IntegrationMethod::kErk, IntegrationMethod::kAdams}) {
    SolverParams solver = study.solver;
    solver.method = method;
    // At T the ball is in mid floor contact (v changes by 500 m/s^2 there):
    // CVODES at the study's rtol 1e-8 is 2.8e-6 m/s off, so it is held to the
    // bound at rtol 1e-10; ERKStep meets it at the study's own.
    if (method == IntegrationMethod::kAdams) {
      solver.rtol = 1e-10;
      solver.atol = 1e-12;
    }
    const Eigen::Vector2d image = PeriodWithDribble(model, solver, x0);
    std::vector<double> touchdowns;
    Rk4Reference reference(model, kReferenceStep);
    const std::vector<double> x = reference.MapOnePeriod(0.0, x0, &touchdowns);
    ASSERT_EQ(touchdowns.size(), 1u);
    EXPECT_NEAR(touchdowns[0], 0.13105,
                UnitInLastDigit(0.13105, 5));  // the independent DOP853 run, to its 5 digits
    EXPECT_NEAR(image[0], x[0], kAgreement) << ToString(method);
    EXPECT_NEAR(image[1], x[1], kAgreement) << ToString(method);
    EXPECT_NEAR(image[0], 0.113369, UnitInLastDigit(0.113369, 6))
        << ToString(method);  // DOP853, to its 6 digits
    EXPECT_NEAR(image[1], 2.444757, UnitInLastDigit(2.444757, 7)) << ToString(method);
  }
}

// `count` seeded random states around a 1-DoF model's section, each mapped
// over one period by dribble (the study's solver) and by RK4.
void ExpectRandomStatesAgree(const ModelParams& params, const SolverParams& solver, int count,
                             unsigned seed) {
  const DribbleModel model(params, Eigen::Vector3d(0, 0, 0));
  InitialState s;
  Rk4Reference reference(model, kReferenceStep);
  std::mt19937 rng(seed);
  // Heights from above the floor to below the finger's lowest reach, any
  // vertical velocity a dribble has: contacts of every depth, grazes included.
  std::uniform_real_distribution<double> z(0.25, 0.70), vz(-4.0, 4.0);
  int compared = 0, worst_index = -1;
  double worst = 0.0;
  for (int k = 0; k < count; ++k) {
    s.position.z() = z(rng);
    s.velocity.z() = vz(rng);
    const std::vector<double> x0 = model.MakeState(s);
    if (model.ModeAt(0.0, x0) != ContactMode{}) continue;  // the section is in flight
    const Eigen::Vector2d image = PeriodWithDribble(model, solver, x0);
    if (!std::isfinite(image[0])) continue;  // a ball the hand loses: no period to compare
    const std::vector<double> x = reference.MapOnePeriod(0.0, x0, nullptr);
    const double error = std::max(std::abs(image[0] - x[0]), std::abs(image[1] - x[1]));
    if (error > worst) {
      worst = error;
      worst_index = k;
    }
    ++compared;
  }
  EXPECT_GE(compared, count * 3 / 4);
  EXPECT_LT(worst, kAgreement) << "worst state #" << worst_index;
  std::printf("[ measured ] %d states, worst map difference %.3g\n", compared, worst);
}

TEST(GuardWatch, RandomStatesAroundTheDefaultOrbitMapAsAnIndependentRk4Does) {
  const Study study = testing::LoadShippedStudy("default.json");
  ExpectRandomStatesAgree(study.model, study.solver, 110, 14);
}

TEST(GuardWatch, RandomStatesAroundAStiffFingerOrbitMapAsAnIndependentRk4Does) {
  Study study = testing::LoadShippedStudy("default.json");
  study.model.finger.thickness = 3.2e-3;  // K 2.6x the default's: shorter, harder contacts
  ExpectRandomStatesAgree(study.model, study.solver, 110, 15);
}

}  // namespace
}  // namespace dribble
