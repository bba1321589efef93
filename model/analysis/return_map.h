#pragma once
/// The return map of the hand-driven (T-periodic) system and its Jacobian
/// (the monodromy matrix) by forward sensitivities through every event, or
/// by central finite differences. Two kinds of Poincare section
/// (ReturnMapOptions::section):
///  - time (default): the stroboscopic map P: y(t0) -> y(t0 + T);
///  - an event section (ball apex, finger touch-down; event_section.h): from
///    a point on Sigma = {g(t, x) = 0} to the next crossing of Sigma. The
///    system is non-autonomous, so the map carries the hand phase (crossing
///    time mod T, "hand_phase_time") as a coordinate, and drops the one state
///    coordinate that Sigma fixes (v_z at the apex, z at the touch-down).
///
/// The map's state y is the reduced state: the integrator state without
///  - the attitude (6-DoF quaternion, 3-DoF angle): a homogeneous sphere's
///    forces do not depend on it, so it cannot affect the cycle, and the
///    4-component quaternion would add a meaningless norm direction;
///  - the bristle states of contacts that are open at the section: they are
///    reset to zero at every touch-down and lift-off, so they are 0 there and
///    would only add zero multipliers (at the touch-down section also the
///    finger's, which that crossing has just reset);
/// (event sections: followed by hand_phase_time).
///
/// In closed loop (model.controller.enabled) the map's state is the plant's
/// reduced state followed by the controller's continuous state (filters,
/// observers, integrators, held command: Controller::kStateSize entries);
/// the monodromy is then always by central differences (the controller's
/// step is not differentiated), and the sensor noise restarts from its seed
/// in every evaluation, so the map is a deterministic function. The closed
/// loop has the time section only.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/analysis/event_section.h"
#include "model/control/closed_loop.h"
#include "model/core/enum_names.h"
#include "model/simulation/period_metrics.h"
#include "model/simulation/simulator.h"
#include "model/system/dribble_model.h"

