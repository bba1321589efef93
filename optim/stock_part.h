#pragma once
/// The part to make from an optimised finger: stock gauges near the designed
/// thickness, each with widths on a grid, every candidate's periodic orbit
/// solved again at its stock dimensions and checked against every
/// constraint of the study (docs/export.md, "Choosing the stock part").
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "model/system/model_params.h"
#include "optim/design_evaluation.h"
#include "optim/finger_part.h"
#include "optim/objective.h"

namespace dribble {

struct StockSearchOptions {
  std::vector<double> gauges;  ///< stock thicknesses [m], any order
  int gauges_per_side = 2;     ///< gauges taken below and at-or-above the design (NearbyGauges)
  double width_grid = 0.5e-3;  ///< [m]: widths are whole multiples of it
  /// Bounds [m] of the widths that keep the design's b h^3 at another gauge
  /// (the design's own width on the grid is always tried): the study's
  /// width variable, when it has one.
  double width_lower = 0.0;
  double width_upper = std::numeric_limits<double>::infinity();
  /// A constraint is met when its scaled g <= this: the optimiser's own
  /// feasibility tolerance (optim/design_problem.h, DesignProblem).
  double feasibility_tolerance = 1e-6;
};

/// Every rule of the options: at least one gauge, each in (0, 0.1] m; at
/// least one gauge per side; a width grid in (0, 0.1] m; width bounds with
/// 0 <= lower < upper (upper may be infinite); a feasibility tolerance in
/// [0, 1]. StockCandidateDimensions throws InvalidParameters with it.
ValidationReport Validate(const StockSearchOptions& options);

/// One candidate: the designed finger at a stock thickness and a grid width.
struct StockCandidate {
  double width = 0.0;      ///< b [m]
  double thickness = 0.0;  ///< h [m]
  ModelParams params;      ///< the design with this b and h
  DesignEvaluation evaluation;
  double objective = std::numeric_limits<double>::quiet_NaN();  ///< NaN when it failed
  std::vector<double> constraints;  ///< g of each ConstraintLabels entry (> 0 violated)
  bool feasible = false;            ///< evaluation ok, objective finite, every g met
};

struct StockChoice {
  std::vector<StockCandidate> candidates;  ///< in the order they were evaluated
  int chosen = -1;                         ///< index of the part to make, -1: none is feasible
  bool ok() const { return chosen >= 0; }
};

/// Evaluates one candidate's parameters (EvaluateDesign, or the robust
/// aggregate for a robust study; tests pass analytic functions).
using CandidateEvaluator = std::function<DesignEvaluation(const ModelParams&)>;

/// (width, thickness) pairs [m] to try, duplicates removed: for each gauge
/// of NearbyGauges(h), the grid widths just below and above the designed b
/// and, within [width_lower, width_upper], those just below and above
/// b (h / h_gauge)^3, which keeps the strip's E I (so K at the contact) of
/// the design. Throws std::invalid_argument for a grid that is not > 0 or a
/// bad gauge list (NearbyGauges).
std::vector<std::pair<double, double>> StockCandidateDimensions(const FingerParams& designed,
                                                                const StockSearchOptions& options);

/// The constraints of `spec` at `evaluation` for a part: one per
/// ConstraintLabels entry, satisfied when its scaled g <= `tolerance`.
std::vector<PartConstraint> StockConstraints(const ObjectiveSpec& spec,
                                             const DesignEvaluation& evaluation,
                                             double tolerance = 1e-6);

/// Evaluates every candidate and picks the feasible one with the lowest
/// objective (ties: the first). `designed` supplies everything but b and h.
StockChoice ChooseStockPart(const ModelParams& designed, const ObjectiveSpec& spec,
                            const StockSearchOptions& options, const CandidateEvaluator& evaluate);

}  // namespace dribble
