#include "model/simulation/cvodes_integrator.h"

#include <cvodes/cvodes.h>
#include <cvodes/cvodes_proj.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "model/simulation/dense_lu_solver.h"

namespace dribble {

struct CvodesIntegrator::Impl {
  OdeSystem* system = nullptr;
  SUNContext context = nullptr;
  N_Vector y = nullptr, atol = nullptr, q = nullptr, scratch = nullptr;
  N_Vector* sens = nullptr;
  int ns = 0;
  std::vector<double> jacobian;               // cached for the sensitivity right-hand side
  std::vector<double> parameter_derivatives;  // df/dp, n x NumParameters(), cached with it
  std::vector<double> newton_jacobian;        // the last one given to the Newton matrix
  bool newton_jacobian_valid = false;  // evaluated since the last Reinit that changed the RHS
  bool reuse_newton_jacobian = false;  // once, after a Reinit that allows it
  std::vector<double> jacobian_state;
  double jacobian_time = 0.0;
  bool jacobian_valid = false;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver solver = nullptr;
  void* memory = nullptr;
  std::string last_error;
  double stop_time = 0.0;
  bool stop_time_set = false;
  // What Reset was given, for queries before the first step after it
  // (CVODES has no interpolant then).
  std::vector<double> reset_state, reset_sensitivities;
  bool sensitivity_error_control = true;
  double sensitivity_rtol = 1e-8, sensitivity_atol = 1e-10;
  bool profiling = false;
  IntegratorProfile profile;
  double clock_overhead_s = 0.0;
  // The category to time a callback into, or nullptr when not profiling.
  TimedCategory* Timed(TimedCategory* category) { return profiling ? category : nullptr; }
  IntegratorStats before_reinit;  // CVodeReInit zeroes the counters; keep the totals
  bool stepped_since_reinit = false;

  // The counters of the segment since the last Reinit. Before its first
  // step the linear solver still reports the previous segment's Jacobian
  // count (CVODES resets it at the first step), already in before_reinit.
  IntegratorStats Current() const {
    IntegratorStats s;
    if (!stepped_since_reinit) return s;
    CVodeGetNumSteps(memory, &s.steps);
    CVodeGetNumRhsEvals(memory, &s.rhs_evals);
    CVodeGetNumJacEvals(memory, &s.jac_evals);
    CVodeGetNumLinSolvSetups(memory, &s.lin_setups);
    CVodeGetNumErrTestFails(memory, &s.error_test_fails);
    CVodeGetNumNonlinSolvConvFails(memory, &s.nonlin_conv_fails);
    return s;
  }

  ~Impl() {
    if (memory) CVodeFree(&memory);
    if (sens) N_VDestroyVectorArray(sens, ns);
    if (solver) SUNLinSolFree(solver);
    if (matrix) SUNMatDestroy(matrix);
    for (N_Vector v : {y, atol, q, scratch}) {
      if (v) N_VDestroy(v);
    }
    if (context) SUNContext_Free(&context);
  }

  void Check(int flag, const char* call) const {
    if (flag >= 0) return;
    std::string message = std::string(call) + " failed: " + CVodeGetReturnFlagName(flag);
    if (!last_error.empty()) message += " (" + last_error + ")";
    throw IntegratorError(message);
  }

