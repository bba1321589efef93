// The less common guards: running off the finger's tip, starting at the
// clamp, Zeno-like chatter, the step limit, and the series ball stiffness.
#include <gtest/gtest.h>

#include <cmath>

#include "model/physics/normal_contact.h"
#include "model/system/dynamics.h"
#include "test_support.h"

namespace dribble {
namespace {

bool HasAction(const std::vector<EventRecord>& events, EventAction action) {
  for (const EventRecord& e : events) {
    if (e.action == action) return true;
  }
  return false;
}

TEST(HybridEvents, BallRollingTowardTheTipRunsOffIt) {
  // 3-DoF: the finger extends along +y. A ball pressed 5 mm into the strip
  // 5 mm from its tip, moving at 1 m/s along +y, reaches a = L within the
  // ~14 ms it takes the strip to push it off, and leaves past the tip.
  ModelParams p = testing::PaperModel(3);
  p.finger.contact_position = 0.165;
  const DribbleModel model(p, Eigen::Vector3d(0, 0, 0));
  InitialState init;
  const HandPose<double> hand = model.trajectory().Evaluate(0.0);
  init.position = {0, 0, hand.position.z() - p.finger.mount_dx - p.ball.radius + 0.005};
  init.velocity = {0, 1.0, 0};
  HybridSimulator sim(model, SolverParams{});
  testing::EventLog log;
  SimulationOptions options;
  options.periods = 2;
  sim.Run(MakeHybridState(model, init), options, &log);
  // The tip-exit event at the default rtol: the contact point on the tip to
  // 1 nm (a bound, not derived).
  constexpr double kTipExitArc_m = 1e-9;
  ASSERT_TRUE(HasAction(log.events, EventAction::kTipExit));
  for (const EventRecord& e : log.events) {
    if (e.action != EventAction::kTipExit) continue;
    const ContactState<double> c =
        EvaluateContacts(model, ContactMode{}, Unpack(model, e.t, e.state.data()));
    EXPECT_NEAR(c.arc_length, p.finger.length, kTipExitArc_m);
    EXPECT_GT(c.deflection, 0.0);  // the contact ends with the strip still bent
    EXPECT_FALSE(e.mode_after.finger);
  }
}

TEST(HybridEvents, StartingPressedIntoTheClampIsAnInvalidStart) {
  ModelParams p = testing::PaperModel(1);
  p.finger.contact_position = 0.005;
  p.finger.clamp_margin = 0.004;
  // The hand sits at y = -(dz + a) = -5 mm: a ball at y = -2 mm meets the
  // strip at a = 3 mm, inside the 4 mm clamp margin.
  const DribbleModel model(p, Eigen::Vector3d(0, -0.002, 0));
  const HandPose<double> hand = model.trajectory().Evaluate(0.0);
  InitialState init;
  init.position = {0, -0.002, hand.position.z() - p.ball.radius + 0.001};
  HybridSimulator sim(model, SolverParams{});
  const SimulationResult r = sim.Run(MakeHybridState(model, init), SimulationOptions{});
  EXPECT_EQ(r.status.outcome, SimulationOutcome::kInvalidStart);
  EXPECT_NE(r.status.message.find("clamp"), std::string::npos);
}

TEST(HybridEvents, ConstantRestitutionBouncingOnTheFloorIsReportedAsChatter) {
  // Kelvin-Voigt with force clipping has a constant e: the bounces shrink
  // geometrically. On a stiff floor (1e7 N/m, 0.77 ms contacts) with e = 0.95
  // the ~70 bounces between 0.1 m/s and settling (v < g / w = 2.4 mm/s) fall
  // into the last 0.3 s: far more than 50 events in one period.
  ModelParams p = testing::PaperModel(1);
  testing::RemoveHand(&p);
  p.floor.contact.law = NormalContactLaw::kKelvinVoigt;
  p.floor.contact.stiffness = 1e7;
  p.floor.contact.damping = 80.0;
  ASSERT_NEAR(KelvinVoigtRestitution(1e7, 80.0, p.ball.mass), 0.95,
              testing::UnitInLastDigit(0.95, 2));
  InitialState init;
  init.position = {0, 0, 0.5};
  const DribbleModel model(p, init.position);
  SolverParams solver;
  solver.max_events_per_period = 50;
  HybridSimulator sim(model, solver);
  const SimulationResult r = sim.Run(MakeHybridState(model, init), testing::FloorOnlyOptions(50));
  EXPECT_EQ(r.status.outcome, SimulationOutcome::kEventChatter) << r.status.message;
}

TEST(HybridEvents, TooManyStepsInOnePeriodIsAnIntegratorFailure) {
  // At rtol 1e-12 both back-ends need more than the smallest limit, 100
  // steps a period (ERKStep ~60 at the default 1e-8, CVODES ~140).
  for (IntegrationMethod method : {IntegrationMethod::kErk, IntegrationMethod::kAdams}) {
    SolverParams solver = testing::TightSolver(1e-12);
    solver.method = method;
    solver.max_steps_per_period = 100;
    const DribbleModel model(testing::PaperModel(1));
    HybridSimulator sim(model, solver);
    const SimulationResult r =
        sim.Run(MakeHybridState(model, testing::PaperInitialState()), SimulationOptions{});
    EXPECT_EQ(r.status.outcome, SimulationOutcome::kIntegratorFailure) << ToString(method);
    EXPECT_NE(r.status.message.find("steps"), std::string::npos) << ToString(method);
  }
}

TEST(HybridEvents, BallStiffnessInSeriesLengthensTheHandContact) {
  // Massless springs in series: K_eff = K K_b / (K + K_b). For the paper strip
  // (K = 7.97 kN/m) and K_b = 41 kN/m, K_eff = 6.67 kN/m; the contact is a
  // half-wave of the ball on K_eff, so T_c scales as sqrt(K / K_eff) = 1.093.
  auto contact_time = [](double ball_stiffness) {
    ModelParams p = testing::PaperModel(1);
    p.finger.ball_stiffness = ball_stiffness;
    const DribbleModel model(p);
    HybridSimulator sim(model, SolverParams{});
    PeriodMetricsRecorder metrics(model);
    SimulationOptions options;
    options.periods = 1;
    sim.Run(MakeHybridState(model, testing::PaperInitialState()), options, &metrics);
    return metrics.periods().at(0).contact_time_hand;
  };
  const double rigid = contact_time(0.0);
  const double soft = contact_time(4.1e4);
  const double k = 3 * FlexuralRigidity(FingerParams{}) / std::pow(0.15, 3);
  const double ratio = std::sqrt(k / (k * 4.1e4 / (k + 4.1e4)));
  // The hand moves during contact, so the ratio holds to a few percent only.
  constexpr double kMovingHand = 0.03;
  EXPECT_NEAR(soft / rigid, ratio, kMovingHand);
  EXPECT_GT(soft, rigid);
}

}  // namespace
}  // namespace dribble
