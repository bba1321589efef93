#include "cli/optimize_command.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>

#include "cli/exit_codes.h"
#include "cli/optimized_study.h"
#include "cli/output_directory.h"
#include "cli/output_writers.h"
#include "cli/process_group.h"
#include "cli/progress_reporter.h"
#include "cli/rank_messages.h"
#include "cli/result_readers.h"
#include "cli/store_lock.h"
#include "cli/study.h"
#include "cli/study_evaluation.h"
#include "cli/version.h"
#include "optim/design_problem.h"
#include "optim/metric_table.h"
#include "optim/optimization_campaign.h"
#include "optim/optimizer.h"
#include "optim/parallel_for.h"
#include "optim/rank_stores.h"
#include "optim/robustness.h"
#include "optim/study_store.h"

namespace dribble {

namespace {

nlohmann::json MetricsJson(const DesignEvaluation& e) {
  nlohmann::json m = nlohmann::json::object();
  for (const auto& [name, value] : e.metrics) m[name] = value;
  return m;
}

// Whether the run has a best design: some evaluation succeeded. Without
// one there is no objective and no metric to show (null, "none"), never a
// made-up 0 or NaN.
bool HasBestDesign(const OptimizationResult& r) { return !r.design.empty() && r.evaluation.ok(); }

// A metric or constraint value for the text output: "none" when there is
// no value, "unbounded (...)" for an infinite safety factor.
std::string ValueText(double value) {
  if (std::isnan(value)) return "none";
  if (std::isinf(value) && value > 0.0) return "unbounded (no stress in the cycle)";
  return FormatNumber(value);
}

// Failed evaluations within this distance of the optimum (scaled
// coordinates, max norm) are "near" it: 100 of the optimiser's final steps
// (xtol_rel), the scale on which it resolved the optimum.
double NearFailureRadius(const OptimizerOptions& options) { return 100.0 * options.xtol_rel; }

nlohmann::json FailuresJson(const FailureSummary& f) {
  nlohmann::json by_reason = nlohmann::json::object();
  for (const auto& [reason, count] : f.by_reason) by_reason[reason] = count;
  return {
      {"by_reason", by_reason}, {"near_optimum", f.near_optimum}, {"near_radius_scaled", f.radius}};
}

// "ball_lost 3, not_converged 1".
std::string FailureCounts(const FailureSummary& f) {
  std::string text;
  for (const auto& [reason, count] : f.by_reason) {
    text += (text.empty() ? "" : ", ") + reason + " " + std::to_string(count);
  }
  return text;
}

nlohmann::json RunJson(const OptimizationResult& r, const std::string& material,
                       const FailureSummary& failures) {
  nlohmann::json design = nlohmann::json::object();
  for (std::size_t i = 0; i < r.names.size() && i < r.design.size(); ++i)
    design[r.names[i]] = r.design[i];
  const bool has_design = HasBestDesign(r);
  nlohmann::json constraints = nlohmann::json::array();
  for (const auto& c : r.constraints) {
    constraints.push_back({{"constraint", c.label},
                           {"metric", c.metric},
                           {"value", c.value},
                           {"bound", c.bound},
                           {"active", c.active},
                           {"satisfied", c.satisfied}});
  }
  return {{"material", material},
          {"design", design},
          {"metrics", MetricsJson(r.evaluation)},
          {"objective", has_design && std::isfinite(r.objective) ? nlohmann::json(r.objective)
                                                                 : nlohmann::json()},
          {"constraints", constraints},
          {"feasible", r.feasible},
          {"termination", r.TerminationName()},
          {"message", r.message},
          {"evaluations", r.evaluations},
          {"replayed", r.replayed},
          {"failed_evaluations", r.failed},
          {"wall_time_s", r.wall_time_s},
          {"backend", r.backend},
          {"gradient", r.gradient ? nlohmann::json(ToString(*r.gradient)) : nlohmann::json()},
          {"failures", FailuresJson(failures)}};
}

// The optimize.pareto front (epsilon-constraint sweeps) and its files.
int RunParetoFront(const OptimizeCommandOptions& options, const Study& study,
                   const EvaluationSettings& evaluation, StudyStore* store, std::ostream& out,
                   std::ostream& err) {
  const OptimizeSettings& settings = study.optimize_settings;
  if (settings.pareto.metrics.empty()) {
    err << options.study_path << ": optimize.pareto: --pareto needs a pareto section\n";
    return kExitBadInput;
  }
  const ParetoFront front = ComputeParetoFront(
      [&](const ObjectiveSpec& spec, int run) {
        DesignProblem problem(study.model, StudyStart(study), evaluation,
                              DesignSpace(settings.variables, study.model), spec, {store, run});
        problem.stop_requested = [] { return InterruptRequested(); };
        return problem;
      },
      settings.objective, settings.pareto, settings.optimizer, study.solver.rtol, options.threads);
  if (InterruptRequested()) {
    err << "interrupted after " << front.evaluations << " evaluations; "
        << (store ? "rerun with the same --store to resume\n"
                  : "nothing kept (no --store to resume from)\n");
    return InterruptExitCode();
  }
  std::string csv;
  for (const auto& n : front.names) csv += n + ",";
  for (const auto& m : settings.pareto.metrics) csv += m.metric + ",";
  csv += "dominated\n";
  nlohmann::json points = nlohmann::json::array();
  int kept = 0;
  for (const ParetoPoint& p : front.points) {
    for (double v : p.design) csv += FormatFull(v) + ",";
    for (double v : p.values) csv += FormatFull(v) + ",";
    csv += std::string(p.dominated ? "1" : "0") + "\n";
    if (p.dominated) continue;
    ++kept;
    nlohmann::json design = nlohmann::json::object(), values = nlohmann::json::object();
    for (std::size_t i = 0; i < front.names.size(); ++i) design[front.names[i]] = p.design[i];
    for (std::size_t i = 0; i < p.values.size(); ++i) {
      values[settings.pareto.metrics[i].metric] = p.values[i];
    }
    points.push_back({{"design", design}, {"metrics", values}});
  }
  const nlohmann::json summary = {{"study", study.name},
                                  {"study_hash", study.content_hash},
                                  {"pareto", points},
                                  {"evaluations", front.evaluations}};
  if (!options.out_dir.empty()) {
    WriteTextFile(options.out_dir + "/pareto.csv", csv);
    WriteTextFile(options.out_dir + "/pareto.json", summary.dump(2) + "\n");
  }
  if (options.json) {
    out << summary.dump(2) << "\n";
  } else {
    out << "Pareto front of '" << study.name << "': " << kept << " non-dominated of "
        << front.points.size() << " feasible designs, " << front.evaluations << " evaluations\n"
        << csv;
  }
  return kept > 0 ? kExitSuccess : kExitComputationFailed;
}

// What the study's store and its rank journals are of.
StoreIdentity StoreOf(const Study& study) {
  return {study.content_hash, study.optimize.dump(), ProgramVersion()};
}

// Opens the study's store at `path` and takes its writer's lock (kept in
// *lock for the run), then merges rank journals a killed spread run left;
// an exit code and the reason on `err` if not. The store's folder must
// exist (docs/optimization.md); another study's store or rank journal is
// bad input, a store that another process writes is refused at once.
int OpenStore(const std::string& path, const Study& study, std::unique_ptr<StoreLock>* lock,
              std::unique_ptr<StudyStore>* store, std::ostream& err) {
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(folder.empty() ? "." : folder, ec)) {
    err << "--store " << path << ": the folder " << folder.string()
        << " does not exist (create it first: --store does not)\n";
    return kExitBadInput;
  }
  try {
    *lock = std::make_unique<StoreLock>(
        path, DescribeThisProcess("dribble optimize " + study.source_path));
    *store = OpenStudyStore(path, StoreOf(study));
    MergeRankStores(path, StoreOf(study), store->get());
  } catch (const StoreMismatch& e) {
    err << "--store " << path << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const StoreBusy& e) {
    err << e.what() << "\n";
    return kExitComputationFailed;
  }
  return kExitSuccess;
}

// The robust aggregate of `design` with its samples spread over `group`:
// rank k solves the samples s with s % size == k (on `threads` threads),
// rank 0 gathers them and sends all of them to every rank, and each rank
// aggregates the same samples, so every rank's optimiser takes the same next
// step. Collective: the ranks call it for the same designs in the same order
// (they run one optimisation in lock-step, see RunOptimize).
DesignEvaluation SpreadRobustEvaluation(const ModelParams& design, const Study& study,
                                        const ProcessGroup& group, int threads) {
  const SampleEvaluator evaluate = StudySampleEvaluator(study, study.optimize_settings.scoring);
  const RobustnessOptions& robustness = study.optimize_settings.robustness;
  const std::vector<ModelParams> perturbed = RobustnessSamples(design, robustness);
  std::vector<int> own;
  for (int s = 0; s < static_cast<int>(perturbed.size()); ++s) {
    if (s % group.size() == group.rank()) own.push_back(s);
  }
  IndexedSamples solved(own.size());
  ParallelFor(static_cast<int>(own.size()), threads, [&](int k) {
    const int s = own[static_cast<std::size_t>(k)];
    solved[static_cast<std::size_t>(k)] = {s, evaluate(perturbed[static_cast<std::size_t>(s)])};
  });
  const std::vector<std::string> shares = group.GatherToRoot(EncodeSamples(solved));
  IndexedSamples all;
  for (const std::string& share : shares) {
    for (auto& sample : DecodeSamples(share)) all.push_back(std::move(sample));
  }
  all = DecodeSamples(group.Broadcast(EncodeSamples(all)));
  std::vector<DesignEvaluation> samples(perturbed.size());
  std::vector<bool> filled(perturbed.size(), false);
  for (auto& [s, sample] : all) {
    if (s < 0 || static_cast<std::size_t>(s) >= samples.size() ||
        filled[static_cast<std::size_t>(s)]) {
      throw std::runtime_error("a rank sent robustness sample " + std::to_string(s) +
                               " twice or outside the " + std::to_string(samples.size()) +
                               " samples");
    }
    samples[static_cast<std::size_t>(s)] = std::move(sample);
    filled[static_cast<std::size_t>(s)] = true;
  }
  if (std::find(filled.begin(), filled.end(), false) != filled.end()) {
    throw std::runtime_error("the ranks did not solve every robustness sample");
  }
  return AggregateRobustness(std::move(samples), robustness).aggregate;
}

// Ctrl-C: every finished evaluation is already one committed store transaction.
int ReportInterruption(const std::vector<OptimizationResult>& runs, bool stored,
                       std::ostream& err) {
  long done = 0;
  for (const auto& r : runs) done += r.evaluations;
  err << "interrupted after " << done << " evaluations; "
      << (stored ? "rerun with the same --store to resume\n"
                 : "nothing kept (no --store to resume from)\n");
  return InterruptExitCode();
}

// The optimum's study beside the result, its entry in the result; a line
// for the summary, or the reason it was not written on `err`.
void AddOptimizedStudy(const OptimizeCommandOptions& options, const Study& study,
                       const std::string& material, const OptimizationResult& r,
                       nlohmann::json* result, std::vector<std::string>* wrote, std::ostream& err) {
  if (r.design.empty()) return;
  const OptimizedStudy o = WriteOptimizedStudy(study, material, r.design, options.out_dir);
  if (!o.ok) {
    err << "warning: optimized_study.json not written: " << o.message << "\n";
    (*result)["optimized_study"] = {{"message", o.message}};
    return;
  }
  (*result)["optimized_study"] = {{"path", RelativeTo(o.path, options.out_dir)},
                                  {"hash", o.hash},
                                  {"section_time", o.section_time},
                                  {"event_distance_s", o.event_distance_s},
                                  {"section_moved", o.moved},
                                  {"initial_state_on_orbit", o.initial_state_on_orbit}};
  wrote->push_back(o.path + " (the optimum, initial_state " +
                   (o.initial_state_on_orbit
                        ? "on its orbit at t = " + FormatShort(o.section_time, 6) + " s, " +
                              FormatShort(o.event_distance_s * 1e3) +
                              " ms from the nearest contact event"
                        : std::string("of the study: closed loop")) +
                   ")");
}
// The optimum's metrics the summary shows: the orbit's main ones, or a
// closed-loop trial's plant and closed-loop ones (metric_table.h).
std::vector<std::string> ShownMetrics(const DesignScoring& scoring) {
  if (scoring.kind == EvaluationKind::kOrbit) {
    return {"spectral_radius",      "contact_time_hand", "peak_power",  "max_stress",
            "stress_safety_factor", "deflection_ratio",  "apex_height", "finger_mass"};
  }
  std::vector<std::string> shown = {"max_stress", "stress_safety_factor", "deflection_ratio",
                                    "finger_mass", "stiffness_at_contact"};
  for (const MetricInfo& m : MetricTable()) {
    if (m.source == MetricSource::kClosedLoop || m.source == MetricSource::kAggregate) {
      shown.emplace_back(m.name);
    }
  }
  return shown;
}

// The best run, its files and its summary; the exit code.
// The best run: feasible before infeasible, then the lowest objective.
std::size_t BestRun(const std::vector<OptimizationResult>& runs) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < runs.size(); ++i) {
    const bool better = runs[i].feasible != runs[best].feasible
                            ? runs[i].feasible
                            : runs[i].objective < runs[best].objective;
    if (better) best = i;
  }
  return best;
}

