#pragma once
/// controller.csv of a closed-loop simulation: one row per controller sample
/// with the true and estimated ball, the true (contact only), measured (raw
/// sensor) and filtered wrench in the hand frame, and the commands. The JSON
/// summary of the closed-loop metrics per period.
#include <ostream>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/control/closed_loop.h"
#include "model/control/closed_loop_metrics.h"

namespace dribble {

void WriteControllerCsv(const std::vector<ControllerSample>& log, std::ostream& out);
nlohmann::json ClosedLoopMetricsToJson(const std::vector<ClosedLoopPeriodMetrics>& periods);

}  // namespace dribble
