// The finger's pseudo-rigid-body chain against the closed forms it is
// built on (docs/simulator_export.md): static stiffness 3 E I / a^3 at the
// contact point to round-off, the midpoint rule's factor 1 - 1 / (4 m^2),
// the strip's mass, the Euler-Bernoulli f1 (Blevins 1979) in the limit, and
// the damping mapping.
#include "model/physics/pseudo_rigid_body_chain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <stdexcept>

#include "tolerances.h"

namespace dribble {
namespace {

// A few round-offs of a sum over at most kMaxChainLinks terms: kRoundOff.
using testing::kRoundOff;
using testing::kUlpRoundOff;

double RelativeError(double value, double exact) { return value / exact - 1.0; }

TEST(PseudoRigidBodyChain, ContactStiffnessIsExactlyThreeEIOverACubed) {
  for (double a : {0.15, 0.17, 0.02, 0.169}) {
    FingerParams finger;
    finger.contact_position = a;
    for (int n : {1, 2, 3, 4, 8, 10, 16, 64, kMaxChainLinks}) {
      const PseudoRigidBodyChain chain = MakePseudoRigidBodyChain(finger, n, 0.0);
      const double exact = CantileverStiffness(FlexuralRigidity(finger), a);
      EXPECT_NEAR(RelativeError(1.0 / ChainCompliance(chain, a), exact), 0.0, kRoundOff)
          << "a = " << a << ", n = " << n;
    }
  }
}

TEST(PseudoRigidBodyChain, JointsSitAtSegmentMidpointsWithTheMidpointRulesFactor) {
  // Default strip, 10 links: m = round(10 * 0.15 / 0.17) = 9 segments of
  // a / 9 on [0, a], one of (L - a) on [a, L]. The midpoint rule
  // underestimates each segment's share of the integral of (a - s)^2 by
  // l^3 / 12, so the raw compliance is a^3 / 3 (1 - 1 / (4 m^2)) / (E I).
  const FingerParams finger;
  const PseudoRigidBodyChain chain = MakePseudoRigidBodyChain(finger, 10, 0.0);
  ASSERT_EQ(chain.joints.size(), 10u);
  ASSERT_EQ(chain.links.size(), 11u);
  const double l = 0.15 / 9;
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(chain.joints[i].position, (i + 0.5) * l, kUlpRoundOff);
  EXPECT_NEAR(chain.joints[9].position, 0.15 + 0.5 * 0.02, kUlpRoundOff);
  EXPECT_NEAR(chain.stiffness_factor, 1.0 - 1.0 / (4.0 * 81.0), kRoundOff);
  const double ei = FlexuralRigidity(finger);
  EXPECT_NEAR(RelativeError(chain.joints[0].stiffness, chain.stiffness_factor * ei / l), 0.0,
              kRoundOff);
  EXPECT_EQ(chain.contact_link, 9);
  EXPECT_NEAR(chain.links[9].start + chain.links[9].length, chain.joints[9].position, kUlpRoundOff);
}

TEST(PseudoRigidBodyChain, LinksPartitionTheStripAndItsMass) {
  const FingerParams finger;
  for (int n : {1, 7, 10, kMaxChainLinks}) {
    const PseudoRigidBodyChain chain = MakePseudoRigidBodyChain(finger, n, 0.0);
    double mass = 0.0, end = 0.0;
    for (const ChainLink& link : chain.links) {
      EXPECT_NEAR(link.start, end, kUlpRoundOff);
      end = link.start + link.length;
      mass += link.mass;
    }
    EXPECT_NEAR(end, finger.length, kUlpRoundOff);
    EXPECT_NEAR(RelativeError(mass, FingerMass(finger)), 0.0, kRoundOff) << n;
  }
}

TEST(PseudoRigidBodyChain, FirstFrequencyConvergesToEulerBernoulli) {
  // The table of docs/simulator_export.md. The bound for each n is the
  // the midpoint rule converges as 1 / n^2 once a segment ends at a.
  const FingerParams finger;
  const double f1 = FirstNaturalFrequency(finger);
  std::cout << "n    f1 chain [Hz]   error vs Euler-Bernoulli " << f1 << " Hz\n";
  double previous = INFINITY;
  for (int n : {1, 2, 4, 8, 10, 16, 32}) {
    const double f = MakePseudoRigidBodyChain(finger, n, 0.0).first_frequency;
    const double error = RelativeError(f, f1);
    std::cout << n << "    " << f << "    " << 100.0 * error << " %\n";
    if (n >= 4) {
      EXPECT_LT(std::abs(error), previous) << n;
    }
    previous = std::abs(error);
  }
  EXPECT_LT(std::abs(RelativeError(MakePseudoRigidBodyChain(finger, 10, 0.0).first_frequency, f1)),
            1e-3);
  EXPECT_LT(previous, 1e-4);  // n = 32
}

TEST(PseudoRigidBodyChain, DampingIsStiffnessProportionalAndGivesTheLinearisedContactDamping) {
  // lambda d d_dot at d = d_ref is a damper lambda d_ref at the contact
  // point; joints with c_i / k_i = tau give tau K there.
  FingerParams finger;
  finger.damping = 200.0;
  const double d_ref = 0.02;
  const PseudoRigidBodyChain chain = MakePseudoRigidBodyChain(finger, 10, d_ref);
  EXPECT_NEAR(chain.contact_damping, 200.0 * d_ref, kRoundOff);
  const double tau = chain.contact_damping / CantileverStiffness(FlexuralRigidity(finger), 0.15);
  for (const ChainJoint& j : chain.joints) {
    EXPECT_NEAR(RelativeError(j.damping, tau * j.stiffness), 0.0, kRoundOff);
  }
  EXPECT_EQ(MakePseudoRigidBodyChain(FingerParams{}, 10, d_ref).joints[0].damping, 0.0);
}

TEST(PseudoRigidBodyChain, LimitsComeFromTheAllowableStress) {
  const FingerParams finger;
  const PseudoRigidBodyChain chain = MakePseudoRigidBodyChain(finger, 10, 0.0);
  const double moment = 1100e6 * 0.040 * 2.34e-3 * 2.34e-3 / 6.0;  // C75S, sigma b h^2 / 6
  EXPECT_NEAR(RelativeError(chain.effort_limit, moment), 0.0, kRoundOff);
  for (const ChainJoint& j : chain.joints) {
    EXPECT_NEAR(RelativeError(j.angle_limit * j.stiffness, moment), 0.0, kRoundOff);
    EXPECT_NEAR(RelativeError(j.velocity_limit, 2 * M_PI * chain.first_frequency * j.angle_limit),
                0.0, kRoundOff);
  }
}

TEST(PseudoRigidBodyChain, RejectsLinkCountsOutsideItsRange) {
  const FingerParams finger;
  EXPECT_THROW(MakePseudoRigidBodyChain(finger, 0, 0.0), std::invalid_argument);
  EXPECT_THROW(MakePseudoRigidBodyChain(finger, kMaxChainLinks + 1, 0.0), std::invalid_argument);
  EXPECT_THROW(MakePseudoRigidBodyChain(finger, 10, -1.0), std::invalid_argument);
  FingerParams bad;
  bad.width = -1.0;
  EXPECT_THROW(MakePseudoRigidBodyChain(bad, 10, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace dribble
