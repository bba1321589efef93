#include "cli/simulate_command.h"

#include <algorithm>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/controller_csv.h"
#include "cli/exit_codes.h"
#include "cli/model_warnings.h"
#include "cli/orbit_command.h"
#include "cli/output_directory.h"
#include "cli/output_writers.h"
#include "cli/study.h"
#include "model/control/closed_loop_metrics.h"
#include "model/control/closed_loop_trial.h"
#include "model/simulation/observer_fan.h"
#include "model/simulation/period_metrics.h"
#include "model/simulation/simulator.h"
#include "model/simulation/trajectory_recorder.h"
#include "model/system/dribble_model.h"
#include "optim/design_evaluation.h"

namespace dribble {

namespace {

// The cycles in which the finger bent past the range of linear beam theory
// (PeriodMetrics::linear_theory_exceeded), as one warning line.
void WarnLinearTheory(const std::vector<PeriodMetrics>& periods, const FingerParams& finger,
                      std::ostream& err) {
  int exceeded = 0;
  double worst = 0.0;
  for (const PeriodMetrics& m : periods) {
    if (!m.linear_theory_exceeded) continue;
    ++exceeded;
    worst = std::max(worst, m.deflection_ratio);
  }
  if (exceeded == 0) return;
  err << LinearTheoryWarning(
      "in " + std::to_string(exceeded) + " of " + std::to_string(periods.size()) + " cycle(s)",
      worst, finger.deflection_ratio_limit);
}

}  // namespace

ClosedLoopTrial SimulateStudy(const DribbleModel& model, const SolverParams& solver,
                              const SimulationOptions& options, const HybridState& start,
                              RunWiring wiring) {
  // Closed loop: the controller samples the plant (seed Fig. 6); its log
  // becomes controller.csv.
  if (model.params().controller.enabled) {
    return RunClosedLoopTrial(model, solver, options, start, std::move(wiring));
  }
  ClosedLoopTrial run;
  PeriodMetricsRecorder recorder(model);
  ObserverFan fan({&recorder, wiring.observer});
  wiring.observer = &fan;
  run.result = HybridSimulator(model, solver).Run(start, options, wiring);
  run.plant = recorder.periods();
  return run;
}

double OutputInterval(const Study& study, const DribbleModel& model) {
  return study.simulate_output_interval > 0.0 ? study.simulate_output_interval
                                              : model.period() / 200.0;
}

namespace {

bool IsClosedLoop(const DribbleModel& model) { return model.params().controller.enabled; }

// summary.json (and --json): the outcome, the per-cycle metrics, the
// solver's statistics and, in closed loop, the controller's per-cycle
// figures and the run's closed-loop metrics (optim/metric_table.h names).
nlohmann::json SimulationSummary(const Study& study, const DribbleModel& model,
                                 const ClosedLoopTrial& run) {
  const SimulationResult& result = run.result;
  nlohmann::json cycles = nlohmann::json::array();
  for (const PeriodMetrics& m : run.plant) cycles.push_back(PeriodMetricsToJson(m, model.layout()));
  const auto& st = result.stats;
  nlohmann::json summary = {
      {"study", study.name},
      {"study_hash", study.content_hash},
      {"outcome", ToString(result.status.outcome)},
      {"message", result.status.message},
      {"t_end", result.status.t},
      {"periods_completed", result.periods_completed},
      {"period", model.period()},
      {"cycles", cycles},
      {"solver_stats",
       {{"method", ToString(result.method)},
        {"steps", st.steps},
        {"rhs_evals", st.rhs_evals},
        {"jacobian_evals", st.jac_evals},
        {"error_test_fails", st.error_test_fails},
        {"guard_evals", st.guard_evals},
        {"reinits", st.reinits}}},
  };
  if (IsClosedLoop(model)) {
    nlohmann::json metrics = nlohmann::json::object();
    for (const auto& [name, value] : ClosedLoopMetricValues(run.summary)) metrics[name] = value;
    summary["closed_loop"] = {{"sample_time", model.params().controller.sample_time},
                              {"samples", run.log.size()},
                              {"cycles", ClosedLoopMetricsToJson(run.periods)},
                              {"metrics", metrics}};
  }
  return summary;
}

// trajectory.csv, events.csv, controller.csv (closed loop) and
// summary.json, whose "files" lists them all.
void WriteSimulationFiles(const std::string& dir, const DribbleModel& model,
                          const TrajectoryRecorder& trajectory, const ClosedLoopTrial& run,
                          nlohmann::json* summary) {
  std::ostringstream csv, events;
  WriteTrajectoryCsv(trajectory.samples(), csv);
  WriteEventsCsv(model, trajectory.events(), events);
  WriteTextFile(dir + "/trajectory.csv", csv.str());
  WriteTextFile(dir + "/events.csv", events.str());
  (*summary)["files"] = {dir + "/trajectory.csv", dir + "/events.csv", dir + "/summary.json"};
  if (IsClosedLoop(model)) {
    std::ostringstream controller_csv;
    WriteControllerCsv(run.log, controller_csv);
    WriteTextFile(dir + "/controller.csv", controller_csv.str());
    (*summary)["files"].push_back(dir + "/controller.csv");
  }
  WriteTextFile(dir + "/summary.json", summary->dump(2) + "\n");
}

void PrintSimulation(const Study& study, const DribbleModel& model, const ClosedLoopTrial& run,
                     const std::string& out_dir, std::ostream& out) {
  const SimulationResult& result = run.result;
  out << "study '" << study.name << "', dof " << study.model.dof << ", period " << model.period()
      << " s\n";
  PrintPeriodTable(run.plant, out);
  if (IsClosedLoop(model)) {
    out << "closed loop (controller at " << 1.0 / model.params().controller.sample_time
        << " Hz):\n  cycle  lateral error [mm]  max estimate error [mm]  peak normal force [N]\n";
    for (const ClosedLoopPeriodMetrics& m : run.periods) {
      out << "  " << m.cycle << "      " << FormatShort(1e3 * m.lateral_error_start) << "      "
          << FormatShort(1e3 * m.max_estimate_error) << "      " << FormatShort(m.peak_normal_force)
          << "\n";
    }
  }
  out << "outcome: " << ToString(result.status.outcome);
  if (!result.status.message.empty()) out << " (" << result.status.message << ")";
  out << ", " << result.periods_completed << " period(s), " << result.stats.steps << " steps\n";
  if (!out_dir.empty()) {
    out << "wrote " << out_dir << "/{trajectory,events"
        << (IsClosedLoop(model) ? ",controller" : "") << "}.csv, summary.json\n";
  }
}

}  // namespace

int RunSimulate(const SimulateOptions& options, std::ostream& out, std::ostream& err) {
  StudyParseResult parsed;
  if (!LoadStudyOrReport(options.study_path, err, &parsed)) return kExitBadInput;
  if (options.cycles && !(*options.cycles >= 1 && *options.cycles <= kMaxStudyPeriods)) {
    err << "--cycles: must be in [1, " << kMaxStudyPeriods << "], got " << *options.cycles << "\n";
    return kExitBadInput;
  }
  if (!options.out_dir.empty() && !CheckOutputDirectory("--out", options.out_dir, err)) {
    return kExitBadInput;
  }
  const Study& study = parsed.study;
  const DribbleModel model(study.model, study.initial_state.position);
  SimulationOptions sim_options = study.simulate;
  if (options.cycles) sim_options.periods = *options.cycles;
  HybridState start;
  std::string start_note;
  if (!SimulationStart(study, model, &start, &start_note)) {
    err << options.study_path << ": " << start_note << "\n";
    return kExitComputationFailed;
  }
  if (!start_note.empty()) err << start_note << "\n";
  TrajectoryRecorder trajectory(model, OutputInterval(study, model));
  RunWiring wiring;
  wiring.observer = &trajectory;
  const ClosedLoopTrial run = SimulateStudy(model, study.solver, sim_options, start, wiring);
  nlohmann::json summary = SimulationSummary(study, model, run);
  if (!options.out_dir.empty()) {
    WriteSimulationFiles(options.out_dir, model, trajectory, run, &summary);
  }
  if (options.json) {
    out << summary.dump(2) << "\n";
  } else {
    PrintSimulation(study, model, run, options.out_dir, out);
  }
  WarnLinearTheory(run.plant, study.model.finger, err);
  return run.result.status.ok() ? kExitSuccess : kExitComputationFailed;
}

}  // namespace dribble
