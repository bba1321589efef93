#include "model/simulation/simulation_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "model/system/dynamics.h"
#include "model/system/saltation.h"

namespace dribble {

namespace {

IntegratorKind KindOf(IntegrationMethod method) {
  switch (method) {
    case IntegrationMethod::kAdams:
      return IntegratorKind::kAdams;
    case IntegrationMethod::kBdf:
      return IntegratorKind::kBdf;
    case IntegrationMethod::kErk:
    case IntegrationMethod::kAuto:
      break;
  }
  return IntegratorKind::kErk;
}

IntegratorOptions MakeIntegratorOptions(const DribbleModel& model, const SolverParams& solver,
                                        IntegrationMethod method) {
  const StateLayout& L = model.layout();
  IntegratorOptions o;
  o.kind = KindOf(method);
  o.rtol = solver.rtol;
  o.atol.assign(L.size, solver.atol);
  for (int i : {L.floor_bristle[0], L.floor_bristle[1], L.finger_bristle[0], L.finger_bristle[1]}) {
    if (i >= 0) o.atol[i] = solver.atol_bristle;
  }
  // Quaternion entries are O(1) and dimensionless; rtol-like absolute accuracy.
  for (int i : L.quaternion) {
    if (i >= 0) o.atol[i] = solver.rtol * 1e-2;
  }
  o.sensitivity_error_control = solver.sensitivity_error_control;
  o.sensitivity_rtol = solver.SensitivityRtol();
  o.sensitivity_atol = solver.SensitivityAtol();
  o.quadrature_error_control = solver.energy_error_control;
  o.quadrature_rtol = solver.EnergyRtol();
  o.quadrature_atol = solver.EnergyAtol();
  o.max_step = solver.max_step;
  o.max_num_steps = solver.max_steps_per_period;
  return o;
}

int ModeIndex(const ContactMode& mode) { return (mode.floor ? 1 : 0) + (mode.finger ? 2 : 0); }

double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

// The back-end's dense output as a plant state: with a servo track, the
// servo entries from their exact solution (HybridOde::set_servo_track).
class SimulationRun::PlantInterpolant final : public StepInterpolant {
 public:
  PlantInterpolant(Integrator& integrator, const HybridOde& ode)
      : integrator_(integrator), ode_(ode), reduced_(ode.StateSize()) {}
  void StateAt(double t, double* x) const override {
    integrator_.StateAt(t, reduced_.data());
    ode_.Expand(t, reduced_.data(), x);
  }
  void RefinedStateAt(double t, double* x) const override {
    integrator_.Refine(t, reduced_.data(), nullptr, nullptr);
    ode_.Expand(t, reduced_.data(), x);
  }
  double refined_from() const override { return integrator_.refine_from(); }