// The campaign's runs with the failure summary of each (its own material's space).
struct CampaignRuns {
  const std::vector<std::string>& materials;
  const std::vector<OptimizationResult>& runs;
  std::vector<FailureSummary> failures;
  std::size_t best = 0;
  double wall_time_s = 0.0;
  const OptimizationResult& best_run() const { return runs[best]; }
  // Failed evaluations next to a converged optimum, which then may sit on
  // the edge of the designs that dribble.
  long near_optimum() const {
    return best_run().termination == Termination::kConverged ? failures[best].near_optimum : 0;
  }
};

CampaignRuns SummariseCampaign(const Study& study, const std::vector<std::string>& materials,
                               const std::vector<OptimizationResult>& runs, double wall_time_s) {
  CampaignRuns c{materials, runs, {}, BestRun(runs), wall_time_s};
  const OptimizeSettings& settings = study.optimize_settings;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    ModelParams base = study.model;
    if (const Material* m = FindMaterial(materials[i])) base.finger.material = *m;
    c.failures.push_back(SummariseFailures(runs[i], DesignSpace(settings.variables, base),
                                           NearFailureRadius(settings.optimizer)));
  }
  return c;
}

// optimization_result.json: the best run, and every candidate when there are several.
nlohmann::json ResultJson(const OptimizeCommandOptions& options, const Study& study,
                          const CampaignRuns& c) {
  const OptimizationResult& r = c.best_run();
  nlohmann::json result = RunJson(r, c.materials[c.best], c.failures[c.best]);
  result["study"] = study.name;
  // Relative to the result's folder, where export and report look for it.
  result["study_path"] =
      options.out_dir.empty() ? study.source_path : RelativeTo(study.source_path, options.out_dir);
  result["study_hash"] = study.content_hash;
  result["wall_time_s"] = c.wall_time_s;
  result["note"] =
      "K at the contact depends on E I_y / a^3 alone in the massless-finger model: "
      "stress, deflection and mass are what tell E and I_y apart.";
  if (c.near_optimum() > 0) {
    result["message"] = r.message + "; " + std::to_string(c.near_optimum()) +
                        " failed evaluation(s) near the optimum";
  }
  if (c.runs.size() > 1) {
    nlohmann::json all = nlohmann::json::array();
    for (std::size_t i = 0; i < c.runs.size(); ++i) {
      all.push_back(RunJson(c.runs[i], c.materials[i], c.failures[i]));
    }
    result["candidates"] = all;
  }
  return result;
}

