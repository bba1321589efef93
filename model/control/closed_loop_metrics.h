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
                                                         const Eigen::Vector2d& setpoint, double t0,
                                                         double period);

/// The lateral error below which the ball counts as converged [m]
/// (cycles_to_1mm).
inline constexpr double kConvergedLateralError = 1e-3;

/// A closed-loop run in a few numbers (the co-design metrics, docs/controller.md
/// "Closed-loop metrics"). e_k is the lateral error at the start of cycle k
/// (e_N: at the end of the run); the steady window is the last quarter of
/// the completed cycles (at least one). A value that does not exist is NaN:
/// the metric is absent, never a made-up number.
struct ClosedLoopSummary {
  int completed_cycles = 0;
  bool ball_lost = false;
  int lost_cycle = -1;  ///< the cycle the run ended in, when the ball was lost
  /// exp of the least-squares slope of ln e_k over the cycles before e_k
  /// first falls to 2 x steady_lateral_error (the noise floor), and at
  /// least e_0 and e_1: the error's contraction per cycle.
  double lateral_convergence_rate = 0.0;
  double steady_lateral_error = 0.0;  ///< max e_k over the steady window's ends [m]
  /// Largest |estimate - true ball| over a cycle and at a cycle's end, over
  /// the cycles after the first (the first holds the study's initial guess) [m].
  double observer_max_error = 0.0, observer_end_error = 0.0;
  double peak_finger_force = 0.0;  ///< true force along the finger normal, all cycles [N]
  /// First k after which e stays below kConvergedLateralError, interpolated
  /// on ln e between the bracketing cycles: a real number, so that an
  /// optimiser sees progress between whole cycles.
  double cycles_to_1mm = 0.0;
};

/// `periods` from SummariseClosedLoop of a run that completed
/// `completed_cycles` cycles, or lost the ball (the other summaries are then
/// NaN: a lost run has no steady state).
ClosedLoopSummary SummariseClosedLoopRun(const std::vector<ClosedLoopPeriodMetrics>& periods,
                                         int completed_cycles, bool ball_lost);

}  // namespace dribble
