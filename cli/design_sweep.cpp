#include "cli/design_sweep.h"

#include <atomic>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/output_writers.h"
#include "cli/progress_reporter.h"
#include "cli/study_evaluation.h"
#include "optim/design_space.h"
#include "optim/metric_table.h"
#include "optim/parallel_for.h"

namespace dribble {

namespace {

struct GridPoint {
  double first = 0.0, second = 0.0;
  DesignEvaluation evaluation;
};

std::vector<GridPoint> GridOf(const SweepOptions& sweep) {
  std::vector<GridPoint> grid;
  const int rows = sweep.second ? sweep.second->steps : 1;
  for (int row = 0; row < rows; ++row) {
    for (int i = 0; i < sweep.first.steps; ++i) {
      grid.push_back({sweep.first.Value(i), sweep.second ? sweep.second->Value(row) : 0.0, {}});
    }
  }
  return grid;
}

// The study's path "model.finger.thickness" as a design parameter path.
std::string ParameterOf(const std::string& path) {
  return path.rfind("model.", 0) == 0 ? path.substr(6) : path;
}

// One row per point: the axes, the status, every metric (empty where the
// point has none: never a made-up 0).
std::string DesignSweepCsv(const std::vector<GridPoint>& grid, const SweepOptions& sweep) {
  std::ostringstream csv;
  csv << sweep.first.path;
  if (sweep.second) csv << ',' << sweep.second->path;
  csv << ",status";
  for (const std::string& name : MetricNames()) csv << ',' << name;
  csv << '\n';
  for (const GridPoint& p : grid) {
    csv << FormatFull(p.first);
    if (sweep.second) csv << ',' << FormatFull(p.second);
    csv << ',' << ToString(p.evaluation.outcome);
    for (const std::string& name : MetricNames()) {
      const double v = p.evaluation.Metric(name);
      csv << ',' << (std::isfinite(v) ? FormatFull(v) : std::string());
    }
    csv << '\n';
  }
  return csv.str();
}

void PrintTable(const std::vector<GridPoint>& grid, const SweepOptions& sweep, std::ostream& out) {
  const char* shown[] = {"ball_lost_fraction",   "ball_lost",     "lateral_convergence_rate",
                         "steady_lateral_error", "cycles_to_1mm", "peak_finger_force"};
  out << sweep.first.path;
  if (sweep.second) out << "  " << sweep.second->path;
  out << "  status";
  for (const char* name : shown) out << "  " << name;
  out << '\n';
  for (const GridPoint& p : grid) {
    out << FormatShort(p.first);
    if (sweep.second) out << "  " << FormatShort(p.second);
    out << "  " << ToString(p.evaluation.outcome);
    for (const char* name : shown) {
      const double v = p.evaluation.Metric(name);
      out << "  " << (std::isfinite(v) ? FormatShort(v) : std::string("-"));
    }
    out << '\n';
  }
}

}  // namespace

int RunDesignSweep(const SweepCommandOptions& options, const Study& study,
                   const SweepOptions& sweep, std::ostream& out, std::ostream& err) {
  std::vector<GridPoint> grid = GridOf(sweep);
  const SweepSettings& settings = study.sweep_settings;
  const InterruptScope interrupt_scope;  // Ctrl-C stops between points
  std::unique_ptr<ProgressReporter> progress;
  if (options.progress) {
    progress = std::make_unique<ProgressReporter>(err, "sweep", static_cast<long>(grid.size()),
                                                  StderrIsTerminal());
  }
  std::atomic<long> done{0};
  std::atomic<bool> stopped{false};
  ParallelFor(static_cast<int>(grid.size()), sweep.threads, [&](int k) {
    if (stopped || InterruptRequested()) {
      stopped = true;
      return;
    }
    GridPoint& p = grid[static_cast<std::size_t>(k)];
    ModelParams params = study.model;
    SetDesignParameter(&params, ParameterOf(sweep.first.path), p.first);
    if (sweep.second) SetDesignParameter(&params, ParameterOf(sweep.second->path), p.second);
    p.evaluation = EvaluateStudyDesign(study, settings.scoring, settings.robustness, params);
    const long now = ++done;
    if (progress) progress->Update(now);
    if (options.on_point) options.on_point(static_cast<int>(now));
  });
  if (progress) progress->Finish("", !stopped);
  if (stopped) {
    err << "interrupted after " << done << " points; nothing written\n";
    return InterruptExitCode();
  }
  int succeeded = 0;
  for (const GridPoint& p : grid) succeeded += p.evaluation.ok();
  const nlohmann::json summary = {
      {"study", study.name},
      {"study_hash", study.content_hash},
      {"evaluation", ToString(settings.scoring.kind)},
      {"cycles", settings.scoring.cycles},
      {"robust_samples", settings.robustness.robust ? settings.robustness.options.samples : 0},
      {"param", sweep.first.path},
      {"points", grid.size()},
      {"succeeded", succeeded}};
  if (!options.out_dir.empty()) {
    WriteTextFile(options.out_dir + "/sweep.csv", DesignSweepCsv(grid, sweep));
    WriteTextFile(options.out_dir + "/sweep_summary.json", summary.dump(2) + "\n");
  }
  if (options.json) {
    out << summary.dump(2) << "\n";
  } else {
    PrintTable(grid, sweep, out);
    if (!options.out_dir.empty()) {
      out << "wrote " << options.out_dir << "/sweep.csv, sweep_summary.json\n";
    }
  }
  return succeeded > 0 ? kExitSuccess : kExitComputationFailed;
}

}  // namespace dribble
