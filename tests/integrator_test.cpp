// The CVODES wrapper's own parts: the Eigen LU linear solver behind the
// SUNDIALS interface, and the callback profile's bookkeeping.
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>

#include "model/analysis/periodic_orbit.h"
#include "model/simulation/cvodes_integrator.h"
#include "model/simulation/dense_lu_solver.h"
#include "test_support.h"

namespace dribble {
namespace {

// Owns the SUNDIALS objects of one linear-solver check.
struct LinearSystem {
  explicit LinearSystem(int n) {
    EXPECT_EQ(SUNContext_Create(nullptr, &context), 0);
    a = SUNDenseMatrix(n, n, context);
    x = N_VNew_Serial(n, context);
    b = N_VNew_Serial(n, context);
    solver = MakeDenseLuSolver(n, context, nullptr, 0.0);
  }
  ~LinearSystem() {
    SUNLinSolFree(solver);
    N_VDestroy(b);
    N_VDestroy(x);
    SUNMatDestroy(a);
    SUNContext_Free(&context);
  }
  Eigen::Map<Eigen::MatrixXd> A(int n) { return {SUNDenseMatrix_Data(a), n, n}; }
  Eigen::Map<Eigen::VectorXd> X(int n) { return {N_VGetArrayPointer(x), n}; }
  Eigen::Map<Eigen::VectorXd> B(int n) { return {N_VGetArrayPointer(b), n}; }
  SUNContext context = nullptr;
  SUNMatrix a = nullptr;
  N_Vector x = nullptr, b = nullptr;
  SUNLinearSolver solver = nullptr;
};

TEST(DenseLuSolver, SolvesANewtonMatrixToRoundOff) {
  // I - gamma J with a random J of the 6-DoF ball's size: partial pivoting
  // is backward stable, so the residual is a few n eps |A| |x|.
  const int n = 17;
  LinearSystem s(n);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) a(i, j) = (i == j ? 1.0 : 0.0) - 0.3 * u(rng);
  }
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) b[i] = u(rng);
  s.A(n) = a;
  s.B(n) = b;
  ASSERT_EQ(SUNLinSolGetType(s.solver), SUNLINEARSOLVER_DIRECT);
  ASSERT_EQ(SUNLinSolInitialize(s.solver), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSetup(s.solver, s.a), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSolve(s.solver, s.a, s.x, s.b, 0.0), SUNLS_SUCCESS);
  const Eigen::VectorXd x = s.X(n);
  const double bound = 10.0 * n * std::numeric_limits<double>::epsilon() * a.norm() * x.norm();
  EXPECT_LT((a * x - b).norm(), bound);
  // CVODES may pass the same vector as x and b.
  ASSERT_EQ(SUNLinSolSolve(s.solver, s.a, s.b, s.b, 0.0), SUNLS_SUCCESS);
  EXPECT_LT((s.B(n) - x).norm(), bound);
}

TEST(DenseLuSolver, ReportsASingularMatrixAsRecoverable) {
  // A zero column: CVODES must see a positive (recoverable) failure, as from
  // SUNLinSol_Dense, so that it retries with a smaller step.
  const int n = 3;
  LinearSystem s(n);
  s.A(n) << 1, 0, 2, 0, 0, 1, 3, 0, 1;
  const int flag = SUNLinSolSetup(s.solver, s.a);
  EXPECT_EQ(flag, SUNLS_LUFACT_FAIL);
  EXPECT_GT(flag, 0);
  EXPECT_EQ(SUNLinSolLastFlag(s.solver), 2);  // the 1-based column of the zero pivot
}

// x'' = -w^2 x: after one period the state returns to its start; with BDF
// every Newton iteration goes through the LU solver.
class Oscillator final : public OdeSystem {
 public:
  int StateSize() const override { return 2; }
  int NumQuadratures() const override { return 0; }
  int Rhs(double, const double* x, double* xdot) override {
    xdot[0] = x[1];
    xdot[1] = -kOmega * kOmega * x[0];
    return 0;
  }
  int Jacobian(double, const double*, double* j) override {
    j[0] = 0.0, j[1] = -kOmega * kOmega, j[2] = 1.0, j[3] = 0.0;  // column-major
    ++jacobian_evaluations;
    return 0;
  }
  long jacobian_evaluations = 0;
  int Quadratures(double, const double*, double*) override { return 0; }
  static constexpr double kOmega = 2.0 * M_PI;
};

constexpr double kRtol = 1e-10;