namespace dribble {

enum class MonodromyMethod { kSensitivity, kFiniteDifference };
inline constexpr EnumName<MonodromyMethod> kMonodromyMethodNames[] = {
    {MonodromyMethod::kSensitivity, "sensitivity"},
    {MonodromyMethod::kFiniteDifference, "fd"},
};
inline std::string ToString(MonodromyMethod method) {
  return NameOf(kMonodromyMethodNames, method);
}
/// Throws std::invalid_argument for a name other than "sensitivity" or "fd".
inline MonodromyMethod MonodromyMethodFromString(const std::string& name) {
  return ValueNamedOrThrow(kMonodromyMethodNames, name, "monodromy method");
}

struct ReturnMapOptions {
  /// Time section: t0 [s], the section is t = t0 + k T. Event sections: the
  /// time of the reference state, from which the first crossing is sought.
  double section_time = 0.0;
  PoincareSection section = PoincareSection::kTime;
  /// Event sections: hand periods simulated in search of the next crossing
  /// before the map fails with SimulationOutcome::kSectionNotReached, >= 1.
  int max_periods_to_section = 3;
  MonodromyMethod method = MonodromyMethod::kSensitivity;
  /// Central-difference step as a fraction of max(|y_i|, 1) (0: derived from
  /// rtol as rtol^(1/3), balancing truncation h^2 and integration error rtol/h;
  /// event sections rtol^(1/3) / 100, their maps bend more: docs/model.md 8.9).
  double fd_relative_step = 0.0;
  /// Accumulate where the time goes (ReturnMap::profile); benchmarks only.
  bool profile = false;
  /// Called after each column of a finite-difference monodromy with the
  /// columns done and the map's dimension (each column is two period
  /// simulations: 114 in the 3-DoF closed loop); empty: not called. For a
  /// caller's progress report; called on the thread evaluating the map.
  std::function<void(int done, int total)> fd_progress;
  /// Polled before every integrator step of the map's simulations (empty:
  /// never); true ends them as kInterrupted, so a caller's Ctrl-C stops an
  /// orbit search within one step.
  std::function<bool()> stop_requested;
};

/// The ranges of the options a study sets ("max_periods_to_section",
/// "fd_relative_step"), for the documentation and the schema.
std::vector<NamedRange> ReturnMapOptionRanges();
/// Every rule of the options, each problem at its field's name; the
/// ReturnMap constructor throws InvalidParameters with this report.
ValidationReport Validate(const ReturnMapOptions& options);

/// Result of one application of the map.
struct MapEvaluation {
  SimulationStatus status;
  Eigen::VectorXd image;      ///< P(y)
  Eigen::MatrixXd monodromy;  ///< dP/dy (when requested)
  /// dP/dp_k, one column per direction (EvaluateWithParameters)
  Eigen::MatrixXd parameter_jacobian;
  PeriodMetrics metrics;  ///< of the period simulated
  ContactMode mode_at_section;
  bool ok() const { return status.ok(); }
};

/// How many one-period integrations a ReturnMap has run, by kind: what a
/// Newton solve costs does not show in its iteration count (a map with
/// forward sensitivities costs several plain ones in 6-DoF).
struct MapCounts {
  int with_sensitivities = 0;  ///< carrying forward sensitivities (monodromy)
  /// The state alone: trials, finite-difference columns, event sections'
  /// metrics runs, and each period of Iterate.
  int plain = 0;
};

/// What a map evaluation computes besides P(y); each costs extra work at
/// every step.
struct MapOutputs {
  bool monodromy = false;  ///< dP/dy (sensitivities or differences, the map's method)
  bool metrics = false;    ///< the period's metrics (PeriodMetrics)
  static MapOutputs Monodromy() { return {true, false}; }
  static MapOutputs Metrics() { return {false, true}; }
  static MapOutputs MonodromyAndMetrics() { return {true, true}; }
};

/// Owns a simulator (its CVODES workspace): one ReturnMap per thread.
class ReturnMap {
 public:
  /// `reference` (the state at options.section_time) supplies the
  /// coordinates that are not map coordinates and, through its mode at t0,
  /// which bristle states are removed. Event sections: the reference's first
  /// crossing of the section is simulated here and plays that role (its mode
  /// is the section's mode); throws std::runtime_error if there is none
  /// within max_periods_to_section, std::invalid_argument in closed loop.
  ReturnMap(const DribbleModel& model, const SolverParams& solver, const ReturnMapOptions& options,
            const std::vector<double>& reference);
  ReturnMap(DribbleModel&&, const SolverParams&, const ReturnMapOptions&,
            const std::vector<double>&) = delete;  // keeps a reference: no temporaries
  ~ReturnMap();

  const DribbleModel& model() const { return model_; }
  const ReturnMapOptions& options() const { return options_; }
  const SolverParams& solver() const { return solver_; }
  int dimension() const {
    return static_cast<int>(coordinates_.size()) + phase_dimension() + controller_dimension();
  }
  PoincareSection section() const { return options_.section; }
  /// Event sections: 1 (the hand_phase_time coordinate after the plant's).
  int phase_dimension() const { return event_section_ ? 1 : 0; }
  /// Closed loop: the controller's entries at the end of the map's state.
  bool closed_loop() const { return closed_loop_ != nullptr; }
  int controller_dimension() const { return closed_loop_ ? Controller::kStateSize : 0; }
  /// The method actually used (closed loop: always finite differences).
  MonodromyMethod monodromy_method() const;
  /// Indices of the plant's map coordinates in the integrator state.
  const std::vector<int>& coordinates() const { return coordinates_; }
  std::vector<std::string> coordinate_names() const;

