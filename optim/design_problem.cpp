#include "optim/design_problem.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "model/physics/hand.h"
#include "optim/study_store.h"

namespace dribble {

namespace {

// The orbit's state on its section as the store's orbit values:
// "section_time" [s], then the plant state entries "x0", "x1", ...
MetricValues OrbitValues(const SectionState& on_orbit) {
  if (on_orbit.state.empty()) return {};
  MetricValues values = {{"section_time", on_orbit.time}};
  for (std::size_t i = 0; i < on_orbit.state.size(); ++i) {
    values.emplace_back("x" + std::to_string(i), on_orbit.state[i]);
  }
  return values;
}

// The inverse of OrbitValues (empty when the record has none: stores written
// before orbit values were journalled).
SectionState OrbitFromValues(const MetricValues& values) {
  SectionState on_orbit;
  if (values.empty() || values.front().first != "section_time") return on_orbit;
  on_orbit.time = values.front().second;
  for (std::size_t i = 1; i < values.size(); ++i) on_orbit.state.push_back(values[i].second);
  return on_orbit;
}

}  // namespace

TangentEvaluator MakeTangentEvaluator(const StartingPoint& start,
                                      const EvaluationSettings& settings) {
  return [start, settings](const DesignParamsAt& params_at, const DesignEvaluation& centre,
                           int variables, const std::vector<double>& step_plus,
                           const std::vector<double>& step_minus) {
    return EvaluateAlongOrbitTangent(params_at, centre, variables, step_plus, step_minus, start,
                                     settings);
  };
}

DesignProblem::DesignProblem(ModelParams base, StartingPoint start, EvaluationSettings settings,
                             DesignSpace space, ObjectiveSpec spec, ProblemJournal journal)
    : DesignProblem(
          std::move(base),
          [start, settings](const ModelParams& p, const SectionState* neighbour) {
            return EvaluateDesign(p, start, settings, neighbour);
          },
          std::move(space), std::move(spec), journal) {
  // The closed loop's map differentiates no controller step (its monodromy
  // is by finite differences), and parameter columns exist for the
  // stroboscopic section only: no parameter sensitivities otherwise.
  if (!base_.controller.enabled && settings.map.section == PoincareSection::kTime) {
    tangent_evaluator_ = MakeTangentEvaluator(start, settings);
  }
}

DesignProblem::DesignProblem(ModelParams base, DesignEvaluator evaluator, DesignSpace space,
                             ObjectiveSpec spec, ProblemJournal journal)
    : base_(std::move(base)),
      evaluator_(std::move(evaluator)),
      space_(std::move(space)),
      spec_(std::move(spec)),
      labels_(ConstraintLabels(spec_)),
      journal_(journal) {
  const ValidationReport report = Validate(spec_);
  if (!report.ok()) throw InvalidParameters(report);
  // A variable moves the period if the hand period differs at its bounds.
  const std::vector<double> initial = space_.Initial();
  const double period = HandTrajectory(base_.hand.trajectory, Eigen::Vector2d::Zero()).period();
  for (int i = 0; i < space_.size(); ++i) {
    for (double u : {0.0, 1.0}) {
      std::vector<double> scaled = space_.ToScaled(initial);
      scaled[i] = u;
      const ModelParams moved = space_.Apply(base_, space_.ToPhysical(scaled));
      if (HandTrajectory(moved.hand.trajectory, Eigen::Vector2d::Zero()).period() != period)
        variables_keep_period_ = false;
    }
  }
}

const SectionState* DesignProblem::NearestOrbit(const std::vector<double>& u) const {
  if (!continuation_ || !variables_keep_period_) return nullptr;
  const SectionState* nearest = nullptr;
  double nearest_distance = std::numeric_limits<double>::infinity();
  for (const ProblemEvaluation& e : history_) {
    if (!e.evaluation.ok() || e.evaluation.on_orbit.state.empty()) continue;
    const std::vector<double> v = space_.ToScaled(e.design);
    double distance = 0.0;
    for (std::size_t i = 0; i < u.size(); ++i) distance = std::max(distance, std::abs(u[i] - v[i]));
    if (distance < nearest_distance) {  // the first of equals: deterministic
      nearest_distance = distance;
      nearest = &e.evaluation.on_orbit;
    }
  }
  return nearest;
}

const ProblemEvaluation& DesignProblem::Evaluate(const std::vector<double>& u_in) {
  std::vector<double> u = u_in;
  for (double& v : u) v = std::min(1.0, std::max(0.0, v));
  ProblemEvaluation pe;
  pe.sequence = static_cast<long>(history_.size());
  pe.design = space_.ToPhysical(u);
  bool replayed = false;
  if (journal_.store != nullptr) {
    if (const auto record = journal_.store->Find(journal_.run, pe.sequence)) {
      if (record->design != pe.design || record->design_names != space_.names()) {
        // The store is keyed by the study hash, which covers the optimiser's
        // settings: a different request here means the run is not the one
        // that was journalled. Refuse rather than mix two runs.
        throw std::runtime_error("the store holds another design at run " +
                                 std::to_string(journal_.run) + ", evaluation " +
                                 std::to_string(pe.sequence) +
                                 ": this optimisation does not repeat the journalled one");
      }
      const std::optional<EvaluationOutcome> outcome = EvaluationOutcomeNamed(record->outcome);
      if (!outcome) {
        throw std::runtime_error("the store holds an evaluation with the unknown outcome '" +
                                 record->outcome + "' at run " + std::to_string(journal_.run) +
                                 ", evaluation " + std::to_string(pe.sequence));
      }
      pe.evaluation.outcome = *outcome;
      pe.evaluation.message = record->message;
      pe.evaluation.metrics = record->metrics;
      pe.evaluation.on_orbit = OrbitFromValues(record->orbit);
      pe.wall_time_s = record->wall_time_s;
      replayed = true;
    }
  }
  if (!replayed) {
    const auto start = std::chrono::steady_clock::now();
    pe.evaluation = evaluator_(space_.Apply(base_, pe.design), NearestOrbit(u));
    pe.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  pe.replayed = replayed;
  pe.objective = pe.evaluation.ok() ? ObjectiveValue(spec_, pe.evaluation)
                                    : std::numeric_limits<double>::quiet_NaN();
  pe.constraints = ConstraintValues(spec_, pe.evaluation);
  for (double g : pe.constraints) pe.max_violation = std::max(pe.max_violation, g);
  pe.feasible = pe.evaluation.ok() && std::isfinite(pe.objective) &&
                pe.max_violation <= kFeasibilityTolerance;
  if (journal_.store != nullptr && !replayed) {
    EvaluationRecord record;
    record.run = journal_.run;
    record.sequence = pe.sequence;
    record.design_names = space_.names();
    record.design = pe.design;
    record.outcome = ToString(pe.evaluation.outcome);
    record.message = pe.evaluation.message;
    record.metrics = pe.evaluation.metrics;
    record.orbit = OrbitValues(pe.evaluation.on_orbit);
    record.objective = pe.objective;
    record.wall_time_s = pe.wall_time_s;
    record.backend = backend_;
    journal_.store->Append(record);
  }
  if (replayed) ++replayed_;
  history_.push_back(std::move(pe));
  if (on_evaluation) on_evaluation(*this, history_.back());
  return history_.back();
}

ProblemGradient DesignProblem::Gradient(const std::vector<double>& u,
                                        const ProblemEvaluation& centre, double step) const {
  ProblemGradient out;
  if (!tangent_evaluator_) {
    out.message = "no sensitivity gradient for this problem";
    return out;
  }
  const int n = NumVariables();
  const int m = NumConstraints();
  std::vector<double> step_plus(n), step_minus(n);
  for (int i = 0; i < n; ++i) {
    step_plus[i] = std::min(step, 1.0 - u[i]);
    step_minus[i] = std::min(step, u[i]);
  }
  const DesignParamsAt params_at = [&](int variable, double du) {
    std::vector<double> moved = u;
    moved[variable] += du;
    return space_.Apply(base_, space_.ToPhysical(moved));
  };
  TangentEvaluations along;
  try {  // called from Ipopt's callbacks: report, never throw
    along = tangent_evaluator_(params_at, centre.evaluation, n, step_plus, step_minus);
  } catch (const std::exception& e) {
    along.ok = false;
    along.message = e.what();
  }
  if (!along.ok) {
    out.message = along.message;
    return out;
  }
  out.objective.assign(n, 0.0);
  out.constraints.assign(static_cast<std::size_t>(n) * m, 0.0);
  for (int i = 0; i < n; ++i) {
    const double span = step_plus[i] + step_minus[i];
    const std::vector<double> g_plus = ConstraintValues(spec_, along.plus[i]);
    const std::vector<double> g_minus = ConstraintValues(spec_, along.minus[i]);
    out.objective[i] =
        (ObjectiveValue(spec_, along.plus[i]) - ObjectiveValue(spec_, along.minus[i])) / span;
    for (int j = 0; j < m; ++j) out.constraints[j * n + i] = (g_plus[j] - g_minus[j]) / span;
  }
  for (double v : out.objective) {
    if (!std::isfinite(v)) {
      out.message = "non-finite objective gradient";
      return out;
    }
  }
  out.ok = true;
  return out;
}

DesignProblem DesignProblem::WithRun(int run) const {
  DesignProblem copy(base_, evaluator_, space_, spec_, {journal_.store, run});
  copy.backend_ = backend_;
  copy.continuation_ = continuation_;
  copy.on_evaluation = on_evaluation;
  copy.stop_requested = stop_requested;
  copy.tangent_evaluator_ = tangent_evaluator_;
  return copy;
}

void DesignProblem::CheckNoStoredEvaluationBeyondHistory() const {
  const long next = static_cast<long>(history_.size());
  if (journal_.store == nullptr || !journal_.store->Find(journal_.run, next)) return;
  throw std::runtime_error(
      "the store holds more evaluations of run " + std::to_string(journal_.run) + " than this " +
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