// The text report of the best run: termination, design, objective,
// constraints, metrics and failures.
void PrintBestRun(const Study& study, const CampaignRuns& c, std::ostream& out) {
  const OptimizationResult& r = c.best_run();
  const FailureSummary& failures = c.failures[c.best];
  std::string termination = r.TerminationName();
  if (c.near_optimum() > 0) {
    termination += " (next to " + std::to_string(c.near_optimum()) +
                   " failed evaluation(s) within " + FormatShort(failures.radius) +
                   " scaled: the optimum may sit on the edge of the designs that dribble)";
  }
  out << "study '" << study.name << "': " << termination << " with " << r.backend << " ("
      << r.evaluations << " evaluations, " << r.replayed << " replayed, " << r.failed << " failed, "
      << FormatNumber(c.wall_time_s) << " s)\n";
  if (c.runs.size() > 1) out << "best material: " << c.materials[c.best] << "\n";
  if (!HasBestDesign(r))
    out << "no successful evaluation: no design, objective or metrics to show\n";
  for (std::size_t i = 0; i < r.names.size() && i < r.design.size(); ++i) {
    out << "  " << r.names[i] << " = " << FormatNumber(r.design[i]) << "\n";
  }
  if (HasBestDesign(r)) out << "objective " << ValueText(r.objective) << "\n";
  for (const auto& k : r.constraints) {
    out << "  " << (k.satisfied ? (k.active ? "ACTIVE   " : "ok       ") : "VIOLATED ") << k.label
        << "   (value " << ValueText(k.value) << ")\n";
  }
  for (const std::string& m : ShownMetrics(study.optimize_settings.scoring)) {
    if (!HasBestDesign(r)) break;
    out << "  " << m << " = " << ValueText(ConstraintMetric(r.evaluation, m)) << "\n";
  }
  if (!r.feasible) out << r.message << "\n";
  out << "failed evaluations: " << r.failed;
  if (r.failed > 0) {
    out << " (" << FailureCounts(failures) << "; " << failures.near_optimum << " within "
        << FormatShort(failures.radius) << " scaled of the optimum)";
  }
  out << "\n";
}

