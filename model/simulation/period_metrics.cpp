#include "model/simulation/period_metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "model/system/dynamics.h"

namespace dribble {

namespace {

using ContactSample = PeriodMetricsRecorder::ContactSample;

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

// An interpolant's maximum between samples: where, and its value.
struct InterpolatedPeak {
  double t = 0.0;
  double value = 0.0;
};

// Where on (t[0], t[4]) the quartic through five samples (t ascending,
// distinct) peaks: Newton on p'(t) = 0 from the largest sample. Nothing
// when the largest sample is an end one (monotone there: that sample is the
// peak) or the quartic has no maximum near it.
std::optional<InterpolatedPeak> PeakOfFive(const std::array<double, 5>& t,
                                           const std::array<double, 5>& y) {
  int best = 0;
  for (int i = 1; i < 5; ++i) {
    if (y[i] > y[best]) best = i;
  }
  if (best == 0 || best == 4) return std::nullopt;
  // Newton form: p(x) = c0 + c1 (x - t0) + c2 (x - t0)(x - t1) + ...
  std::array<double, 5> c = y;
  for (int k = 1; k < 5; ++k) {
    for (int i = 4; i >= k; --i) c[i] = (c[i] - c[i - 1]) / (t[i] - t[i - k]);
  }
  // Value and first two derivatives at x by Horner on the Newton form.
  auto evaluate = [&](double x, double* d1, double* d2) {
    double p = c[4], dp = 0.0, ddp = 0.0;
    for (int i = 3; i >= 0; --i) {
      ddp = ddp * (x - t[i]) + 2.0 * dp;
      dp = dp * (x - t[i]) + p;
      p = p * (x - t[i]) + c[i];
    }
    *d1 = dp;
    *d2 = ddp;
    return p;
  };
  double x = t[best];
  for (int it = 0; it < 20; ++it) {
    double d1 = 0.0, d2 = 0.0;
    evaluate(x, &d1, &d2);
    if (!(d2 < 0.0)) return std::nullopt;  // not a maximum of the interpolant
    const double next = std::min(t[4], std::max(t[0], x - d1 / d2));
    const bool converged = std::abs(next - x) <= 1e-14 * std::max(1.0, std::abs(x));
    x = next;
    if (converged) break;
  }
  double d1 = 0.0, d2 = 0.0;
  return InterpolatedPeak{x, evaluate(x, &d1, &d2)};
}

// The same for one interval's ends (t0, t2) and midpoint: the parabola's
// vertex when the midpoint is the largest sample (the first step of a
// contact phase, before five samples exist).
std::optional<InterpolatedPeak> PeakOfThree(double t0, double t2, double y0, double y1, double y2) {
  if (y1 < y0 || y1 < y2) return std::nullopt;
  const double curvature = y0 - 2.0 * y1 + y2;  // < 0 at an interior maximum
  if (curvature >= 0.0) return std::nullopt;
  const double offset = 0.5 * (y0 - y2) / curvature;  // vertex in units of half-intervals
  if (std::abs(offset) > 1.0) return std::nullopt;
  return InterpolatedPeak{0.5 * (t0 + t2) + offset * 0.5 * (t2 - t0),
                          y1 - 0.25 * (y0 - y2) * offset};
}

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
                                   const double* x_end, const StepInterpolant& interpolant,
                                   const double* /*energy*/) {
  if (!open_ || t_end <= t_begin) return;
  const double dt = t_end - t_begin;
  if (mode.finger) current_.contact_time_hand += dt;
  if (mode.floor) current_.contact_time_floor += dt;
  if (!mode.finger && !mode.floor) {
    previous_valid_ = false;
    return;
  }
  const int n = model_.layout().size;
  double* x0 = scratch_.data();
  double* x1 = x0 + n;
  double* x2 = x1 + n;
  const double t_mid = 0.5 * (t_begin + t_end);
  interpolant.StateAt(t_begin, x0);
  interpolant.StateAt(t_mid, x1);
  std::copy(x_end, x_end + n, x2);
  const ContactSample a = Sample(model_, mode, t_begin, x0);
  const ContactSample b = Sample(model_, mode, t_mid, x1);
  const ContactSample c = Sample(model_, mode, t_end, x2);
  // With the previous step of the same contact phase (contiguous, same
  // mode), five samples locate a peak by their quartic; otherwise this
  // step's parabola. The value is taken from the state there as accurately
  // as a step (StepInterpolant::RefinedStateAt): at a maximum an error dt
  // in its time moves the value by only q'' dt^2 / 2, and a value
  // interpolated between samples would carry the dense output's error,
  // which jumps between neighbouring designs and spoils their gradients.
  const bool five = previous_valid_ && previous_mode_ == mode && previous_t_end_ == t_begin;
  const std::array<double, 5> times = {previous_t_begin_, previous_t_mid_, t_begin, t_mid, t_end};
  std::vector<std::pair<double, ContactSample>> refined;  // samples at located peaks
  auto sample_at_peak = [&](double t_peak) {
    for (const auto& [t, sample] : refined) {
      if (t == t_peak) return sample;
    }
    double* xr = scratch_.data();  // x0 and x1 are no longer needed
    interpolant.RefinedStateAt(t_peak, xr);
    refined.emplace_back(t_peak, Sample(model_, mode, t_peak, xr));
    return refined.back().second;
  };
  auto peak_of = [&](double ContactSample::*q, double sign) {
    // The step's ends are exact states; the midpoint is the dense output's.
    double best = std::max(sign * (a.*q), sign * (c.*q));
    const std::optional<InterpolatedPeak> p =
        five ? PeakOfFive(times, {sign * (previous_begin_.*q), sign * (previous_mid_.*q),
                                  sign * (a.*q), sign * (b.*q), sign * (c.*q)})
             : PeakOfThree(t_begin, t_end, sign * (a.*q), sign * (b.*q), sign * (c.*q));
    if (!p) return sign * best;
    // Before the refinable range (CVODES: the previous step), the
    // interpolant's own value, as accurate as CVODES's dense output.
    const double at_peak =
        p->t >= interpolant.refined_from() ? sign * (sample_at_peak(p->t).*q) : p->value;
    return sign * std::max(best, at_peak);
  };
  auto peak = [&](double* acc, double ContactSample::*q) {
    *acc = std::max(*acc, peak_of(q, 1.0));
  };
  peak(&current_.peak_power, &ContactSample::power);
  current_.min_power = std::min(current_.min_power, peak_of(&ContactSample::power, -1.0));
  peak(&current_.peak_hand_force, &ContactSample::hand_force);
  peak(&current_.peak_floor_force, &ContactSample::floor_force);
  peak(&current_.peak_finger_energy, &ContactSample::finger_energy);
  peak(&current_.peak_deflection, &ContactSample::deflection);
  peak(&current_.deflection_ratio, &ContactSample::deflection_ratio);
  peak(&current_.max_stress, &ContactSample::stress);
  previous_valid_ = true;
  previous_mode_ = mode;
  previous_t_begin_ = t_begin;
  previous_t_mid_ = t_mid;
  previous_t_end_ = t_end;
  previous_begin_ = a;
  previous_mid_ = b;
}

void PeriodMetricsRecorder::OnEvent(const EventRecord& event) {
  previous_valid_ = false;  // a quantity may jump at an event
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
