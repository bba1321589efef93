#pragma once
/// Objectives and constraints built from the design metrics: a weighted sum
/// of scaled terms to minimise, and bounds on metrics as constraints g <= 0.
#include <limits>
#include <string>
#include <vector>

#include "model/core/validation.h"
#include "optim/design_evaluation.h"

namespace dribble {

struct ObjectiveTerm {
  std::string metric;
  double weight = 1.0;
  double scale = 1.0;  ///< typical magnitude: terms are summed as weight * value / scale
  bool maximize = false;
};

struct MetricConstraint {
  std::string metric;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double scale = 1.0;  ///< g = (value - upper) / scale, (lower - value) / scale
};

struct ObjectiveSpec {
  std::vector<ObjectiveTerm> terms;
  std::vector<MetricConstraint> constraints;
};

/// Paths "objective[i].…", "constraints[i].…".
ValidationReport Validate(const ObjectiveSpec& spec);

/// Sum of weight * (+-value) / scale; NaN if a metric is missing.
double ObjectiveValue(const ObjectiveSpec& spec, const DesignEvaluation& evaluation);

/// One entry per finite bound, in order: g <= 0 is feasible. A missing
/// metric gives +1 (violated); an infinite one (ConstraintMetric) gives -1
/// on the side of its bound (met), +1 on the other.
std::vector<double> ConstraintValues(const ObjectiveSpec& spec, const DesignEvaluation& evaluation);

/// The value of `metric` that a constraint judges: the evaluation's, except
/// that a stress safety factor missing from a successful evaluation whose
/// max_stress is 0 (a cycle without hand contact: nothing bends the strip)
/// is +infinity, which meets a lower bound and fails an upper one. NaN when
/// the metric is absent otherwise.
double ConstraintMetric(const DesignEvaluation& evaluation, const std::string& metric);

/// What each ConstraintValues entry means, e.g. "max_stress <= 7.3e+08"; and its bound.
struct ConstraintLabel {
  std::string text, metric;
  double bound = 0.0;
  bool upper = true;
};
std::vector<ConstraintLabel> ConstraintLabels(const ObjectiveSpec& spec);

}  // namespace dribble
