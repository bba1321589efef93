#pragma once
/// The one table of design metrics: every name an objective, a constraint,
/// a robustness aggregate or a sweep column may use, with its unit, where
/// it comes from and which side of it is adverse. Everything else (the
/// objective's name check, the robust aggregate, DesignMetricNames) is
/// driven from it; docs/study_format.md lists the same names (checked by
/// tests/schema_consistency_test.cpp).
#include <string>
#include <vector>

namespace dribble {

/// Which evaluation reports a metric.
enum class MetricSource {
  kFinger,      ///< the strip's static properties, known whatever the orbit does
  kPeriod,      ///< one hand period: of the periodic orbit, or the worst of a closed-loop trial's
  kOrbit,       ///< the periodic orbit's Floquet analysis only
  kClosedLoop,  ///< a closed-loop trial (model/control/closed_loop_summary.h)
  kAggregate,   ///< a robustness aggregate only (over samples)
};

/// The side on which a value is worse: a robust aggregate takes the
/// metric at its quantile on that side, a trial's period metrics the
/// worst period on it. kNeither: a band (apex height) or a design property
/// (finger mass): the aggregate reports the median, a trial the last period.
enum class AdverseSide { kLarger = 1, kSmaller = -1, kNeither = 0 };

struct MetricInfo {
  const char* name;
  const char* unit;  ///< SI, "1" for a pure number
  MetricSource source;
  AdverseSide adverse;
};

const std::vector<MetricInfo>& MetricTable();
/// nullptr for an unknown name.
const MetricInfo* FindMetric(const std::string& name);
/// The table's names, in its order.
const std::vector<std::string>& MetricNames();
/// The names, comma-separated (for error messages).
std::string MetricNameList();

}  // namespace dribble
