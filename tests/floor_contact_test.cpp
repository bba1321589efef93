// Floor bounces: energy conservation without damping, the restitution that
// calibrated Hunt-Crossley damping gives, and the calibration relations.
#include <gtest/gtest.h>

#include <cmath>

#include "model/physics/normal_contact.h"
#include "model/system/dynamics.h"
#include "test_support.h"

namespace dribble {
namespace {

using testing::EventLog;
using testing::kRoundOff;
using testing::UnitInLastDigit;

// One vertical drop (gravity off) at speed v onto the floor; returns the
// rebound speed over the impact speed, measured at lift-off.
double MeasuredRestitution(const NormalContactParams& contact, double speed) {
  ModelParams p = testing::PaperModel(1);
  testing::RemoveHand(&p);
  p.gravity = 0.0;
  p.floor.contact = contact;
  InitialState init;
  init.position = {0, 0, p.ball.radius + 0.01};
  init.velocity = {0, 0, -speed};
  const DribbleModel model(p, init.position);
  HybridSimulator sim(model, testing::TightSolver(1e-11));
  EventLog log;
  sim.Run(MakeHybridState(model, init), testing::FloorOnlyOptions(1), &log);
  for (const EventRecord& e : log.events) {
    if (e.action == EventAction::kLiftoff || e.action == EventAction::kLiftoffByForce) {
      return Unpack(model, e.t, e.state.data()).velocity.z() / speed;
    }
  }
  return -1.0;
}

TEST(FloorContact, UndampedBouncesConserveEnergyOverOneHundredBounces) {
  ModelParams p = testing::PaperModel(1);
  testing::RemoveHand(&p);
  p.floor.contact.damping = 0.0;
  InitialState init;
  init.position = {0, 0, 1.2};
  const DribbleModel model(p, init.position);
  HybridSimulator sim(model, testing::TightSolver(1e-11));
  EventLog log;
  // One bounce from 1.2 m takes ~0.9 s: 220 hand periods of 0.45 s > 100 bounces.
  sim.Run(MakeHybridState(model, init), testing::FloorOnlyOptions(220), &log);
  const double e0 = MechanicalEnergy(model, ContactMode{}, 0.0, model.MakeState(init).data());
  int bounces = 0;
  double worst = 0.0;
  for (const EventRecord& e : log.events) {
    if (e.action == EventAction::kLiftoff) ++bounces;
    if (e.action != EventAction::kApex) continue;
    const double energy = MechanicalEnergy(model, e.mode_after, e.t, e.state.data());
    worst = std::max(worst, std::abs(energy - e0) / e0);
  }
  EXPECT_GE(bounces, 100);
  EXPECT_LT(worst, 1e-6);
}

// The restitution measured at rtol 1e-11 against the Hunt-Crossley
// calibration's target: 1e-3, a bound kept as it was (not derived).
constexpr double kCalibratedRestitution = 1e-3;

TEST(FloorContact, CalibratedDampingGivesTheTargetRestitution) {
  NormalContactParams c;
  c.stiffness = 4.1e4;
  c.damping = HuntCrossleyDampingForRestitution(c.stiffness, 0.8, 5.94);
  EXPECT_NEAR(MeasuredRestitution(c, 5.94), 0.8, kCalibratedRestitution);
  // The relation holds for any exponent n (docs/theory.md section 2).
  c.exponent = 1.5;
  c.damping = HuntCrossleyDampingForRestitution(c.stiffness, 0.8, 5.94);
  EXPECT_NEAR(MeasuredRestitution(c, 5.94), 0.8, kCalibratedRestitution);
}

TEST(FloorContact, RestitutionFallsMonotonicallyAsDampingRises) {
  NormalContactParams c;
  double previous = 1.0 + 1e-9;
  for (double damping : {0.0, 500.0, 1500.0, 2900.0, 6000.0, 12000.0}) {
    c.damping = damping;
    const double e = MeasuredRestitution(c, 5.94);
    EXPECT_LT(e, previous) << "damping " << damping;
    previous = e;
  }
  EXPECT_LT(previous, 0.6);
}

TEST(FloorContact, HuntCrossleyChiMatchesTheExactRelationTable) {
  // docs/theory.md section 2: exact chi for e = 0.9, 0.8, 0.6 is 0.167, 0.373, 0.975 (3 digits).
  EXPECT_NEAR(HuntCrossleyChiForRestitution(0.9), 0.167, UnitInLastDigit(0.167, 3));
  EXPECT_NEAR(HuntCrossleyChiForRestitution(0.8), 0.373, UnitInLastDigit(0.373, 3));
  EXPECT_NEAR(HuntCrossleyChiForRestitution(0.6), 0.975, UnitInLastDigit(0.975, 3));
  for (double e : {0.3, 0.55, 0.78, 0.95}) {
    const double chi = HuntCrossleyChiForRestitution(e);
    EXPECT_NEAR(std::log((1 + chi) / (1 - chi * e)), chi * (1 + e), kRoundOff);
    EXPECT_NEAR(HuntCrossleyRestitutionForChi(chi), e, kRoundOff);
  }
}

TEST(FloorContact, GravityChangesTheCalibratedRestitutionOnlyThroughTheDamping) {
  // The calibration neglects gravity. For an undamped contact gravity does
  // not change the rebound speed at all (energy: the potential is the same at
  // both ends of the contact), so its effect is confined to the dissipated
  // part: |e_g - e| < (1 - e) g T_c / v.
  ModelParams p = testing::PaperModel(1);
  testing::RemoveHand(&p);
  p.floor.contact.damping = HuntCrossleyDampingForRestitution(4.1e4, 0.8, 5.94);
  const double drop = 5.94 * 5.94 / (2 * p.gravity);
  InitialState init;
  init.position = {0, 0, p.ball.radius + drop};
  const DribbleModel model(p, init.position);
  HybridSimulator sim(model, testing::TightSolver());
  EventLog log;
  sim.Run(MakeHybridState(model, init), testing::FloorOnlyOptions(2), &log);
  double t_down = 0, t_up = 0, v_up = 0;
  for (const EventRecord& e : log.events) {
    if (e.action == EventAction::kTouchdown && t_down == 0) t_down = e.t;
    if (e.action == EventAction::kLiftoff && t_up == 0) {
      t_up = e.t;
      v_up = Unpack(model, e.t, e.state.data()).velocity.z();
    }
  }
  const double contact_time = t_up - t_down;
  // The Hertzian contact against the linear spring's half period: 15 %.
  constexpr double kLinearSpringEstimate = 0.15;
  EXPECT_NEAR(contact_time, M_PI * std::sqrt(p.ball.mass / 4.1e4),
              kLinearSpringEstimate * contact_time);
  const double bound = (1.0 - 0.8) * p.gravity * contact_time / 5.94;
  EXPECT_LT(v_up / 5.94, 0.8);  // deeper, longer contact: a little more loss
  EXPECT_GT(v_up / 5.94, 0.8 - bound);
}

TEST(FloorContact, KelvinVoigtRestitutionIsConstantAndMatchesTheClosedForm) {
  NormalContactParams c;
  c.law = NormalContactLaw::kKelvinVoigt;
  c.stiffness = 4.1e4;
  c.damping = 40.0;
  // The run at rtol 1e-11 against the closed form: 1e-6 kept (not derived).
  constexpr double kKelvinVoigtClosedForm = 1e-6;
  const double expected = KelvinVoigtRestitution(c.stiffness, c.damping, 0.6);
  EXPECT_NEAR(MeasuredRestitution(c, 2.0), expected, kKelvinVoigtClosedForm);
  EXPECT_NEAR(MeasuredRestitution(c, 6.0), expected, kKelvinVoigtClosedForm);
  // Overdamped contact still lets go when the force vanishes.
  c.damping = 2.5 * 2.0 * std::sqrt(c.stiffness * 0.6);
  EXPECT_NEAR(MeasuredRestitution(c, 3.0), KelvinVoigtRestitution(c.stiffness, c.damping, 0.6),
              kKelvinVoigtClosedForm);
}

}  // namespace
}  // namespace dribble
