// The 6-DoF attitude quaternion stays on the unit sphere over 1000 cycles.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"

namespace dribble {
namespace {

class QuaternionNormWatch : public SimulationObserver {
 public:
  explicit QuaternionNormWatch(const StateLayout& layout) : layout_(layout) {}
  void OnStep(double, double, const ContactMode&, const double* x, const StepInterpolant&,
              const double*) override {
    double norm2 = 0.0;
    for (int i : layout_.quaternion) norm2 += x[i] * x[i];
    worst = std::max(worst, std::abs(std::sqrt(norm2) - 1.0));
    ++steps;
  }
  double worst = 0.0;
  long steps = 0;

 private:
  const StateLayout& layout_;
};

TEST(Quaternion, NormStaysWithin1e12OfOneOverOneThousandCycles) {
  ModelParams p = testing::PaperModel(6);
  InitialState init = testing::PaperInitialState();
  init.angular_velocity = {0.0, 0.0, 12.0};  // spin about the vertical: no slip, orbit unchanged
  const DribbleModel model(p, Eigen::Vector3d(0, 0, 0));
  HybridSimulator sim(model, SolverParams{});
  QuaternionNormWatch watch(model.layout());
  SimulationOptions options;
  options.periods = 1000;
  const SimulationResult result = sim.Run(MakeHybridState(model, init), options, &watch);
  ASSERT_TRUE(result.status.ok()) << result.status.message;
  EXPECT_GT(watch.steps, 1000);
  EXPECT_LT(watch.worst, 1e-12);
}

}  // namespace
}  // namespace dribble
