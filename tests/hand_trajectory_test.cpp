// Hand trajectories: the sine, the periodic spline of a measured trajectory,
// and the Euler sequence of the seed's Fig. 3.
#include <gtest/gtest.h>

#include <cmath>

#include "model/physics/hand.h"
#include "tolerances.h"

namespace dribble {
namespace {

using testing::kUlpRoundOff;

TEST(HandTrajectory, SineGivesPositionVelocityAcceleration) {
  TrajectoryParams p;
  p.sine = {0.85, 0.1, 0.45, 0.3};
  const HandTrajectory tr(p, Eigen::Vector2d(0.0, -0.15));
  const double w = 2 * M_PI / 0.45, t = 0.123;
  const HandPose<double> pose = tr.Evaluate(t);
  // A sine and its derivatives: a few ulps, each derivative a factor
  // w = 14 /s larger (rounded up to 100).
  EXPECT_NEAR(pose.position.z(), 0.85 + 0.1 * std::sin(w * t + 0.3), kUlpRoundOff);
  EXPECT_NEAR(pose.velocity.z(), 0.1 * w * std::cos(w * t + 0.3), 100.0 * kUlpRoundOff);
  EXPECT_NEAR(pose.acceleration.z(), -0.1 * w * w * std::sin(w * t + 0.3), 1e4 * kUlpRoundOff);
  EXPECT_NEAR(pose.position.y(), -0.15, kUlpRoundOff);
}

// The spline's rate and acceleration errors at 40 knots a period, relative
// to the sine's amplitude (O(h^3), O(h^2); bounds, not derived), and the
// error ratio of halving h at fourth order, 2^4 = 16 (+-2).
constexpr double kSplineRate = 2e-3, kSplineAcceleration = 2e-2, kFourthOrderRatio = 2.0;

TEST(HandTrajectory, PeriodicSplineOfASineConvergesAtFourthOrder) {
  // Cubic splines interpolate smooth periodic data with O(h^4) error in the
  // value and O(h^2) in the second derivative.
  double previous_error = 0.0;
  for (int n : {40, 80}) {
    TrajectoryParams p;
    p.type = TrajectoryType::kCsv;
    const double period = 0.5;
    for (int k = 0; k <= n; ++k) {
      const double t = period * k / n;
      p.csv.time.push_back(t);
      p.csv.position.emplace_back(0.01 * std::cos(2 * M_PI * t / period), 0.0,
                                  0.8 + 0.1 * std::sin(2 * M_PI * t / period));
    }
    const HandTrajectory tr(p, Eigen::Vector2d::Zero());
    EXPECT_NEAR(tr.period(), period, kUlpRoundOff);
    double error = 0.0;
    for (double t = -0.3; t < 1.2; t += 0.0137) {
      const HandPose<double> pose = tr.Evaluate(t);
      const double w = 2 * M_PI / period;
      error = std::max(error, std::abs(pose.position.z() - (0.8 + 0.1 * std::sin(w * t))));
      EXPECT_NEAR(pose.velocity.z(), 0.1 * w * std::cos(w * t), kSplineRate * 0.1 * w);
      EXPECT_NEAR(pose.acceleration.z(), -0.1 * w * w * std::sin(w * t),
                  kSplineAcceleration * 0.1 * w * w);
    }
    if (previous_error > 0.0) {
      EXPECT_NEAR(previous_error / error, 16.0, kFourthOrderRatio);
    }
    previous_error = error;
  }
}

TEST(HandTrajectory, NominalPoseHasContactNormalDownAndFingerAlongY) {
  const Mat3<double> R = HandRotation(Vec3<double>(0, 0, 0));
  EXPECT_NEAR((R.col(0) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, kUlpRoundOff);
  EXPECT_NEAR((R.col(2) - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, kUlpRoundOff);
  EXPECT_NEAR(R.determinant(), 1.0, kUlpRoundOff);
}

TEST(HandTrajectory, EulerAngularVelocityMatchesTheRotationDerivative) {
  // w^ = dR/dt R^T, checked by central differences of R(angles(t)).
  const Vec3<double> a0(0.3, -0.2, 0.5), rates(1.1, -0.7, 2.3);
  const double h = 1e-6;
  const Mat3<double> dR =
      (HandRotation(Vec3<double>(a0 + h * rates)) - HandRotation(Vec3<double>(a0 - h * rates))) /
      (2 * h);
  const Mat3<double> W = dR * HandRotation(a0).transpose();
  // Central differences at h = 1e-6: eps / h = 2e-10 of round-off, h^2 of
  // truncation; 1e-8 leaves a factor ~50.
  constexpr double kCentralDifference = 1e-8;
  const Vec3<double> w(W(2, 1), W(0, 2), W(1, 0));
  EXPECT_NEAR((w - HandAngularVelocity(a0, rates)).norm(), 0.0, kCentralDifference);
}

}  // namespace
}  // namespace dribble
