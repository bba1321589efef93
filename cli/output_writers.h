#pragma once
/// Writing simulation results: trajectory and event CSV files, the per-cycle
/// summary as a table and as JSON.
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/simulation/period_metrics.h"
#include "model/simulation/simulator.h"
#include "model/simulation/trajectory_recorder.h"

namespace dribble {

/// trajectory.csv: time, mode, ball state (world), hand pose, contact forces,
/// power, deflection, stress. One row per sample; header names carry units.
void WriteTrajectoryCsv(const std::vector<TrajectorySample>& samples, std::ostream& out);

/// events.csv: time, guard, direction, action, contact, mode before/after, state.
void WriteEventsCsv(const DribbleModel& model, const std::vector<EventRecord>& events,
                    std::ostream& out);

/// Metrics of one period as JSON, with the metric names of docs/model.md section 7.
nlohmann::json PeriodMetricsToJson(const PeriodMetrics& m, const StateLayout& layout);

/// Human-readable per-cycle table.
void PrintPeriodTable(const std::vector<PeriodMetrics>& periods, std::ostream& out);

/// Full-precision decimal text ("%.17g"), so a CSV read back reproduces the numbers.
std::string FormatFull(double value);

/// `digits` significant digits ("%.4g"), for human-readable summaries.
std::string FormatShort(double value, int digits = 4);

/// Writes `text` to `path` atomically (cli/atomic_file.h), creating parent
/// folders; throws std::runtime_error naming the path and the reason.
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace dribble
