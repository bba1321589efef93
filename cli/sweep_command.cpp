#include "cli/sweep_command.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/design_sweep.h"
#include "cli/exit_codes.h"
#include "cli/output_directory.h"
#include "cli/output_writers.h"
#include "cli/process_group.h"
#include "cli/progress_reporter.h"
#include "cli/rank_messages.h"
#include "cli/study.h"
#include "model/analysis/parameter_sweep.h"

namespace dribble {

namespace {

std::string Num(double v) { return FormatFull(v); }

// A number, or an empty cell where a point has none (never a made-up 0).
std::string Cell(bool has, double v) { return has ? Num(v) : std::string(); }

// One row per point: parameters, outcome, stability, the two largest
// multipliers, the orbit's metrics, where its start came from, and its
// fixed point (the section time and one column per map coordinate).
std::string SweepCsv(const SweepResult& r, const SweepOptions& o) {
  std::ostringstream csv;
  csv << o.first.path;
  if (o.second) csv << ',' << o.second->path;
  csv << ",status,newton_iterations,spectral_radius,stable,"
         "multiplier0_re,multiplier0_im,multiplier1_re,multiplier1_im,"
         "contact_time_hand,contact_time_floor,peak_power,energy_per_cycle,peak_hand_force,"
         "peak_floor_force,apex_height,peak_deflection,deflection_ratio,max_stress,"
         "source,branch_changed,section_time";
  for (const std::string& name : r.coordinates) csv << ",fixed_point." << name;
  csv << '\n';
  for (const SweepPoint& p : r.points) {
    csv << Num(p.first);
    if (o.second) csv << ',' << Num(p.second);
    const std::string status =
        p.status == OrbitStatus::kSimulationFailed ? ToString(p.failure) : ToString(p.status);
    csv << ',' << status << ',' << p.newton_iterations << ',' << Cell(p.ok(), p.spectral_radius)
        << ',' << (p.stable ? 1 : 0);
    for (int k = 0; k < 2; ++k) {
      const bool has = k < static_cast<int>(p.multipliers.size());
      csv << ',' << Cell(has, has ? p.multipliers[k].real() : 0.0) << ','
          << Cell(has, has ? p.multipliers[k].imag() : 0.0);
    }
    const PeriodMetrics& m = p.metrics;
    for (double v : {m.contact_time_hand, m.contact_time_floor, m.peak_power, m.energy_per_cycle,
                     m.peak_hand_force, m.peak_floor_force, m.apex_height, m.peak_deflection,
                     m.deflection_ratio, m.max_stress}) {
      csv << ',' << Cell(p.ok(), v);
    }
    csv << ',' << ToString(p.source) << ',' << (p.branch_changed ? 1 : 0) << ','
        << Cell(p.ok(), p.on_orbit.time);
    for (std::size_t k = 0; k < r.coordinates.size(); ++k) {
      const bool has = p.ok() && static_cast<int>(k) < p.fixed_point.size();
      csv << ',' << Cell(has, has ? p.fixed_point[k] : 0.0);
    }
    csv << '\n';
  }
  return csv.str();
}

nlohmann::json Summary(const SweepResult& r, const SweepOptions& o, const Study& study) {
  nlohmann::json intervals = nlohmann::json::array();
  for (const auto& s : r.stable_intervals) {
    nlohmann::json j = {{"from", s.from}, {"to", s.to}};
    if (o.second) j["second"] = s.second;
    intervals.push_back(j);
  }
  nlohmann::json bifurcations = nlohmann::json::array();
  for (const auto& b : r.bifurcations) {
    nlohmann::json j = {{"kind", b.kind},
                        {"value", b.first},
                        {"multiplier", {b.multiplier.real(), b.multiplier.imag()}},
                        {"stable_below", b.stable_below}};
    if (o.second) j["second"] = b.second;
    bifurcations.push_back(j);
  }
  int converged = 0;
  for (const auto& p : r.points) converged += p.ok();
  nlohmann::json summary = {{"study", study.name},
                            {"study_hash", study.content_hash},
                            {"param", o.first.path},
                            {"from", o.first.from},
                            {"to", o.first.to},
                            {"steps", o.first.steps},
                            {"points", r.points.size()},
                            {"converged", converged},
                            {"coordinates", r.coordinates},
                            {"stable_intervals", intervals},
                            {"bifurcations", bifurcations}};
  if (o.second) {
    summary["second"] = {{"param", o.second->path},
                         {"from", o.second->from},
                         {"to", o.second->to},
                         {"steps", o.second->steps}};
  }
  return summary;
}

SweepProblem SweepProblemOf(const Study& study, const ReturnMapOptions& map_options) {
  SweepProblem problem;
  problem.base = study.model;
  problem.start = StudyStart(study);
  problem.orbit = StudyOrbitSettings(study);
  problem.orbit.map = map_options;
  return problem;
}

// Bifurcations, outputs and the exit code, from every point of the grid.
int FinishSweepOnRoot(const SweepCommandOptions& options, const SweepOptions& sweep,
                      const Study& study, const ReturnMapOptions& map_options, SweepResult* merged,
                      ProgressReporter* progress, std::ostream& out, std::ostream& err) {
  SweepResult& result = *merged;
  if (!result.interrupted) {
    FinishSweep(SweepProblemOf(study, map_options), sweep, &result);
  }
  if (progress != nullptr) progress->Finish("", !result.interrupted);
  if (result.interrupted) {
    err << "interrupted after " << result.points_done << " points; nothing written\n";
    return InterruptExitCode();
  }
  const nlohmann::json summary = Summary(result, sweep, study);
  if (!options.out_dir.empty()) {
    WriteTextFile(options.out_dir + "/sweep.csv", SweepCsv(result, sweep));
    WriteTextFile(options.out_dir + "/sweep_summary.json", summary.dump(2) + "\n");
  }
  if (options.json) {
    out << summary.dump(2) << "\n";
  } else {
    out << "sweep of " << sweep.first.path << " over [" << FormatNumber(sweep.first.from) << ", "
        << FormatNumber(sweep.first.to) << "], " << result.points.size() << " points, "
        << summary["converged"].get<int>() << " with a period-1 orbit\n";
    for (const auto& s : result.stable_intervals) {
      out << "  stable for " << FormatNumber(s.from) << " .. " << FormatNumber(s.to);
      if (sweep.second) out << " at " << sweep.second->path << " = " << FormatNumber(s.second);
      out << "\n";
    }
    for (const auto& b : result.bifurcations) {
      out << "  " << b.kind << " at " << FormatNumber(b.first) << " (multiplier "
          << FormatNumber(b.multiplier.real()) << (b.multiplier.imag() >= 0 ? "+" : "")
          << FormatNumber(b.multiplier.imag()) << "i)\n";
    }
    if (!options.out_dir.empty())
      out << "wrote " << options.out_dir << "/sweep.csv, sweep_summary.json\n";
  }
  return summary["converged"].get<int>() > 0 ? kExitSuccess : kExitComputationFailed;
}

}  // namespace

int RunSweepCommand(const SweepCommandOptions& options, std::ostream& out, std::ostream& err) {
  const SingleProcess single{};
  const ProcessGroup& group = options.group ? *options.group : single;
  // Every rank reads and checks the same study, so they all leave here alike
  // (before any collective) on bad input; only rank 0 says why.
  std::ostream silent(nullptr);  // no stream buffer: output is dropped
  std::ostream& report_err = group.root() ? err : silent;
  StudyParseResult parsed;
  if (!LoadStudyOrReport(options.study_path, report_err, &parsed)) return kExitBadInput;
  const Study& study = parsed.study;
  SweepOptions sweep = study.sweep_settings.options;
  if (!options.param.empty()) {
    sweep.first = {options.param,     options.from,
                   options.to,        options.steps > 0 ? options.steps : 11,
                   options.log_scale, {}};
    sweep.second.reset();
  } else if (!study.sweep_settings.present) {
    report_err << options.study_path
               << ": no sweep section; give --param PATH --from A --to B --steps N\n";
    return kExitBadInput;
  }
  if (options.threads > 0) sweep.threads = options.threads;
  sweep.rank = group.rank();
  sweep.ranks = group.size();
  const ValidationReport report = Validate(sweep, study.model);
  if (!report.ok()) {
    report_err << report.ToString();
    return kExitBadInput;
  }
  if (!OutputDirectoryReady(options.out_dir, group, err)) return kExitBadInput;
  if (study.sweep_settings.scoring.kind == EvaluationKind::kClosedLoopTrial) {
    if (group.size() > 1) {
      report_err << options.study_path
                 << ": sweep.evaluation: closed-loop trial sweeps run in one process (use "
                    "--threads); got "
                 << group.size() << " MPI ranks\n";
      return kExitBadInput;
    }
    return RunDesignSweep(options, study, sweep, out, err);
  }
  ReturnMapOptions map_options = study.poincare_settings.map;
  const InterruptScope interrupt_scope;  // Ctrl-C stops between points
  sweep.stop_requested = [] { return InterruptRequested(); };
  std::unique_ptr<ProgressReporter> progress;
  if (options.progress && group.root()) {
    int share = 0;  // rank 0 reports its own points: the others are not heard until the end
    for (int i = 0; i < SweepPointCount(sweep); ++i) share += SweepPointOwned(sweep, i);
    progress =
        std::make_unique<ProgressReporter>(err, "sweep", std::max(1, share), StderrIsTerminal());
    sweep.on_point = [&](int done, int) { progress->Update(done); };
  }
  if (options.on_point) {
    auto show = sweep.on_point;
    sweep.on_point = [show, hook = options.on_point](int done, int total) {
      if (show) show(done, total);
      hook(done);
    };
  }
  SweepResult result = SolveSweepPoints(SweepProblemOf(study, map_options), sweep);
  if (group.size() > 1) {
    const std::vector<std::string> shares = group.GatherToRoot(EncodeSweepShare(result, sweep));
    if (!group.root()) return std::stoi(group.Broadcast(""));
    for (std::size_t r = 1; r < shares.size(); ++r) MergeSweepShare(shares[r], &result);
  }
  // Rank 0 alone from here: it tells the others its exit code at the end.
  const int code =
      FinishSweepOnRoot(options, sweep, study, map_options, &result, progress.get(), out, err);
  if (group.size() > 1) group.Broadcast(std::to_string(code));
  return code;
}

}  // namespace dribble
