// The exact Jacobian (dual numbers) against central finite differences.
#include <gtest/gtest.h>

#include <cmath>

#include "model/simulation/hybrid_ode.h"
#include "test_support.h"

namespace dribble {
namespace {

void ExpectJacobianMatchesFiniteDifferences(const DribbleModel& model, const ContactMode& mode,
                                            double t, std::vector<double> x) {
  HybridOde ode(model, false);
  ode.set_mode(mode);
  const int n = ode.StateSize();
  std::vector<double> jac(n * n), fp(n), fm(n);
  ode.Jacobian(t, x.data(), jac.data());
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
    std::vector<double> xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    ode.Rhs(t, xp.data(), fp.data());
    ode.Rhs(t, xm.data(), fm.data());
    for (int i = 0; i < n; ++i) {
      const double fd = (fp[i] - fm[i]) / (2 * h);
      // With h = 1e-6 relative that is ~2e-10 relative; 1e-5 is kept
      // (the contact forces' third derivatives are large; not derived).
      constexpr double kCentralDifference = 1e-5;
      // Central differences: error ~ h^2 f''' + eps f / h.
      EXPECT_NEAR(jac[j * n + i], fd, kCentralDifference * std::max(1.0, std::abs(fd)))
          << "d f[" << model.layout().names[i] << "] / d " << model.layout().names[j];
    }
  }
}

TEST(Jacobian, SixDofInBothContactsMatchesFiniteDifferences) {
  ModelParams p = testing::PaperModel(6);
  p.finger.damping = 150.0;
  p.finger.slope_force = true;
  p.hand.model = HandModelType::kImpedance;
  const DribbleModel model(p, Eigen::Vector3d(0, 0, 0));
  InitialState init;
  init.position = {0.01, -0.02, 0.7};
  init.velocity = {0.3, -0.2, 1.0};
  init.angular_velocity = {2.0, -1.0, 3.0};
  std::vector<double> x = model.MakeState(init);
  const StateLayout& L = model.layout();
  // A ball pressed into both floor and finger (not physical, but every term on).
  x[L.position[2]] = 0.11;
  for (int i : L.floor_bristle) x[i] = 2e-4;
  for (int i : L.finger_bristle) x[i] = -1e-4;
  x[L.hand_position[2]] = 0.11 + p.ball.radius - 0.01;
  ExpectJacobianMatchesFiniteDifferences(model, ContactMode{true, true}, 0.1, x);
}

TEST(Jacobian, OneDofMatchesFiniteDifferences) {
  const DribbleModel model(testing::PaperModel(1));
  InitialState init;
  init.position = {0, 0, 0.71};
  init.velocity = {0, 0, 1.2};
  ExpectJacobianMatchesFiniteDifferences(model, ContactMode{false, true}, 0.13,
                                         model.MakeState(init));
}

}  // namespace
}  // namespace dribble
