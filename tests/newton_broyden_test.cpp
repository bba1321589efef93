// Newton shooting with Broyden-updated matrices and trials without
// sensitivities (NewtonJacobian::kBroyden, the default) against the full
// sensitivity Newton (kExact: a true monodromy at every trial): the same
// orbit and multipliers, the monodromy a true one at the fixed point, and
// the number of maps of each kind a solve costs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

#include "model/analysis/periodic_orbit.h"
#include "test_support.h"

namespace dribble {
namespace {

constexpr double kRtol = 1e-10;

struct Solve {
  PeriodicOrbit orbit;
  MapCounts counts;
};

// The paper orbit, then FindPeriodicOrbit with `jacobian` from a guess 1 mm /
// 1 cm/s off it (the issue-3 benchmark's guess), counting its maps.
class NewtonCase {
 public:
  NewtonCase(int dof, MonodromyMethod method)
      : model_(testing::PaperModel(dof), Eigen::Vector3d(0, 0, 0)) {
    ReturnMapOptions options;
    options.method = method;
    map_ = std::make_unique<ReturnMap>(model_, testing::TightSolver(kRtol), options,
                                       model_.MakeState(testing::PaperInitialState()));
    OrbitOptions exact;
    exact.jacobian = NewtonJacobian::kExact;
    const PeriodicOrbit reference = FindPeriodicOrbit(*map_, map_->StartPoint(), exact);
    EXPECT_TRUE(reference.ok()) << reference.message;
    orbit_ = reference.fixed_point;
    guess_ = reference.fixed_point;
    for (int i = 0; i < guess_.size(); ++i) guess_[i] += (i % 2 == 0 ? 1e-3 : -1e-2);
  }

  // `offset` scales the guess's distance from the orbit.
  Solve Run(NewtonJacobian jacobian, double offset = 1.0) {
    OrbitOptions options;
    options.jacobian = jacobian;
    map_->ResetCounts();
    const Eigen::VectorXd guess = orbit_ + offset * (guess_ - orbit_);
    Solve s{FindPeriodicOrbit(*map_, guess, options), map_->counts()};
    return s;
  }
  ReturnMap& map() { return *map_; }

