#pragma once
/// Forwards every callback of a simulation to several observers, in order
/// (a trajectory recorder and the period metrics of one run, say).
#include <vector>

#include "model/simulation/simulator.h"

namespace dribble {

class ObserverFan : public SimulationObserver {
 public:
  /// Null entries are skipped; the observers are not owned.
  explicit ObserverFan(std::vector<SimulationObserver*> observers) {
    for (SimulationObserver* o : observers) {
      if (o) observers_.push_back(o);
    }
  }
  void OnStep(double t0, double t1, const ContactMode& mode, const double* x_end,
              const StepInterpolant& interpolant, const double* energy) override {
    for (auto* o : observers_) o->OnStep(t0, t1, mode, x_end, interpolant, energy);
  }
  void OnEvent(const EventRecord& e) override {
    for (auto* o : observers_) o->OnEvent(e);
  }
  void OnPeriodStart(int index, const HybridState& s, const double* energy) override {
    for (auto* o : observers_) o->OnPeriodStart(index, s, energy);
  }
  void OnFinish(const HybridState& s, const SimulationStatus& status,
                const double* energy) override {
    for (auto* o : observers_) o->OnFinish(s, status, energy);
  }

 private:
  std::vector<SimulationObserver*> observers_;
};

}  // namespace dribble
