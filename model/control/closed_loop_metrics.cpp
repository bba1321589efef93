#include "model/control/closed_loop_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dribble {

std::vector<ClosedLoopPeriodMetrics> SummariseClosedLoop(const std::vector<ControllerSample>& log,
                                                         const Eigen::Vector2d& setpoint, double t0,
                                                         double period) {
  std::vector<ClosedLoopPeriodMetrics> out;
  for (const ControllerSample& s : log) {
    // Half a sample of slack: the sample at the period end opens the next.
    const int cycle = static_cast<int>(std::floor((s.t - t0) / period + 1e-6));
    if (cycle < 0) continue;
    while (static_cast<int>(out.size()) <= cycle) {
      ClosedLoopPeriodMetrics m;
      m.cycle = static_cast<int>(out.size());
      m.t_start = t0 + m.cycle * period;
      m.lateral_error_start = (s.true_ball.head<2>() - setpoint).norm();
      out.push_back(m);
    }
    ClosedLoopPeriodMetrics& m = out[cycle];
    const double error = (s.signals.ball_estimate - s.true_ball).norm();
    m.max_estimate_error = std::max(m.max_estimate_error, error);
    m.estimate_error_end = error;
    if (s.t - m.t_start >= 0.5 * period) {
      m.max_filtered_error_late = std::max(m.max_filtered_error_late,
                                           (s.signals.filtered_ball_estimate - s.true_ball).norm());
    }
    m.peak_normal_force = std::max(m.peak_normal_force, -s.true_contact.force.x());
    m.peak_measured_normal_force = std::max(m.peak_measured_normal_force, -s.measurement.force.x());
    m.peak_filtered_normal_force =
        std::max(m.peak_filtered_normal_force, -s.signals.compensated_wrench[0]);
    m.max_abs_beta = std::max(m.max_abs_beta, std::abs(s.command[kHandBeta]));
    m.max_abs_gamma = std::max(m.max_abs_gamma, std::abs(s.command[kHandGamma]));
  }
  return out;
}

}  // namespace dribble

namespace dribble {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// exp(slope) of the least-squares line through (k, ln e_k), k < count.
double LogLinearRate(const std::vector<double>& e, std::size_t count) {
  double sk = 0, se = 0, skk = 0, ske = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const double y = std::log(e[k]);
    sk += k;
    se += y;
    skk += static_cast<double>(k * k);
    ske += k * y;
  }
  const double n = static_cast<double>(count);
  return std::exp((n * ske - sk * se) / (n * skk - sk * sk));
}

// The fractional cycle after which e stays below the threshold; NaN if it
// does not by the run's end.
double CyclesBelow(const std::vector<double>& e, double threshold) {
  std::size_t k = e.size();
  while (k > 0 && e[k - 1] < threshold) --k;
  if (k == e.size()) return kNaN;
  if (k == 0) return 0.0;
  // e[k-1] >= threshold > e[k]: where ln e crosses ln threshold.
  return static_cast<double>(k - 1) + std::log(e[k - 1] / threshold) / std::log(e[k - 1] / e[k]);
}

}  // namespace

ClosedLoopSummary SummariseClosedLoopRun(const std::vector<ClosedLoopPeriodMetrics>& periods,
                                         int completed_cycles, bool ball_lost) {
  ClosedLoopSummary s;
  s.completed_cycles = completed_cycles;
  s.ball_lost = ball_lost;
  const std::size_t cycles = std::min(periods.size(), static_cast<std::size_t>(completed_cycles));
  for (std::size_t k = 0; k < cycles; ++k) {
    s.peak_finger_force = std::max(s.peak_finger_force, periods[k].peak_normal_force);
  }
  if (ball_lost || cycles == 0) {
    s.lost_cycle = ball_lost ? completed_cycles : -1;
    s.lateral_convergence_rate = s.steady_lateral_error = s.observer_max_error =
        s.observer_end_error = s.cycles_to_1mm = kNaN;
    return s;
  }
  // The errors at the cycle boundaries, the run's end included (it opens
  // the period after the last).
  std::vector<double> e;
  for (std::size_t k = 0; k < std::min(periods.size(), cycles + 1); ++k) {
    e.push_back(periods[k].lateral_error_start);
  }
  const std::size_t window = std::max<std::size_t>(1, cycles / 4);
  for (std::size_t k = e.size() - window; k < e.size(); ++k) {
    s.steady_lateral_error = std::max(s.steady_lateral_error, e[k]);
  }
  std::size_t transient = 0;
  while (transient < e.size() && e[transient] > 2.0 * s.steady_lateral_error) ++transient;
  // At least e_0 and e_1: a loop that reaches its floor in one cycle has
  // contracted by e_1 / e_0.
  transient = std::max<std::size_t>(transient, 2);
  s.lateral_convergence_rate = e.size() >= transient ? LogLinearRate(e, transient) : kNaN;
  s.cycles_to_1mm = CyclesBelow(e, kConvergedLateralError);
  for (std::size_t k = cycles > 1 ? 1 : 0; k < cycles; ++k) {
    s.observer_max_error = std::max(s.observer_max_error, periods[k].max_estimate_error);
    s.observer_end_error = std::max(s.observer_end_error, periods[k].estimate_error_end);
  }
  return s;
}

}  // namespace dribble