  static int RhsCallback(realtype t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<Impl*>(data);
    ScopedTimer timer(self->Timed(&self->profile.rhs), self->clock_overhead_s);
    return self->system->Rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  }
  static int JacobianCallback(realtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix jac, void* data,
                              N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(data);
    ScopedTimer timer(self->Timed(&self->profile.jacobian), self->clock_overhead_s);
    // The dense matrix is column-major with leading dimension n.
    double* out = SUNDenseMatrix_Data(jac);
    const std::size_t entries = self->newton_jacobian.size();
    if (self->reuse_newton_jacobian) {
      self->reuse_newton_jacobian = false;
      std::copy(self->newton_jacobian.begin(), self->newton_jacobian.end(), out);
      return 0;
    }
    const int flag = self->system->Jacobian(t, N_VGetArrayPointer(y), out);
    if (flag == 0) std::copy(out, out + entries, self->newton_jacobian.begin());
    self->newton_jacobian_valid = flag == 0;
    return flag;
  }
  static int SensitivityCallback(int ns, realtype t, N_Vector y, N_Vector /*ydot*/, N_Vector* yS,
                                 N_Vector* ySdot, void* data, N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(data);
    ScopedTimer timer(self->Timed(&self->profile.sensitivity_rhs), self->clock_overhead_s);
    const int n = self->system->StateSize();
    double* jac = self->jacobian.data();
    const double* x = N_VGetArrayPointer(y);
    // The staggered corrector calls this repeatedly at the same (t, y).
    if (!self->jacobian_valid || t != self->jacobian_time ||
        !std::equal(x, x + n, self->jacobian_state.begin())) {
      const int flag = self->system->Jacobian(t, x, jac);
      if (flag != 0) return flag;
      const int np = self->system->NumParameters();
      self->parameter_derivatives.resize(static_cast<std::size_t>(n) * np);
      for (int k = 0; k < np; ++k) {
        const int pflag =
            self->system->ParameterDerivative(t, x, k, self->parameter_derivatives.data() + k * n);
        if (pflag != 0) return pflag;
      }
      self->jacobian_time = t;
      self->jacobian_state.assign(x, x + n);
      self->jacobian_valid = true;
    }
    const int first_parameter = ns - self->system->NumParameters();
    for (int k = 0; k < ns; ++k) {
      const double* s = N_VGetArrayPointer(yS[k]);
      double* out = N_VGetArrayPointer(ySdot[k]);
      if (k >= first_parameter) {
        const double* dfdp = self->parameter_derivatives.data() + (k - first_parameter) * n;
        for (int i = 0; i < n; ++i) out[i] = dfdp[i];
      } else {
        for (int i = 0; i < n; ++i) out[i] = 0.0;
      }
      for (int j = 0; j < n; ++j) {
        const double sj = s[j];
        if (sj == 0.0) continue;
        const double* column = jac + j * n;
        for (int i = 0; i < n; ++i) out[i] += column[i] * sj;
      }
    }
    return 0;
  }
  static int QuadratureCallback(realtype t, N_Vector y, N_Vector qdot, void* data) {
    auto* self = static_cast<Impl*>(data);
    ScopedTimer timer(self->Timed(&self->profile.quadratures), self->clock_overhead_s);
    return self->system->Quadratures(t, N_VGetArrayPointer(y), N_VGetArrayPointer(qdot));
  }
  static int ProjectionCallback(realtype t, N_Vector y, N_Vector corr, realtype /*eps*/,
                                N_Vector /*err*/, void* data) {
    auto* self = static_cast<Impl*>(data);
    self->system->Project(t, N_VGetArrayPointer(y), N_VGetArrayPointer(corr));
    return 0;
  }
  static void ErrorHandler(int /*code*/, const char* module, const char* function, char* msg,
                           void* data) {
    auto* self = static_cast<Impl*>(data);
    self->last_error = std::string(module) + "::" + function + ": " + msg;
  }
};

CvodesIntegrator::CvodesIntegrator(OdeSystem& system, const IntegratorOptions& options, double t0,
                                   const double* x0)
    : impl_(std::make_unique<Impl>()), t_(t0), t_start_(t0) {
  Impl& m = *impl_;
  m.system = &system;
  const sunindextype n = system.StateSize();
  if (static_cast<sunindextype>(options.atol.size()) != n) {
    throw std::invalid_argument("atol needs one entry per state");
  }
  if (SUNContext_Create(nullptr, &m.context) != 0)
    throw IntegratorError("SUNContext_Create failed");
  m.y = N_VNew_Serial(n, m.context);
  m.atol = N_VNew_Serial(n, m.context);
  std::memcpy(N_VGetArrayPointer(m.y), x0, sizeof(double) * n);
  std::memcpy(N_VGetArrayPointer(m.atol), options.atol.data(), sizeof(double) * n);
  if (options.kind == IntegratorKind::kErk) {
    throw std::invalid_argument("CvodesIntegrator: kind must be Adams or BDF");
  }
  m.memory = CVodeCreate(options.kind == IntegratorKind::kBdf ? CV_BDF : CV_ADAMS, m.context);
  if (!m.memory) throw IntegratorError("CVodeCreate failed");
  m.Check(CVodeSetErrHandlerFn(m.memory, &Impl::ErrorHandler, &m), "CVodeSetErrHandlerFn");
  m.Check(CVodeInit(m.memory, &Impl::RhsCallback, t0, m.y), "CVodeInit");
  m.Check(CVodeSetUserData(m.memory, &m), "CVodeSetUserData");
  m.Check(CVodeSVtolerances(m.memory, options.rtol, m.atol), "CVodeSVtolerances");
  m.profiling = options.profile;
  if (m.profiling) {
    m.clock_overhead_s = CalibrateClockOverhead();
    m.profile.clock_overhead_s = m.clock_overhead_s;
  }
  m.matrix = SUNDenseMatrix(n, n, m.context);
  m.newton_jacobian.assign(static_cast<std::size_t>(n) * n, 0.0);
  m.solver = MakeDenseLuSolver(static_cast<int>(n), m.context, m.profiling ? &m.profile : nullptr,
                               m.clock_overhead_s);
  if (!m.matrix || !m.solver) throw IntegratorError("dense linear solver: out of memory");
  m.Check(CVodeSetLinearSolver(m.memory, m.solver, m.matrix), "CVodeSetLinearSolver");
  m.Check(CVodeSetJacFn(m.memory, &Impl::JacobianCallback), "CVodeSetJacFn");
  m.Check(CVodeSetMaxNumSteps(m.memory, options.max_num_steps), "CVodeSetMaxNumSteps");
  if (options.max_step > 0.0)
    m.Check(CVodeSetMaxStep(m.memory, options.max_step), "CVodeSetMaxStep");
  if (system.NumQuadratures() > 0) {
    m.q = N_VNew_Serial(system.NumQuadratures(), m.context);
    N_VConst(0.0, m.q);
    m.Check(CVodeQuadInit(m.memory, &Impl::QuadratureCallback, m.q), "CVodeQuadInit");
    m.Check(CVodeQuadSStolerances(m.memory, options.quadrature_rtol, options.quadrature_atol),
            "CVodeQuadSStolerances");
    m.Check(CVodeSetQuadErrCon(m.memory, options.quadrature_error_control ? SUNTRUE : SUNFALSE),
            "CVodeSetQuadErrCon");
  }
  if (system.HasProjection()) {
    m.Check(CVodeSetProjFn(m.memory, &Impl::ProjectionCallback), "CVodeSetProjFn");
    m.Check(CVodeSetProjErrEst(m.memory, SUNFALSE), "CVodeSetProjErrEst");
  }
  m.scratch = N_VNew_Serial(n, m.context);
  m.reset_state.assign(x0, x0 + n);
  m.sensitivity_error_control = options.sensitivity_error_control;
  m.sensitivity_rtol = options.sensitivity_rtol;
  m.sensitivity_atol = options.sensitivity_atol;
}

CvodesIntegrator::~CvodesIntegrator() = default;

void CvodesIntegrator::EnableSensitivities(int ns, const double* s0) {
  Impl& m = *impl_;
  const int n = m.system->StateSize();
  m.ns = ns;
  m.sens = N_VCloneVectorArray(ns, m.y);
  for (int k = 0; k < ns; ++k) {
    std::memcpy(N_VGetArrayPointer(m.sens[k]), s0 + k * n, sizeof(double) * n);
  }
  m.jacobian.assign(static_cast<std::size_t>(n) * n, 0.0);
  m.jacobian_state.assign(n, 0.0);
  m.Check(CVodeSensInit(m.memory, ns, CV_STAGGERED, &Impl::SensitivityCallback, m.sens),
          "CVodeSensInit");
  // The sensitivities are dx/dy: their scale is that of x over that of y,
  // O(1) for the return map's columns (solver.sensitivity_rtol / _atol).
  std::vector<double> atol_s(ns, m.sensitivity_atol);
  m.Check(CVodeSensSStolerances(m.memory, m.sensitivity_rtol, atol_s.data()),
          "CVodeSensSStolerances");
  m.Check(CVodeSetSensErrCon(m.memory, m.sensitivity_error_control ? SUNTRUE : SUNFALSE),
          "CVodeSetSensErrCon");
  m.reset_sensitivities.assign(s0, s0 + static_cast<std::size_t>(ns) * n);
}

int CvodesIntegrator::num_sensitivities() const { return impl_->ns; }

void CvodesIntegrator::SensitivitiesAt(double t, double* s) const {
  Impl& m = *impl_;
  if (!m.stepped_since_reinit) {
    std::copy(m.reset_sensitivities.begin(), m.reset_sensitivities.end(), s);
    return;
  }
  m.Check(CVodeGetSensDky(m.memory, t, 0, m.sens), "CVodeGetSensDky");
  const int n = m.system->StateSize();
  for (int k = 0; k < m.ns; ++k) {
    std::memcpy(s + k * n, N_VGetArrayPointer(m.sens[k]), sizeof(double) * n);
  }
}

void CvodesIntegrator::Reset(double t, const double* x, const double* sensitivities,
                             bool reuse_jacobian, double /*step_hint*/) {
  // CVODES restarts at order 1 and estimates its own first step.
  Impl& m = *impl_;
  // Only a Jacobian of the same right-hand side can be reused (an event
  // restart in between, even with no step after it, invalidates it).
  if (!reuse_jacobian) m.newton_jacobian_valid = false;
  m.reuse_newton_jacobian = reuse_jacobian && m.newton_jacobian_valid;
  m.before_reinit += m.Current();
  ++m.before_reinit.reinits;
  m.stepped_since_reinit = false;
  std::memcpy(N_VGetArrayPointer(m.y), x, sizeof(double) * m.system->StateSize());
  m.Check(CVodeReInit(m.memory, t, m.y), "CVodeReInit");
  m.stop_time_set = false;  // CVodeReInit clears the stop time
  m.reset_state.assign(x, x + m.system->StateSize());
  if (m.q) {
    N_VConst(0.0, m.q);
    m.Check(CVodeQuadReInit(m.memory, m.q), "CVodeQuadReInit");
  }
  if (m.ns > 0) {
    if (sensitivities == nullptr) throw std::invalid_argument("Reinit needs the sensitivities");
    const int n = m.system->StateSize();
    for (int k = 0; k < m.ns; ++k) {
      std::memcpy(N_VGetArrayPointer(m.sens[k]), sensitivities + k * n, sizeof(double) * n);
    }
    m.Check(CVodeSensReInit(m.memory, CV_STAGGERED, m.sens), "CVodeSensReInit");
    m.reset_sensitivities.assign(sensitivities, sensitivities + static_cast<std::size_t>(m.ns) * n);
    m.jacobian_valid = false;  // the mode (and so the Jacobian) may have changed
  }
  t_ = t;
  t_start_ = t;
}

bool CvodesIntegrator::Step(double t_stop) {
  Impl& m = *impl_;
  m.last_error.clear();
  if (!m.stop_time_set || m.stop_time != t_stop) {
    m.Check(CVodeSetStopTime(m.memory, t_stop), "CVodeSetStopTime");
    m.stop_time = t_stop;
    m.stop_time_set = true;
  }
  realtype t_reached = t_;
  int flag = 0;
  {
    ScopedTimer timer(m.Timed(&m.profile.cvode), m.clock_overhead_s);
    flag = CVode(m.memory, t_stop, m.y, &t_reached, CV_ONE_STEP);
  }
  m.stepped_since_reinit = true;
  m.Check(flag, "CVode");
  t_start_ = t_;
  t_ = t_reached;
  if (flag == CV_TSTOP_RETURN) {
    m.stop_time_set = false;  // CVODES clears a stop time it has reached
    return true;
  }
  return false;
}

const double* CvodesIntegrator::state() const { return N_VGetArrayPointer(impl_->y); }

void CvodesIntegrator::StateAt(double t, double* x) const {
  Impl& m = *impl_;
  if (!m.stepped_since_reinit) {
    std::copy(m.reset_state.begin(), m.reset_state.end(), x);
    return;
  }
  m.Check(CVodeGetDky(m.memory, t, 0, m.scratch), "CVodeGetDky");
  std::memcpy(x, N_VGetArrayPointer(m.scratch), sizeof(double) * m.system->StateSize());
}

void CvodesIntegrator::QuadraturesAt(double t, double* q) const {
  Impl& m = *impl_;
  if (!m.q) return;
  const int nq = m.system->NumQuadratures();
  if (!m.stepped_since_reinit) {
    std::fill(q, q + nq, 0.0);
    return;
  }
  m.Check(CVodeGetQuadDky(m.memory, t, 0, m.q), "CVodeGetQuadDky");
  std::memcpy(q, N_VGetArrayPointer(m.q), sizeof(double) * nq);
}

void CvodesIntegrator::Refine(double t, double* x, double* s, double* q) {
  StateAt(t, x);
  if (s != nullptr && impl_->ns > 0) SensitivitiesAt(t, s);
  if (q != nullptr) QuadraturesAt(t, q);
}

const IntegratorProfile* CvodesIntegrator::profile() const {
  return impl_->profiling ? &impl_->profile : nullptr;
}

IntegratorStats CvodesIntegrator::stats() const {
  const Impl& m = *impl_;
  IntegratorStats s = m.Current();
  s += m.before_reinit;
  return s;
}

}  // namespace dribble
