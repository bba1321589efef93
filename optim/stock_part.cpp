#include "optim/stock_part.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dribble {

namespace {

// The grid widths next to `width`: one if it is on the grid.
std::vector<double> GridNeighbours(double width, double grid) {
  // Decimal widths are not exact in binary: within 1e-9 of a grid line is on it.
  const double k = width / grid;
  const double below = std::floor(k + 1e-9), above = std::ceil(k - 1e-9);
  std::vector<double> widths;
  if (below >= 1.0) widths.push_back(below * grid);
  if (above != below && above >= 1.0) widths.push_back(above * grid);
  return widths;
}

void AddUnique(double width, double thickness, std::vector<std::pair<double, double>>* out) {
  for (const auto& [b, h] : *out) {
    if (std::abs(b - width) <= 1e-12 && std::abs(h - thickness) <= 1e-12) return;
  }
  out->emplace_back(width, thickness);
}

}  // namespace

ValidationReport Validate(const StockSearchOptions& o) {
  // A strip thicker or wider than 10 cm is no spring-steel finger.
  constexpr Range kStripDimension = Positive(0.1, "m");
  ValidationReport report;
  if (o.gauges.empty()) report.Add("gauges", "must list at least one stock thickness");
  for (std::size_t i = 0; i < o.gauges.size(); ++i) {
    report.RequireInRange("gauges[" + std::to_string(i) + "]", o.gauges[i], kStripDimension);
  }
  report.RequireCount("gauges_per_side", o.gauges_per_side, {1.0, 1000.0, ""});
  report.RequireInRange("width_grid", o.width_grid, kStripDimension);
  report.RequireNonNegative("width_lower", o.width_lower);
  if (!(o.width_upper > o.width_lower)) {
    report.Add("width_upper", "must be > width_lower (" + FormatNumber(o.width_lower) + "), got " +
                                  FormatNumber(o.width_upper));
  }
  report.RequireInRange("feasibility_tolerance", o.feasibility_tolerance, NonNegative(1.0, ""));
  return report;
}

std::vector<std::pair<double, double>> StockCandidateDimensions(const FingerParams& designed,
                                                                const StockSearchOptions& o) {
  const ValidationReport report = Validate(o);
  if (!report.ok()) throw InvalidParameters(report);
  std::vector<std::pair<double, double>> out;
  for (double h : NearbyGauges(designed.thickness, o.gauges, o.gauges_per_side)) {
    for (double b : GridNeighbours(designed.width, o.width_grid)) AddUnique(b, h, &out);
    // The same E b h^3 at this gauge: the stiffness, and in 1-DoF the whole
    // dribble, of the design (K = 3 E I / a^3, I = b h^3 / 12).
    const double matching = designed.width * std::pow(designed.thickness / h, 3);
    for (double b : GridNeighbours(matching, o.width_grid)) {
      if (b >= o.width_lower - 1e-12 && b <= o.width_upper + 1e-12) AddUnique(b, h, &out);
    }
  }
  return out;
}

std::vector<PartConstraint> StockConstraints(const ObjectiveSpec& spec,
                                             const DesignEvaluation& evaluation, double tolerance) {
  const std::vector<ConstraintLabel> labels = ConstraintLabels(spec);
  const std::vector<double> g = ConstraintValues(spec, evaluation);
  std::vector<PartConstraint> out;
  for (std::size_t j = 0; j < labels.size() && j < g.size(); ++j) {
    out.push_back({labels[j].text, labels[j].metric, evaluation.Metric(labels[j].metric),
                   labels[j].bound, g[j] <= tolerance});
  }
  return out;
}

StockChoice ChooseStockPart(const ModelParams& designed, const ObjectiveSpec& spec,
                            const StockSearchOptions& options, const CandidateEvaluator& evaluate) {
  StockChoice choice;
  for (const auto& [width, thickness] : StockCandidateDimensions(designed.finger, options)) {
    StockCandidate c;
    c.width = width;
    c.thickness = thickness;
    c.params = designed;
    c.params.finger.width = width;
    c.params.finger.thickness = thickness;
    c.evaluation = evaluate(c.params);
    c.objective = ObjectiveValue(spec, c.evaluation);
    c.constraints = ConstraintValues(spec, c.evaluation);
    c.feasible = c.evaluation.ok() && std::isfinite(c.objective) &&
                 std::all_of(c.constraints.begin(), c.constraints.end(),
                             [&](double g) { return g <= options.feasibility_tolerance; });
    choice.candidates.push_back(std::move(c));
  }
  for (std::size_t i = 0; i < choice.candidates.size(); ++i) {
    const StockCandidate& c = choice.candidates[i];
    if (!c.feasible) continue;
    if (choice.chosen < 0 ||
        c.objective < choice.candidates[static_cast<std::size_t>(choice.chosen)].objective) {
      choice.chosen = static_cast<int>(i);
    }
  }
  return choice;
}

}  // namespace dribble
