#include "optim/objective.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "optim/metric_table.h"

namespace dribble {

namespace {

bool KnownMetric(const std::string& name) { return FindMetric(name) != nullptr; }

std::string MetricList() { return MetricNameList(); }

}  // namespace

ValidationReport Validate(const ObjectiveSpec& spec) {
  ValidationReport report;
  if (spec.terms.empty()) report.Add("objective", "needs at least one term");
  for (std::size_t i = 0; i < spec.terms.size(); ++i) {
    const std::string p = "objective[" + std::to_string(i) + "]";
    const ObjectiveTerm& t = spec.terms[i];
    if (!KnownMetric(t.metric)) {
      report.Add(p + ".metric",
                 "unknown metric '" + t.metric + "' (expected one of: " + MetricList() + ")");
    }
    report.RequireFinite(p + ".weight", t.weight);
    report.RequirePositive(p + ".scale", t.scale);
  }
  for (std::size_t i = 0; i < spec.constraints.size(); ++i) {
    const std::string p = "constraints[" + std::to_string(i) + "]";
    const MetricConstraint& c = spec.constraints[i];
    if (!KnownMetric(c.metric)) {
      report.Add(p + ".metric",
                 "unknown metric '" + c.metric + "' (expected one of: " + MetricList() + ")");
    }
    report.RequirePositive(p + ".scale", c.scale);
    if (!std::isfinite(c.lower) && !std::isfinite(c.upper)) {
      report.Add(p, "needs a finite lower or upper bound");
    } else if (std::isfinite(c.lower) && std::isfinite(c.upper) && !(c.upper > c.lower)) {
      report.Add(p + ".upper",
                 "must be > lower (" + FormatNumber(c.lower) + "), got " + FormatNumber(c.upper));
    }
  }
  return report;
}

double ObjectiveValue(const ObjectiveSpec& spec, const DesignEvaluation& e) {
  double f = 0.0;
  for (const ObjectiveTerm& t : spec.terms) {
    const double v = e.Metric(t.metric);
    f += t.weight * (t.maximize ? -v : v) / t.scale;
  }
  return f;
}

double ConstraintMetric(const DesignEvaluation& e, const std::string& metric) {
  const double v = e.Metric(metric);
  if (std::isnan(v) && metric == "stress_safety_factor" && e.ok() &&
      e.Metric("max_stress") == 0.0) {
    return std::numeric_limits<double>::infinity();
  }
  return v;
}

std::vector<double> ConstraintValues(const ObjectiveSpec& spec, const DesignEvaluation& e) {
  // A metric without a finite value violates its bounds by one scale, except
  // an infinite one on the side of its bound: it meets it by one scale (the
  // back-ends need finite constraint values).
  std::vector<double> g;
  for (const MetricConstraint& c : spec.constraints) {
    const double v = ConstraintMetric(e, c.metric);
    if (std::isfinite(c.upper)) g.push_back(std::isfinite(v) ? (v - c.upper) / c.scale : 1.0);
    if (std::isfinite(c.lower)) {
      g.push_back(std::isfinite(v) ? (c.lower - v) / c.scale : (v > 0.0 ? -1.0 : 1.0));
    }
  }
  return g;
}

std::vector<ConstraintLabel> ConstraintLabels(const ObjectiveSpec& spec) {
  std::vector<ConstraintLabel> labels;
  for (const MetricConstraint& c : spec.constraints) {
    if (std::isfinite(c.upper)) {
      labels.push_back({c.metric + " <= " + FormatNumber(c.upper), c.metric, c.upper, true});
    }
    if (std::isfinite(c.lower)) {
      labels.push_back({c.metric + " >= " + FormatNumber(c.lower), c.metric, c.lower, false});
    }
  }
  return labels;
}

}  // namespace dribble
