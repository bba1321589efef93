#include "model/control/closed_loop_metrics.h"

#include <algorithm>
#include <cmath>

namespace dribble {

std::vector<ClosedLoopPeriodMetrics> SummariseClosedLoop(const std::vector<ControllerSample>& log,
                                                         const Eigen::Vector2d& setpoint,
                                                         double t0, double period) {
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
      m.max_filtered_error_late = std::max(
          m.max_filtered_error_late, (s.signals.filtered_ball_estimate - s.true_ball).norm());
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
