#pragma once
/// Records the trajectory at a fixed output interval (interpolated by the
/// integrator, not re-simulated) plus the state at every event.
#include <vector>

#include "model/simulation/simulator.h"
#include "model/system/dynamics.h"

namespace dribble {

struct TrajectorySample {
  double t = 0.0;
  ContactMode mode;
  bool at_event = false;
  PhysicalState<double> state;
  ContactState<double> contact;
  double clamp_stress = 0.0;  ///< [Pa]
};

class TrajectoryRecorder : public SimulationObserver {
 public:
  /// `interval` [s] > 0 between samples, from the start time.
  TrajectoryRecorder(const DribbleModel& model, double interval);
  TrajectoryRecorder(DribbleModel&&, double) = delete;  // keeps a reference

  void OnStep(double t_begin, double t_end, const ContactMode& mode, const double* x_end,
              const StepInterpolant& interpolant, const double* energy) override;
  void OnEvent(const EventRecord& event) override;
  void OnPeriodStart(int index, const HybridState& state, const double* energy) override;

  const std::vector<TrajectorySample>& samples() const { return samples_; }
  const std::vector<EventRecord>& events() const { return events_; }

 private:
  void Add(double t, const ContactMode& mode, const double* x, bool at_event);

  const DribbleModel& model_;
  double interval_;
  double t_first_ = 0.0;
  long next_index_ = 1;
  bool started_ = false;
  std::vector<TrajectorySample> samples_;
  std::vector<EventRecord> events_;
  std::vector<double> scratch_;
};

}  // namespace dribble
