#include "model/analysis/return_map.h"

#include <cmath>
#include <stdexcept>

namespace dribble {

namespace {

// A central-difference step beyond a tenth of the state measures the map's
// curvature, not its derivative.
constexpr Range kFdRelativeStep = NonNegative(0.1, "");
constexpr Range kSectionSearchPeriods = {1.0, static_cast<double>(kMaxPeriodCount), ""};

}  // namespace

std::vector<NamedRange> ReturnMapOptionRanges() {
  return {{"max_periods_to_section", kSectionSearchPeriods}, {"fd_relative_step", kFdRelativeStep}};
}

ValidationReport Validate(const ReturnMapOptions& options) {
  ValidationReport report;
  report.RequireFinite("section_time", options.section_time);
  report.RequireCount("max_periods_to_section", options.max_periods_to_section,
                      kSectionSearchPeriods);
  report.RequireInRange("fd_relative_step", options.fd_relative_step, kFdRelativeStep);
  return report;
}

ReturnMap::ReturnMap(const DribbleModel& model, const SolverParams& solver,
                     const ReturnMapOptions& options, const std::vector<double>& reference)
    : model_(model),
      solver_(solver),
      options_(options),
      reference_(reference),
      simulator_(model, solver) {
  const ValidationReport report = Validate(options);
  if (!report.ok()) throw InvalidParameters(report);
  const StateLayout& L = model.layout();
  if (static_cast<int>(reference.size()) != L.size) {
    throw std::invalid_argument("reference state has the wrong size");
  }
  reference_mode_ = model.ModeAt(options.section_time, reference);
  if (options.section != PoincareSection::kTime) {
    if (model.params().controller.enabled) {
      // The controller samples at fixed instants t0 + j dt and its observer
      // has a discrete mode: an event section would need the sample phase as
      // one more coordinate. Its time section is exact.
      throw std::invalid_argument("poincare.section '" + ToString(options.section) +
                                  "': event sections are for the open loop; with "
                                  "model.controller.enabled use the time section");
    }
    event_section_ = std::make_unique<EventSection>(model, options.section);
    // The reference's first crossing is the section's reference point.
    const HybridState start{options.section_time, reference, reference_mode_};
    const SimulationResult r = simulator_.Run(start, SectionRunOptions(), SectionWiring());
    if (!r.status.ok() || !r.reached_section) {
      throw std::runtime_error(
          "poincare.section '" + ToString(options.section) +
          "': the initial state does not reach the section: " + r.status.message);
    }
    section_reference_ = r.final_state;
    reference_mode_ = section_reference_.mode;
  }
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
  if (!reference_mode_.finger || (event_section_ && event_section_->resets_finger_bristle())) {
    for (int i : L.finger_bristle) {
      if (i >= 0) removed[i] = true;
    }
  }
  if (event_section_) removed[event_section_->eliminated()] = true;  // fixed by g = 0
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
  if (event_section_) names.push_back("hand_phase_time");
  for (int i = 0; i < controller_dimension(); ++i) {
    names.push_back(std::string("controller.") + Controller::StateName(i));
  }
  return names;
}

Eigen::VectorXd ReturnMap::Reduce(const std::vector<double>& x) const {
  if (event_section_) {
    throw std::logic_error("ReturnMap::Reduce: a point of the " + ToString(options_.section) +
                           " section needs its time (use StartPoint)");
  }
  return Compose(x, reference_controller_state_);
}

Eigen::VectorXd ReturnMap::StartPoint() const {
  return event_section_ ? ReduceOnSection(section_reference_) : Reduce(reference_);
}

Eigen::VectorXd ReturnMap::ReduceOnSection(const HybridState& s) const {
  const int plant = static_cast<int>(coordinates_.size());
  Eigen::VectorXd y(dimension());
  for (int k = 0; k < plant; ++k) y[k] = s.x[coordinates_[k]];
  // The crossing time modulo T, in the window of +-T/2 around the reference
  // crossing, so that the orbit's phase is far from the wrap.
  const double period = model_.period();
  const double t_ref = section_reference_.t;
  y[plant] = s.t - period * std::round((s.t - t_ref) / period);
  return y;
}

HybridState ReturnMap::ExpandOnSection(const Eigen::VectorXd& y) const {
  if (y.size() != dimension()) {
    throw std::invalid_argument("return-map state needs " + std::to_string(dimension()) +
                                " entries, got " + std::to_string(y.size()));
  }
  HybridState s = section_reference_;
  const StateLayout& L = model_.layout();
  // Bristles that are not map coordinates are zero by the reset rule.
  for (int i : {L.floor_bristle[0], L.floor_bristle[1], L.finger_bristle[0], L.finger_bristle[1]}) {
    if (i >= 0) s.x[i] = 0.0;
  }
  const int plant = static_cast<int>(coordinates_.size());
  for (int k = 0; k < plant; ++k) s.x[coordinates_[k]] = y[k];
  s.t = y[plant];
  s.mode = reference_mode_;
  event_section_->PlaceOnSection(s.t, s.mode, &s.x);
  return s;
}

std::vector<double> ReturnMap::Expand(const Eigen::VectorXd& y) const {
  if (event_section_) return ExpandOnSection(y).x;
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

RunWiring ReturnMap::MapWiring() const {
  RunWiring wiring = StartModeAsGiven();
  wiring.stop_requested = options_.stop_requested;
  return wiring;
}

bool ReturnMap::RunAndCheck(const HybridState& start, const SimulationOptions& options,
                            const RunWiring& wiring, SimulationResult* r, MapEvaluation* out) {
  try {
    *r = simulator_.Run(start, options, wiring);
  } catch (const std::exception& e) {  // e.g. a grazing event (saltation undefined)
    out->status = {SimulationOutcome::kIntegratorFailure, start.t, e.what()};
    return false;
  }
  profile_ += r->profile;
  out->status = r->status;
  if (!r->status.ok()) return false;
  if (r->final_state.mode != reference_mode_) {
    const std::string mode = "'" + ToString(r->final_state.mode) + "'";
    out->status = {SimulationOutcome::kSectionModeMismatch, r->final_state.t,
                   event_section_
                       ? "the " + ToString(options_.section) +
                             " section is crossed in contact mode " + mode +
                             ", the reference crossing in '" + ToString(reference_mode_) + "'"
                       : "the state returns to the section in contact mode " + mode +
                             ": the section sits on an event; move initial_state.time into "
                             "flight (the section is t = initial_state.time mod T)"};
    return false;
  }
  return true;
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
    out.status = {SimulationOutcome::kSectionModeMismatch, start.t,
                  "the state at the section is in contact mode '" + ToString(start.mode) +
                      "', the reference in '" + ToString(reference_mode_) +
                      "': the section sits on an event; move initial_state.time into flight (the "
                      "section is t = initial_state.time mod T)"};
    return out;
  }
  SimulationOptions options;
  RunWiring wiring = MapWiring();
  if (closed_loop_) {
    closed_loop_->controller().SetState(y.data() + coordinates_.size());
    closed_loop_->controller().set_mode(reference_controller_mode_);
    closed_loop_->sensor().Reseed();
    wiring.sampled = closed_loop_.get();
  }
  options.periods = periods;
  options.profile = options_.profile;
  options.energy_quadratures = metrics;
  options.max_periods_without_hand_contact = std::max(periods + 1, 3);
  if (sensitivities) {
    const int n = model_.layout().size;
    // Parameter columns start at zero: y(t0) does not depend on p.
    const int np = parameters ? parameters->size() : 0;
    wiring.initial_sensitivities = Eigen::MatrixXd::Zero(n, dimension() + np);
    for (int k = 0; k < dimension(); ++k) wiring.initial_sensitivities(coordinates_[k], k) = 1.0;
    wiring.parameters = parameters;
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
  wiring.observer = metrics      ? static_cast<SimulationObserver*>(&recorder)
                    : trajectory ? static_cast<SimulationObserver*>(&boundaries)
                                 : nullptr;
  (sensitivities ? counts_.with_sensitivities : counts_.plain) += periods;
  SimulationResult r;
  if (!RunAndCheck(start, options, wiring, &r, &out)) return out;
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
        out.parameter_jacobian.row(i) =
            r.sensitivities.row(coordinates_[i]).tail(parameters->size());
      }
    }
  }
  return out;
}

