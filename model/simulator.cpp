#include "model/simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "model/dynamics.h"
#include "model/hybrid_ode.h"
#include "model/saltation.h"

namespace dribble {

std::string ToString(SimulationOutcome outcome) {
  switch (outcome) {
    case SimulationOutcome::kCompleted: return "completed";
    case SimulationOutcome::kBallLost: return "ball_lost";
    case SimulationOutcome::kIntegratorFailure: return "integrator_failure";
    case SimulationOutcome::kEventChatter: return "event_chatter";
    case SimulationOutcome::kTimeLimit: return "time_limit";
    case SimulationOutcome::kSectionNotReached: return "section_not_reached";
  }
  return "unknown";
}

std::string ToString(EventAction action) {
  switch (action) {
    case EventAction::kTouchdown: return "touchdown";
    case EventAction::kLiftoff: return "liftoff";
    case EventAction::kLiftoffByForce: return "liftoff_by_force";
    case EventAction::kTipExit: return "tip_exit";
    case EventAction::kTipEntry: return "tip_entry";
    case EventAction::kSideExit: return "side_exit";
    case EventAction::kSideEntry: return "side_entry";
    case EventAction::kMiss: return "miss";
    case EventAction::kApex: return "apex";
    case EventAction::kClampReached: return "clamp_reached";
    case EventAction::kEscape: return "escape";
  }
  return "unknown";
}

ValidationReport Validate(const SimulationOptions& o) {
  ValidationReport report;
  if (o.periods < 1) report.Add("cycles", "must be >= 1, got " + std::to_string(o.periods));
  report.RequirePositive("max_wall_time_s", o.max_wall_time_s);
  if (o.max_periods_without_hand_contact < 1) {
    report.Add("max_periods_without_hand_contact",
               "must be >= 1, got " + std::to_string(o.max_periods_without_hand_contact));
  }
  return report;
}

HybridState MakeHybridState(const DribbleModel& model, const InitialState& initial) {
  HybridState s;
  s.t = initial.time;
  s.x = model.MakeState(initial);
  s.mode = model.ModeAt(s.t, s.x);
  return s;
}

namespace {

IntegratorOptions MakeIntegratorOptions(const DribbleModel& model, const SolverParams& solver) {
  const StateLayout& L = model.layout();
  IntegratorOptions o;
  // auto = Adams: at the accuracies measured (rtol 1e-8 and 1e-10) the steps
  // are limited by accuracy, not by the LuGre bristles' stiffness; measured
  // in docs/model.md section 5 (Integrator).
  o.bdf = solver.method == IntegrationMethod::kBdf;
  o.quadrature_error_control = solver.energy_error_control;
  o.rtol = solver.rtol;
  o.atol.assign(L.size, solver.atol);
  for (int i : {L.floor_bristle[0], L.floor_bristle[1], L.finger_bristle[0], L.finger_bristle[1]}) {
    if (i >= 0) o.atol[i] = solver.atol_bristle;
  }
  // Quaternion entries are O(1) and dimensionless; rtol-like absolute accuracy.
  for (int i : L.quaternion) {
    if (i >= 0) o.atol[i] = solver.rtol * 1e-2;
  }
  o.quadrature_rtol = solver.rtol;
  o.quadrature_atol = solver.atol;
  o.max_step = solver.max_step;
  o.max_num_steps = solver.max_steps_per_period;
  return o;
}

void ZeroEntries(const std::array<int, 2>& indices, std::vector<double>* x) {
  for (int i : indices) {
    if (i >= 0) (*x)[i] = 0.0;
  }
}

// The outcome of one guard crossing: the new mode (with its resets applied to
// x) or the end of the simulation.
struct EventOutcome {
  bool applies = false;  // the crossing matters in the current mode
  EventAction action = EventAction::kApex;
  bool at_finger = false;
  bool terminate = false;
  std::string message;
};

// Applies a guard crossing to (mode, x). Resets: the bristle state of a
// contact is zeroed when it opens and when it closes (frozen in flight).
EventOutcome ApplyGuard(const DribbleModel& model, Guard guard, int direction, double t,
                        ContactMode* mode, std::vector<double>* x) {
  const StateLayout& L = model.layout();
  const FingerParams& f = model.params().finger;
  const double r = model.params().ball.radius;
  auto geometry = [&]() {
    return EvaluateContacts(model, ContactMode{}, Unpack(model, t, x->data()));
  };
  // Opening or closing a contact resets its bristle state.
  auto set_contact = [&](bool finger, bool closed, EventAction action) {
    (finger ? mode->finger : mode->floor) = closed;
    ZeroEntries(finger ? L.finger_bristle : L.floor_bristle, x);
    return EventOutcome{true, action, finger, false, ""};
  };
  auto terminate = [](EventAction action, bool finger, const std::string& message) {
    return EventOutcome{true, action, finger, true, message};
  };
  // Contact that starts with the ball already inside the strip's surface
  // (tip, side, or a re-press after a lift-off by tension).
  auto close_finger_if_admissible = [&](EventAction action) {
    const ContactState<double> c = geometry();
    if (FingerContactAdmissible(f, r, c.arc_length, c.ball_in_hand.y(), c.deflection)) {
      return set_contact(true, true, action);
    }
    return EventOutcome{};
  };
  const bool rising = direction > 0, falling = direction < 0;
  switch (guard) {
    case Guard::kFloorPenetration:
      if (!mode->floor && rising) return set_contact(false, true, EventAction::kTouchdown);
      if (mode->floor && falling) return set_contact(false, false, EventAction::kLiftoff);
      break;
    case Guard::kFloorForce:
      if (mode->floor && falling) return set_contact(false, false, EventAction::kLiftoffByForce);
      if (!mode->floor && rising && geometry().floor_penetration > 0.0) {
        return set_contact(false, true, EventAction::kTouchdown);  // presses in again
      }
      break;
    case Guard::kFingerDeflection:
      if (!mode->finger && rising) {
        const ContactState<double> c = geometry();
        const double a = c.arc_length;
        if (a > f.length || std::abs(c.ball_in_hand.y()) > 0.5 * f.width) {
          return EventOutcome{true, EventAction::kMiss, true, false, ""};  // beside the strip
        }
        if (a <= f.clamp_margin) {
          return terminate(EventAction::kClampReached, true,
                           "ball struck the hand at the finger clamp (a = " + FormatNumber(a) +
                               " m)");
        }
        return set_contact(true, true, EventAction::kTouchdown);
      }
      if (mode->finger && falling) return set_contact(true, false, EventAction::kLiftoff);
      break;
    case Guard::kFingerForce:
      if (mode->finger && falling) return set_contact(true, false, EventAction::kLiftoffByForce);
      if (!mode->finger && rising) return close_finger_if_admissible(EventAction::kTouchdown);
      break;
    case Guard::kFingerTip:
      if (mode->finger && falling) return set_contact(true, false, EventAction::kTipExit);
      // The tip comes down onto a ball beside it: contact starts with a
      // finite deflection (a force jump, like a Kelvin-Voigt touch-down).
      if (!mode->finger && rising) return close_finger_if_admissible(EventAction::kTipEntry);
      break;
    case Guard::kFingerSide:
      if (mode->finger && falling) return set_contact(true, false, EventAction::kSideExit);
      if (!mode->finger && rising) return close_finger_if_admissible(EventAction::kSideEntry);
      break;
    case Guard::kFingerClamp:
      if (mode->finger && falling) {
        return terminate(EventAction::kClampReached, true,
                         "ball slid to the finger clamp (a = " + FormatNumber(f.clamp_margin) +
                             " m), where the beam model ends");
      }
      break;
    case Guard::kApex:
      if (falling) return EventOutcome{true, EventAction::kApex, false, false, ""};
      break;
    case Guard::kBallEscape:
      if (falling) {
        return terminate(EventAction::kEscape, false,
                         "ball rolled more than lost_radius = " +
                             FormatNumber(model.params().lost_radius) + " m away laterally");
      }
      break;
    case Guard::kCount:
      break;
  }
  return EventOutcome{};
}

class WallClock {
 public:
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace

SimulationProfile& SimulationProfile::operator+=(const SimulationProfile& o) {
  integrator += o.integrator;
  events += o.events;
  samples += o.samples;
  run += o.run;
  steps += o.steps;
  return *this;
}

HybridSimulator::HybridSimulator(const DribbleModel& model, const SolverParams& solver)
    : model_(model), solver_(solver) {
  ValidationReport report = Validate(solver);
  if (!report.ok()) throw InvalidParameters(report);
}

HybridSimulator::~HybridSimulator() = default;

SimulationResult HybridSimulator::Run(HybridState start, const SimulationOptions& options,
                                      SimulationObserver* observer, bool recompute_mode) {
  const WallClock clock;
  const double period = model_.period();
  SimulationResult result;
  HybridState& s = result.final_state;
  s = std::move(start);
  NormaliseQuaternion(model_, s.x.data());
  if (recompute_mode) s.mode = model_.ModeAt(s.t, s.x);

  IntegratorOptions integrator_options = MakeIntegratorOptions(model_, solver_);
  integrator_options.profile = options.profile;
  // CVODES projects onto |q| = 1 with BDF only; with Adams the quaternion is
  // normalised at events and in every reported state.
  const int ns = static_cast<int>(options.initial_sensitivities.cols());
  if (ns > 0 && options.initial_sensitivities.rows() != model_.layout().size) {
    throw std::invalid_argument("initial_sensitivities must have one row per state entry");
  }
  // Projection is not combined with sensitivities (the quaternion is not a
  // return-map coordinate; it is normalised at events instead).
  HybridOde ode(model_, options.energy_quadratures, integrator_options.bdf && ns == 0);
  ode.set_mode(s.mode);
  const ParameterFamily* const parameters = options.parameters;
  const int np = parameters ? parameters->size() : 0;
  if (parameters && (&parameters->base() != &model_ || np > ns)) {
    throw std::invalid_argument(
        "parameter directions must be built on the simulator's model, one sensitivity column each");
  }
  ode.set_parameters(parameters);
  {
    // A ball that starts pressed into the finger at the clamp is outside the
    // beam model from the outset.
    const ContactState<double> c = EvaluateContacts(model_, ContactMode{},
                                                    Unpack(model_, s.t, s.x.data()));
    const FingerParams& f = model_.params().finger;
    if (!s.mode.finger && c.deflection > 0.0 && c.deflection < model_.params().ball.radius &&
        c.arc_length <= f.clamp_margin && c.arc_length > -model_.params().ball.radius &&
        std::abs(c.ball_in_hand.y()) <= 0.5 * f.width) {
      result.status = {SimulationOutcome::kBallLost, s.t,
                       "ball starts pressed into the hand at the finger clamp (a = " +
                           FormatNumber(c.arc_length) + " m)"};
      return result;
    }
  }
  // Every CVODES set-up call: a failure is a typed outcome, not an exception.
  const double t0 = s.t;
  double period_start = t0;
  double period_end = t0 + period;
  SampledSystem* const sampled = options.sampled;
  if (sampled != nullptr && ns > 0) {
    throw std::invalid_argument("sensitivities are not propagated through a sampled controller");
  }
  // Sample instants: period_start + j * dt, j = 1 .. samples_per_period (the
  // last one is period_end itself, so the grid never drifts from the period).
  const int samples_per_period =
      sampled ? std::max(1, static_cast<int>(std::lround(period / sampled->sample_time()))) : 0;
  int sample_in_period = 1;
  auto next_sample_time = [&]() {
    return sample_in_period >= samples_per_period
               ? period_end
               : period_start + sample_in_period * sampled->sample_time();
  };
  if (sampled) sampled->Sample(s.t, s.mode, &s.x);
  // Integrate to the next period end or sample instant, whichever is first.
  auto stop_time = [&]() { return sampled ? std::min(period_end, next_sample_time()) : period_end; };
  std::unique_ptr<CvodesIntegrator> integrator_memory;
  Eigen::MatrixXd sens = options.initial_sensitivities;
  try {
    integrator_memory =
        std::make_unique<CvodesIntegrator>(ode, integrator_options, s.t, s.x.data());
    if (ns > 0) integrator_memory->EnableSensitivities(ns, sens.data());
    const auto directions = GuardDirections(model_, s.mode);
    integrator_memory->SetRootDirections(directions.data());
    integrator_memory->SetStopTime(stop_time());
  } catch (const IntegratorError& e) {
    result.status = {SimulationOutcome::kIntegratorFailure, s.t, e.what()};
    return result;
  }
  CvodesIntegrator& integrator = *integrator_memory;
  const int nq = ode.NumQuadratures();
  std::vector<double> energy_before_reinit(nq, 0.0), energy(nq, 0.0), quad(nq, 0.0);
  bool stepped_since_reinit = false;  // CVodeGetQuad needs a step after (re)init
  auto cumulative_energy = [&]() -> const double* {
    if (nq == 0) return nullptr;
    if (stepped_since_reinit) {
      integrator.Quadratures(quad.data());
    } else {
      std::fill(quad.begin(), quad.end(), 0.0);
    }
    for (int i = 0; i < nq; ++i) energy[i] = energy_before_reinit[i] + quad[i];
    return energy.data();
  };
  // `same_rhs`: a controller sample changed held set-points only (same mode,
  // same right-hand side), so the last Jacobian may seed the Newton matrix.
  auto restart = [&](bool same_rhs) {
    cumulative_energy();
    energy_before_reinit = energy;
    NormaliseQuaternion(model_, s.x.data());
    ode.set_mode(s.mode);
    integrator.Reinit(s.t, s.x.data(), ns > 0 ? sens.data() : nullptr, same_rhs);
    stepped_since_reinit = false;
    const auto directions = GuardDirections(model_, s.mode);
    integrator.SetRootDirections(directions.data());
  };
  int period_index = 0;
  int events_this_period = 0;
  long steps_this_period = 0;
  int periods_without_hand_contact = 0;
  bool hand_contact_this_period = s.mode.finger;
  auto finish = [&](SimulationOutcome outcome, const std::string& message) {
    result.status = {outcome, s.t, message};
  };
  if (observer) observer->OnPeriodStart(0, s, cumulative_energy());

  try {
    while (true) {
      if (clock.Seconds() > options.max_wall_time_s) {
        finish(SimulationOutcome::kTimeLimit,
               "wall-clock limit of " + FormatNumber(options.max_wall_time_s) + " s reached");
        break;
      }
      const double t_begin = integrator.time();
      if (++steps_this_period > solver_.max_steps_per_period) {
        finish(SimulationOutcome::kIntegratorFailure,
               "more than " + std::to_string(solver_.max_steps_per_period) +
                   " integration steps in one period near t = " + FormatNumber(s.t) + " s");
        break;
      }
      const double t_stop = stop_time();
      const auto step = integrator.Step(t_stop);
      stepped_since_reinit = true;
      s.t = integrator.time();
      s.x.assign(integrator.state(), integrator.state() + s.x.size());
      // Steps are projected onto |q| = 1 by CVODES; states interpolated to a
      // root are not, so they are normalised here (and at every restart).
      NormaliseQuaternion(model_, s.x.data());
      if (observer) {
        observer->OnStep(t_begin, s.t, s.mode, s.x.data(), integrator, cumulative_energy());
      }

      bool terminated = false;
      if (step == CvodesIntegrator::StepResult::kRoot) {
        ScopedTimer event_timer(options.profile ? &result.profile.events : nullptr, 0.0);
        const std::vector<int> found = integrator.RootsFound();
        bool changed = false;
        if (ns > 0) integrator.Sensitivities(sens.data());
        for (int g = 0; g < kNumGuards && !terminated; ++g) {
          if (found[g] == 0) continue;
          const ContactMode before = s.mode;
          const std::vector<double> x_minus = s.x;
          const EventOutcome out =
              ApplyGuard(model_, static_cast<Guard>(g), found[g], s.t, &s.mode, &s.x);
          if (!out.applies) continue;
          const bool mode_changed = s.mode != before;
          if (ns > 0 && mode_changed) {
            const SaltationTerms salt =
                ComputeSaltation(model_, static_cast<Guard>(g), s.t, x_minus, before, s.x, s.mode);
            sens = salt.Matrix() * sens;
            for (int k = 0; k < np; ++k) {
              const double dg_dp =
                  parameters->GuardDerivative(k, before, static_cast<Guard>(g), s.t, x_minus.data());
              sens.col(ns - np + k) += salt.jump * (dg_dp / salt.rate);
            }
          }
          changed = changed || mode_changed;
          if (mode_changed) {
            ++events_this_period;
            if (s.mode.finger) hand_contact_this_period = true;
          }
          if (observer) {
            EventRecord e{s.t, static_cast<Guard>(g), found[g], out.action, out.at_finger,
                          before, s.mode, s.x};
            observer->OnEvent(e);
          }
          if (out.terminate) {
            finish(SimulationOutcome::kBallLost, out.message);
            terminated = true;
          }
          if (options.stop_at_section && options.stop_at_section->guard == static_cast<Guard>(g) &&
              options.stop_at_section->action == out.action && s.t > t0) {
            result.reached_section = true;
          }
        }
        if (terminated) break;
        if (result.reached_section) {
          // The remaining guards of this root were applied above (table
          // order); `sens` already holds their saltation matrices.
          finish(SimulationOutcome::kCompleted, "");
          break;
        }
        if (events_this_period > solver_.max_events_per_period) {
          finish(SimulationOutcome::kEventChatter,
                 "more than " + std::to_string(solver_.max_events_per_period) +
                     " contact events in one period (Zeno-like chatter) near t = " +
                     FormatNumber(s.t) + " s");
          break;
        }
        if (changed) {
          restart(false);
          integrator.SetStopTime(stop_time());
        }
      }
      const bool at_stop = step == CvodesIntegrator::StepResult::kStopTime || s.t >= t_stop;
      if (at_stop && t_stop >= period_end) {
        ++period_index;
        result.periods_completed = period_index;
        periods_without_hand_contact = hand_contact_this_period ? 0 : periods_without_hand_contact + 1;
        if (period_index >= options.periods) {
          if (options.stop_at_section) {
            finish(SimulationOutcome::kSectionNotReached,
                   "no crossing of the section (guard " + ToString(options.stop_at_section->guard) +
                       ", " + ToString(options.stop_at_section->action) + ") within " +
                       std::to_string(options.periods) + " periods");
          } else {
            finish(SimulationOutcome::kCompleted, "");
          }
          break;
        }
        if (periods_without_hand_contact >= options.max_periods_without_hand_contact) {
          finish(SimulationOutcome::kBallLost,
                 "no finger contact for " + std::to_string(periods_without_hand_contact) +
                     " periods: the ball no longer reaches the hand");
          break;
        }
        if (observer) observer->OnPeriodStart(period_index, s, cumulative_energy());
        events_this_period = 0;
        steps_this_period = 0;
        hand_contact_this_period = s.mode.finger;
        period_start = period_end;
        period_end = t0 + (period_index + 1) * period;
        if (!sampled) integrator.SetStopTime(period_end);
      }
      if (sampled && at_stop) {
        // A sample instant (possibly the period end just passed): the
        // controller measures, then its new held set-points restart CVODES.
        ScopedTimer sample_timer(options.profile ? &result.profile.samples : nullptr, 0.0);
        sampled->Sample(s.t, s.mode, &s.x);
        sample_in_period = sample_in_period >= samples_per_period ? 1 : sample_in_period + 1;
        restart(true);
        integrator.SetStopTime(stop_time());
      }
    }
  } catch (const IntegratorError& e) {
    finish(SimulationOutcome::kIntegratorFailure, e.what());
  }
  cumulative_energy();
  result.energy = energy;
  if (ns > 0) {
    // At a section stop `sens` is already the root's, mapped through that
    // event's saltation; the integrator still holds the value before it.
    if (stepped_since_reinit && !result.reached_section) integrator.Sensitivities(sens.data());
    result.sensitivities = sens;
  }
  result.stats = integrator.stats();
  if (options.profile) {
    result.profile.integrator = *integrator.profile();
    result.profile.steps = result.stats.steps;
    result.profile.run.seconds = clock.Seconds();
    result.profile.run.calls = 1;
  }
  if (observer) observer->OnFinish(s, result.status, nq ? energy.data() : nullptr);
  return result;
}

}  // namespace dribble
