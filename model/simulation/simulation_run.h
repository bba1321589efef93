#pragma once
/// The one simulation loop, in named parts, whatever the integrator
/// back-end:
///
///   Start          check the start, build the integrator, first sample
///   Advance        one integrator step, then WatchStep over it
///   WatchStep      the guards over the step, piece by piece between the
///                  controller samples inside it (TakeSample at each)
///   HandleCrossing a guard crossing: refine the state there, apply the
///                  guards' actions and saltation matrices, Restart
///   AtStopTime     a period end (ClosePeriod) or a sample instant the
///                  integrator stopped at
///   Finish         the final state, sensitivities, energies, statistics
///
/// One SimulationRun is one HybridSimulator::Run; it is not reused.
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "model/simulation/guard_watch.h"
#include "model/simulation/hybrid_ode.h"
#include "model/simulation/integrator.h"
#include "model/simulation/servo_track.h"
#include "model/simulation/simulator.h"

namespace dribble {

class SimulationRun {
 public:
  SimulationRun(const DribbleModel& model, const SolverParams& solver,
                const SimulationOptions& options, const RunWiring& wiring);
  ~SimulationRun();
  SimulationRun(const SimulationRun&) = delete;
  SimulationRun& operator=(const SimulationRun&) = delete;

  /// Simulates from `start` (its mode as given).
  SimulationResult Run(HybridState start);

 private:
  class PlantInterpolant;

  bool Start(HybridState start);
  bool StartIsOutsideTheModel();
  void CreateIntegrator();
  void Advance();
  // The guards over the last step [t_begin, integrator time]; true if a
  // crossing ended the step early (the integrator has restarted there, or
  // the run ended).
  bool WatchStep(double t_begin);
  // Off the grid: the controller samples strictly inside the step, watched
  // up to each; a crossing before one of them ends the walk.
  std::optional<GuardCrossing> WalkSamplesInside(double* piece_begin);
  // True when the integrator restarted at the crossing or the run ended.
  bool HandleCrossing(const GuardCrossing& crossing, double piece_begin);
  // The state (and sensitivities, energies) at a located crossing, refined
  // by the back-end and, where it refines, by one Newton step on the guard.
  void RefineAt(const GuardCrossing& crossing);
  bool ApplyCrossing(const GuardCrossing& crossing);
  void ApplySaltation(Guard guard, const std::vector<double>& x_minus, const ContactMode& before);
  void AtStopTime();
  void ClosePeriod();
  void TakeSample(double t, std::vector<double>* x);
  // `crossed_here`: the guards of the crossing restarted on (nullable).
  void Restart(bool same_rhs, const std::array<int, kNumGuards>* crossed_here = nullptr);
  // Cumulative energies at t inside the last step (nullptr without them).
  const double* EnergyAt(double t);
  void Finish(SimulationOutcome outcome, const std::string& message);
  void Collect();

  bool sampled() const { return wiring_.sampled != nullptr; }
  // Whether the integrator stops at every controller sample: in contact
  // (the next interval's hand depends on the command computed at the
  // sample), or always for the reference servo and the impedance hand.
  bool StopsAtSamples() const;
  double NextSampleTime() const;
  double StopTime() const;
  const double* Integrated();

  const DribbleModel& model_;
  SolverParams solver_;
  SimulationOptions options_;
  RunWiring wiring_;
  SimulationResult result_;
  HybridState& s_;
  IntegrationMethod method_;
  int ns_ = 0, np_ = 0;

  std::unique_ptr<HybridOde> ode_;
  std::unique_ptr<Integrator> integrator_;
  std::unique_ptr<PlantInterpolant> interpolant_;
  GuardWatch watch_;
  std::optional<ServoTrack> track_;
  bool restart_at_samples_ = false;
  bool samples_off_grid_ = false;  // stepping over samples in flight allowed

  Eigen::MatrixXd sensitivities_;
  std::vector<double> x_integrated_, sample_scratch_;
  int nq_ = 0;
  std::vector<double> energy_before_restart_, energy_, quadratures_;

  double t0_ = 0.0, period_ = 0.0, period_start_ = 0.0, period_end_ = 0.0;
  int samples_per_period_ = 0, sample_in_period_ = 1;
  int period_index_ = 0, events_this_period_ = 0, periods_without_hand_contact_ = 0;
  long steps_this_period_ = 0;
  bool hand_contact_this_period_ = false;
  // Per contact mode (floor, finger bits): the longest step of the last
  // visit to that mode, whose quarter is the first step tried on the next
  // restart into it; and the longest step of the current visit.
  std::array<double, 4> longest_step_in_mode_{};
  double longest_step_this_visit_ = 0.0;
  ContactMode visit_mode_;
  double StepHint();
  bool done_ = false;
  double wall_start_ = 0.0;
};

}  // namespace dribble