int ReportRuns(const OptimizeCommandOptions& options, const Study& study,
               const std::vector<std::string>& materials,
               const std::vector<OptimizationResult>& runs,
               std::chrono::steady_clock::time_point t0, std::ostream& out, std::ostream& err) {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const CampaignRuns c = SummariseCampaign(study, materials, runs, wall);
  nlohmann::json result = ResultJson(options, study, c);
  std::vector<std::string> wrote;
  if (!options.out_dir.empty()) {
    AddOptimizedStudy(options, study, materials[c.best], c.best_run(), &result, &wrote, err);
    WriteTextFile(options.out_dir + "/optimization_result.json", result.dump(2) + "\n");
    wrote.insert(wrote.begin(), options.out_dir + "/optimization_result.json");
  }
  if (options.json) {
    out << result.dump(2) << "\n";
  } else {
    PrintBestRun(study, c, out);
    for (const std::string& w : wrote) out << "wrote " << w << "\n";
  }
  return c.best_run().feasible ? kExitSuccess : kExitComputationFailed;
}

// A design's evaluation for the study (cli/study_evaluation.h): nominal
// (an orbit continuing from the nearest evaluated design's), or the robust
// aggregate over the seeded spread (each sample from the study's start: its
// orbit is the aggregate's, not one sample's), its samples spread over the
// ranks when `spread_samples`.
DesignEvaluator StudyEvaluator(const Study& study, const ProcessGroup& group, bool spread_samples,
                               int sample_threads) {
  return [&study, &group, spread_samples, sample_threads](const ModelParams& p,
                                                          const SectionState* neighbour) {
    if (spread_samples) return SpreadRobustEvaluation(p, study, group, sample_threads);
    return EvaluateStudyDesign(study, study.optimize_settings.scoring, OptimizeRobustness(study), p,
                               neighbour, sample_threads);
  };
}

