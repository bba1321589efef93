// Parameter sensitivities of the return map: dP/dp by CVODES forward
// sensitivities (the df/dp forcing, and the guards' dg/dp at events) against
// central differences of the map in the parameter, and the orbit's tangent
// dy*/dp against central differences of the periodic orbit itself.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "model/analysis/periodic_orbit.h"
#include "model/system/parameter_family.h"
#include "test_support.h"

namespace dribble {
namespace {

struct Direction {
  std::string name;
  std::function<double&(ModelParams&)> value;
};

const std::vector<Direction>& Directions() {
  static const std::vector<Direction> directions = {
      {"finger.thickness", [](ModelParams& p) -> double& { return p.finger.thickness; }},
      {"finger.contact_position",
       [](ModelParams& p) -> double& { return p.finger.contact_position; }},
      {"finger.length", [](ModelParams& p) -> double& { return p.finger.length; }},
      {"floor.stiffness", [](ModelParams& p) -> double& { return p.floor.contact.stiffness; }},
  };
  return directions;
}

ModelParams Perturbed(ModelParams p, const Direction& d, double relative) {
  d.value(p) *= 1.0 + relative;
  return p;
}

// Half span 1e-6 of each value: the df/dp differences are then exact to
// ~1e-12 (truncation) + 1e-16 / 1e-6 = 1e-10 (round-off), far below the
// integration error.
ParameterFamily MakeFamily(const DribbleModel& model, double relative = 1e-6) {
  std::vector<ModelParams> plus, minus;
  std::vector<double> half;
  for (const Direction& d : Directions()) {
    plus.push_back(Perturbed(model.params(), d, relative));
    minus.push_back(Perturbed(model.params(), d, -relative));
    ModelParams copy = model.params();
    half.push_back(relative * d.value(copy));
  }
  return ParameterFamily(model, plus, minus, half);
}

PeriodicOrbit Orbit(const DribbleModel& model, const SolverParams& solver,
                    const InitialState& initial, const OrbitOptions& options = OrbitOptions{}) {
  const std::vector<double> x0 = model.MakeState(initial);
  ReturnMap map(model, solver, ReturnMapOptions{}, x0);
  return FindPeriodicOrbit(map, map.Reduce(x0), options);
}

double RelativeError(const Eigen::VectorXd& value, const Eigen::VectorXd& reference) {
  return (value - reference).norm() / reference.norm();
}

// dP/dp at the orbit (rtol 1e-10; the sensitivities ride on the state's
// steps without their own error test, so they carry ~1e-6 relative error)
// vs Richardson-extrapolated central differences of P at rtol 1e-12: 1e-5
// (the bound) has margin.
void ExpectParameterJacobianAgrees(const ModelParams& params, const InitialState& initial) {
  const DribbleModel model(params, initial.position);
  const PeriodicOrbit orbit = Orbit(model, testing::TightSolver(1e-10), initial);
  ASSERT_TRUE(orbit.ok()) << ToString(orbit.status) << ": " << orbit.message;
  const ParameterFamily family = MakeFamily(model);
  ReturnMap map(model, testing::TightSolver(1e-10), ReturnMapOptions{}, model.MakeState(initial));
  const MapEvaluation eval = map.EvaluateWithParameters(orbit.fixed_point, family);
  ASSERT_TRUE(eval.ok()) << eval.status.message;
  ASSERT_EQ(eval.parameter_jacobian.cols(), family.size());
  // The state columns are the ordinary monodromy: that of the same map
  // without parameter columns (not the orbit's own, whose map also carried
  // the metrics' energy quadratures, under error control in TightSolver,
  // and so took other steps).
  const MapEvaluation plain = map.Evaluate(orbit.fixed_point, MapOutputs::Monodromy());
  ASSERT_TRUE(plain.ok()) << plain.status.message;
  EXPECT_LT((eval.monodromy - plain.monodromy).norm(), 1e-9 * plain.monodromy.norm());
  for (int k = 0; k < family.size(); ++k) {
    const Direction& d = Directions()[k];
    // Central difference with relative step h of the value.
    auto central = [&](double h) -> Eigen::VectorXd {
      const DribbleModel up(Perturbed(params, d, h), initial.position);
      const DribbleModel down(Perturbed(params, d, -h), initial.position);
      ReturnMap map_up(up, testing::TightSolver(1e-12), ReturnMapOptions{}, up.MakeState(initial));
      ReturnMap map_down(down, testing::TightSolver(1e-12), ReturnMapOptions{},
                         down.MakeState(initial));
      const MapEvaluation a = map_up.Evaluate(orbit.fixed_point);
      const MapEvaluation b = map_down.Evaluate(orbit.fixed_point);
      EXPECT_TRUE(a.ok() && b.ok()) << d.name;
      ModelParams copy = params;
      return (a.image - b.image) / (2.0 * h * d.value(copy));
    };
    // Richardson on h = 2e-4 and 1e-4 removes the h^2 term, which is large
    // where the event times depend strongly on p (the tip exit moves 1e-4
    // relative at h = 1e-4 in the strip length); the rest, h^4 and the
    // integration noise 1e-12 / 1e-4, is ~1e-8.
    const Eigen::VectorXd fd = (4.0 * central(1e-4) - central(2e-4)) / 3.0;
    const Eigen::VectorXd sens = eval.parameter_jacobian.col(k);
    if (fd.norm() == 0.0) {
      EXPECT_EQ(sens.norm(), 0.0) << d.name;
      continue;
    }
    EXPECT_LT(RelativeError(sens, fd), 1e-5)
        << d.name << "\nsensitivity: " << sens.transpose() << "\nfd:          " << fd.transpose();
  }
}

TEST(ParameterSensitivity, MapJacobianEqualsFiniteDifferencesOnTheDefaultOrbit) {
  ExpectParameterJacobianAgrees(testing::PaperModel(1), testing::PaperInitialState());
}

TEST(ParameterSensitivity, MapJacobianEqualsFiniteDifferencesWithAKelvinVoigtFloor) {
  // The floor force jumps at touch-down: the event's dg/dp and the jump
  // term of the saltation matrix both act on the parameter columns.
  ModelParams p = testing::PaperModel(1);
  p.floor.contact.law = NormalContactLaw::kKelvinVoigt;
  p.floor.contact.damping = 25.0;
  ExpectParameterJacobianAgrees(p, testing::PaperInitialState());
}

TEST(ParameterSensitivity, MapJacobianEqualsFiniteDifferencesWhenTheBallRunsOffTheTip) {
  // The tip-exit guard L - a(t) depends on the strip length: its dg/dp moves
  // the event and so the state after it.
  ExpectParameterJacobianAgrees(testing::TipExitModel(), testing::PaperInitialState());
}

// The orbit's tangent (implicit function theorem) vs central differences of
// the orbit: both orbits to a residual of 1e-13 at rtol 1e-12, steps 1e-4
// of each value: error ~ h^2 + 1e-12 / 1e-4 ~ 1e-8.
TEST(ParameterSensitivity, OrbitTangentEqualsFiniteDifferencesOfTheOrbit) {
  const ModelParams params = testing::PaperModel(1);
  const InitialState initial = testing::PaperInitialState();
  const DribbleModel model(params, initial.position);
  OrbitOptions tight;
  tight.tolerance = 1e-13;
  const PeriodicOrbit orbit = Orbit(model, testing::TightSolver(1e-10), initial);
  ASSERT_TRUE(orbit.ok()) << orbit.message;
  const ParameterFamily family = MakeFamily(model);
  ReturnMap map(model, testing::TightSolver(1e-10), ReturnMapOptions{}, model.MakeState(initial));
  const MapEvaluation eval = map.EvaluateWithParameters(orbit.fixed_point, family);
  ASSERT_TRUE(eval.ok()) << eval.status.message;
  const Eigen::MatrixXd tangent =
      OrbitParameterTangent(map, eval.monodromy, eval.parameter_jacobian, OrbitOptions{});
  const double step = 1e-4;
  for (int k = 0; k < family.size(); ++k) {
    const Direction& d = Directions()[k];
    const DribbleModel up(Perturbed(params, d, step), initial.position);
    const DribbleModel down(Perturbed(params, d, -step), initial.position);
    const PeriodicOrbit a = Orbit(up, testing::TightSolver(1e-12), initial, tight);
    const PeriodicOrbit b = Orbit(down, testing::TightSolver(1e-12), initial, tight);
    ASSERT_TRUE(a.ok() && b.ok()) << d.name;
    ModelParams copy = params;
    const double h = step * d.value(copy);
    const Eigen::VectorXd fd = (a.fixed_point - b.fixed_point) / (2.0 * h);
    if (fd.norm() == 0.0) {  // the strip length, without a tip exit: no effect at all
      EXPECT_EQ(tangent.col(k).norm(), 0.0) << d.name;
      continue;
    }
    EXPECT_LT(RelativeError(tangent.col(k), fd), 1e-5)
        << d.name << "\ntangent: " << tangent.col(k).transpose() << "\nfd:      " << fd.transpose();
  }
}

TEST(ParameterSensitivity, RefusesADirectionThatMovesTheHandPeriod) {
  const DribbleModel model(testing::PaperModel(1));
  ModelParams plus = model.params(), minus = model.params();
  plus.hand.trajectory.sine.period *= 1.001;
  minus.hand.trajectory.sine.period *= 0.999;
  EXPECT_THROW(ParameterFamily(model, {plus}, {minus}, {1e-3}), std::invalid_argument);
}

}  // namespace
}  // namespace dribble
