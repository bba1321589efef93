// Reduced models are restrictions of the full one: a 3- or 6-DoF ball with no
// lateral offset and no spin follows the 1-DoF trajectory.
#include <gtest/gtest.h>

#include <cmath>

#include "model/system/dynamics.h"
#include "test_support.h"

namespace dribble {
namespace {

constexpr double kRtol = 1e-12;
// 100x each run's own global error at kRtol.
constexpr double kAgreement = 100.0 * testing::IntegrationTolerance(kRtol);
// Ball height and vertical velocity at the start of every period.
std::vector<std::pair<double, double>> VerticalSamples(int dof, int periods) {
  const ModelParams p = testing::PaperModel(dof);
  const DribbleModel model(p, Eigen::Vector3d(0, 0, 0));
  // kRtol: the three models have different state sizes and so different
  // error norms; their integration errors must stay well below kAgreement.
  HybridSimulator sim(model, testing::TightSolver(kRtol));
  PeriodMetricsRecorder recorder(model);
  SimulationOptions options;
  options.periods = periods;
  const SimulationResult r =
      sim.Run(MakeHybridState(model, testing::PaperInitialState()), options, &recorder);
  EXPECT_TRUE(r.status.ok()) << r.status.message;
  std::vector<std::pair<double, double>> out;
  for (const PeriodMetrics& m : recorder.periods()) {
    out.emplace_back(m.ball_height_start, m.ball_velocity_start);
  }
  return out;
}

TEST(DofConsistency, ThreeAndSixDofWithoutOffsetReproduceOneDof) {
  const int periods = 10;
  const auto one = VerticalSamples(1, periods);
  const auto three = VerticalSamples(3, periods);
  const auto six = VerticalSamples(6, periods);
  ASSERT_EQ(one.size(), static_cast<std::size_t>(periods));
  ASSERT_EQ(three.size(), one.size());
  ASSERT_EQ(six.size(), one.size());
  for (std::size_t k = 0; k < one.size(); ++k) {
    EXPECT_NEAR(three[k].first, one[k].first, kAgreement) << "period " << k;
    EXPECT_NEAR(three[k].second, one[k].second, kAgreement) << "period " << k;
    EXPECT_NEAR(six[k].first, one[k].first, kAgreement) << "period " << k;
    EXPECT_NEAR(six[k].second, one[k].second, kAgreement) << "period " << k;
  }
}

}  // namespace
}  // namespace dribble