// The progress line's note: the candidate's best so far ("[C75S] best
// -2.07"), or that there is none yet (no objective to show, not "nan").
std::string BestNote(const std::optional<ProblemEvaluation>& best, const std::string& material,
                     bool several_candidates) {
  const std::string prefix = several_candidates ? "[" + material + "] " : "";
  if (!best) return prefix + "no successful evaluation yet";
  char value[32];
  std::snprintf(value, sizeof value, "%.6g", best->objective);
  return prefix + "best " + (best->feasible ? "" : "(infeasible) ") + value;
}

// The study's campaign (optim/optimization_campaign.h) on this rank.
CampaignPlan StudyCampaignPlan(const Study& study, const ProcessGroup& group, int threads) {
  const OptimizeSettings& settings = study.optimize_settings;
  return PlanCampaign(settings.materials, study.model.finger.material.name, settings.optimizer,
                      settings.robust, {group.rank(), group.size()}, threads);
}

// Progress over every work item of this rank: the evaluation count, each
// candidate's best so far over all its starts (a start's own problem knows
// only its own evaluations), the stderr line and the caller's hooks.
// Thread-safe: the items' problems report from their threads.
class OptimizeProgress {
 public:
  OptimizeProgress(const OptimizeCommandOptions& options, const CampaignPlan& plan,
                   const OptimizerOptions& optimizer, bool root, std::ostream& err)
      : options_(options), plan_(plan), best_(plan.materials.size()) {
    // The budget is an upper bound (a solver may converge earlier), so is
    // the ETA. Rank 0 reports its own share: the others are heard at the end.
    if (options.progress && root) {
      const long budget =
          static_cast<long>(optimizer.max_evaluations) * static_cast<long>(plan.mine.size());
      reporter_ = std::make_unique<ProgressReporter>(err, "optimize", std::max(1L, budget),
                                                     StderrIsTerminal());
    }
  }

