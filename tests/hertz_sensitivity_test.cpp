// Sensitivities under the error test: on a Hertzian floor (exponent 1.5)
// the Jacobian entry -1.5 d^0.5 (K + D d')/m has an unbounded rate at
// touch-down, so sensitivities that ride on the state's steps miss the
// monodromy by ~3e-5 and do not converge with rtol (issue 14, item 2).
// With them in the error test the multipliers converge monotonically and
// agree with central differences of the map and a tight reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <complex>
#include <vector>

#include "model/analysis/orbit_solver.h"
#include "model/physics/normal_contact.h"
#include "test_support.h"

namespace dribble {
namespace {

// The paper's 1-DoF model on a Hertzian floor: K chosen for the same
// penetration as the linear floor's at the impact (41 kN/m at ~1 cm:
// 410 kN/m^1.5), the damping for the same restitution 0.78 at 5.94 m/s.
ModelParams HertzModel() {
  ModelParams p = testing::PaperModel(1);
  p.floor.contact.exponent = 1.5;
  p.floor.contact.stiffness = 4.1e5;
  p.floor.contact.damping = HuntCrossleyDampingForRestitution(4.1e5, 0.78, 5.94);
  return p;
}

struct Multipliers {
  std::vector<std::complex<double>> values;  ///< sorted by modulus, then argument
};

Multipliers Solve(const DribbleModel& model, double rtol, MonodromyMethod method,
                  const SectionState& start) {
  OrbitRequest request;
  request.settings.solver = testing::TightSolver(rtol);
  request.settings.map.method = method;
  request.settings.orbit.tolerance = 1e-13;
  request.neighbour = &start;
  request.discover = false;
  const OrbitSolution s = SolveOrbit(model, request);
  EXPECT_TRUE(s.ok()) << s.orbit.message;
  Multipliers m;
  m.values = s.orbit.floquet.multipliers;
  std::sort(m.values.begin(), m.values.end(), [](auto a, auto b) {
    return std::abs(a) != std::abs(b) ? std::abs(a) > std::abs(b) : std::arg(a) > std::arg(b);
  });
  return m;
}

double Distance(const Multipliers& a, const Multipliers& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < std::min(a.values.size(), b.values.size()); ++k) {
    d = std::max(d, std::abs(a.values[k] - b.values[k]));
  }
  return a.values.size() == b.values.size() ? d : 1.0;
}

TEST(HertzSensitivity, MultipliersConvergeWithRtolAndAgreeWithFiniteDifferences) {
  const DribbleModel model(HertzModel(), testing::PaperInitialState().position);
  // The orbit, from the physics, at a moderate tolerance; every solve below
  // starts from its state.
  OrbitRequest find;
  find.settings.solver = testing::TightSolver(1e-10);
  const OrbitSolution orbit = SolveOrbit(model, find);
  ASSERT_TRUE(orbit.ok()) << orbit.orbit.message;
  const SectionState start = orbit.on_orbit;
  // The reference: sensitivities at rtol 1e-13, whose own error is some
  // 1e-9 of the multipliers' unit modulus scale.
  const Multipliers reference = Solve(model, 1e-13, MonodromyMethod::kSensitivity, start);
  const Multipliers sens10 = Solve(model, 1e-10, MonodromyMethod::kSensitivity, start);
  const Multipliers sens12 = Solve(model, 1e-12, MonodromyMethod::kSensitivity, start);
  // Central differences at rtol 1e-12 (h = rtol^(1/3) = 1e-4: truncation
  // h^2 P''' ~ 1e-8, integration noise rtol / h ~ 1e-8).
  const Multipliers fd12 = Solve(model, 1e-12, MonodromyMethod::kFiniteDifference, start);
  const double e10 = Distance(sens10, reference), e12 = Distance(sens12, reference);
  std::printf(
      "[ measured ] |m(1e-10) - m_ref| %.3g, |m(1e-12) - m_ref| %.3g, |m(1e-12) - fd| %.3g\n", e10,
      e12, Distance(sens12, fd12));
  // The bound: within 1e-6 of the finite differences and of the
  // tight reference at both tolerances.
  EXPECT_LT(e10, 1e-6);
  EXPECT_LT(e12, 1e-6);
  EXPECT_LT(Distance(sens10, fd12), 1e-6);
  EXPECT_LT(Distance(sens12, fd12), 1e-6);
  // Monotone: the error falls as rtol does (with riding sensitivities it
  // rose from 2.0e-5 to 3.4e-5).
  EXPECT_LT(e12, e10);
}

}  // namespace
}  // namespace dribble
