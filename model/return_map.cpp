#include "model/return_map.h"

#include <cmath>
#include <stdexcept>

namespace dribble {

std::string ToString(MonodromyMethod method) {
  return method == MonodromyMethod::kFiniteDifference ? "fd" : "sensitivity";
}

MonodromyMethod MonodromyMethodFromString(const std::string& name) {
  if (name == "sensitivity") return MonodromyMethod::kSensitivity;
  if (name == "fd") return MonodromyMethod::kFiniteDifference;
  throw std::invalid_argument("unknown monodromy method '" + name +
                              "' (expected sensitivity or fd)");
}

ReturnMap::ReturnMap(const DribbleModel& model, const SolverParams& solver,
                     const ReturnMapOptions& options, const std::vector<double>& reference)
    : model_(model),
      solver_(solver),
      options_(options),
      reference_(reference),
      simulator_(model, solver) {
  const StateLayout& L = model.layout();
  if (static_cast<int>(reference.size()) != L.size) {
    throw std::invalid_argument("reference state has the wrong size");
  }
  reference_mode_ = model.ModeAt(options.section_time, reference);
  std::vector<bool> removed(L.size, false);
  for (int i : L.quaternion) {
    if (i >= 0) removed[i] = true;
  }
  if (L.angle_x >= 0) removed[L.angle_x] = true;
  if (!reference_mode_.floor) {
    for (int i : L.floor_bristle) {
      if (i >= 0) removed[i] = true;
    }
  }
  if (!reference_mode_.finger) {
    for (int i : L.finger_bristle) {
      if (i >= 0) removed[i] = true;
    }
  }
  for (int i = 0; i < L.size; ++i) {
    if (!removed[i]) coordinates_.push_back(i);
  }
  if (model.params().controller.enabled) {
    closed_loop_ = std::make_unique<ClosedLoop>(model);
    closed_loop_->Reset(options.section_time, reference, reference_mode_);
    reference_controller_state_ = CurrentControllerState();
    reference_controller_mode_ = closed_loop_->controller().mode();
  }
}

ReturnMap::~ReturnMap() = default;

MonodromyMethod ReturnMap::monodromy_method() const {
  return closed_loop_ ? MonodromyMethod::kFiniteDifference : options_.method;
}

Eigen::VectorXd ReturnMap::CurrentControllerState() const {
  Eigen::VectorXd state(controller_dimension());
  if (closed_loop_) closed_loop_->controller().GetState(state.data());
  return state;
}

Eigen::VectorXd ReturnMap::Compose(const std::vector<double>& x,
                                   const Eigen::VectorXd& controller) const {
  const int plant = static_cast<int>(coordinates_.size());
  Eigen::VectorXd y(dimension());
  for (int k = 0; k < plant; ++k) y[k] = x[coordinates_[k]];
  y.tail(controller_dimension()) = controller;
  return y;
}

std::vector<std::string> ReturnMap::coordinate_names() const {
  std::vector<std::string> names;
  for (int i : coordinates_) names.push_back(model_.layout().names[i]);
  for (int i = 0; i < controller_dimension(); ++i) {
    names.push_back(std::string("controller.") + Controller::StateName(i));
  }
  return names;
}

Eigen::VectorXd ReturnMap::Reduce(const std::vector<double>& x) const {
  return Compose(x, reference_controller_state_);
}

std::vector<double> ReturnMap::Expand(const Eigen::VectorXd& y) const {
  if (y.size() != dimension()) {
    throw std::invalid_argument("return-map state needs " + std::to_string(dimension()) +
                                " entries, got " + std::to_string(y.size()));
  }
  std::vector<double> x = reference_;
  const StateLayout& L = model_.layout();
  // Removed bristles of open contacts are zero by the reset rule.
  for (int i : {L.floor_bristle[0], L.floor_bristle[1], L.finger_bristle[0], L.finger_bristle[1]}) {
    if (i >= 0) x[i] = 0.0;
  }
  for (std::size_t k = 0; k < coordinates_.size(); ++k) x[coordinates_[k]] = y[k];
  return x;
}

MapEvaluation ReturnMap::Simulate(const Eigen::VectorXd& y, int periods, bool sensitivities,
                                  bool metrics, std::vector<Eigen::VectorXd>* trajectory,
                                  const ParameterFamily* parameters) {
  MapEvaluation out;
  HybridState start;
  start.t = options_.section_time;
  start.x = Expand(y);
  start.mode = model_.ModeAt(start.t, start.x);
  out.mode_at_section = start.mode;
  if (start.mode != reference_mode_) {
    out.status = {SimulationOutcome::kIntegratorFailure, start.t,
                  "the state at the section is in contact mode '" + ToString(start.mode) +
                      "', the reference in '" + ToString(reference_mode_) +
                      "': the section sits on an event; choose poincare.section_time in flight"};
    return out;
  }
  SimulationOptions options;
  if (closed_loop_) {
    closed_loop_->controller().SetState(y.data() + coordinates_.size());
    closed_loop_->controller().set_mode(reference_controller_mode_);
    closed_loop_->sensor().Reseed();
    options.sampled = closed_loop_.get();
  }
  options.periods = periods;
  options.profile = options_.profile;
  options.energy_quadratures = metrics;
  options.max_periods_without_hand_contact = std::max(periods + 1, 3);
  if (sensitivities) {
    const int n = model_.layout().size;
    // Parameter columns start at zero: y(t0) does not depend on p.
    const int np = parameters ? parameters->size() : 0;
    options.initial_sensitivities = Eigen::MatrixXd::Zero(n, dimension() + np);
    for (int k = 0; k < dimension(); ++k) options.initial_sensitivities(coordinates_[k], k) = 1.0;
    options.parameters = parameters;
  }
  // Records the reduced state at every period boundary.
  struct Boundaries : public SimulationObserver {
    Boundaries(const ReturnMap& map, std::vector<Eigen::VectorXd>* states)
        : map_(map), states_(states) {}
    void OnPeriodStart(int, const HybridState& s, const double*) override {
      states_->push_back(map_.Compose(s.x, map_.CurrentControllerState()));
    }
    const ReturnMap& map_;
    std::vector<Eigen::VectorXd>* states_;
  } boundaries(*this, trajectory);
  PeriodMetricsRecorder recorder(model_);
  SimulationObserver* observer = metrics ? static_cast<SimulationObserver*>(&recorder)
                                 : trajectory ? static_cast<SimulationObserver*>(&boundaries)
                                              : nullptr;
  SimulationResult r;
  try {
    r = simulator_.Run(start, options, observer, false);
  } catch (const std::exception& e) {  // e.g. a grazing event (saltation undefined)
    out.status = {SimulationOutcome::kIntegratorFailure, start.t, e.what()};
    return out;
  }
  profile_ += r.profile;
  out.status = r.status;
  if (!r.status.ok()) return out;
  if (r.final_state.mode != reference_mode_) {
    out.status = {SimulationOutcome::kIntegratorFailure, r.final_state.t,
                  "the state returns to the section in contact mode '" +
                      ToString(r.final_state.mode) +
                      "': the section sits on an event; choose poincare.section_time in flight"};
    return out;
  }
  out.image = Compose(r.final_state.x, CurrentControllerState());
  if (trajectory) trajectory->push_back(out.image);
  if (!recorder.periods().empty()) out.metrics = recorder.periods().back();
  if (sensitivities) {
    out.monodromy.resize(dimension(), dimension());
    for (int i = 0; i < dimension(); ++i) {
      out.monodromy.row(i) = r.sensitivities.row(coordinates_[i]).head(dimension());
    }
    if (parameters) {
      out.parameter_jacobian.resize(dimension(), parameters->size());
      for (int i = 0; i < dimension(); ++i) {
        out.parameter_jacobian.row(i) = r.sensitivities.row(coordinates_[i]).tail(parameters->size());
      }
    }
  }
  return out;
}

MapEvaluation ReturnMap::Evaluate(const Eigen::VectorXd& y, bool with_monodromy,
                                  bool with_metrics) {
  const bool sensitivities =
      with_monodromy && monodromy_method() == MonodromyMethod::kSensitivity;
  MapEvaluation out = Simulate(y, 1, sensitivities, with_metrics, nullptr);
  if (!out.ok() || !with_monodromy || sensitivities) return out;
  // Central differences; the default step balances the truncation error
  // (h^2 P''') against the integration noise (rtol / h): h = rtol^(1/3).
  const double relative =
      options_.fd_relative_step > 0.0 ? options_.fd_relative_step : std::cbrt(solver_.rtol);
  out.monodromy.resize(dimension(), dimension());
  for (int j = 0; j < dimension(); ++j) {
    const double h = relative * std::max(1.0, std::abs(y[j]));
    Eigen::VectorXd plus = y, minus = y;
    plus[j] += h;
    minus[j] -= h;
    const MapEvaluation up = Simulate(plus, 1, false, false, nullptr);
    const MapEvaluation down = Simulate(minus, 1, false, false, nullptr);
    if (!up.ok() || !down.ok()) {
      out.status = up.ok() ? down.status : up.status;
      out.status.message = "finite-difference monodromy: " + out.status.message;
      return out;
    }
    out.monodromy.col(j) = (up.image - down.image) / (2.0 * h);
  }
  return out;
}

MapEvaluation ReturnMap::EvaluateWithParameters(const Eigen::VectorXd& y,
                                                const ParameterFamily& parameters) {
  if (closed_loop_ || monodromy_method() != MonodromyMethod::kSensitivity) {
    throw std::invalid_argument(
        "parameter sensitivities need the open-loop map with the sensitivity monodromy");
  }
  return Simulate(y, 1, true, false, nullptr, &parameters);
}

std::vector<Eigen::VectorXd> ReturnMap::Iterate(const Eigen::VectorXd& y, int periods,
                                                SimulationStatus* status) {
  std::vector<Eigen::VectorXd> states;
  const MapEvaluation out = Simulate(y, periods, false, false, &states);
  if (status) *status = out.status;
  // Simulate records every period start plus the final state.
  return states;
}

}  // namespace dribble