  void Record(int candidate, const ProblemEvaluation& pe) {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    std::optional<ProblemEvaluation>& best = best_[static_cast<std::size_t>(candidate)];
    if (pe.evaluation.ok() && std::isfinite(pe.objective) && (!best || IsBetter(pe, *best))) {
      best = pe;
    }
    if (reporter_) {
      reporter_->Update(done_, BestNote(best, plan_.materials[static_cast<std::size_t>(candidate)],
                                        plan_.candidates > 1));
    }
    if (options_.on_evaluation) options_.on_evaluation(done_);
    if (options_.on_progress) {
      options_.on_progress(done_,
                           best ? best->objective : std::numeric_limits<double>::quiet_NaN());
    }
  }

  void Finish(bool completed) {
    if (reporter_) reporter_->Finish("", completed);
  }

 private:
  const OptimizeCommandOptions& options_;
  const CampaignPlan& plan_;
  std::mutex mutex_;
  long done_ = 0;
  std::vector<std::optional<ProblemEvaluation>> best_;
  std::unique_ptr<ProgressReporter> reporter_;
};

// What every candidate's problem shares: the study, the plan, the journal,
// the progress and the stop flags.
struct ProblemContext {
  const Study& study;
  const ProcessGroup& group;
  const CampaignPlan& plan;
  StudyStore* journal;
  OptimizeProgress& progress;
  /// A work item that throws (a store that does not match) stops the
  /// others at their next evaluation.
  std::atomic<bool>& item_failed;
};

// The problem of candidate `candidate`, journalled as store run `store_run`.
DesignProblem CandidateProblem(const ProblemContext& c, int candidate, int store_run) {
  const OptimizeSettings& settings = c.study.optimize_settings;
  ModelParams base = c.study.model;
  // Candidates come from the catalogue; without a list the study's own
  // material is kept with its overrides.
  if (!settings.materials.empty()) {
    if (const Material* m = FindMaterial(c.plan.materials[static_cast<std::size_t>(candidate)])) {
      base.finger.material = *m;
    }
  }
  DesignProblem problem(
      base, StudyEvaluator(c.study, c.group, c.plan.spread_samples, c.plan.sample_threads),
      DesignSpace(settings.variables, base), settings.objective, {c.journal, store_run});
  // The robust aggregate is a quantile over samples, the closed loop's
  // controller step is not differentiated, and parameter columns exist on
  // the time section only: no sensitivity gradients there.
  const EvaluationSettings evaluation = StudyOrbitSettings(c.study);
  if (!settings.robust && !base.controller.enabled &&
      evaluation.map.section == PoincareSection::kTime) {
    problem.set_tangent_evaluator(MakeTangentEvaluator(StudyStart(c.study), evaluation));
  }
  std::atomic<bool>& item_failed = c.item_failed;
  problem.stop_requested = [&item_failed] { return item_failed || InterruptRequested(); };
  if (c.plan.spread_samples) {
    // Collective: rank 0's Ctrl-C, the same answer on every rank.
    const ProcessGroup& group = c.group;
    problem.stop_requested = [&group] {
      return group.Broadcast(InterruptRequested() ? "1" : "0") == "1";
    };
  }
  OptimizeProgress& progress = c.progress;
  problem.on_evaluation = [&progress, candidate](const DesignProblem&,
                                                 const ProblemEvaluation& pe) {
    progress.Record(candidate, pe);
  };
  return problem;
}

// Rank 0 gathers every rank's start outcomes and merges the rank journals
// into the one store; false on the other ranks (they only wait for the
// exit code).
bool GatherOnRoot(const OptimizeCommandOptions& options, const Study& study,
                  const ProcessGroup& group, StudyStore* store, IndexedStarts* done) {
  const std::vector<std::string> shares = group.GatherToRoot(EncodeStartOutcomes(*done));
  if (!group.root()) return false;
  for (std::size_t r = 1; r < shares.size(); ++r) {
    for (auto& entry : DecodeStartOutcomes(shares[r])) done->push_back(std::move(entry));
  }
  if (store) MergeRankStores(options.store_path, StoreOf(study), store);
  return true;
}

