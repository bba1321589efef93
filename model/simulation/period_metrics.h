#pragma once
/// Per-period metrics of a simulation (names as in docs/model.md section 7),
/// collected by an observer of the hybrid simulator.
#include <limits>
#include <vector>

#include "model/simulation/simulator.h"

namespace dribble {

struct PeriodMetrics {
  int index = 0;
  double t_start = 0.0, t_end = 0.0;  ///< [s]
  std::vector<double> state_start;    ///< continuous state at t_start
  ContactMode mode_start;
  double ball_height_start = 0.0;             ///< ball centre z at t_start [m]
  double ball_velocity_start = 0.0;           ///< ball v_z at t_start [m/s]
  double contact_time_hand = 0.0;             ///< time in finger contact [s]
  double contact_time_floor = 0.0;            ///< time in floor contact [s]
  int hand_contacts = 0, floor_contacts = 0;  ///< touch-downs in the period
  double peak_power = 0.0;                    ///< max hand power [W]
  double min_power = 0.0;                     ///< min hand power [W] (< 0: the hand absorbs)
  double energy_per_cycle = 0.0;              ///< hand work over the period [J]
  double peak_finger_energy = 0.0;            ///< max 1/2 K d^2 [J]
  double peak_hand_force = 0.0;               ///< max finger normal force [N]
  double peak_floor_force = 0.0;              ///< max floor normal force [N]
  double apex_height = std::numeric_limits<double>::quiet_NaN();  ///< max ball centre height [m]
  double peak_deflection = 0.0;                                   ///< max d_H [m]
  double deflection_ratio = 0.0;                                  ///< max d_H / a [-]
  double max_stress = 0.0;                                        ///< max clamp bending stress [Pa]
  double stress_safety_factor = std::numeric_limits<double>::infinity();  ///< yield / max_stress
  double floor_damping_loss = 0.0;                                        ///< [J]
  double finger_damping_loss = 0.0;                                       ///< [J]
  double friction_work = 0.0;           ///< floor + finger friction work on the ball [J]
  bool linear_theory_exceeded = false;  ///< deflection_ratio > finger.deflection_ratio_limit
};

/// Collects PeriodMetrics for every completed period. Peaks are located to
/// within the interpolation accuracy of the integrator: each step in contact
/// is sampled at its ends and midpoint and a parabola refines an interior max.
class PeriodMetricsRecorder : public SimulationObserver {
 public:
  explicit PeriodMetricsRecorder(const DribbleModel& model);
  PeriodMetricsRecorder(DribbleModel&&) = delete;  // keeps a reference

  /// Quantities whose peaks are tracked, in contact, at one instant.
  struct ContactSample {
    double power, hand_force, floor_force, finger_energy, deflection, deflection_ratio, stress;
  };

  void OnStep(double t_begin, double t_end, const ContactMode& mode, const double* x_end,
              const StepInterpolant& interpolant, const double* energy) override;
  void OnEvent(const EventRecord& event) override;
  void OnPeriodStart(int index, const HybridState& state, const double* energy) override;
  void OnFinish(const HybridState& state, const SimulationStatus& status,
                const double* energy) override;

  /// Completed periods only (a period cut short by a failure is dropped).
  const std::vector<PeriodMetrics>& periods() const { return periods_; }

 private:
  void ClosePeriod(const HybridState& state, const double* energy);

  const DribbleModel& model_;
  std::vector<PeriodMetrics> periods_;
  PeriodMetrics current_;
  bool open_ = false;
  std::vector<double> energy_start_;
  std::vector<double> scratch_;
  // The previous contact step's first two samples (peaks over five samples).
  bool previous_valid_ = false;
  ContactMode previous_mode_;
  double previous_t_begin_ = 0.0, previous_t_mid_ = 0.0, previous_t_end_ = 0.0;
  ContactSample previous_begin_{}, previous_mid_{};
};

}  // namespace dribble