  /// Map state of plant state x (closed loop: with the controller's state as
  /// it was started at the section from the reference). Time section only
  /// (a point of an event section needs its time): std::logic_error otherwise.
  Eigen::VectorXd Reduce(const std::vector<double>& x) const;
  /// Plant state of map state y (the controller's entries are not used; event
  /// sections: placed on the section at the time hand_phase_time).
  std::vector<double> Expand(const Eigen::VectorXd& y) const;
  /// The map state of the reference: Reduce(reference) for the time section,
  /// the reference's first crossing for an event section. Newton's default guess.
  Eigen::VectorXd StartPoint() const;

  /// P(y), with the outputs asked for; never throws for a failed run (the
  /// status says why).
  MapEvaluation Evaluate(const Eigen::VectorXd& y, MapOutputs outputs = {});
  /// P(y), its monodromy and dP/dp for the parameter directions (built on
  /// this map's model), all by forward sensitivities in one integration.
  /// Throws std::invalid_argument in closed loop, on an event section or with
  /// the fd method.
  MapEvaluation EvaluateWithParameters(const Eigen::VectorXd& y, const ParameterFamily& parameters);
  /// y after `periods` applications, each state recorded (front = y).
  std::vector<Eigen::VectorXd> Iterate(const Eigen::VectorXd& y, int periods,
                                       SimulationStatus* status);
  /// Summed over every simulation since construction or the last reset
  /// (ReturnMapOptions::profile; all zero otherwise).
  const SimulationProfile& profile() const { return profile_; }
  void ResetProfile() { profile_ = SimulationProfile{}; }
  /// Since construction or the last reset (the constructor's own search for
  /// an event section's reference crossing is not counted).
  const MapCounts& counts() const { return counts_; }
  void ResetCounts() { counts_ = MapCounts{}; }

 private:
  MapEvaluation Simulate(const Eigen::VectorXd& y, int periods, bool sensitivities, bool metrics,
                         std::vector<Eigen::VectorXd>* trajectory,
                         const ParameterFamily* parameters = nullptr);
  // Runs the simulator from `start` with `wiring` (MapWiring's) into *r; false, with
  // out->status saying why, for a failed run or one that ends in another
  // contact mode than the section's.
  bool RunAndCheck(const HybridState& start, const SimulationOptions& options,
                   const RunWiring& wiring, SimulationResult* r, MapEvaluation* out);
  // What every run of the map plugs in: its start mode as given (the
  // section's), the stop request.
  RunWiring MapWiring() const;
  // Event sections: from y on the section to the next crossing.
  MapEvaluation SimulateToSection(const Eigen::VectorXd& y, bool sensitivities);
  // Event sections: the metrics of one hand period from y on the section.
  PeriodMetrics MetricsOfPeriodFrom(const Eigen::VectorXd& y, SimulationStatus* status);
  // Event sections: the point of the section of map state y, and back.
  HybridState ExpandOnSection(const Eigen::VectorXd& y) const;
  Eigen::VectorXd ReduceOnSection(const HybridState& s) const;
  // Event sections: the simulation's settings for the run to the next
  // crossing, and the wiring that stops it there.
  SimulationOptions SectionRunOptions() const;
  RunWiring SectionWiring() const;
  // Plant coordinates of x and, in closed loop, the given controller state.
  Eigen::VectorXd Compose(const std::vector<double>& x, const Eigen::VectorXd& controller) const;
  Eigen::VectorXd CurrentControllerState() const;

  const DribbleModel& model_;
  SolverParams solver_;
  ReturnMapOptions options_;
  std::vector<double> reference_;
  ContactMode reference_mode_;
  std::vector<int> coordinates_;
  HybridSimulator simulator_;
  std::unique_ptr<EventSection> event_section_;  // null: the time section
  HybridState section_reference_;                // event sections: first crossing of the reference
  std::unique_ptr<ClosedLoop> closed_loop_;
  Eigen::VectorXd reference_controller_state_;
  std::pair<bool, bool> reference_controller_mode_{false, false};
  SimulationProfile profile_;
  MapCounts counts_;
};

}  // namespace dribble
