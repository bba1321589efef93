#pragma once
/// The stroboscopic return map P: y(t0) -> y(t0 + T) of the hand-driven
/// (T-periodic) system, its Jacobian (the monodromy matrix) by forward
/// sensitivities through every event, or by central finite differences.
///
/// The map's state y is the reduced state: the integrator state without
///  - the attitude (6-DoF quaternion, 3-DoF angle): a homogeneous sphere's
///    forces do not depend on it, so it cannot affect the cycle, and the
///    4-component quaternion would add a meaningless norm direction;
///  - the bristle states of contacts that are open at the section: they are
///    reset to zero at every touch-down and lift-off, so they are 0 there and
///    would only add zero multipliers.
///
/// In closed loop (model.controller.enabled) the map's state is the plant's
/// reduced state followed by the controller's continuous state (filters,
/// observers, integrators, held command: Controller::kStateSize entries);
/// the monodromy is then always by central differences (the controller's
/// step is not differentiated), and the sensor noise restarts from its seed
/// in every evaluation, so the map is a deterministic function.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/control/closed_loop.h"
#include "model/dribble_model.h"
#include "model/period_metrics.h"
#include "model/simulator.h"

namespace dribble {

enum class MonodromyMethod { kSensitivity, kFiniteDifference };
std::string ToString(MonodromyMethod method);
/// Throws std::invalid_argument for a name other than "sensitivity" or "fd".
MonodromyMethod MonodromyMethodFromString(const std::string& name);

struct ReturnMapOptions {
  double section_time = 0.0;  ///< t0 [s]: the section is t = t0 + k T
  MonodromyMethod method = MonodromyMethod::kSensitivity;
  /// Central-difference step as a fraction of max(|y_i|, 1) (0: derived from
  /// rtol as rtol^(1/3), balancing truncation h^2 and integration error rtol/h).
  double fd_relative_step = 0.0;
  /// Accumulate where the time goes (ReturnMap::profile); benchmarks only.
  bool profile = false;
};

/// Result of one application of the map.
struct MapEvaluation {
  SimulationStatus status;
  Eigen::VectorXd image;       ///< P(y)
  Eigen::MatrixXd monodromy;   ///< dP/dy (when requested)
  Eigen::MatrixXd parameter_jacobian;  ///< dP/dp_k, one column per direction (EvaluateWithParameters)
  PeriodMetrics metrics;       ///< of the period simulated
  ContactMode mode_at_section;
  bool ok() const { return status.ok(); }
};

/// Owns a simulator (its CVODES workspace): one ReturnMap per thread.
class ReturnMap {
 public:
  /// `reference` supplies the coordinates that are not map coordinates and,
  /// through its mode at t0, which bristle states are removed.
  ReturnMap(const DribbleModel& model, const SolverParams& solver, const ReturnMapOptions& options,
            const std::vector<double>& reference);
  ~ReturnMap();

  const DribbleModel& model() const { return model_; }
  const ReturnMapOptions& options() const { return options_; }
  const SolverParams& solver() const { return solver_; }
  int dimension() const { return static_cast<int>(coordinates_.size()) + controller_dimension(); }
  /// Closed loop: the controller's entries at the end of the map's state.
  bool closed_loop() const { return closed_loop_ != nullptr; }
  int controller_dimension() const { return closed_loop_ ? Controller::kStateSize : 0; }
  /// The method actually used (closed loop: always finite differences).
  MonodromyMethod monodromy_method() const;
  /// Indices of the plant's map coordinates in the integrator state.
  const std::vector<int>& coordinates() const { return coordinates_; }
  std::vector<std::string> coordinate_names() const;

  /// Map state of plant state x (closed loop: with the controller's state as
  /// it was started at the section from the reference).
  Eigen::VectorXd Reduce(const std::vector<double>& x) const;
  /// Plant state of map state y (the controller's entries are not used).
  std::vector<double> Expand(const Eigen::VectorXd& y) const;

  /// P(y), optionally with the monodromy and the period's metrics (these cost
  /// extra work at every step); never throws for a failed run (the status
  /// says why).
  MapEvaluation Evaluate(const Eigen::VectorXd& y, bool with_monodromy,
                         bool with_metrics = false);
  /// P(y), its monodromy and dP/dp for the parameter directions (built on
  /// this map's model), all by forward sensitivities in one integration.
  /// Throws std::invalid_argument in closed loop or with the fd method.
  MapEvaluation EvaluateWithParameters(const Eigen::VectorXd& y,
                                       const ParameterFamily& parameters);
  /// y after `periods` applications, each state recorded (front = y).
  std::vector<Eigen::VectorXd> Iterate(const Eigen::VectorXd& y, int periods,
                                       SimulationStatus* status);
  /// Summed over every simulation since construction or the last reset
  /// (ReturnMapOptions::profile; all zero otherwise).
  const SimulationProfile& profile() const { return profile_; }
  void ResetProfile() { profile_ = SimulationProfile{}; }

 private:
  MapEvaluation Simulate(const Eigen::VectorXd& y, int periods, bool sensitivities,
                         bool metrics, std::vector<Eigen::VectorXd>* trajectory,
                         const ParameterFamily* parameters = nullptr);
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
  std::unique_ptr<ClosedLoop> closed_loop_;
  Eigen::VectorXd reference_controller_state_;
  std::pair<bool, bool> reference_controller_mode_{false, false};
  SimulationProfile profile_;
};

}  // namespace dribble
