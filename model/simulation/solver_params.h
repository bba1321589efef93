#pragma once
/// Integrator settings (the study's "solver" section): which SUNDIALS
/// back-end integrates the hybrid system, its tolerances, and the limits
/// that turn a runaway integration into a typed failure.
#include <string>
#include <vector>

#include "model/core/enum_names.h"
#include "model/core/validation.h"

namespace dribble {

/// kErk: ARKODE ERKStep with Verner's 8(7) pair (model/simulation/
/// erk_integrator.h), a one-step method that restarts at full order after
/// every contact event. kAdams, kBdf: CVODES (multistep; BDF for stiff
/// bristles). kAuto picks by measurement (ResolveMethod).
enum class IntegrationMethod { kAuto, kErk, kAdams, kBdf };
inline constexpr EnumName<IntegrationMethod> kIntegrationMethodNames[] = {
    {IntegrationMethod::kAuto, "auto"},
    {IntegrationMethod::kErk, "erk"},
    {IntegrationMethod::kAdams, "adams"},
    {IntegrationMethod::kBdf, "bdf"}};
inline std::string ToString(IntegrationMethod m) { return NameOf(kIntegrationMethodNames, m); }

struct SolverParams {
  IntegrationMethod method = IntegrationMethod::kAuto;
  double rtol = 1e-8;           ///< relative tolerance, > 0
  double atol = 1e-10;          ///< absolute tolerance of positions [m] and velocities, > 0
  double atol_bristle = 1e-11;  ///< absolute tolerance of LuGre bristle states [m], > 0
  double max_step = 0.0;        ///< [s], 0 = no limit
  long max_steps_per_period = 200000;
  int max_events_per_period = 200;  ///< more than this is reported as event chatter (Zeno)
  /// Forward sensitivities (the monodromy, parameter sensitivities) inside
  /// the integrator's error test, with their own tolerances below. Off:
  /// they ride on the state's steps (faster, but unbounded error where the
  /// Jacobian is not smooth, e.g. a Hertzian floor's d^(n-1) at touch-down).
  bool sensitivity_error_control = true;
  double sensitivity_rtol = 0.0;  ///< 0: rtol
  double sensitivity_atol = 0.0;  ///< [units of x per unit of y], 0: atol
  /// The energy quadratures (injected energy, floor and finger damping
  /// losses, friction work) inside the error test, with their tolerances.
  bool energy_error_control = true;
  double energy_rtol = 0.0;  ///< 0: rtol
  double energy_atol = 0.0;  ///< [J], 0: atol (taken as joules)
  /// Guards that move with the hand are checked at least this often, as a
  /// fraction of the hand period, whatever the integrator's step
  /// (model/simulation/guard_watch.h). In (0, 0.01].
  double guard_watch_fraction = 0.01;

  double SensitivityRtol() const { return sensitivity_rtol > 0.0 ? sensitivity_rtol : rtol; }
  double SensitivityAtol() const { return sensitivity_atol > 0.0 ? sensitivity_atol : atol; }
  double EnergyRtol() const { return energy_rtol > 0.0 ? energy_rtol : rtol; }
  double EnergyAtol() const { return energy_atol > 0.0 ? energy_atol : atol; }
};

/// Field names as in the study's "solver" section.
ValidationReport Validate(const SolverParams& solver);
/// The range of each real solver setting ("rtol", "atol", ...).
std::vector<NamedRange> SolverRanges();

/// The back-end a run uses: `method` unless kAuto. kAuto: kErk in the open
/// loop (measured 5-10x faster on the return maps, docs/performance.md) and
/// in the closed loop (a one-step method restarts at full order at every
/// controller sample); kBdf never, as no shipped model is stiff at the
/// tolerances used.
IntegrationMethod ResolveMethod(const SolverParams& solver, bool closed_loop);

}  // namespace dribble
