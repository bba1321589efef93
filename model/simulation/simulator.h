#pragma once
/// Hybrid simulation: an integrator back-end (ARKODE ERKStep or CVODES)
/// between events, the loop's own watch of the guards, mode switches and
/// resets at events, per-period bookkeeping, typed outcome. The loop itself
/// is SimulationRun (simulation_run.h).
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/simulation/guard_watch.h"
#include "model/simulation/integrator.h"
#include "model/simulation/sampled_system.h"
#include "model/simulation/solver_params.h"
#include "model/system/contact_mode.h"
#include "model/system/dribble_model.h"
#include "model/system/guards.h"
#include "model/system/model_params.h"
#include "model/system/parameter_family.h"

namespace dribble {

/// State of the hybrid system: time, continuous state, discrete mode.
struct HybridState {
  double t = 0.0;
  std::vector<double> x;
  ContactMode mode;
};

enum class SimulationOutcome {
  kCompleted,          ///< all requested periods simulated
  kBallLost,           ///< ball left the hand's reach (see message)
  kIntegratorFailure,  ///< the integrator failed; message holds its report
  kEventChatter,       ///< too many events in one period (Zeno-like contact)
  kTimeLimit,          ///< wall-clock limit reached
  kSectionNotReached,  ///< SimulationOptions::stop_at_section: no crossing within `periods`
  /// A guard crossed at zero speed: the event's saltation matrix is
  /// undefined, so sensitivities cannot pass it (a tangential touch).
  kGrazing,
  /// The run came back to its section in another contact mode than it left
  /// in: the section sits on an event (the return map's check).
  kSectionModeMismatch,
  /// The start lies outside the model: the ball pressed into the hand at the
  /// finger clamp, or deep in the floor.
  kInvalidStart,
  /// SimulationOptions::stop_requested asked the run to stop (Ctrl-C).
  kInterrupted,
};
inline constexpr EnumName<SimulationOutcome> kSimulationOutcomeNames[] = {
    {SimulationOutcome::kCompleted, "completed"},
    {SimulationOutcome::kBallLost, "ball_lost"},
    {SimulationOutcome::kIntegratorFailure, "integrator_failure"},
    {SimulationOutcome::kEventChatter, "event_chatter"},
    {SimulationOutcome::kTimeLimit, "time_limit"},
    {SimulationOutcome::kSectionNotReached, "section_not_reached"},
    {SimulationOutcome::kGrazing, "grazing"},
    {SimulationOutcome::kSectionModeMismatch, "section_mode_mismatch"},
    {SimulationOutcome::kInvalidStart, "invalid_start"},
    {SimulationOutcome::kInterrupted, "interrupted"}};
inline std::string ToString(SimulationOutcome o) { return NameOf(kSimulationOutcomeNames, o); }

struct SimulationStatus {
  SimulationOutcome outcome = SimulationOutcome::kCompleted;
  double t = 0.0;       ///< simulated time when the run ended [s]
  std::string message;  ///< human-readable reason
  bool ok() const { return outcome == SimulationOutcome::kCompleted; }
};

struct EventRecord {
  double t = 0.0;
  Guard guard = Guard::kApex;
  int direction = 0;  ///< +1 rising, -1 falling
  EventAction action = EventAction::kApex;
  bool at_finger = false;  ///< the contact concerned is the finger (else the floor)
  ContactMode mode_before, mode_after;
  std::vector<double> state;  ///< continuous state after the reset
};

/// A Poincaré event section for the run to end at (the return map's event
/// sections, model/event_section.h): the first crossing of `guard` that is
/// applied with `action` after the start. The start itself lies on the
/// section (g = 0 there); the guard watch does not count a guard that is
/// exactly zero at a start as a crossing, so the start is not found again.
struct SectionStop {
  Guard guard = Guard::kApex;
  EventAction action = EventAction::kApex;
};

/// Options of one simulation run (the study's "simulate" section).
struct SimulationOptions {
  int periods = 20;                ///< hand periods to simulate, >= 1
  double max_wall_time_s = 600.0;  ///< wall-clock limit [s], > 0
  /// No finger contact for this many whole periods means the ball is lost
  /// (it rests on the floor or bounces below the hand). >= 1
  int max_periods_without_hand_contact = 3;
  bool energy_quadratures = true;  ///< integrate the energy balance terms
  /// Time the integrator's callbacks and the event handling
  /// (SimulationResult::profile); costs two clock reads per callback.
  bool profile = false;
};

/// Field names as in the study's "simulate" section ("cycles" = periods).
ValidationReport Validate(const SimulationOptions& options);

class SimulationObserver;

/// The contact mode a run starts in.
enum class StartMode {
  kRecompute,  ///< from the start's state (DribbleModel::ModeAt), the default
  /// The caller's: a start on a section that sits on a guard (d_H = 0 on the
  /// touch-down section, where ModeAt would call the finger open).
  kAsGiven,
};

/// What a caller plugs into one run, apart from the settings a user gives
/// (SimulationOptions): who watches it, sensitivities, a closed loop, where
/// it stops. The pointers are nullable and not owned; a default RunWiring
/// is a plain run.
struct RunWiring {
  SimulationObserver* observer = nullptr;  ///< receives the run as it goes
  StartMode start_mode = StartMode::kRecompute;
  /// Forward sensitivities: initial values dx(t0)/dy (n x ns); empty = none.
  /// Propagated through every event by its saltation matrix.
  Eigen::MatrixXd initial_sensitivities;
  /// Parameter directions (built on this simulator's model): the last
  /// parameters->size() columns of initial_sensitivities are dx/dp_k
  /// (usually zero at t0), integrated with the df/dp_k forcing and the
  /// guards' dg/dp_k at events.
  const ParameterFamily* parameters = nullptr;
  /// Closed loop: called at t0 and every sample instant after it. Not
  /// combined with sensitivities (the controller's step is not
  /// differentiated; closed-loop monodromies are finite differences).
  SampledSystem* sampled = nullptr;
  /// Closed loop: solve the hand servo exactly between samples, so the
  /// integrator goes on through them, and step over the samples while the
  /// ball is off the finger (servo_track.h; the default). false: the
  /// reference it is tested against, the servo integrated with the plant
  /// and the integrator restarted at every sample (about 13x slower with
  /// CVODES in 6-DoF).
  bool exact_servo = true;
  /// End the run (kCompleted) at the first crossing of this section, after
  /// that event's reset and saltation; kSectionNotReached when `periods`
  /// periods pass without one.
  std::optional<SectionStop> stop_at_section;
  /// Polled before every integrator step (empty: never); true ends the run
  /// as kInterrupted. How a caller's Ctrl-C reaches a long run.
  std::function<bool()> stop_requested;
};

/// A run from a start whose mode the caller gives, watched by `observer`.
inline RunWiring StartModeAsGiven(SimulationObserver* observer = nullptr) {
  RunWiring wiring;
  wiring.observer = observer;
  wiring.start_mode = StartMode::kAsGiven;
  return wiring;
}

/// Receives the simulation as it runs (trajectory recording, metrics).
class SimulationObserver {
 public:
  virtual ~SimulationObserver() = default;
  /// After each accepted internal step, or each piece of it between
  /// controller samples, (t_begin, t_end] in `mode`. `interpolant` gives the
  /// state anywhere in that interval. `energy` holds the cumulative energy
  /// quadratures at t_end (or nullptr). `x_end` is the state at t_end with
  /// its quaternion normalised.
  virtual void OnStep(double /*t_begin*/, double /*t_end*/, const ContactMode& /*mode*/,
                      const double* /*x_end*/, const StepInterpolant& /*interpolant*/,
                      const double* /*energy*/) {}
  virtual void OnEvent(const EventRecord& /*event*/) {}
  /// At the start of period `index` (0 = start of the run) with the state there.
  virtual void OnPeriodStart(int /*index*/, const HybridState& /*state*/,
                             const double* /*energy*/) {}
  virtual void OnFinish(const HybridState& /*state*/, const SimulationStatus& /*status*/,
                        const double* /*energy*/) {}
};

/// Where a run's time went (SimulationOptions::profile).
struct SimulationProfile {
  IntegratorProfile integrator;  ///< inside the back-end, by callback
  TimedCategory events;          ///< guard actions, saltation matrices, restarts
  TimedCategory samples;         ///< closed loop: controller sample and restart
  TimedCategory run;             ///< the whole Run: the rest is the simulator's loop
  long steps = 0;                ///< integrator steps
  /// The simulator's own work: CVODES set-up and teardown, sensitivity
  /// initialisation, step bookkeeping, observers (metrics), stop times.
  double loop_seconds() const {
    return run.seconds - integrator.cvode.seconds - events.seconds - samples.seconds -
           integrator.clock_overhead_s * static_cast<double>(integrator.cvode.calls);
  }
  SimulationProfile& operator+=(const SimulationProfile& o);
};

struct SimulationResult {
  SimulationStatus status;
  HybridState final_state;
  int periods_completed = 0;
  IntegratorStats stats;
  IntegrationMethod method = IntegrationMethod::kErk;  ///< the back-end used (never kAuto)
  long guard_evaluations = 0;  ///< guard-table evaluations of the loop's watch
  std::vector<double> energy;  ///< cumulative energy quadratures (kNumEnergyQuadratures)
  /// dx(t_end)/dy when requested (n x ns). With `erk` the attitude rows
  /// (6-DoF quaternion, 3-DoF angle) are zero: no other entry depends on a
  /// homogeneous sphere's attitude, so they are not integrated
  /// (HybridOde::SensitivityRows); CVODES integrates them.
  Eigen::MatrixXd sensitivities;
  bool reached_section = false;  ///< the run ended at SimulationOptions::stop_at_section
  SimulationProfile profile;     ///< when SimulationOptions::profile
};

/// Runs simulations of one model; each Run owns its integrator's workspace.
/// Not shareable between threads (one simulator per thread).
class HybridSimulator {
 public:
  HybridSimulator(const DribbleModel& model, const SolverParams& solver);
  HybridSimulator(DribbleModel&&, const SolverParams&) = delete;  // keeps a reference
  ~HybridSimulator();

  /// Simulates from `start` (its mode recomputed), watched by `observer`.
  SimulationResult Run(HybridState start, const SimulationOptions& options,
                       SimulationObserver* observer = nullptr);
  /// Simulates from `start` with what `wiring` plugs in.
  SimulationResult Run(HybridState start, const SimulationOptions& options,
                       const RunWiring& wiring);

  const DribbleModel& model() const { return model_; }

 private:
  const DribbleModel& model_;
  SolverParams solver_;
};

/// Starting hybrid state for an initial condition.
HybridState MakeHybridState(const DribbleModel& model, const InitialState& initial);

}  // namespace dribble