 private:
  Integrator& integrator_;
  const HybridOde& ode_;
  mutable std::vector<double> reduced_;
};

SimulationRun::SimulationRun(const DribbleModel& model, const SolverParams& solver,
                             const SimulationOptions& options, const RunWiring& wiring)
    : model_(model),
      solver_(solver),
      options_(options),
      wiring_(wiring),
      s_(result_.final_state),
      method_(ResolveMethod(solver, wiring.sampled != nullptr)),
      watch_(model, solver.guard_watch_fraction * model.period()) {}

SimulationRun::~SimulationRun() = default;

SimulationResult SimulationRun::Run(HybridState start) {
  wall_start_ = WallSeconds();
  try {
    if (Start(std::move(start))) {
      while (!done_) Advance();
    }
  } catch (const IntegratorError& e) {
    Finish(SimulationOutcome::kIntegratorFailure, e.what());
  }
  Collect();
  return std::move(result_);
}

bool SimulationRun::StartIsOutsideTheModel() {
  // A ball that starts pressed into the finger at the clamp is outside the
  // beam model from the outset.
  const ContactState<double> c =
      EvaluateContacts(model_, ContactMode{}, Unpack(model_, s_.t, s_.x.data()));
  const FingerParams& f = model_.params().finger;
  const double r = model_.params().ball.radius;
  if (!s_.mode.finger && c.deflection > 0.0 && c.deflection < r && c.arc_length <= f.clamp_margin &&
      c.arc_length > -r && std::abs(c.ball_in_hand.y()) <= 0.5 * f.width) {
    result_.status = {SimulationOutcome::kInvalidStart, s_.t,
                      "ball starts pressed into the hand at the finger clamp (a = " +
                          FormatNumber(c.arc_length) + " m)"};
    return true;
  }
  return false;
}

bool SimulationRun::Start(HybridState start) {
  s_ = std::move(start);
  NormaliseQuaternion(model_, s_.x.data());
  result_.method = method_;
  ns_ = static_cast<int>(wiring_.initial_sensitivities.cols());
  if (ns_ > 0 && wiring_.initial_sensitivities.rows() != model_.layout().size) {
    throw std::invalid_argument("initial_sensitivities must have one row per state entry");
  }
  if (sampled() && ns_ > 0) {
    throw std::invalid_argument("sensitivities are not propagated through a sampled controller");
  }
  const ParameterFamily* parameters = wiring_.parameters;
  np_ = parameters ? parameters->size() : 0;
  if (parameters && (&parameters->base() != &model_ || np_ > ns_)) {
    throw std::invalid_argument(
        "parameter directions must be built on the simulator's model, one sensitivity column each");
  }
  if (StartIsOutsideTheModel()) return false;
  t0_ = period_start_ = s_.t;
  period_ = model_.period();
  period_end_ = t0_ + period_;
  // Sample instants: period_start + j dt, j = 1 .. samples_per_period (the
  // last one is period_end itself, so the grid never drifts from the period).
  if (sampled()) {
    samples_per_period_ =
        std::max(1, static_cast<int>(std::lround(period_ / wiring_.sampled->sample_time())));
  }
  const StateLayout& layout = model_.layout();
  // Projection onto |q| = 1 is CVODES BDF's alone, and not combined with
  // sensitivities (the quaternion is not a return-map coordinate; it is
  // normalised at events and in every reported state instead).
  ode_ = std::make_unique<HybridOde>(model_, options_.energy_quadratures,
                                     method_ == IntegrationMethod::kBdf && ns_ == 0);
  ode_->set_mode(s_.mode);
  ode_->set_parameters(parameters);
  // Closed loop: the servo is solved exactly between samples and held
  // inside the integrator (servo_track.h), so a sample changes the
  // right-hand side only in the hand's acceleration and the integration
  // goes on without a restart. An impedance hand feeds that acceleration
  // forward into its own integrated state, whose derivative then jumps: it
  // restarts at samples.
  const bool exact_servo = sampled() && wiring_.exact_servo;
  if (exact_servo && layout.HasCommandedHand()) track_.emplace(model_.params().hand.servo, layout);
  restart_at_samples_ = sampled() && (!exact_servo || layout.HasImpedanceHand());
  // In flight the ball does not feel the hand: the integrator steps over
  // the samples and the loop takes them on its dense output.
  samples_off_grid_ = exact_servo && !layout.HasImpedanceHand();
  if (sampled()) wiring_.sampled->Sample(s_.t, s_.mode, &s_.x);
  if (track_) {
    track_->Reset(s_.t, s_.x.data());
    ode_->set_servo_track(&*track_);
  }
  x_integrated_.resize(ode_->StateSize());
  sample_scratch_.resize(s_.x.size());
  sensitivities_ = wiring_.initial_sensitivities;
  CreateIntegrator();
  nq_ = ode_->NumQuadratures();
  energy_before_restart_.assign(nq_, 0.0);
  energy_.assign(nq_, 0.0);
  quadratures_.assign(nq_, 0.0);
  watch_.Start(s_.t, s_.mode, s_.x.data());
  hand_contact_this_period_ = s_.mode.finger;
  visit_mode_ = s_.mode;
  if (wiring_.observer) wiring_.observer->OnPeriodStart(0, s_, EnergyAt(s_.t));
  return true;
}

void SimulationRun::CreateIntegrator() {
  IntegratorOptions o = MakeIntegratorOptions(model_, solver_, method_);
  o.profile = options_.profile;
  if (track_) {
    std::vector<double> atol(ode_->StateSize());
    ode_->Compress(o.atol.data(), atol.data());
    o.atol = atol;
  }
  integrator_ = MakeIntegrator(*ode_, o, s_.t, Integrated());
  if (ns_ > 0) integrator_->EnableSensitivities(ns_, sensitivities_.data());
  interpolant_ = std::make_unique<PlantInterpolant>(*integrator_, *ode_);
}

const double* SimulationRun::Integrated() {
  ode_->Compress(s_.x.data(), x_integrated_.data());
  return x_integrated_.data();
}

bool SimulationRun::StopsAtSamples() const {
  // In flight the ball's state is a polynomial of degree 2 in time, which
  // every back-end's dense output reproduces exactly, so the samples can be
  // taken on it; in floor contact ERKStep's cubic interpolant would be
  // off by ~1e-7 m at a sample, so the integrator stops there (no restart).
  const bool in_flight = !s_.mode.finger && !s_.mode.floor;
  return sampled() && !(samples_off_grid_ && in_flight);
}

double SimulationRun::NextSampleTime() const {
  return sample_in_period_ >= samples_per_period_
             ? period_end_
             : period_start_ + sample_in_period_ * wiring_.sampled->sample_time();
}

double SimulationRun::StopTime() const {
  return StopsAtSamples() ? std::min(period_end_, NextSampleTime()) : period_end_;
}

void SimulationRun::Advance() {
  if (wiring_.stop_requested && wiring_.stop_requested()) {
    Finish(SimulationOutcome::kInterrupted, "interrupted");
    return;
  }
  if (WallSeconds() - wall_start_ > options_.max_wall_time_s) {
    Finish(SimulationOutcome::kTimeLimit,
           "wall-clock limit of " + FormatNumber(options_.max_wall_time_s) + " s reached");
    return;
  }
  if (s_.t >= StopTime()) {  // a restart on a period end or a sample instant
    AtStopTime();
    return;
  }
  if (++steps_this_period_ > solver_.max_steps_per_period) {
    Finish(SimulationOutcome::kIntegratorFailure,
           "more than " + std::to_string(solver_.max_steps_per_period) +
               " integration steps in one period near t = " + FormatNumber(s_.t) + " s");
    return;
  }
  const double t_begin = integrator_->time();
  integrator_->Step(StopTime());
  s_.t = integrator_->time();
  longest_step_this_visit_ = std::max(longest_step_this_visit_, s_.t - integrator_->step_start());
  ode_->Expand(s_.t, integrator_->state(), s_.x.data());
  // Dense output and steps are not projected onto |q| = 1 (but by CVODES
  // BDF): every reported state is normalised, as is every restart.
  NormaliseQuaternion(model_, s_.x.data());
  if (WatchStep(t_begin)) return;
  AtStopTime();
}

bool SimulationRun::WatchStep(double t_begin) {
  const double t_end = s_.t;
  double piece_begin = t_begin;
  while (true) {
    const bool sample_inside = sampled() && !StopsAtSamples() &&
                               sample_in_period_ < samples_per_period_ && NextSampleTime() <= t_end;
    const double target = sample_inside ? NextSampleTime() : t_end;
    if (std::optional<GuardCrossing> crossing = watch_.Advance(target, *interpolant_)) {
      if (HandleCrossing(*crossing, piece_begin)) return true;  // restarted there, or ended
      piece_begin = s_.t;                                       // nothing changed: the step goes on
      continue;
    }
    if (!sample_inside) break;
    // A controller sample inside the step: the observers' piece of
    // trajectory up to it (the servo solution changes at it), then the
    // controller, on the state the watch interpolated there.
    ScopedTimer timer(options_.profile ? &result_.profile.samples : nullptr, 0.0);
    sample_scratch_ = watch_.state();
    if (wiring_.observer) {
      wiring_.observer->OnStep(piece_begin, target, s_.mode, sample_scratch_.data(), *interpolant_,
                               EnergyAt(target));
    }
    TakeSample(target, &sample_scratch_);
    piece_begin = target;
  }
  if (piece_begin > t_begin || (sampled() && !StopsAtSamples())) {
    // An apex or a sample inside the step moved the run's state to it; the
    // step's end is the integrator's, with the servo entries as the
    // samples left their track.
    s_.t = t_end;
    interpolant_->StateAt(t_end, s_.x.data());
    NormaliseQuaternion(model_, s_.x.data());
  }
  if (wiring_.observer) {
    wiring_.observer->OnStep(piece_begin, t_end, s_.mode, s_.x.data(), *interpolant_,
                             EnergyAt(t_end));
  }
  return false;
}

bool SimulationRun::HandleCrossing(const GuardCrossing& crossing, double piece_begin) {
  ScopedTimer timer(options_.profile ? &result_.profile.events : nullptr, 0.0);
  // Every crossing is refined, those that change no mode too: an apex's
  // height is a metric, and an event section ends on one.
  RefineAt(crossing);
  if (wiring_.observer) {
    wiring_.observer->OnStep(piece_begin, s_.t, s_.mode, s_.x.data(), *interpolant_,
                             nq_ > 0 ? energy_.data() : nullptr);
  }
  bool changed = false;
  try {
    changed = ApplyCrossing(crossing);
  } catch (const std::runtime_error& e) {  // ComputeSaltation: the guard grazes
    Finish(SimulationOutcome::kGrazing, e.what());
  }
  if (done_) return true;
  if (events_this_period_ > solver_.max_events_per_period) {
    Finish(SimulationOutcome::kEventChatter,
           "more than " + std::to_string(solver_.max_events_per_period) +
               " contact events in one period (Zeno-like chatter) near t = " + FormatNumber(s_.t) +
               " s");
    return true;
  }
  if (changed) {
    Restart(false, &crossing.directions);
    return true;
  }
  // No mode changed (an apex, a ball passing beside the strip): the watch
  // goes on along the integrator's trajectory from the refined instant.
  interpolant_->StateAt(s_.t, s_.x.data());
  watch_.Start(s_.t, s_.mode, s_.x.data(), &crossing.directions);
  return false;
}

void SimulationRun::RefineAt(const GuardCrossing& crossing) {
  const int n = ode_->StateSize();
  std::vector<double> x(n), q(nq_);
  double t = crossing.t;
  integrator_->Refine(t, x.data(), ns_ > 0 ? sensitivities_.data() : nullptr, q.data());
  if (integrator_->refines()) {
    // The root was located on the dense output; the refined state sits off
    // it by the interpolant's error. One Newton step on the located guard,
    // g + (dg/dt + grad g . f) delta = 0, moves time and state (and
    // sensitivities and energies along their rates) onto its root.
    std::vector<double> xdot(n), qdot(nq_);
    Eigen::MatrixXd sdot(n, ns_);
    if (ns_ > 0) {
      ode_->RhsWithSensitivities(t, x.data(), ns_, sensitivities_.data(), xdot.data(), sdot.data());
    } else {
      ode_->Rhs(t, x.data(), xdot.data());
    }
    // The guard's rate on the plant state, whose servo entries (with a
    // track) move by the servo's own dynamics.
    std::vector<double> plant(s_.x.size()), plant_rate(s_.x.size());
    ode_->Expand(t, x.data(), plant.data());
    EvaluateDynamics(model_, s_.mode, t, plant.data(), plant_rate.data());
    double g = 0.0, rate = 0.0;
    GuardValueAndRate(model_, s_.mode, crossing.first, t, plant.data(), plant_rate.data(), &g,
                      &rate);
    const double delta = -g / rate;
    // Only a correction of the interpolant's size: a slow crossing (rate
    // near zero) is left where the dense output put it.
    const double step = integrator_->time() - integrator_->step_start();
    if (std::isfinite(delta) && std::abs(delta) < 1e-3 * step) {
      if (ns_ > 0) sensitivities_ += delta * sdot;
      if (nq_ > 0) ode_->Quadratures(t, x.data(), qdot.data());
      for (int i = 0; i < n; ++i) x[i] += delta * xdot[i];
      for (int i = 0; i < nq_; ++i) q[i] += delta * qdot[i];
      t += delta;
    }
  }
  s_.t = t;
  ode_->Expand(t, x.data(), s_.x.data());
  NormaliseQuaternion(model_, s_.x.data());
  for (int i = 0; i < nq_; ++i) energy_[i] = energy_before_restart_[i] + q[i];
}

bool SimulationRun::ApplyCrossing(const GuardCrossing& crossing) {
  bool changed = false;
  for (int k = 0; k < kNumGuards; ++k) {
    if (crossing.directions[k] == 0) continue;
    const Guard guard = static_cast<Guard>(k);
    const ContactMode before = s_.mode;
    const std::vector<double> x_minus = s_.x;
    const EventOutcome out =
        ApplyGuard(model_, guard, crossing.directions[k], s_.t, &s_.mode, &s_.x);
    if (!out.applies) continue;
    const bool mode_changed = s_.mode != before;
    if (ns_ > 0 && mode_changed) ApplySaltation(guard, x_minus, before);
    changed = changed || mode_changed;
    if (mode_changed) {
      ++events_this_period_;
      if (s_.mode.finger) hand_contact_this_period_ = true;
    }
    if (wiring_.observer) {
      wiring_.observer->OnEvent(
          {s_.t, guard, crossing.directions[k], out.action, out.at_finger, before, s_.mode, s_.x});
    }
    if (out.terminate) {
      Finish(SimulationOutcome::kBallLost, out.message);
      return changed;
    }
    const std::optional<SectionStop>& section = wiring_.stop_at_section;
    if (section && section->guard == guard && section->action == out.action && s_.t > t0_) {
      result_.reached_section = true;
    }
  }
  // The remaining guards of this crossing were applied above (table
  // order); the sensitivities already carry their saltation matrices.
  if (result_.reached_section) Finish(SimulationOutcome::kCompleted, "");
  return changed;
}

void SimulationRun::ApplySaltation(Guard guard, const std::vector<double>& x_minus,
                                   const ContactMode& before) {
  const SaltationTerms salt = ComputeSaltation(model_, guard, s_.t, x_minus, before, s_.x, s_.mode);
  sensitivities_ = salt.Matrix() * sensitivities_;
  for (int k = 0; k < np_; ++k) {
    const double dg_dp =
        wiring_.parameters->GuardDerivative(k, before, guard, s_.t, x_minus.data());
    sensitivities_.col(ns_ - np_ + k) += salt.jump * (dg_dp / salt.rate);
  }
}

void SimulationRun::AtStopTime() {
  // The integrator never steps past a stop time, so reaching an instant
  // means standing on it. Decided before the period bookkeeping moves the grid.
  const bool at_sample = sampled() && s_.t >= NextSampleTime();
  if (s_.t >= period_end_) {
    ClosePeriod();
    if (done_) return;
  }
  if (!at_sample) return;
  // A sample instant the integrator stopped at (possibly the period end just
  // passed): the controller measures and sets new held set-points.
  ScopedTimer timer(options_.profile ? &result_.profile.samples : nullptr, 0.0);
  TakeSample(s_.t, &s_.x);
  if (restart_at_samples_) Restart(true);
}

void SimulationRun::ClosePeriod() {
  ++period_index_;
  result_.periods_completed = period_index_;
  periods_without_hand_contact_ = hand_contact_this_period_ ? 0 : periods_without_hand_contact_ + 1;
  if (period_index_ >= options_.periods) {
    if (wiring_.stop_at_section) {
      Finish(SimulationOutcome::kSectionNotReached,
             "no crossing of the section (guard " + ToString(wiring_.stop_at_section->guard) +
                 ", " + ToString(wiring_.stop_at_section->action) + ") within " +
                 std::to_string(options_.periods) + " periods");
    } else {
      Finish(SimulationOutcome::kCompleted, "");
    }
    return;
  }
  if (periods_without_hand_contact_ >= options_.max_periods_without_hand_contact) {
    Finish(SimulationOutcome::kBallLost, "no finger contact for " +
                                             std::to_string(periods_without_hand_contact_) +
                                             " periods: the ball no longer reaches the hand");
    return;
  }
  if (wiring_.observer) wiring_.observer->OnPeriodStart(period_index_, s_, EnergyAt(s_.t));
  events_this_period_ = 0;
  steps_this_period_ = 0;
  hand_contact_this_period_ = s_.mode.finger;
  period_start_ = period_end_;
  period_end_ = t0_ + (period_index_ + 1) * period_;
}

void SimulationRun::TakeSample(double t, std::vector<double>* x) {
  wiring_.sampled->Sample(t, s_.mode, x);
  if (track_) track_->Reset(t, x->data());
  sample_in_period_ = sample_in_period_ >= samples_per_period_ ? 1 : sample_in_period_ + 1;
}

double SimulationRun::StepHint() {
  // A quarter of the new mode's longest step last time: near the steps the
  // error test will accept there, where the integrator's own estimate for a
  // restart is orders of magnitude smaller and takes ten steps to grow back.
  // Before a first visit, a thousandth of the hand period.
  const double hint = 0.25 * longest_step_in_mode_[ModeIndex(s_.mode)];
  return hint > 0.0 ? hint : 1e-3 * period_;
}

void SimulationRun::Restart(bool same_rhs, const std::array<int, kNumGuards>* crossed_here) {
  // The energies integrated so far go on from their value here: after an
  // event RefineAt has set them, at a sample the dense output gives them.
  if (same_rhs) EnergyAt(s_.t);
  energy_before_restart_ = energy_;
  if (!same_rhs) {  // a new visit to a contact mode
    longest_step_in_mode_[ModeIndex(visit_mode_)] = longest_step_this_visit_;
    longest_step_this_visit_ = 0.0;
    visit_mode_ = s_.mode;
  }
  NormaliseQuaternion(model_, s_.x.data());
  ode_->set_mode(s_.mode);
  integrator_->Reset(s_.t, Integrated(), ns_ > 0 ? sensitivities_.data() : nullptr, same_rhs,
                     same_rhs ? 0.0 : StepHint());
  watch_.Start(s_.t, s_.mode, s_.x.data(), crossed_here);
}

const double* SimulationRun::EnergyAt(double t) {
  if (nq_ == 0) return nullptr;
  integrator_->QuadraturesAt(t, quadratures_.data());
  for (int i = 0; i < nq_; ++i) energy_[i] = energy_before_restart_[i] + quadratures_[i];
  return energy_.data();
}

void SimulationRun::Finish(SimulationOutcome outcome, const std::string& message) {
  result_.status = {outcome, s_.t, message};
  done_ = true;
}

void SimulationRun::Collect() {
  if (integrator_) {
    if (integrator_->time() == s_.t) EnergyAt(s_.t);
    result_.energy = energy_;
    if (ns_ > 0) {
      // At a section stop the sensitivities are the crossing's, mapped
      // through its saltation matrices; the integrator holds those before.
      if (!result_.reached_section && integrator_->time() == s_.t) {
        integrator_->SensitivitiesAt(s_.t, sensitivities_.data());
      }
      result_.sensitivities = sensitivities_;
    }
    result_.stats = integrator_->stats();
    result_.stats.guard_evals = watch_.evaluations();
    result_.guard_evaluations = watch_.evaluations();
  }
  if (options_.profile && integrator_ && integrator_->profile()) {
    result_.profile.integrator = *integrator_->profile();
    result_.profile.steps = result_.stats.steps;
    result_.profile.run.seconds = WallSeconds() - wall_start_;
    result_.profile.run.calls = 1;
  }
  if (wiring_.observer)
    wiring_.observer->OnFinish(s_, result_.status, nq_ > 0 ? energy_.data() : nullptr);
}

}  // namespace dribble
