#pragma once
/// Reading the result files of other commands (optimization_result.json,
/// finger.json, poincare --json, summary.json, sweep_summary.json,
/// pareto.json) for `export` and `report`: each kind has one table of the
/// fields they read and the JSON types allowed for each, checked before any
/// field is read, so a wrongly typed file is bad input that names the file
/// and the field instead of a raw nlohmann::json exception.
#include <string>

#include <nlohmann/json.hpp>

namespace dribble {

enum class ResultKind {
  kOptimization,
  kFinger,
  kPoincare,
  kSimulationSummary,
  kSweepSummary,
  kPareto
};
/// "optimization_result.json", "finger.json", "poincare --json output", ...
std::string ToString(ResultKind kind);

/// The first field of `content` that breaks the shape of `kind`, as
/// "constraints[2].value: must be a number or null, got string \"x\"", or ""
/// when the file has the shape. Absent fields are allowed unless the table
/// marks them required.
std::string CheckResultShape(ResultKind kind, const nlohmann::json& content);

/// Reads a JSON result file of `kind` into *out; on failure returns the
/// message "PATH: ..." (cannot read, not JSON, or the shape's problem).
std::string ReadResultFile(const std::string& path, ResultKind kind, nlohmann::json* out);

/// A study path written in a result file, resolved against that file's
/// folder when it is relative (the result files record it so, optimize's
/// `study_path`), else as written.
std::string ResolveBeside(const std::string& result_file, const std::string& written_path);

/// `path` as a path relative to folder `dir` (both made absolute first),
/// for writing into a file in `dir`; `path` itself when no relative path exists.
std::string RelativeTo(const std::string& path, const std::string& dir);

}  // namespace dribble
