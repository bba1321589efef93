#include "model/period_metrics.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "model/dynamics.h"

namespace dribble {

namespace {

// Quantities whose peaks are tracked, in contact.
struct ContactSample {
  double power, hand_force, floor_force, finger_energy, deflection, deflection_ratio, stress;
};

ContactSample Sample(const DribbleModel& model, const ContactMode& mode, double t,
                     const double* x) {
  const ContactState<double> c = EvaluateContacts(model, mode, Unpack(model, t, x));
  ContactSample s{};
  s.power = c.hand_power;
  s.floor_force = c.floor_normal_force;
  if (mode.finger) {
    s.hand_force = c.finger_normal_force;
    s.finger_energy = c.finger_elastic_energy;
    s.deflection = c.deflection;
    s.deflection_ratio = c.deflection / c.arc_length;
    s.stress = ClampStress(c.finger_normal_force, c.arc_length, model.params().finger.thickness,
                           model.area_moment());
  }
  return s;
}

// Peak of a quantity sampled at the ends (y0, y2) and midpoint (y1) of an
// interval: the parabola's vertex when the midpoint is the largest sample.
double PeakOfThree(double y0, double y1, double y2) {
  const double best = std::max({y0, y1, y2});
  if (y1 < y0 || y1 < y2) return best;
  const double curvature = y0 - 2.0 * y1 + y2;  // < 0 at an interior maximum
  if (curvature >= 0.0) return best;
  const double offset = 0.5 * (y0 - y2) / curvature;  // vertex in units of half-intervals
  if (std::abs(offset) > 1.0) return best;
  return std::max(best, y1 - 0.25 * (y0 - y2) * offset);
}

double MinOfThree(double y0, double y1, double y2) { return -PeakOfThree(-y0, -y1, -y2); }

}  // namespace

PeriodMetricsRecorder::PeriodMetricsRecorder(const DribbleModel& model)
    : model_(model), scratch_(3 * model.layout().size) {}

void PeriodMetricsRecorder::OnPeriodStart(int index, const HybridState& state,
                                          const double* energy) {
  if (open_) ClosePeriod(state, energy);
  current_ = PeriodMetrics{};
  current_.index = index;
  current_.t_start = state.t;
  current_.state_start = state.x;
  current_.mode_start = state.mode;
  const PhysicalState<double> ball = Unpack(model_, state.t, state.x.data());
  current_.ball_height_start = ball.position.z();
  current_.ball_velocity_start = ball.velocity.z();
  current_.apex_height = ball.position.z();
  energy_start_.assign(energy ? energy : nullptr,
                       energy ? energy + kNumEnergyQuadratures : nullptr);
  open_ = true;
}

void PeriodMetricsRecorder::OnStep(double t_begin, double t_end, const ContactMode& mode,
                                   const double* x_end, const CvodesIntegrator& integrator,
                                   const double* /*energy*/) {
  if (!open_ || t_end <= t_begin) return;
  const double dt = t_end - t_begin;
  if (mode.finger) current_.contact_time_hand += dt;
  if (mode.floor) current_.contact_time_floor += dt;
  if (!mode.finger && !mode.floor) return;
  const int n = model_.layout().size;
  double* x0 = scratch_.data();
  double* x1 = x0 + n;
  double* x2 = x1 + n;
  const double t_mid = 0.5 * (t_begin + t_end);
  integrator.StateAt(t_begin, x0);
  integrator.StateAt(t_mid, x1);
  std::copy(x_end, x_end + n, x2);
  const ContactSample a = Sample(model_, mode, t_begin, x0);
  const ContactSample b = Sample(model_, mode, t_mid, x1);
  const ContactSample c = Sample(model_, mode, t_end, x2);
  auto peak = [](double* acc, double y0, double y1, double y2) {
    *acc = std::max(*acc, PeakOfThree(y0, y1, y2));
  };
  peak(&current_.peak_power, a.power, b.power, c.power);
  current_.min_power = std::min(current_.min_power, MinOfThree(a.power, b.power, c.power));
  peak(&current_.peak_hand_force, a.hand_force, b.hand_force, c.hand_force);
  peak(&current_.peak_floor_force, a.floor_force, b.floor_force, c.floor_force);
  peak(&current_.peak_finger_energy, a.finger_energy, b.finger_energy, c.finger_energy);
  peak(&current_.peak_deflection, a.deflection, b.deflection, c.deflection);
  peak(&current_.deflection_ratio, a.deflection_ratio, b.deflection_ratio, c.deflection_ratio);
  peak(&current_.max_stress, a.stress, b.stress, c.stress);
}

void PeriodMetricsRecorder::OnEvent(const EventRecord& event) {
  if (!open_) return;
  if (event.action == EventAction::kApex) {
    const double z = Unpack(model_, event.t, event.state.data()).position.z();
    current_.apex_height = std::max(current_.apex_height, z);
  } else if (event.action == EventAction::kTouchdown || event.action == EventAction::kTipEntry ||
             event.action == EventAction::kSideEntry) {
    (event.at_finger ? current_.hand_contacts : current_.floor_contacts) += 1;
  }
}

void PeriodMetricsRecorder::OnFinish(const HybridState& state, const SimulationStatus& status,
                                     const double* energy) {
  // Only a period that ended on its boundary is complete.
  if (open_ && status.ok()) ClosePeriod(state, energy);
  open_ = false;
}

void PeriodMetricsRecorder::ClosePeriod(const HybridState& state, const double* energy) {
  current_.t_end = state.t;
  const double z = Unpack(model_, state.t, state.x.data()).position.z();
  current_.apex_height = std::max(current_.apex_height, z);
  if (energy && energy_start_.size() == static_cast<std::size_t>(kNumEnergyQuadratures)) {
    auto delta = [&](int i) { return energy[i] - energy_start_[i]; };
    current_.energy_per_cycle = delta(0);
    current_.floor_damping_loss = delta(1);
    current_.finger_damping_loss = delta(2);
    current_.friction_work = delta(3) + delta(4);
  }
  const FingerParams& f = model_.params().finger;
  current_.stress_safety_factor = current_.max_stress > 0.0
                                      ? f.material.yield_strength / current_.max_stress
                                      : std::numeric_limits<double>::infinity();
  current_.linear_theory_exceeded = current_.deflection_ratio > f.deflection_ratio_limit;
  periods_.push_back(current_);
  open_ = false;
}

}  // namespace dribble
