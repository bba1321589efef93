#include "model/simulation/erk_integrator.h"

#include <arkode/arkode_butcher.h>
#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>

#include <algorithm>
#include <cmath>
#include <cstdio>  // arkode_butcher.h uses FILE without including it
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "model/simulation/small_vector_ops.h"
#include "model/simulation/verner_table.h"

namespace dribble {

namespace {

// The augmented state's blocks, in order: state, sensitivities (the m
// rows OdeSystem::SensitivityRows of each of the ns columns), quadratures.
struct AugmentedLayout {
  int n = 0, m = 0, ns = 0, nq = 0;
  int sensitivity_offset() const { return n; }
  int quadrature_offset() const { return n + m * ns; }
  int size() const { return n + m * ns + nq; }
};

}  // namespace

struct ErkIntegrator::Impl {
  OdeSystem* system = nullptr;
  IntegratorOptions options;
  AugmentedLayout layout;
  // The sensitivity rows carried (all n unless the system says fewer).
  std::vector<int> rows;
  bool all_rows = true;
  SUNContext context = nullptr;
  ARKodeButcherTable table = nullptr;
  void* memory = nullptr;  // the adaptive integrator
  void* restep = nullptr;  // a fixed-step twin for Refine
  N_Vector z = nullptr, z_start = nullptr, z_previous_start = nullptr, dense = nullptr;
  double t_previous_start = 0.0;
  bool previous_valid = false;  // z_previous_start holds the step before the last
  std::vector<double> initial;  // z at construction, until the memory exists
  std::vector<double> atol;     // one per augmented entry
  bool stepped_since_reset = false;
  long reinits = 0;
  IntegratorStats before_restart;  // ERKStepReInit zeroes the counters; the totals
  std::string last_error;
  bool profiling = false;
  IntegratorProfile profile;
  double clock_overhead_s = 0.0;

  ~Impl() {
    if (memory) ERKStepFree(&memory);
    if (restep) ERKStepFree(&restep);
    for (N_Vector v : {z, z_start, z_previous_start, dense}) {
      if (v) N_VDestroy(v);
    }
    if (table) ARKodeButcherTable_Free(table);
    if (context) SUNContext_Free(&context);
  }

  void Check(int flag, const char* call) const {
    if (flag >= 0) return;
    std::string message = std::string(call) + " failed: " + ERKStepGetReturnFlagName(flag);
    if (!last_error.empty()) message += " (" + last_error + ")";
    throw IntegratorError(message);
  }

  double* Data(N_Vector v) const { return N_VGetArrayPointer(v); }

  static int RhsCallback(realtype t, N_Vector z, N_Vector zdot, void* data) {
    auto* self = static_cast<Impl*>(data);
    ScopedTimer timer(self->profiling ? &self->profile.rhs : nullptr, self->clock_overhead_s);
    const AugmentedLayout& L = self->layout;
    const double* x = N_VGetArrayPointer(z);
    double* out = N_VGetArrayPointer(zdot);
    const double* s = x + L.sensitivity_offset();
    double* sdot = out + L.sensitivity_offset();
    const int flag = L.ns == 0 ? self->system->Rhs(t, x, out)
                     : self->all_rows
                         ? self->system->RhsWithSensitivities(t, x, L.ns, s, out, sdot)
                         : self->system->RhsWithRowSensitivities(t, x, L.ns, s, out, sdot);
    if (flag != 0) return flag;
    if (L.nq > 0) return self->system->Quadratures(t, x, out + L.quadrature_offset());
    return 0;
  }

  // Error weights w_i = scale_b / (rtol_b |z_i| + atol_i) per block b, with
  // scale_b = sqrt(N / N_b) (0 for a block outside the error test): the
  // weighted RMS norm over all N entries is then sqrt(sum_b rms_b^2), each
  // block judged on its own tolerances whatever its size.
  static int WeightCallback(N_Vector z, N_Vector weights, void* data) {
    const auto* self = static_cast<const Impl*>(data);
    const AugmentedLayout& L = self->layout;
    const IntegratorOptions& o = self->options;
    const double* y = N_VGetArrayPointer(z);
    double* w = N_VGetArrayPointer(weights);
    const double total = L.size();
    auto block = [&](int begin, int size, double rtol, bool controlled) {
      const double scale = controlled && size > 0 ? std::sqrt(total / size) : 0.0;
      for (int i = begin; i < begin + size; ++i) {
        w[i] = scale / (rtol * std::abs(y[i]) + self->atol[i]);
      }
    };
    block(0, L.n, o.rtol, true);
    block(L.sensitivity_offset(), L.m * L.ns, o.sensitivity_rtol, o.sensitivity_error_control);
    block(L.quadrature_offset(), L.nq, o.quadrature_rtol, o.quadrature_error_control);
    return 0;
  }