namespace {

// Central differences of `image` (one application of the map) at y; the
// default step balances the truncation error (h^2 P''') against the
// integration noise (rtol / h): h = rtol^(1/3).
template <class Apply>
void FiniteDifferenceMonodromy(const Eigen::VectorXd& y, double relative, Apply image,
                               const std::function<void(int, int)>& progress, MapEvaluation* out) {
  out->monodromy.resize(y.size(), y.size());
  for (int j = 0; j < y.size(); ++j) {
    const double h = relative * std::max(1.0, std::abs(y[j]));
    Eigen::VectorXd plus = y, minus = y;
    plus[j] += h;
    minus[j] -= h;
    const MapEvaluation up = image(plus);
    const MapEvaluation down = image(minus);
    if (!up.ok() || !down.ok()) {
      out->status = up.ok() ? down.status : up.status;
      out->status.message = "finite-difference monodromy: " + out->status.message;
      return;
    }
    out->monodromy.col(j) = (up.image - down.image) / (2.0 * h);
    if (progress) progress(j + 1, static_cast<int>(y.size()));
  }
}

}  // namespace

MapEvaluation ReturnMap::Evaluate(const Eigen::VectorXd& y, MapOutputs outputs) {
  const bool with_monodromy = outputs.monodromy;
  const bool with_metrics = outputs.metrics;
  const bool sensitivities = with_monodromy && monodromy_method() == MonodromyMethod::kSensitivity;
  // The event-section maps bend far more than the stroboscopic one while
  // their integration noise stays small: on the paper orbit the apex map's
  // central differences still carry an h^2 error of 1e-4 at h = 1e-4 (rtol
  // 1e-8), and 3e-6 at 2e-5 (docs/model.md 8.9), hence rtol^(1/3) / 100.
  const double derived_step = (event_section_ ? 0.01 : 1.0) * std::cbrt(solver_.rtol);
  const double relative =
      options_.fd_relative_step > 0.0 ? options_.fd_relative_step : derived_step;
  if (event_section_) {
    MapEvaluation out = SimulateToSection(y, sensitivities);
    if (out.ok() && with_metrics) out.metrics = MetricsOfPeriodFrom(y, &out.status);
    if (!out.ok() || !with_monodromy || sensitivities) return out;
    FiniteDifferenceMonodromy(
        y, relative, [&](const Eigen::VectorXd& z) { return SimulateToSection(z, false); },
        options_.fd_progress, &out);
    return out;
  }
  MapEvaluation out = Simulate(y, 1, sensitivities, with_metrics, nullptr);
  if (!out.ok() || !with_monodromy || sensitivities) return out;
  FiniteDifferenceMonodromy(
      y, relative, [&](const Eigen::VectorXd& z) { return Simulate(z, 1, false, false, nullptr); },
      options_.fd_progress, &out);
  return out;
}