TEST(CvodesIntegrator, BdfAndAdamsReturnAnOscillatorToItsStartAfterOnePeriod) {
  for (const bool bdf : {true, false}) {
    Oscillator ode;
    IntegratorOptions o;
    o.kind = bdf ? IntegratorKind::kBdf : IntegratorKind::kAdams;
    o.rtol = kRtol;
    o.atol = {1e-12, 1e-12};
    o.profile = true;
    const double x0[2] = {1.0, 0.0};
    CvodesIntegrator integrator(ode, o, 0.0, x0);
    while (!integrator.Step(1.0)) {
    }
    // (100 steps of local error kRtol, with margin: 10x in the position,
    // 100x in the rate, which carries omega = 2 pi.)
    // The global error of a 1e-10 local tolerance over ~100 steps.
    EXPECT_NEAR(integrator.state()[0], 1.0, 1e3 * kRtol) << (bdf ? "bdf" : "adams");
    EXPECT_NEAR(integrator.state()[1], 0.0, 1e4 * kRtol) << (bdf ? "bdf" : "adams");
    const IntegratorStats stats = integrator.stats();
    const IntegratorProfile& p = *integrator.profile();
    EXPECT_EQ(p.linear_setup.calls, stats.lin_setups);
    EXPECT_GT(p.linear_solve.calls, 0);
  }
}

TEST(CvodesIntegrator, ASampleRestartReusesTheLastJacobianAndAnEventRestartDoesNot) {
  // Restarts every 0.01 s as a 100 Hz controller's samples would make them:
  // with reuse, the first Newton matrix after each takes the stored
  // Jacobian, so the system evaluates fewer than CVODES asks for; the
  // accuracy is that of the plain run (Newton converges either way).
  auto run = [](bool reuse, long* evaluations, long* requested) {
    Oscillator ode;
    IntegratorOptions o;
    o.kind = IntegratorKind::kAdams;
    o.rtol = 1e-10;
    o.atol = {1e-12, 1e-12};
    const double x0[2] = {1.0, 0.0};
    CvodesIntegrator integrator(ode, o, 0.0, x0);
    for (int sample = 1; sample <= 100; ++sample) {
      const double t_stop = 0.01 * sample;
      while (!integrator.Step(t_stop)) {
      }
      const double x[2] = {integrator.state()[0], integrator.state()[1]};
      integrator.Reset(t_stop, x, nullptr, reuse);
    }
    *evaluations = ode.jacobian_evaluations;
    *requested = integrator.stats().jac_evals;
    return std::hypot(integrator.state()[0] - 1.0, integrator.state()[1]);
  };
  long fresh_evaluations = 0, fresh_requested = 0, reused_evaluations = 0, reused_requested = 0;
  const double error_fresh = run(false, &fresh_evaluations, &fresh_requested);
  const double error_reused = run(true, &reused_evaluations, &reused_requested);
  EXPECT_EQ(fresh_evaluations, fresh_requested);         // every request evaluated
  EXPECT_GE(fresh_requested, 100);                       // at least one per restart
  EXPECT_LE(reused_evaluations, reused_requested - 99);  // 99 restarts reused one
  EXPECT_LT(error_fresh, 1e-6);
  EXPECT_LT(error_reused, 1e-6);
}

TEST(IntegratorProfile, CountsEveryCallbackCvodesReportsOnThePaperOrbit) {
  // The profiled 1-DoF map with sensitivities: each timed category must have
  // exactly the calls CVODES counts, and the parts must fit in the whole.
  const ModelParams params = testing::PaperModel(1);
  const InitialState init = testing::PaperInitialState();
  const DribbleModel model(params, init.position);
  SolverParams solver;
  solver.method = IntegrationMethod::kAdams;
  HybridSimulator simulator(model, solver);
  const HybridState start = MakeHybridState(model, init);
  SimulationOptions options;
  options.periods = 2;
  options.profile = true;
  RunWiring wiring;
  wiring.initial_sensitivities = Eigen::MatrixXd::Identity(model.layout().size, 2);
  const SimulationResult r = simulator.Run(start, options, wiring);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const IntegratorProfile& p = r.profile.integrator;
  EXPECT_EQ(p.rhs.calls, r.stats.rhs_evals);
  EXPECT_EQ(p.jacobian.calls, r.stats.jac_evals);
  EXPECT_EQ(p.linear_setup.calls, r.stats.lin_setups);
  EXPECT_GT(r.stats.guard_evals, r.stats.steps);  // the loop's watch, at least once a step
  // One CVode call per step: the guards are the loop's, not CVODES's.
  EXPECT_EQ(p.cvode.calls, r.stats.steps);
  EXPECT_GT(p.sensitivity_rhs.calls, 0);
  EXPECT_EQ(r.profile.steps, r.stats.steps);
  EXPECT_GE(r.profile.events.calls, 4 * options.periods);  // two touch-downs, two lift-offs
  EXPECT_GT(p.cvodes_internal_seconds(), 0.0);
  EXPECT_GT(r.profile.loop_seconds(), 0.0);
  EXPECT_LE(p.cvode.seconds + r.profile.events.seconds, r.profile.run.seconds);
}

}  // namespace
}  // namespace dribble