 private:
  DribbleModel model_;
  std::unique_ptr<ReturnMap> map_;
  Eigen::VectorXd orbit_, guess_;
};

// Smallest non-dropped singular value of M_ff - I (pinned ball_x, ball_y
// removed), as Newton's least squares sees it: how much a residual error
// moves the fixed point.
double SmallestSingularValue(const ReturnMap& map, const Eigen::MatrixXd& monodromy) {
  const std::vector<std::string> names = map.coordinate_names();
  std::vector<int> free;
  for (int i = 0; i < map.dimension(); ++i) {
    if (names[i] != "ball_x" && names[i] != "ball_y") free.push_back(i);
  }
  Eigen::MatrixXd a(free.size(), free.size());
  for (std::size_t r = 0; r < free.size(); ++r) {
    for (std::size_t c = 0; c < free.size(); ++c) {
      a(r, c) = monodromy(free[r], free[c]) - (r == c ? 1.0 : 0.0);
    }
  }
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(a).singularValues();
  double smallest = sigma[0];
  for (int k = 0; k < sigma.size(); ++k) {
    if (sigma[k] > 1e-9 * sigma[0]) smallest = sigma[k];
  }
  return smallest;
}

// The monodromy's own integration noise at y, relative: how much it changes
// when y moves by 1e-10 or 1e-9 in every coordinate, far too little to
// change the true monodromy but enough to change CVODES's steps, on which
// the sensitivities ride without an error test of their own.
double MonodromyNoise(ReturnMap& map, const Eigen::VectorXd& y) {
  const MapEvaluation at = map.Evaluate(y, MapOutputs::MonodromyAndMetrics());
  double noise = 0.0;
  for (double h : {1e-10, 1e-9}) {
    const MapEvaluation moved =
        map.Evaluate(y + Eigen::VectorXd::Constant(y.size(), h), MapOutputs::MonodromyAndMetrics());
    EXPECT_TRUE(at.ok() && moved.ok());
    noise = std::max(noise, (moved.monodromy - at.monodromy).norm() / at.monodromy.norm());
  }
  return noise;
}

std::vector<std::complex<double>> NonNeutral(const PeriodicOrbit& orbit) {
  std::vector<std::complex<double>> m;
  for (const auto& x : orbit.floquet.multipliers) {
    if (std::abs(x - 1.0) >= 1e-6) m.push_back(x);
  }
  return m;
}

// Broyden's orbit equals the full sensitivity Newton's:
//  - fixed point: both are fixed points of the map integrated at rtol 1e-10,
//    whose global error over a period is up to ~100 rtol |y| (the images of
//    runs with and without sensitivities, which take different steps,
//    differ by 2e-8 in 6-DoF, |y| = 4); a residual error e moves the fixed
//    point by e / sigma_min(M_ff - I), so two solves agree to
//    2 (100 rtol |y|) / sigma_min;
//  - monodromy and multipliers: both are sensitivity monodromies at rtol
//    1e-10, at points that differ by the above (~1e-8 here). The
//    sensitivities ride on the state's steps without an error test of
//    their own (CVodeSetSensErrCon off), so a monodromy changes by ~5e-8
//    relative (1-DoF) to 2e-7 (6-DoF) when the steps change: with the
//    energy quadratures (metrics, error-controlled in TightSolver) or when
//    y moves by 1e-10..1e-8 (both measured on these orbits). Hence
//    `multiplier_tolerance` 1e-6 (relative for M), the bound of
//    return_map_test's 6-DoF multipliers and parameter_sensitivity_test's
//    ~1e-6 sensitivity error; the measured differences are 9e-8 (1-DoF)
//    and 3e-7 (6-DoF). Finite-difference monodromies are differences of
//    the plain map taken with the same step h, and agree to 1e-9: 1e-7.
void ExpectSameOrbit(NewtonCase& c, const Solve& broyden, const Solve& exact,
                     double multiplier_tolerance) {
  ASSERT_TRUE(broyden.orbit.ok()) << broyden.orbit.message;
  ASSERT_TRUE(exact.orbit.ok()) << exact.orbit.message;
  const double scale = std::max(1.0, exact.orbit.fixed_point.norm());
  const double sigma = SmallestSingularValue(c.map(), exact.orbit.monodromy);
  const double fixed_point_tolerance = 2.0 * 100.0 * kRtol * scale / sigma;
  EXPECT_LT((broyden.orbit.fixed_point - exact.orbit.fixed_point).norm(), fixed_point_tolerance)
      << "Broyden " << broyden.orbit.fixed_point.transpose() << "\nexact   "
      << exact.orbit.fixed_point.transpose();
  // The reported monodromy is the true one at the reported fixed point.
  const MapEvaluation at =
      c.map().Evaluate(broyden.orbit.fixed_point, MapOutputs::MonodromyAndMetrics());
  ASSERT_TRUE(at.ok()) << at.status.message;
  EXPECT_LT((at.monodromy - broyden.orbit.monodromy).norm(), 1e-12 * at.monodromy.norm());
  EXPECT_LT((broyden.orbit.monodromy - exact.orbit.monodromy).norm(),
            multiplier_tolerance * exact.orbit.monodromy.norm());
  const auto mb = NonNeutral(broyden.orbit), me = NonNeutral(exact.orbit);
  ASSERT_EQ(mb.size(), me.size());
  for (std::size_t k = 0; k < me.size(); ++k) {
    EXPECT_LT(std::abs(mb[k] - me[k]), multiplier_tolerance)
        << "multiplier " << k << ": " << mb[k] << " vs " << me[k];
  }
  EXPECT_EQ(broyden.orbit.floquet.neutral.size(), exact.orbit.floquet.neutral.size());
  EXPECT_NEAR(broyden.orbit.floquet.spectral_radius, exact.orbit.floquet.spectral_radius,
              multiplier_tolerance);
}

// Two maps with sensitivities (the guess's, for the first matrix, and the
// fixed point's, with the metrics), one plain trial per iteration (this
// guess needs no backtracking and no refresh); the reference has the guess
// and every trial with sensitivities and one more plain map for the metrics.
void ExpectBroydenMatchesExact(int dof, double multiplier_tolerance) {
  NewtonCase c(dof, MonodromyMethod::kSensitivity);
  const Solve exact = c.Run(NewtonJacobian::kExact);
  const Solve broyden = c.Run(NewtonJacobian::kBroyden);
  ExpectSameOrbit(c, broyden, exact, multiplier_tolerance);
  EXPECT_EQ(broyden.counts.with_sensitivities, 2);
  EXPECT_EQ(broyden.counts.plain, broyden.orbit.newton_iterations);
  EXPECT_EQ(exact.counts.with_sensitivities, 1 + exact.orbit.newton_iterations);
  EXPECT_EQ(exact.counts.plain, 1);
}

TEST(NewtonBroyden, FindsTheFullSensitivityNewtonsOrbitIn1Dof) {
  ExpectBroydenMatchesExact(1, 1e-6);
}

TEST(NewtonBroyden, FindsTheFullSensitivityNewtonsOrbitIn6Dof) {
  ExpectBroydenMatchesExact(6, 1e-6);
}

// Far from the orbit (the sweeps and the optimiser start there too):
// Broyden refreshes its matrix when the convergence slows and finds the
// orbit the full Newton finds; where that one fails, it fails the same way.
TEST(NewtonBroyden, FarFromTheOrbitBehavesAsTheFullSensitivityNewton) {
  NewtonCase one(1, MonodromyMethod::kSensitivity);
  const Solve exact1 = one.Run(NewtonJacobian::kExact, 40.0);  // 4 cm, 40 cm/s off
  const Solve broyden1 = one.Run(NewtonJacobian::kBroyden, 40.0);
  ExpectSameOrbit(one, broyden1, exact1, 1e-6);
  EXPECT_LT(broyden1.counts.with_sensitivities, exact1.counts.with_sensitivities);

  // On this 6-DoF orbit (1 cm / 10 cm/s off the paper one) the monodromy's
  // integration noise is ~4e-6 relative, so the two agree to ten times that.
  NewtonCase six(6, MonodromyMethod::kSensitivity);
  const Solve exact6 = six.Run(NewtonJacobian::kExact, 10.0);
  const Solve broyden6 = six.Run(NewtonJacobian::kBroyden, 10.0);
  ASSERT_TRUE(exact6.orbit.ok()) << exact6.orbit.message;
  const double noise = MonodromyNoise(six.map(), exact6.orbit.fixed_point);
  EXPECT_LT(noise, 1e-4);  // still a monodromy worth comparing
  ExpectSameOrbit(six, broyden6, exact6, std::max(1e-6, 10.0 * noise));
  // The first matrix and the final monodromy, plus one per refresh where a
  // step is slow (one with CVODES at rtol 1e-8, none with ERKStep).
  EXPECT_GE(broyden6.counts.with_sensitivities, 2);
  EXPECT_LT(broyden6.counts.with_sensitivities, exact6.counts.with_sensitivities);

  // 2 cm, 20 cm/s off in 6-DoF neither variant finds the orbit. How each
  // fails follows its trials' path through the lateral dynamics, which the
  // friction sets: with the defaults of docs/model.md 3.3 the full Newton
  // runs out of its 20 iterations (residual 0.11) and Broyden's last
  // iterate returns to the section in floor contact (ball_lost); with the
  // previous, ten times more damped bristles both lost the ball.
  const Solve lost_exact = six.Run(NewtonJacobian::kExact, 20.0);
  const Solve lost_broyden = six.Run(NewtonJacobian::kBroyden, 20.0);
  EXPECT_FALSE(lost_exact.orbit.ok()) << lost_exact.orbit.message;
  EXPECT_FALSE(lost_broyden.orbit.ok()) << lost_broyden.orbit.message;
}

TEST(NewtonBroyden, ChordFindsTheSameOrbit) {
  NewtonCase c(1, MonodromyMethod::kSensitivity);
  const Solve exact = c.Run(NewtonJacobian::kExact);
  const Solve chord = c.Run(NewtonJacobian::kChord);
  ExpectSameOrbit(c, chord, exact, 1e-6);
  // The guess's and the fixed point's maps with sensitivities, and one more
  // for each refresh when the unchanged matrix slows the convergence.
  EXPECT_GE(chord.counts.with_sensitivities, 2);
  EXPECT_EQ(chord.counts.plain, chord.orbit.newton_iterations);
}

// Finite-difference monodromies (2n plain maps each): Broyden computes one
// at the guess and one at the fixed point, the reference one per accepted
// step. The fd monodromy at rtol 1e-10 with h = rtol^(1/3) has an error of
// ~h^2 + rtol / h ~ 2e-7 against the true one, but both solves end at fd
// monodromies of the same plain map with the same step h at points ~1e-8
// apart, whose errors coincide: they agree to 1e-7 (measured 1e-9).
TEST(NewtonBroyden, FiniteDifferenceMonodromyFindsTheSameOrbit) {
  NewtonCase c(1, MonodromyMethod::kFiniteDifference);
  const Solve exact = c.Run(NewtonJacobian::kExact);
  const Solve broyden = c.Run(NewtonJacobian::kBroyden);
  ASSERT_TRUE(broyden.orbit.ok()) << broyden.orbit.message;
  ASSERT_TRUE(exact.orbit.ok()) << exact.orbit.message;
  ExpectSameOrbit(c, broyden, exact, 1e-7);
  const int n = c.map().dimension();
  EXPECT_EQ(broyden.counts.with_sensitivities, 0);
  // The guess's and the fixed point's monodromy (each 1 + 2n, the latter
  // with the metrics), one plain trial per iteration.
  EXPECT_EQ(broyden.counts.plain, 2 * (1 + 2 * n) + broyden.orbit.newton_iterations);
  EXPECT_LT(broyden.counts.plain, exact.counts.plain);
}

// The period's metrics from the map that also carries the sensitivities
// (the final map of a solve) equal those of a map without them. With the
// sensitivities in the error test the two runs take other steps, so they
// agree to the integration accuracy: event times and peaks (refined to a
// step's accuracy, PeriodMetricsRecorder) to ~rtol relative.
TEST(NewtonBroyden, MetricsWithSensitivitiesEqualThoseWithout) {
  for (int dof : {1, 6}) {
    NewtonCase c(dof, MonodromyMethod::kSensitivity);
    const Solve s = c.Run(NewtonJacobian::kBroyden);
    ASSERT_TRUE(s.orbit.ok()) << s.orbit.message;
    const MapEvaluation plain = c.map().Evaluate(s.orbit.fixed_point, MapOutputs::Metrics());
    const MapEvaluation with =
        c.map().Evaluate(s.orbit.fixed_point, MapOutputs::MonodromyAndMetrics());
    ASSERT_TRUE(plain.ok() && with.ok());
    const PeriodMetrics& a = plain.metrics;
    const PeriodMetrics& b = with.metrics;
    const PeriodMetrics& reported = s.orbit.metrics;
    // ~rtol relative each (the comment above): 1e4 rtol, a bound with margin.
    auto near = [&](double x, double y, const char* what) {
      EXPECT_NEAR(x, y, 1e4 * kRtol * std::max(1.0, std::abs(x))) << what << " (" << dof << "-DoF)";
    };
    for (const PeriodMetrics* m : {&b, &reported}) {
      near(a.contact_time_hand, m->contact_time_hand, "contact_time_hand");
      near(a.contact_time_floor, m->contact_time_floor, "contact_time_floor");
      EXPECT_EQ(a.hand_contacts, m->hand_contacts);
      EXPECT_EQ(a.floor_contacts, m->floor_contacts);
      near(a.peak_power, m->peak_power, "peak_power");
      near(a.min_power, m->min_power, "min_power");
      near(a.energy_per_cycle, m->energy_per_cycle, "energy_per_cycle");
      near(a.peak_hand_force, m->peak_hand_force, "peak_hand_force");
      near(a.peak_floor_force, m->peak_floor_force, "peak_floor_force");
      near(a.apex_height, m->apex_height, "apex_height");
      near(a.peak_deflection, m->peak_deflection, "peak_deflection");
      near(a.max_stress / 1e6, m->max_stress / 1e6, "max_stress [MPa]");
      near(a.floor_damping_loss, m->floor_damping_loss, "floor_damping_loss");
      near(a.finger_damping_loss, m->finger_damping_loss, "finger_damping_loss");
    }
    EXPECT_GT(a.contact_time_hand, 0.0);
    EXPECT_GT(a.peak_power, 0.0);
  }
}

}  // namespace
}  // namespace dribble