SimulationOptions ReturnMap::SectionRunOptions() const {
  SimulationOptions options;
  options.periods = options_.max_periods_to_section;
  options.profile = options_.profile;
  options.energy_quadratures = false;
  options.max_periods_without_hand_contact = options.periods + 1;
  return options;
}

RunWiring ReturnMap::SectionWiring() const {
  RunWiring wiring = MapWiring();
  wiring.stop_at_section = event_section_->stop();
  return wiring;
}

MapEvaluation ReturnMap::SimulateToSection(const Eigen::VectorXd& y, bool sensitivities) {
  MapEvaluation out;
  HybridState start;
  try {
    start = ExpandOnSection(y);
  } catch (const std::runtime_error& e) {
    out.status = {SimulationOutcome::kIntegratorFailure, y[coordinates_.size()], e.what()};
    return out;
  }
  out.mode_at_section = start.mode;
  const ContactMode geometric = event_section_->GeometricMode(start.t, start.x);
  if (geometric != reference_mode_) {
    out.status = {SimulationOutcome::kSectionModeMismatch, start.t,
                  "the state on the " + ToString(options_.section) +
                      " section is in contact mode '" + ToString(geometric) +
                      "', the reference crossing in '" + ToString(reference_mode_) + "'"};
    return out;
  }
  RunWiring wiring = SectionWiring();
  if (sensitivities) {
    wiring.initial_sensitivities =
        event_section_->StartSensitivities(start.t, start.mode, start.x, coordinates_);
  }
  // The start's mode is the section's (ExpandOnSection): on the touch-down
  // section d_H = 0 exactly, where ModeAt would call the finger open.
  ++(sensitivities ? counts_.with_sensitivities : counts_.plain);
  SimulationResult r;
  if (!RunAndCheck(start, SectionRunOptions(), wiring, &r, &out)) return out;
  out.image = ReduceOnSection(r.final_state);
  if (sensitivities) {
    try {
      out.monodromy = event_section_->ProjectOntoSection(
          r.final_state.t, r.final_state.mode, r.final_state.x, r.sensitivities, coordinates_);
    } catch (const std::runtime_error& e) {
      out.status = {SimulationOutcome::kIntegratorFailure, r.final_state.t, e.what()};
    }
  }
  return out;
}

