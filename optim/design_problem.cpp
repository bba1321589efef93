#include "optim/design_problem.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "optim/study_store.h"

namespace dribble {

DesignProblem::DesignProblem(ModelParams base, InitialState initial, EvaluationSettings settings,
                             DesignSpace space, ObjectiveSpec spec, StudyStore* store, int run,
                             double feasibility_tolerance)
    : DesignProblem(
          std::move(base),
          [initial, settings](const ModelParams& p) { return EvaluateDesign(p, initial, settings); },
          std::move(space), std::move(spec), store, run, feasibility_tolerance) {}

DesignProblem::DesignProblem(ModelParams base, DesignEvaluator evaluator, DesignSpace space,
                             ObjectiveSpec spec, StudyStore* store, int run,
                             double feasibility_tolerance)
    : base_(std::move(base)),
      evaluator_(std::move(evaluator)),
      space_(std::move(space)),
      spec_(std::move(spec)),
      labels_(ConstraintLabels(spec_)),
      store_(store),
      run_(run),
      feasibility_tolerance_(feasibility_tolerance) {
  const ValidationReport report = Validate(spec_);
  if (!report.ok()) throw InvalidParameters(report);
}

const ProblemEvaluation& DesignProblem::Evaluate(const std::vector<double>& u_in) {
  std::vector<double> u = u_in;
  for (double& v : u) v = std::min(1.0, std::max(0.0, v));
  ProblemEvaluation pe;
  pe.sequence = static_cast<long>(history_.size());
  pe.design = space_.ToPhysical(u);
  bool replayed = false;
  if (store_ != nullptr) {
    if (const auto record = store_->Find(run_, pe.sequence)) {
      if (record->design != pe.design || record->design_names != space_.names()) {
        // The store is keyed by the study hash, which covers the optimiser's
        // settings: a different request here means the run is not the one
        // that was journalled. Refuse rather than mix two runs.
        throw std::runtime_error("the store holds another design at run " + std::to_string(run_) +
                                 ", evaluation " + std::to_string(pe.sequence) +
                                 ": this optimisation does not repeat the journalled one");
      }
      pe.evaluation.outcome = record->outcome;
      pe.evaluation.message = record->message;
      pe.evaluation.metrics = record->metrics;
      pe.wall_time_s = record->wall_time_s;
      replayed = true;
    }
  }
  if (!replayed) {
    const auto start = std::chrono::steady_clock::now();
    pe.evaluation = evaluator_(space_.Apply(base_, pe.design));
    pe.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  pe.replayed = replayed;
  pe.objective = pe.evaluation.ok() ? ObjectiveValue(spec_, pe.evaluation)
                                    : std::numeric_limits<double>::quiet_NaN();
  pe.constraints = ConstraintValues(spec_, pe.evaluation);
  for (double g : pe.constraints) pe.max_violation = std::max(pe.max_violation, g);
  pe.feasible = pe.evaluation.ok() && std::isfinite(pe.objective) &&
                pe.max_violation <= feasibility_tolerance_;
  if (store_ != nullptr && !replayed) {
    EvaluationRecord record;
    record.run = run_;
    record.sequence = pe.sequence;
    record.design_names = space_.names();
    record.design = pe.design;
    record.outcome = pe.evaluation.outcome;
    record.message = pe.evaluation.message;
    record.metrics = pe.evaluation.metrics;
    record.objective = pe.objective;
    record.wall_time_s = pe.wall_time_s;
    record.backend = backend_;
    store_->Append(record);
  }
  if (replayed) ++replayed_;
  history_.push_back(std::move(pe));
  if (on_evaluation) on_evaluation(*this, history_.back());
  return history_.back();
}

DesignProblem DesignProblem::WithRun(int run) const {
  DesignProblem copy(base_, evaluator_, space_, spec_, store_, run, feasibility_tolerance_);
  copy.backend_ = backend_;
  copy.on_evaluation = on_evaluation;
  copy.stop_requested = stop_requested;
  return copy;
}

void DesignProblem::CheckNoStoredEvaluationBeyondHistory() const {
  const long next = static_cast<long>(history_.size());
  if (store_ == nullptr || !store_->Find(run_, next)) return;
  throw std::runtime_error(
      "the store holds more evaluations of run " + std::to_string(run_) + " than this " +
      "optimisation makes (" + std::to_string(next) + "): it was written by another sequence, " +
      "e.g. by an older dribble whose multistart starts shared one run; use a new --store");
}

bool IsBetter(const ProblemEvaluation& a, const ProblemEvaluation& b) {
  if (a.feasible != b.feasible) return a.feasible;
  return a.feasible ? a.objective < b.objective : a.max_violation < b.max_violation;
}

const ProblemEvaluation* DesignProblem::best() const {
  const ProblemEvaluation* best = nullptr;
  for (const ProblemEvaluation& pe : history_) {
    if (!pe.evaluation.ok() || !std::isfinite(pe.objective)) continue;
    if (best == nullptr || IsBetter(pe, *best)) best = &pe;
  }
  return best;
}

}  // namespace dribble