  static void ErrorHandler(int /*code*/, const char* module, const char* function, char* msg,
                           void* data) {
    static_cast<Impl*>(data)->last_error = std::string(module) + "::" + function + ": " + msg;
  }

  // A fresh start at (t, z) with first step h (0: ARKODE's estimate). The
  // counters restart with it, so they are kept first.
  void Restart(double t, double h) {
    AddCounters();
    Check(ERKStepReInit(memory, &Impl::RhsCallback, t, z), "ERKStepReInit");
    Check(ERKStepSetInitStep(memory, h), "ERKStepSetInitStep");
  }

  // Full sensitivities s (n x ns) into the carried rows at z, and back
  // (the rows not carried are zero: nothing depends on them).
  void CompactSensitivities(const double* s, double* carried) const {
    for (int k = 0; k < layout.ns; ++k) {
      for (int r = 0; r < layout.m; ++r) carried[k * layout.m + r] = s[k * layout.n + rows[r]];
    }
  }
  void ExpandSensitivities(const double* carried, double* s) const {
    std::fill(s, s + static_cast<std::size_t>(layout.n) * layout.ns, 0.0);
    for (int k = 0; k < layout.ns; ++k) {
      for (int r = 0; r < layout.m; ++r) s[k * layout.n + rows[r]] = carried[k * layout.m + r];
    }
  }

  void AddCounters() {
    long steps = 0, evals = 0, fails = 0;
    ERKStepGetNumSteps(memory, &steps);
    ERKStepGetNumRhsEvals(memory, &evals);
    ERKStepGetNumErrTestFails(memory, &fails);
    before_restart.steps += steps;
    before_restart.rhs_evals += evals;
    before_restart.error_test_fails += fails;
  }

  void* CreateStepper(double t0, N_Vector z0) {
    void* mem = ERKStepCreate(&Impl::RhsCallback, t0, z0, context);
    if (!mem) throw IntegratorError("ERKStepCreate failed");
    Check(ERKStepSetUserData(mem, this), "ERKStepSetUserData");
    Check(ERKStepSetErrHandlerFn(mem, &Impl::ErrorHandler, this), "ERKStepSetErrHandlerFn");
    Check(ERKStepSetTable(mem, table), "ERKStepSetTable");
    Check(ERKStepWFtolerances(mem, &Impl::WeightCallback), "ERKStepWFtolerances");
    // The cubic Hermite interpolant needs only the step's end values and
    // slopes; degrees 4 and 5 cost extra f evaluations per query.
    Check(ERKStepSetInterpolantDegree(mem, 3), "ERKStepSetInterpolantDegree");
    Check(ERKStepSetMaxNumSteps(mem, options.max_num_steps), "ERKStepSetMaxNumSteps");
    // A restart's first step is a guess (SimulationRun::StepHint); from a
    // guess three orders too long, 0.3-fold cuts need more than the
    // default 7 tries to reach a step the error test accepts.
    Check(ERKStepSetMaxErrTestFails(mem, 20), "ERKStepSetMaxErrTestFails");
    if (options.max_step > 0.0)
      Check(ERKStepSetMaxStep(mem, options.max_step), "ERKStepSetMaxStep");
    return mem;
  }

