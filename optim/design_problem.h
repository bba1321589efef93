#pragma once
/// The solver-agnostic optimisation problem: scaled design u in [0, 1]^n,
/// objective f(u) to minimise, constraints g(u) <= 0. Every evaluation is
/// recorded and, with a store, journalled; a resumed run replays stored
/// evaluations by their sequence number instead of recomputing them.
#include <functional>
#include <string>
#include <vector>

#include "optim/design_evaluation.h"
#include "optim/design_space.h"
#include "optim/objective.h"
#include "optim/sensitivity_gradient.h"

namespace dribble {

class StudyStore;

struct ProblemEvaluation {
  long sequence = 0;
  std::vector<double> design;  ///< physical units
  DesignEvaluation evaluation;
  double objective = 0.0;  ///< NaN when the evaluation failed
  std::vector<double> constraints;
  double max_violation = 0.0;  ///< max(0, max g)
  bool feasible = false;
  bool replayed = false;  ///< read back from the store
  double wall_time_s = 0.0;
};

/// Where a problem journals its evaluations: a store (nullable, not owned)
/// and the run they belong to (one per start, material and front point).
struct ProblemJournal {
  StudyStore* store = nullptr;
  int run = 0;
};

/// Whether `a` is a better design than `b`: feasible beats infeasible, then
/// the lower objective (feasible) or the lower violation (infeasible). Equal
/// ones are not better, so among equals the first found is kept. Both must
/// have succeeded (evaluation ok, finite objective).
bool IsBetter(const ProblemEvaluation& a, const ProblemEvaluation& b);

/// Evaluates one design's model parameters (EvaluateDesign by default; tests
/// substitute analytic functions to check the optimisation machinery).
/// `neighbour` (nullable): the orbit of the nearest design evaluated before,
/// to continue from.
using DesignEvaluator =
    std::function<DesignEvaluation(const ModelParams&, const SectionState* neighbour)>;
/// The metrics along the orbit tangent (EvaluateAlongOrbitTangent with the
/// problem's initial state and settings bound).
using TangentEvaluator = std::function<TangentEvaluations(
    const DesignParamsAt&, const DesignEvaluation& centre, int variables,
    const std::vector<double>& step_plus, const std::vector<double>& step_minus)>;

/// EvaluateAlongOrbitTangent with this initial state and these settings.
TangentEvaluator MakeTangentEvaluator(const StartingPoint& start,
                                      const EvaluationSettings& settings);

/// df/du and dg/du at one design (scaled units).
struct ProblemGradient {
  bool ok = false;
  std::string message;
  std::vector<double> objective;    ///< n
  std::vector<double> constraints;  ///< m x n, row j = dg_j/du
};

class DesignProblem {
 public:
  DesignProblem(ModelParams base, StartingPoint start, EvaluationSettings settings,
                DesignSpace space, ObjectiveSpec spec, ProblemJournal journal = {});
  /// With a custom evaluator instead of the simulation.
  DesignProblem(ModelParams base, DesignEvaluator evaluator, DesignSpace space, ObjectiveSpec spec,
                ProblemJournal journal = {});

  /// A design is feasible when its largest scaled constraint value is at
  /// most this (the constraints are scaled to O(1), objective.h).
  static constexpr double kFeasibilityTolerance = 1e-6;

  int NumVariables() const { return space_.size(); }
  int NumConstraints() const { return static_cast<int>(labels_.size()); }
  const DesignSpace& space() const { return space_; }
  const ObjectiveSpec& spec() const { return spec_; }
  const ModelParams& base() const { return base_; }
  const std::vector<ConstraintLabel>& constraint_labels() const { return labels_; }
  int run() const { return journal_.run; }
  void set_backend(const std::string& name) { backend_ = name; }
  /// Each evaluation continues from the nearest evaluated design's orbit
  /// (the default). A gradient-based back-end turns it off: continuation
  /// makes f(u) depend on the path at the integration accuracy (Newton
  /// from another start lands elsewhere in the map's noise), which costs
  /// Ipopt's line search twice the evaluations (measured, the paper
  /// optimisation with sensitivity gradients: 383 against 175).
  void set_continuation(bool on) { continuation_ = on; }

  /// The same problem (evaluator, store, callbacks) with no evaluations yet,
  /// journalled as store run `run`: a multistart start of its own.
  DesignProblem WithRun(int run) const;

  /// Throws std::runtime_error when the store holds an evaluation of this
  /// run past the ones this problem made. Called when a run ends of itself
  /// (not stopped): the deterministic rerun of a journalled run asks for
  /// exactly its evaluations, so more stored ones mean another sequence
  /// wrote them (e.g. an older dribble, whose starts shared one run).
  void CheckNoStoredEvaluationBeyondHistory() const;

  /// Evaluates the design at scaled coordinates u (clamped to [0, 1]).
  const ProblemEvaluation& Evaluate(const std::vector<double>& u);

  /// Sensitivity gradient (sensitivity_gradient.h) at `centre`, an
  /// evaluation of this problem at scaled u; `step` is the scaled step along
  /// the orbit tangent, one-sided at a bound. Its stencil points are not
  /// design evaluations: they are neither recorded nor journalled.
  ProblemGradient Gradient(const std::vector<double>& u, const ProblemEvaluation& centre,
                           double step) const;
  /// Open-loop problems built from a study's initial state and settings
  /// have one, one with a custom evaluator only if set_tangent_evaluator gave
  /// it; none if a variable moves the hand period (it would move the
  /// stroboscopic section).
  bool has_sensitivity_gradient() const {
    return static_cast<bool>(tangent_evaluator_) && variables_keep_period_;
  }
  void set_tangent_evaluator(TangentEvaluator evaluator) {
    tangent_evaluator_ = std::move(evaluator);
  }

  const std::vector<ProblemEvaluation>& history() const { return history_; }
  /// The best feasible evaluation, else the least violating one; nullptr if none succeeded.
  const ProblemEvaluation* best() const;
  long replayed_count() const { return replayed_; }

  /// Called after every evaluation (progress reports).
  std::function<void(const DesignProblem&, const ProblemEvaluation&)> on_evaluation;
  /// Polled by the back-ends before every evaluation (Ctrl-C): once it
  /// returns true they evaluate nothing more and return. Empty = never.
  std::function<bool()> stop_requested;
  bool StopRequested() const { return stop_requested && stop_requested(); }

 private:
  /// The orbit of the evaluated design nearest to scaled u (max norm) that
  /// has one, to continue from; nullptr when none has, or when a variable
  /// moves the hand period (a neighbour's section would be another phase).
  const SectionState* NearestOrbit(const std::vector<double>& u) const;

  ModelParams base_;
  DesignEvaluator evaluator_;
  TangentEvaluator tangent_evaluator_;
  bool variables_keep_period_ = true;
  bool continuation_ = true;
  DesignSpace space_;
  ObjectiveSpec spec_;
  std::vector<ConstraintLabel> labels_;
  ProblemJournal journal_;
  std::string backend_;
  std::vector<ProblemEvaluation> history_;
  long replayed_ = 0;
};

}  // namespace dribble
