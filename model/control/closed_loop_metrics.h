#pragma once
/// Per-period figures of merit of a closed-loop run, from its controller
/// log: how well the observer knows the ball, how far the ball is from the
/// set-point, and the contact force along the finger normal (seed Fig. 13).
#include <vector>

#include "model/control/closed_loop.h"

namespace dribble {

struct ClosedLoopPeriodMetrics {
  int cycle = 0;
  double t_start = 0.0;
  /// Horizontal distance of the true ball from the set-point at the period's
  /// start [m].
  double lateral_error_start = 0.0;
  /// Largest |estimate - true ball| over the period, and at its end [m].
  double max_estimate_error = 0.0;
  double estimate_error_end = 0.0;
  /// Largest |filtered estimate - true ball| in the period's second half,
  /// when the control acts on it after a contact [m].
  double max_filtered_error_late = 0.0;
  /// Peak of the true contact force along -x_H (the finger normal) [N], and
  /// of the measured (raw) and filtered ones.
  double peak_normal_force = 0.0;
  double peak_measured_normal_force = 0.0;
  double peak_filtered_normal_force = 0.0;
  double max_abs_beta = 0.0, max_abs_gamma = 0.0;  ///< commanded tilts [rad]
};

/// Splits `log` into periods of length `period` from `t0`.
std::vector<ClosedLoopPeriodMetrics> SummariseClosedLoop(const std::vector<ControllerSample>& log,
                                                         const Eigen::Vector2d& setpoint,
                                                         double t0, double period);

}  // namespace dribble
