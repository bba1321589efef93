// Event location: every contact of a stiff elastic floor is found, at the
// exact times of the piecewise closed-form solution.
#include <gtest/gtest.h>

#include <cmath>

#include "model/dynamics.h"
#include "test_support.h"

namespace dribble {
namespace {

// Linear undamped floor (HC with n = 1, D = 0) under gravity: contact lasts
// t_c = 2 (pi - atan(v w / g)) / w, w = sqrt(K / m), and the ball leaves at
// the impact speed v; flights last 2 v / g.
TEST(EventLocation, EveryShortContactIsFoundAtItsExactTime) {
  for (double stiffness : {4.1e4, 1e6, 1e7}) {
    ModelParams p = testing::PaperModel(1);
    testing::RemoveHand(&p);
    p.floor.contact.stiffness = stiffness;
    p.floor.contact.damping = 0.0;
    const double h = 0.3;  // drop height of the ball's bottom [m]
    InitialState init;
    init.position = {0, 0, p.ball.radius + h};
    const DribbleModel model(p, init.position);
    HybridSimulator sim(model, testing::TightSolver(1e-10));
    testing::EventLog log;
    const int periods = 20;  // 9 s: about 18 bounces
    sim.Run(MakeHybridState(model, init), testing::FloorOnlyOptions(periods), &log);

    const double g = p.gravity;
    const double v = std::sqrt(2 * g * h);
    const double w = std::sqrt(stiffness / p.ball.mass);
    const double contact = 2 * (M_PI - std::atan(v * w / g)) / w;
    const double cycle = contact + 2 * v / g;
    const double first = v / g;
    int touchdowns = 0, liftoffs = 0;
    double worst = 0.0;
    for (const EventRecord& e : log.events) {
      if (e.action == EventAction::kTouchdown) {
        worst = std::max(worst, std::abs(e.t - (first + touchdowns * cycle)));
        ++touchdowns;
      } else if (e.action == EventAction::kLiftoff) {
        worst = std::max(worst, std::abs(e.t - (first + liftoffs * cycle + contact)));
        ++liftoffs;
      }
    }
    const int expected = static_cast<int>(std::floor((periods * 0.45 - first) / cycle)) + 1;
    EXPECT_EQ(touchdowns, expected) << "K = " << stiffness;
    EXPECT_GE(liftoffs, expected - 1) << "K = " << stiffness;
    // Event times: CVODES locates roots to ~100 u (|t| + |h|) ~ 1e-13 s; what
    // remains is the integration error of the phase, ~ rtol * t. 1e-8 s is
    // 1/77000 of the shortest contact (0.77 ms at 1e7 N/m).
    EXPECT_LT(worst, 1e-8) << "K = " << stiffness << ", contact " << contact << " s";
  }
}

}  // namespace
}  // namespace dribble
