#pragma once
/// The one table of design metrics: every name an objective, a constraint,
/// a robustness aggregate or a sweep column may use, with its unit, its
/// display unit, where it comes from, which side of it is adverse and how
/// it is read off an evaluation. Everything else (the evaluation's values,
/// the objective's name check, the robust aggregate, the report's units,
/// DesignMetricNames) is driven from it; docs/study_format.md lists the
/// same names (checked by tests/schema_consistency_test.cpp).
#include <string>
#include <utility>
#include <vector>

namespace dribble {

struct FingerParams;
struct PeriodMetrics;
struct FloquetAnalysis;
struct ClosedLoopSummary;

/// Metric name and value pairs, in the table's order.
using MetricValues = std::vector<std::pair<std::string, double>>;

/// Which evaluation reports a metric.
enum class MetricSource {
  kFinger,      ///< the strip's static properties, known whatever the orbit does
  kPeriod,      ///< one hand period: of the periodic orbit, or the worst of a closed-loop trial's
  kOrbit,       ///< the periodic orbit's Floquet analysis only
  kClosedLoop,  ///< a closed-loop trial (model/control/closed_loop_metrics.h)
  kAggregate,   ///< a robustness aggregate only (over samples)
};

/// The side on which a value is worse: a robust aggregate takes the
/// metric at its quantile on that side, a trial's period metrics the
/// worst period on it. kNeither: a band (apex height) or a design property
/// (finger mass): the aggregate reports the median, a trial the last period.
enum class AdverseSide { kLarger = 1, kSmaller = -1, kNeither = 0 };

/// What one evaluation knows. A metric reads the inputs its source needs:
/// kFinger the finger; kPeriod the finger and the period; kOrbit the
/// Floquet analysis; kClosedLoop the trial's summary.
struct MetricInputs {
  const FingerParams* finger = nullptr;
  const PeriodMetrics* period = nullptr;
  const FloquetAnalysis* floquet = nullptr;
  const ClosedLoopSummary* closed_loop = nullptr;
};

/// A unit a report reads better in: value_SI * factor is in `name`.
struct DisplayUnit {
  const char* name;
  double factor;
};

struct MetricInfo {
  const char* name;
  const char* unit;  ///< SI, "1" for a pure number
  MetricSource source;
  AdverseSide adverse;
  DisplayUnit display;
  /// The value, NaN where the evaluation does not have it (no apex, an
  /// infinite safety factor, no loss). nullptr for an aggregate, which
  /// robustness.cpp computes over samples.
  double (*value)(const MetricInputs& inputs);
};

const std::vector<MetricInfo>& MetricTable();
/// nullptr for an unknown name.
const MetricInfo* FindMetric(const std::string& name);
/// The table's names, in its order.
const std::vector<std::string>& MetricNames();
/// The names, comma-separated (for error messages).
std::string MetricNameList();

/// Every metric of `source` read off `inputs`, in the table's order; a
/// value that does not exist (NaN, or infinite) is left out, never made up.
/// The inputs the source needs must be given (DRIBBLE_CHECK).
MetricValues MetricValuesOf(MetricSource source, const MetricInputs& inputs);

}  // namespace dribble
