#include "cli/simulate_command.h"

#include <algorithm>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/controller_csv.h"
#include "cli/exit_codes.h"
#include "cli/orbit_command.h"
#include "cli/model_warnings.h"
#include "cli/output_directory.h"
#include "cli/output_writers.h"
#include "cli/study.h"
#include "model/control/closed_loop_trial.h"
#include "model/control/closed_loop_metrics.h"
#include "model/system/dribble_model.h"
#include "model/simulation/period_metrics.h"
#include "model/simulation/observer_fan.h"
#include "model/simulation/simulator.h"
#include "model/simulation/trajectory_recorder.h"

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
  err << LinearTheoryWarning("in " + std::to_string(exceeded) + " of " +
                                 std::to_string(periods.size()) + " cycle(s)",
                             worst, finger.deflection_ratio_limit);
}

}  // namespace

int RunSimulate(const SimulateOptions& options, std::ostream& out, std::ostream& err) {
  StudyParseResult parsed;
  if (!LoadStudyOrReport(options.study_path, err, &parsed)) return kExitBadInput;
  if (options.cycles && !(*options.cycles >= 1 && *options.cycles <= kMaxStudyPeriods)) {
    err << "--cycles: must be in [1, " << kMaxStudyPeriods << "], got " << *options.cycles
        << "\n";
    return kExitBadInput;
  }
  if (!options.out_dir.empty() && !CheckOutputDirectory("--out", options.out_dir, err)) {
    return kExitBadInput;
  }
  const Study& study = parsed.study;
  const DribbleModel model(study.model, study.initial_state.position);
  SimulationOptions sim_options = study.simulate;
  if (options.cycles) sim_options.periods = *options.cycles;
  const double interval = study.simulate_output_interval > 0.0 ? study.simulate_output_interval
                                                               : model.period() / 200.0;
  TrajectoryRecorder trajectory(model, interval);
  HybridState start;
  std::string start_note;
  if (!SimulationStart(study, model, &start, &start_note)) {
    err << options.study_path << ": " << start_note << "\n";
    return kExitComputationFailed;
  }
  if (!start_note.empty()) err << start_note << "\n";
  // Closed loop: the controller samples the plant (seed Fig. 6); its log
  // becomes controller.csv.
  const bool closed_loop = model.params().controller.enabled;
  ClosedLoopTrial run;
  if (closed_loop) {
    run = RunClosedLoopTrial(model, study.solver, sim_options, start, &trajectory);
  } else {
    PeriodMetricsRecorder recorder(model);
    ObserverFan fan({&recorder, &trajectory});
    run.result = HybridSimulator(model, study.solver).Run(start, sim_options, &fan);
    run.plant = recorder.periods();
  }
  const SimulationResult& result = run.result;
  const std::vector<PeriodMetrics>& periods = run.plant;
  const std::vector<ControllerSample>& controller_log = run.log;

  nlohmann::json cycles = nlohmann::json::array();
  for (const PeriodMetrics& m : periods) {
    cycles.push_back(PeriodMetricsToJson(m, model.layout()));
  }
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
       {{"method", ToString(result.method)}, {"steps", st.steps}, {"rhs_evals", st.rhs_evals},
        {"jacobian_evals", st.jac_evals}, {"error_test_fails", st.error_test_fails},
        {"guard_evals", st.guard_evals}, {"reinits", st.reinits}}},
  };
  const std::vector<ClosedLoopPeriodMetrics>& closed_loop_metrics = run.periods;
  if (closed_loop) {
    summary["closed_loop"] = {{"sample_time", model.params().controller.sample_time},
                              {"samples", controller_log.size()},
                              {"cycles", ClosedLoopMetricsToJson(closed_loop_metrics)}};
  }
  if (!options.out_dir.empty()) {
    std::ostringstream csv, events;
    WriteTrajectoryCsv(trajectory.samples(), csv);
    WriteEventsCsv(model, trajectory.events(), events);
    WriteTextFile(options.out_dir + "/trajectory.csv", csv.str());
    WriteTextFile(options.out_dir + "/events.csv", events.str());
    WriteTextFile(options.out_dir + "/summary.json", summary.dump(2) + "\n");
    summary["files"] = {options.out_dir + "/trajectory.csv", options.out_dir + "/events.csv",
                        options.out_dir + "/summary.json"};
    if (closed_loop) {
      std::ostringstream controller_csv;
      WriteControllerCsv(controller_log, controller_csv);
      WriteTextFile(options.out_dir + "/controller.csv", controller_csv.str());
      summary["files"].push_back(options.out_dir + "/controller.csv");
      // summary.json was written before: rewrite it with the full list.
      WriteTextFile(options.out_dir + "/summary.json", summary.dump(2) + "\n");
    }
  }
  if (options.json) {
    out << summary.dump(2) << "\n";
  } else {
    out << "study '" << study.name << "', dof " << study.model.dof << ", period "
        << model.period() << " s\n";
    PrintPeriodTable(periods, out);
    if (closed_loop) {
      out << "closed loop (controller at " << 1.0 / model.params().controller.sample_time
          << " Hz):\n  cycle  lateral error [mm]  max estimate error [mm]  peak normal force [N]\n";
      for (const ClosedLoopPeriodMetrics& m : closed_loop_metrics) {
        out << "  " << m.cycle << "      " << FormatShort(1e3 * m.lateral_error_start) << "      "
            << FormatShort(1e3 * m.max_estimate_error) << "      "
            << FormatShort(m.peak_normal_force) << "\n";
      }
    }
    out << "outcome: " << ToString(result.status.outcome);
    if (!result.status.message.empty()) out << " (" << result.status.message << ")";
    out << ", " << result.periods_completed << " period(s), " << st.steps << " steps\n";
    if (!options.out_dir.empty()) {
      out << "wrote " << options.out_dir << "/{trajectory,events" << (closed_loop ? ",controller" : "")
          << "}.csv, summary.json\n";
    }
  }
  WarnLinearTheory(periods, study.model.finger, err);
  return result.status.ok() ? kExitSuccess : kExitComputationFailed;
}

}  // namespace dribble
