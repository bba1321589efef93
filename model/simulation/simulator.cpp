#include "model/simulation/simulator.h"

#include <utility>

#include "model/simulation/simulation_run.h"

namespace dribble {

ValidationReport Validate(const SimulationOptions& o) {
  ValidationReport report;
  if (o.periods < 1) report.Add("cycles", "must be >= 1, got " + std::to_string(o.periods));
  report.RequirePositive("max_wall_time_s", o.max_wall_time_s);
  if (o.max_periods_without_hand_contact < 1) {
    report.Add("max_periods_without_hand_contact",
               "must be >= 1, got " + std::to_string(o.max_periods_without_hand_contact));
  }
  return report;
}

HybridState MakeHybridState(const DribbleModel& model, const InitialState& initial) {
  HybridState s;
  s.t = initial.time;
  s.x = model.MakeState(initial);
  s.mode = model.ModeAt(s.t, s.x);
  return s;
}

SimulationProfile& SimulationProfile::operator+=(const SimulationProfile& o) {
  integrator += o.integrator;
  events += o.events;
  samples += o.samples;
  run += o.run;
  steps += o.steps;
  return *this;
}

HybridSimulator::HybridSimulator(const DribbleModel& model, const SolverParams& solver)
    : model_(model), solver_(solver) {
  ValidationReport report = Validate(solver);
  if (!report.ok()) throw InvalidParameters(report);
}

HybridSimulator::~HybridSimulator() = default;

SimulationResult HybridSimulator::Run(HybridState start, const SimulationOptions& options,
                                      SimulationObserver* observer) {
  RunWiring wiring;
  wiring.observer = observer;
  return Run(std::move(start), options, wiring);
}

SimulationResult HybridSimulator::Run(HybridState start, const SimulationOptions& options,
                                      const RunWiring& wiring) {
  if (wiring.start_mode == StartMode::kRecompute) start.mode = model_.ModeAt(start.t, start.x);
  SimulationRun run(model_, solver_, options, wiring);
  return run.Run(std::move(start));
}

}  // namespace dribble