  // The SUNDIALS objects, once the sensitivities (and so the augmented
  // size) are known.
  void Create(double t0) {
    const int size = layout.size();
    atol = options.atol;
    atol.resize(layout.quadrature_offset(), options.sensitivity_atol);
    atol.resize(size, options.quadrature_atol);
    z = N_VNew_Serial(size, context);
    if (!z) throw IntegratorError("N_VNew_Serial failed");
    // Fused vector operations: one pass for each stage's linear combination
    // instead of one per term (off by default in the serial N_Vector).
    Check(N_VEnableFusedOps_Serial(z, SUNTRUE), "N_VEnableFusedOps_Serial");
    InstallSmallVectorOps(z);
    z_start = N_VClone(z);
    z_previous_start = N_VClone(z);
    dense = N_VClone(z);
    std::copy(initial.begin(), initial.end(), Data(z));
    std::copy(initial.begin(), initial.end(), Data(z_start));
    memory = CreateStepper(t0, z);
    restep = CreateStepper(t0, z);
  }
};

ErkIntegrator::ErkIntegrator(OdeSystem& system, const IntegratorOptions& options, double t0,
                             const double* x0)
    : impl_(std::make_unique<Impl>()), t_(t0), t_start_(t0) {
  Impl& m = *impl_;
  m.system = &system;
  m.options = options;
  m.layout.n = system.StateSize();
  m.layout.nq = system.NumQuadratures();
  if (static_cast<int>(options.atol.size()) != m.layout.n) {
    throw std::invalid_argument("atol needs one entry per state");
  }
  if (SUNContext_Create(nullptr, &m.context) != 0)
    throw IntegratorError("SUNContext_Create failed");
  m.table = MakeVerner87Table();
  m.initial.assign(x0, x0 + m.layout.n);
  m.initial.resize(m.layout.size(), 0.0);
  m.profiling = options.profile;
  if (m.profiling) {
    m.clock_overhead_s = CalibrateClockOverhead();
    m.profile.clock_overhead_s = m.clock_overhead_s;
  }
}

ErkIntegrator::~ErkIntegrator() = default;

void ErkIntegrator::EnableSensitivities(int ns, const double* s0) {
  Impl& m = *impl_;
  if (m.memory) throw std::logic_error("EnableSensitivities after the first step");
  const std::vector<double> x0(m.initial.begin(), m.initial.begin() + m.layout.n);
  m.rows = m.system->SensitivityRows();
  m.all_rows = m.rows.empty();
  if (m.all_rows) {
    for (int i = 0; i < m.layout.n; ++i) m.rows.push_back(i);
  }
  m.layout.m = static_cast<int>(m.rows.size());
  m.layout.ns = ns;
  m.initial = x0;
  m.initial.resize(m.layout.size(), 0.0);
  m.CompactSensitivities(s0, m.initial.data() + m.layout.sensitivity_offset());
}

void ErkIntegrator::Reset(double t, const double* x, const double* s, bool same_rhs,
                          double step_hint) {
  Impl& m = *impl_;
  const AugmentedLayout& L = m.layout;
  if (L.ns > 0 && s == nullptr) throw std::invalid_argument("Reset needs the sensitivities");
  std::vector<double>& z = m.initial;
  std::copy(x, x + L.n, z.begin());
  if (L.ns > 0) m.CompactSensitivities(s, z.data() + L.sensitivity_offset());
  std::fill(z.begin() + L.quadrature_offset(), z.end(), 0.0);
  if (m.memory) {
    std::copy(z.begin(), z.end(), m.Data(m.z));
    std::copy(z.begin(), z.end(), m.Data(m.z_start));
    if (same_rhs) {
      m.Check(ERKStepReset(m.memory, t, m.z), "ERKStepReset");
    } else {
      m.Restart(t, step_hint);
    }
  }
  ++m.reinits;
  m.stepped_since_reset = false;
  m.previous_valid = false;
  t_ = t;
  t_start_ = t;
}

bool ErkIntegrator::Step(double t_stop) {
  Impl& m = *impl_;
  if (!m.memory) m.Create(t_);
  m.last_error.clear();
  std::swap(m.z_previous_start, m.z_start);
  m.t_previous_start = t_start_;
  m.previous_valid = m.stepped_since_reset;
  N_VScale(1.0, m.z, m.z_start);
  m.Check(ERKStepSetStopTime(m.memory, t_stop), "ERKStepSetStopTime");
  realtype t_reached = t_;
  int flag = 0;
  // ERKStep (6.4) cannot recover from a stage whose f failed recoverably
  // (a non-finite value: a step far too long for a stiff contact). The
  // retry is this one's: the step again from its start, ten times shorter.
  for (int attempt = 0; attempt < 8; ++attempt) {
    ScopedTimer timer(m.profiling ? &m.profile.cvode : nullptr, m.clock_overhead_s);
    flag = ERKStepEvolve(m.memory, t_stop, m.z, &t_reached, ARK_ONE_STEP);
    if (flag != ARK_UNREC_RHSFUNC_ERR) break;
    realtype h_failed = 0.0;
    ERKStepGetCurrentStep(m.memory, &h_failed);
    N_VScale(1.0, m.z_start, m.z);
    m.Restart(t_, 0.1 * h_failed);
    t_reached = t_;
  }
  m.Check(flag, "ERKStepEvolve");
  m.stepped_since_reset = true;
  t_start_ = t_;
  t_ = t_reached;
  return flag == ARK_TSTOP_RETURN || t_reached >= t_stop;
}

const double* ErkIntegrator::state() const {
  const Impl& m = *impl_;
  return m.memory ? m.Data(m.z) : m.initial.data();
}

void ErkIntegrator::StateAt(double t, double* x) const {
  const double* z = AugmentedAt(t);
  std::copy(z, z + impl_->layout.n, x);
}

void ErkIntegrator::SensitivitiesAt(double t, double* s) const {
  impl_->ExpandSensitivities(AugmentedAt(t) + impl_->layout.sensitivity_offset(), s);
}

void ErkIntegrator::QuadraturesAt(double t, double* q) const {
  const AugmentedLayout& L = impl_->layout;
  const double* z = AugmentedAt(t);
  std::copy(z + L.quadrature_offset(), z + L.size(), q);
}

const double* ErkIntegrator::AugmentedAt(double t) const {
  const Impl& m = *impl_;
  if (!m.stepped_since_reset || t == t_) return state();
  m.Check(ERKStepGetDky(m.memory, t, 0, m.dense), "ERKStepGetDky");
  return m.Data(m.dense);
}

double ErkIntegrator::refine_from() const {
  return impl_->previous_valid ? impl_->t_previous_start : t_start_;
}

void ErkIntegrator::Refine(double t, double* x, double* s, double* q) {
  Impl& m = *impl_;
  const AugmentedLayout& L = m.layout;
  const double* z = state();
  if (m.stepped_since_reset && t != t_) {
    // From the start of the step that passed t.
    const bool in_previous = t < t_start_ && m.previous_valid;
    const double t_from = in_previous ? m.t_previous_start : t_start_;
    N_Vector z_from = in_previous ? m.z_previous_start : m.z_start;
    z = m.Data(z_from);
    if (t != t_from) {
      // One fixed step from there to t: the same formula as the step that
      // passed t, with a step that ends on it.
      m.Check(ERKStepReset(m.restep, t_from, z_from), "ERKStepReset");
      m.Check(ERKStepSetFixedStep(m.restep, t - t_from), "ERKStepSetFixedStep");
      m.Check(ERKStepSetStopTime(m.restep, t), "ERKStepSetStopTime");
      realtype t_reached = t_from;
      m.Check(ERKStepEvolve(m.restep, t, m.dense, &t_reached, ARK_ONE_STEP), "ERKStepEvolve");
      z = m.Data(m.dense);
    }
  }
  std::copy(z, z + L.n, x);
  if (s != nullptr) m.ExpandSensitivities(z + L.sensitivity_offset(), s);
  if (q != nullptr) std::copy(z + L.quadrature_offset(), z + L.size(), q);
}

int ErkIntegrator::num_sensitivities() const { return impl_->layout.ns; }

IntegratorStats ErkIntegrator::stats() const {
  const Impl& m = *impl_;
  IntegratorStats s;
  s.reinits = m.reinits;
  if (!m.memory) return s;
  long evals = 0, restep_evals = 0;
  ERKStepGetNumSteps(m.memory, &s.steps);
  ERKStepGetNumRhsEvals(m.memory, &evals);
  ERKStepGetNumRhsEvals(m.restep, &restep_evals);
  ERKStepGetNumErrTestFails(m.memory, &s.error_test_fails);
  s.rhs_evals = evals + restep_evals;
  s.steps += m.before_restart.steps;
  s.rhs_evals += m.before_restart.rhs_evals;
  s.error_test_fails += m.before_restart.error_test_fails;
  return s;
}

const IntegratorProfile* ErkIntegrator::profile() const {
  return impl_->profiling ? &impl_->profile : nullptr;
}

}  // namespace dribble
