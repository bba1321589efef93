#pragma once
/// The ARKODE ERKStep back-end: an explicit one-step method (Verner's 8(7)
/// pair, verner_table.h) that restarts at full order after every event,
/// where a multistep method starts again at order 1 with a tiny step.
///
/// The forward sensitivities (the variational equations s' = J s, plus
/// df/dp for parameter directions) and the quadratures are integrated as
/// part of one augmented state z = [x, s_1 .. s_ns, q] (each s_k on the
/// rows OdeSystem::SensitivityRows only: the rows nothing depends on, the
/// 6-DoF quaternion's, are not integrated and read as zero), so every entry is
/// under the same error test. The error weights give each block (state,
/// sensitivities, quadratures) its own tolerances and the same say in the
/// step size however many entries it has: the weighted RMS norm over z is
/// then the root sum of squares of the blocks' own RMS norms.
///
/// Refine re-steps from the last step's start straight to the requested
/// time with a second, fixed-step ERKStep instance, so a restart state is
/// as accurate as a step, not as the cubic dense output (ARKODE's own root
/// finder restarts from its interpolant, off by ~5e-9 s at a lift-off).
#include <memory>

#include "model/simulation/integrator.h"

namespace dribble {

class ErkIntegrator final : public Integrator {
 public:
  /// `system` must outlive this.
  ErkIntegrator(OdeSystem& system, const IntegratorOptions& options, double t0, const double* x0);
  ~ErkIntegrator() override;
  ErkIntegrator(const ErkIntegrator&) = delete;
  ErkIntegrator& operator=(const ErkIntegrator&) = delete;

  void EnableSensitivities(int ns, const double* s0) override;
  /// A controller sample (`same_rhs`): ERKStepReset, the step size carries
  /// over (one f evaluation). An event: ERKStepReInit with `step_hint` as
  /// the first step (the last one taken in the new contact mode), or
  /// ARKODE's own estimate without one, because a flight's step would
  /// overshoot a contact by orders of magnitude.
  void Reset(double t, const double* x, const double* s, bool same_rhs,
             double step_hint = 0.0) override;
  bool Step(double t_stop) override;

  double time() const override { return t_; }
  double step_start() const override { return t_start_; }
  const double* state() const override;
  void StateAt(double t, double* x) const override;
  void SensitivitiesAt(double t, double* s) const override;
  void QuadraturesAt(double t, double* q) const override;
  void Refine(double t, double* x, double* s, double* q) override;
  bool refines() const override { return true; }
  double refine_from() const override;

  int num_sensitivities() const override;
  IntegratorStats stats() const override;
  const IntegratorProfile* profile() const override;

 private:
  // The whole augmented state at t inside the last step (dense output).
  const double* AugmentedAt(double t) const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
  double t_ = 0.0;
  double t_start_ = 0.0;
};

}  // namespace dribble
