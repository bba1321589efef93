#pragma once
/// The integrator back-ends behind the one simulation loop
/// (simulation_run.h): the problem they solve (OdeSystem), the settings they
/// share (IntegratorOptions) and the step-by-step interface the loop drives
/// (Integrator). Guards are not a back-end's business: the loop watches them
/// itself on the back-end's dense output (guard_watch.h), so every back-end
/// sees the same events, located the same way.
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/simulation/integrator_profile.h"

namespace dribble {

/// The problem an integrator solves: dx/dt = f(t, x), its Jacobian, the
/// forward sensitivities s_k' = J s_k (+ df/dp_k) and quadratures q' = h(t, x).
/// Called from SUNDIALS; must not throw.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int StateSize() const = 0;
  virtual int NumQuadratures() const = 0;
  /// Return 0 on success, > 0 for a recoverable failure (the step is cut).
  virtual int Rhs(double t, const double* x, double* xdot) = 0;
  /// Dense Jacobian, column-major n x n.
  virtual int Jacobian(double t, const double* x, double* jacobian) = 0;
  /// f(t, x) and, for the ns sensitivity columns s (n x ns, column-major),
  /// sdot = J s, plus df/dp_k in the last NumParameters() columns. The
  /// default forms J; a system may do better (directional derivatives).
  virtual int RhsWithSensitivities(double t, const double* x, int ns, const double* s, double* xdot,
                                   double* sdot);
  /// The state entries whose sensitivity rows an integrator must carry:
  /// those the right-hand side of some entry depends on, plus the rows the
  /// caller reads. Empty (the default): all of them. A one-step back-end
  /// that integrates sensitivities as augmented state carries only these
  /// rows and calls RhsWithRowSensitivities.
  virtual std::vector<int> SensitivityRows() const { return {}; }
  /// RhsWithSensitivities with s and sdot holding only the SensitivityRows()
  /// (rows x ns, column-major). Called only when that list is not empty.
  virtual int RhsWithRowSensitivities(double /*t*/, const double* /*x*/, int /*ns*/,
                                      const double* /*s*/, double* /*xdot*/, double* /*sdot*/) {
    return -1;
  }
  virtual int Quadratures(double t, const double* x, double* qdot) = 0;
  /// Projects x onto the invariant manifold in place (x + corr); false if none.
  virtual bool HasProjection() const { return false; }
  virtual void Project(double /*t*/, const double* /*x*/, double* /*corr*/) {}
  /// The last NumParameters() sensitivity columns are parameter directions:
  /// their equation is s' = J s + df/dp_k, with df/dp_k from this call.
  virtual int NumParameters() const { return 0; }
  virtual int ParameterDerivative(double /*t*/, const double* /*x*/, int /*k*/, double* /*dfdp*/) {
    return -1;
  }

 private:
  std::vector<double> jacobian_scratch_;  // for the default RhsWithSensitivities
  std::vector<double> dfdp_scratch_;
};

/// A SUNDIALS call failed; the message is the one SUNDIALS reported.
class IntegratorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The back-ends.
enum class IntegratorKind {
  kErk,    ///< ARKODE ERKStep, Verner 8(7) (erk_integrator.h)
  kAdams,  ///< CVODES Adams-Moulton, Newton + dense LU (cvodes_integrator.h)
  kBdf,    ///< CVODES BDF
};

struct IntegratorOptions {
  IntegratorKind kind = IntegratorKind::kErk;
  double rtol = 1e-8;
  std::vector<double> atol;  ///< one per state entry
  /// Sensitivities and quadratures in the error test, and their tolerances.
  bool sensitivity_error_control = true;
  double sensitivity_rtol = 1e-8;
  double sensitivity_atol = 1e-10;
  bool quadrature_error_control = true;
  double quadrature_rtol = 1e-8;
  double quadrature_atol = 1e-10;
  double max_step = 0.0;        ///< 0: unlimited
  long max_num_steps = 100000;  ///< per call to Step
  /// Time every callback (IntegratorProfile); off for production runs
  /// (two clock reads per callback).
  bool profile = false;
};

struct IntegratorStats {
  long steps = 0, rhs_evals = 0, jac_evals = 0, lin_setups = 0, error_test_fails = 0,
       nonlin_conv_fails = 0, reinits = 0;
  long guard_evals = 0;  ///< the loop's guard-table evaluations (guard_watch.h), not the back-end's
  IntegratorStats& operator+=(const IntegratorStats& o);
};

/// One back-end instance: owns its SUNDIALS memory (one per simulation, not
/// shareable between threads). It integrates one smooth piece of the hybrid
/// trajectory at a time; the loop restarts it with Reset at every event.
class Integrator {
 public:
  virtual ~Integrator() = default;

  /// Forward sensitivities along `ns` directions with initial values `s0`
  /// (n x ns, column-major). Call once, before the first Step.
  virtual void EnableSensitivities(int ns, const double* s0) = 0;
  /// Restarts from (t, x), quadratures at zero; with sensitivities, `s` (n x
  /// ns) gives theirs. `same_rhs`: the right-hand side is the same function
  /// as before (a controller sample changed held inputs only), so a back-end
  /// may keep what it knows of it (CVODES: the last Jacobian; ERKStep: the
  /// step size). Otherwise `step_hint` > 0 is a first step to try (the last
  /// one taken in the new contact mode), 0 lets the back-end choose.
  virtual void Reset(double t, const double* x, const double* s, bool same_rhs,
                     double step_hint = 0.0) = 0;
  /// One internal step toward t_stop, never past it; true when it reached
  /// t_stop. Throws IntegratorError.
  virtual bool Step(double t_stop) = 0;

  virtual double time() const = 0;
  /// Where the last step began (time() right after Reset).
  virtual double step_start() const = 0;
  /// The state at time().
  virtual const double* state() const = 0;
  /// Dense output inside the last step [step_start(), time()].
  virtual void StateAt(double t, double* x) const = 0;
  virtual void SensitivitiesAt(double t, double* s) const = 0;
  virtual void QuadraturesAt(double t, double* q) const = 0;
  /// State, sensitivities (nullable) and quadratures (nullable) at t in
  /// [refine_from(), time()], as accurately as the back-end can give them:
  /// ERKStep re-steps from the start of the step that passed t, which is as
  /// accurate as a step; CVODES interpolates (its interpolant has the
  /// step's order).
  virtual void Refine(double t, double* x, double* s, double* q) = 0;
  /// The earliest t Refine takes: the last step's start, or (ERKStep) the
  /// one before it if no restart came between.
  virtual double refine_from() const { return step_start(); }
  /// Whether Refine is more accurate than the dense output, so that a root
  /// located on the dense output is worth a Newton correction after it.
  virtual bool refines() const = 0;

  virtual int num_sensitivities() const = 0;
  virtual IntegratorStats stats() const = 0;
  /// The callbacks' times, or nullptr unless IntegratorOptions::profile.
  virtual const IntegratorProfile* profile() const = 0;
};

/// The back-end `options.kind` for `system` (which must outlive it), at (t0, x0).
std::unique_ptr<Integrator> MakeIntegrator(OdeSystem& system, const IntegratorOptions& options,
                                           double t0, const double* x0);

}  // namespace dribble
