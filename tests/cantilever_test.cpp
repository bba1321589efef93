// The Euler-Bernoulli finger against hand calculations (Timoshenko & Gere; Roark
// Table 8.1; Blevins 1979 for f1; docs/theory.md section 4).
#include <gtest/gtest.h>

#include <cmath>

#include "model/physics/finger.h"
#include "model/system/dynamics.h"
#include "test_support.h"

namespace dribble {
namespace {

using testing::kRelativeRoundOff;
using testing::kRoundOff;
using testing::UnitInLastDigit;

// The closed forms below evaluated in another order (pow against products):
// ~150 ulps of I = 4.3e-11 m^4 and of K = 8.0e3 N/m.
constexpr double kReorderedI_m4 = 1e-24;
constexpr double kReorderedK_N_per_m = 1e-9;

TEST(Cantilever, StiffnessIsThreeEIOverACubed) {
  // 40 x 2.34 mm steel strip, a = 0.15 m: I = 4.27097e-11 m^4, K = 7.97 kN/m.
  FingerParams f;
  const double I = StripAreaMoment(0.040, 2.34e-3);
  EXPECT_NEAR(I, 0.040 * std::pow(2.34e-3, 3) / 12.0, kReorderedI_m4);
  EXPECT_NEAR(I, 4.27097e-11, UnitInLastDigit(4.27097e-11, 6));
  const double K = CantileverStiffness(210e9 * I, 0.15);
  EXPECT_NEAR(K, 3 * 210e9 * I / std::pow(0.15, 3), kReorderedK_N_per_m);
  EXPECT_NEAR(K, 7972.47, UnitInLastDigit(7972.47, 6));  // docs/theory.md section 8: 7.97 kN/m
  // The seed's E I / (3 a^3) is 9x smaller.
  EXPECT_NEAR(K / (210e9 * I / (3 * std::pow(0.15, 3))), 9.0, kRoundOff);
}

TEST(Cantilever, ClampStressIsForceTimesArmTimesHalfThicknessOverI) {
  const double I = StripAreaMoment(0.040, 2.34e-3);
  // 200 N at 0.15 m: M = 30 N m, sigma = 6 M / (b h^2) = 821.8 MPa.
  const double sigma = ClampStress(200.0, 0.15, 2.34e-3, I);
  EXPECT_NEAR(sigma, 200.0 * 0.15 * 1.17e-3 / I, kRelativeRoundOff * sigma);
  EXPECT_NEAR(sigma, 6 * 30.0 / (0.040 * 2.34e-3 * 2.34e-3), kRelativeRoundOff * sigma);
}

TEST(Cantilever, FingerForceOnTheBallIsStiffnessTimesDeflection) {
  // A ball pressed into the finger of the 1-DoF model: F = K(a) d_H exactly,
  // and the deflection at the contact point is F / K.
  ModelParams p = testing::PaperModel(1);
  const DribbleModel model(p);
  const HandPose<double> hand = model.trajectory().Evaluate(0.0);
  const double deflection = 0.012;
  const double surface = hand.position.z() - p.finger.mount_dx;
  InitialState init;
  init.position = {0, 0, surface - p.ball.radius + deflection};
  const std::vector<double> x = model.MakeState(init);
  const ContactMode mode{false, true};
  // F = K d through the model's contact evaluation: kept at 1e-9 relative
  // (round-off alone would meet kRelativeRoundOff).
  constexpr double kForceRelative = 1e-9;
  const ContactState<double> c = EvaluateContacts(model, mode, Unpack(model, 0.0, x.data()));
  const double K = 3 * FlexuralRigidity(p.finger) / std::pow(p.finger.contact_position, 3);
  EXPECT_NEAR(c.arc_length, p.finger.contact_position, kRoundOff);
  EXPECT_NEAR(c.deflection, deflection, kRoundOff);
  EXPECT_NEAR(c.finger_normal_force, K * deflection, kForceRelative * K * deflection);
  EXPECT_NEAR(c.finger_normal_force / c.finger_stiffness, deflection,
              kRelativeRoundOff * deflection);
  // The force pushes the ball down, along x_H.
  EXPECT_NEAR(c.finger_force.z(), -K * deflection, kForceRelative * K * deflection);
}

TEST(Cantilever, FirstNaturalFrequencyMatchesTheReferenceSizing) {
  // docs/theory.md section 7, row 3: the 40 x 2.34 mm strip of L = 0.17 m has f1 = 68 Hz.
  FingerParams f;
  EXPECT_NEAR(FirstNaturalFrequency(f), 68.0, UnitInLastDigit(68.0, 2));
  EXPECT_NEAR(FingerMass(f), 7850 * 0.040 * 2.34e-3 * 0.17, kRoundOff);
}

}  // namespace
}  // namespace dribble