// The study of `options`, checked, with its store opened on rank 0 (every
// rank learns the outcome); kExitSuccess or the code to leave with.
int LoadOptimizeStudy(const OptimizeCommandOptions& options, const ProcessGroup& group,
                      std::ostream& err, StudyParseResult* parsed,
                      std::unique_ptr<StoreLock>* store_lock, std::unique_ptr<StudyStore>* store) {
  // Every rank reads the same study and leaves alike on bad input (before
  // any collective); rank 0 alone says why.
  std::ostream silent(nullptr);  // no stream buffer: output is dropped
  std::ostream& report_err = group.root() ? err : silent;
  if (!LoadStudyOrReport(options.study_path, report_err, parsed)) return kExitBadInput;
  if (!parsed->study.optimize_settings.present) {
    report_err << options.study_path << ": optimize: the study has no optimize section\n";
    return kExitBadInput;
  }
  if (!OutputDirectoryReady(options.out_dir, group, err)) return kExitBadInput;
  int code = kExitSuccess;
  if (!options.store_path.empty() && group.root()) {
    code = OpenStore(options.store_path, parsed->study, store_lock, store, err);
  }
  if (group.size() > 1) code = std::stoi(group.Broadcast(std::to_string(code)));
  return code;
}

}  // namespace

int RunOptimize(const OptimizeCommandOptions& options, std::ostream& out, std::ostream& err) {
  const SingleProcess single{};
  const ProcessGroup& group = options.group ? *options.group : single;
  const bool spread = group.size() > 1;
  StudyParseResult parsed;
  std::unique_ptr<StoreLock> store_lock;
  std::unique_ptr<StudyStore> store;
  const int load_code = LoadOptimizeStudy(options, group, err, &parsed, &store_lock, &store);
  if (load_code != kExitSuccess) return load_code;
  const Study& study = parsed.study;
  const InterruptScope interrupt_scope;  // Ctrl-C stops between evaluations
  if (options.pareto) {
    // The front's sweeps chain their starts: rank 0 computes it alone.
    if (!group.root()) return std::stoi(group.Broadcast(""));
    const int code =
        RunParetoFront(options, study, StudyOrbitSettings(study), store.get(), out, err);
    if (spread) group.Broadcast(std::to_string(code));
    return code;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const CampaignPlan plan = StudyCampaignPlan(study, group, options.threads);
  // SQLite has one writer at a time: a spread run journals each rank's
  // evaluations in its own file, merged into the one store at the end.
  std::unique_ptr<StudyStore> rank_store;
  if (spread && !options.store_path.empty()) {
    std::vector<int> runs;
    for (const WorkItem& item : plan.mine) runs.push_back(item.store_run);
    rank_store = OpenRankStore(options.store_path, group.rank(), StoreOf(study), runs, store.get());
  }
  OptimizeProgress progress(options, plan, study.optimize_settings.optimizer, group.root(), err);
  std::atomic<bool> item_failed{false};
  const ProblemContext context{study,    group,      plan, spread ? rank_store.get() : store.get(),
                               progress, item_failed};
  const CandidateProblemFactory make_problem = [&context](int candidate, int store_run) {
    return CandidateProblem(context, candidate, store_run);
  };
  const OptimizerOptions& optimizer = study.optimize_settings.optimizer;
  // Each item its own problem and solver memory (the store serialises).
  IndexedStarts done =
      RunCampaignItems(plan, make_problem, optimizer, study.solver.rtol, &item_failed);
  // In lock-step every rank found the same outcome: rank 0's is the one.
  if (plan.spread_samples && !group.root()) done.clear();
  if (spread) {
    rank_store.reset();  // closed before rank 0 reads it
    if (!GatherOnRoot(options, study, group, store.get(), &done)) {
      return std::stoi(group.Broadcast(""));
    }
  }
  const std::vector<OptimizationResult> runs =
      CombineCandidates(plan, make_problem, optimizer, std::move(done));
  bool interrupted = InterruptRequested();
  for (const auto& r : runs) interrupted = interrupted || r.interrupted;
  progress.Finish(!interrupted);
  const int code = interrupted ? ReportInterruption(runs, store != nullptr, err)
                               : ReportRuns(options, study, plan.materials, runs, t0, out, err);
  if (spread) group.Broadcast(std::to_string(code));
  return code;
}

}  // namespace dribble