MapEvaluation ReturnMap::EvaluateWithParameters(const Eigen::VectorXd& y,
                                                const ParameterFamily& parameters) {
  if (closed_loop_ || event_section_ || monodromy_method() != MonodromyMethod::kSensitivity) {
    throw std::invalid_argument(
        "parameter sensitivities need the open-loop stroboscopic map with the sensitivity "
        "monodromy");
  }
  return Simulate(y, 1, true, false, nullptr, &parameters);
}

PeriodMetrics ReturnMap::MetricsOfPeriodFrom(const Eigen::VectorXd& y, SimulationStatus* status) {
  // On a periodic orbit one hand period from the section point is one cycle.
  const HybridState start = ExpandOnSection(y);
  SimulationOptions options;
  options.periods = 1;
  options.profile = options_.profile;
  options.max_periods_without_hand_contact = 2;
  PeriodMetricsRecorder recorder(model_);
  RunWiring wiring = MapWiring();
  wiring.observer = &recorder;
  ++counts_.plain;
  const SimulationResult r = simulator_.Run(start, options, wiring);
  profile_ += r.profile;
  *status = r.status;
  return recorder.periods().empty() ? PeriodMetrics{} : recorder.periods().back();
}

std::vector<Eigen::VectorXd> ReturnMap::Iterate(const Eigen::VectorXd& y, int periods,
                                                SimulationStatus* status) {
  std::vector<Eigen::VectorXd> states;
  if (event_section_) {
    // One crossing per application, `periods` applications.
    states.push_back(y);
    SimulationStatus last;
    for (int k = 0; k < periods && last.ok(); ++k) {
      const MapEvaluation step = SimulateToSection(states.back(), false);
      last = step.status;
      if (step.ok()) states.push_back(step.image);
    }
    if (status) *status = last;
    return states;
  }
  const MapEvaluation out = Simulate(y, periods, false, false, &states);
  if (status) *status = out.status;
  // Simulate records every period start plus the final state.
  return states;
}

}  // namespace dribble
