#include "cli/result_readers.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "cli/json_reader.h"

namespace dribble {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

enum Type : unsigned { kObject = 1, kArray = 2, kString = 4, kNumber = 8, kBool = 16, kNull = 32 };

// A field path and the types allowed there. Segments are separated by '.';
// "[]" after a name means every element of that array, "*" every key of an
// object: "constraints[].value", "design.*".
struct ShapeRule {
  const char* path;
  unsigned types;
  bool required = false;
};

const std::vector<ShapeRule>& OptimizationShape() {
  static const std::vector<ShapeRule> fields = {
      {"", kObject, true},
      {"study", kString},
      {"study_path", kString, true},
      {"study_hash", kString, true},
      {"material", kString, true},
      {"design", kObject, true},
      {"design.*", kNumber},
      {"metrics", kObject},
      {"metrics.*", kNumber | kNull},
      {"objective", kNumber | kNull},
      {"constraints", kArray},
      {"constraints[]", kObject},
      {"constraints[].constraint", kString},
      {"constraints[].metric", kString},
      {"constraints[].value", kNumber | kNull},
      {"constraints[].bound", kNumber | kNull},
      {"constraints[].active", kBool},
      {"constraints[].satisfied", kBool},
      {"feasible", kBool},
      {"termination", kString},
      {"message", kString},
      {"evaluations", kNumber},
      {"replayed", kNumber},
      {"failed_evaluations", kNumber},
      {"backend", kString},
      {"note", kString},
      {"candidates", kArray},
      {"candidates[]", kObject},
      {"candidates[].material", kString},
      {"candidates[].objective", kNumber | kNull},
      {"candidates[].feasible", kBool},
      {"candidates[].termination", kString},
      {"optimized_study", kObject},
      {"optimized_study.path", kString},
      {"optimized_study.hash", kString},
      {"failures", kObject},
      {"failures.by_reason", kObject},
      {"failures.by_reason.*", kNumber},
      {"failures.near_optimum", kNumber},
  };
  return fields;
}

const std::vector<ShapeRule>& FingerShape() {
  static const std::vector<ShapeRule> fields = {
      {"", kObject, true},
      {"study", kString},
      {"study_hash", kString},
      {"status", kString},
      {"designed", kObject},
      {"designed.constraints", kArray},
      {"designed.constraints[]", kObject},
      {"designed.constraints[].constraint", kString},
      {"designed.constraints[].value", kNumber | kNull},
      {"designed.constraints[].bound", kNumber},
      {"designed.constraints[].satisfied", kBool},
      {"designed.metrics", kObject},
      {"designed.metrics.*", kNumber},
      {"chosen", kObject | kNull},
      {"chosen.metrics", kObject},
      {"chosen.metrics.*", kNumber},
      {"chosen.constraints", kArray},
      {"chosen.constraints[]", kObject},
      {"chosen.constraints[].constraint", kString},
      {"chosen.constraints[].value", kNumber | kNull},
      {"chosen.constraints[].bound", kNumber},
      {"chosen.constraints[].satisfied", kBool},
      {"candidates", kArray},
      {"candidates[]", kObject},
      {"candidates[].width", kNumber},
      {"candidates[].thickness", kNumber},
      {"candidates[].outcome", kString},
      {"candidates[].objective", kNumber | kNull},
      {"candidates[].feasible", kBool},
      {"candidates[].chosen", kBool},
      {"candidates[].violated", kArray},
      {"candidates[].violated[]", kString},
      {"gauges", kObject},
      {"gauges.product", kString},
      {"gauges.source", kString},
      {"gauges.thicknesses_m", kArray},
      {"gauges.thicknesses_m[]", kNumber},
  };
  return fields;
}

const std::vector<ShapeRule>& PoincareShape() {
  static const std::vector<ShapeRule> fields = {
      {"", kObject, true},
      {"study", kString},
      {"study_hash", kString},
      {"status", kString, true},
      {"message", kString},
      {"coordinates", kArray, true},
      {"fixed_point", kObject, true},
      {"jacobian", kString},
      {"newton_iterations", kNumber},
      {"residual", kNumber | kNull},
      {"multipliers", kArray},
      {"multipliers[]", kArray},
      {"multipliers[][]", kNumber},
      {"spectral_radius", kNumber | kNull},
      {"stable", kBool},
      {"neutral", kArray},
      {"neutral[]", kObject},
      {"neutral[].multiplier", kArray},
      {"neutral[].multiplier[]", kNumber},
      {"neutral[].meaning", kString},
      {"error_evolution", kObject},
      {"error_evolution.errors", kArray},
      {"error_evolution.errors[]", kNumber | kNull},
      {"error_evolution.observed_ratio", kNumber | kNull},
      {"error_evolution.predicted_ratio", kNumber | kNull},
      {"error_evolution.status", kString},
  };
  return fields;
}

const std::vector<ShapeRule>& SimulationSummaryShape() {
  static const std::vector<ShapeRule> fields = {
      {"", kObject, true},
      {"study", kString},
      {"study_hash", kString},
      {"outcome", kString},
      {"message", kString},
      {"periods_completed", kNumber},
      {"period", kNumber},
      {"cycles", kArray},
      {"cycles[]", kObject},
      {"cycles[].cycle", kNumber},
      {"cycles[].*", kNumber | kNull | kBool | kObject | kString},
  };
  return fields;
}

const std::vector<ShapeRule>& SweepSummaryShape() {
  static const std::vector<ShapeRule> fields = {
      {"", kObject, true},
      {"study", kString},
      {"study_hash", kString},
      {"param", kString},
      {"from", kNumber},
      {"to", kNumber},
      {"steps", kNumber},
      {"points", kNumber},
      {"converged", kNumber},
      {"stable_intervals", kArray},
      {"stable_intervals[]", kObject},
      {"stable_intervals[].from", kNumber},
      {"stable_intervals[].to", kNumber},
      {"stable_intervals[].second", kNumber},
      {"bifurcations", kArray},
      {"bifurcations[]", kObject},
      {"bifurcations[].kind", kString},
      {"bifurcations[].value", kNumber},
      {"bifurcations[].multiplier", kArray},
      {"bifurcations[].multiplier[]", kNumber},
      {"bifurcations[].stable_below", kBool},
      {"second", kObject},
      {"second.param", kString},
      {"second.from", kNumber},
      {"second.to", kNumber},
      {"second.steps", kNumber},
  };
  return fields;
}

const std::vector<ShapeRule>& ParetoShape() {
  static const std::vector<ShapeRule> fields = {
      {"", kObject, true},
      {"study", kString},
      {"study_hash", kString},
      {"evaluations", kNumber},
      {"pareto", kArray},
      {"pareto[]", kObject},
      {"pareto[].design", kObject},
      {"pareto[].design.*", kNumber},
      {"pareto[].metrics", kObject},
      {"pareto[].metrics.*", kNumber | kNull},
  };
  return fields;
}

const std::vector<ShapeRule>& Shape(ResultKind kind) {
  switch (kind) {
    case ResultKind::kOptimization:
      return OptimizationShape();
    case ResultKind::kFinger:
      return FingerShape();
    case ResultKind::kPoincare:
      return PoincareShape();
    case ResultKind::kSimulationSummary:
      return SimulationSummaryShape();
    case ResultKind::kSweepSummary:
      return SweepSummaryShape();
    case ResultKind::kPareto:
      return ParetoShape();
  }
  static const std::vector<ShapeRule> none;
  return none;
}

bool HasType(const json& value, unsigned types) {
  return ((types & kObject) && value.is_object()) || ((types & kArray) && value.is_array()) ||
         ((types & kString) && value.is_string()) || ((types & kNumber) && value.is_number()) ||
         ((types & kBool) && value.is_boolean()) || ((types & kNull) && value.is_null());
}

std::string TypeNames(unsigned types) {
  static const std::pair<unsigned, const char*> names[] = {
      {kObject, "an object"}, {kArray, "an array"}, {kString, "a string"},
      {kNumber, "a number"},  {kBool, "a boolean"}, {kNull, "null"}};
  std::vector<std::string> parts;
  for (const auto& [bit, name] : names) {
    if (types & bit) parts.push_back(name);
  }
  std::string text;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    text += (i == 0 ? "" : i + 1 == parts.size() ? " or " : ", ") + parts[i];
  }
  return text;
}

std::vector<std::string> Segments(const std::string& path) {
  std::vector<std::string> segments;
  std::stringstream in(path);
  std::string part;
  while (std::getline(in, part, '.')) {
    // "a[][]" is "a", "[]", "[]".
    const auto bracket = part.find("[]");
    if (bracket != 0 && !part.substr(0, bracket).empty()) {
      segments.push_back(part.substr(0, bracket));
    }
    for (auto at = part.find("[]"); at != std::string::npos; at = part.find("[]", at + 2)) {
      segments.push_back("[]");
    }
  }
  return segments;
}

// Checks `rule` below `value` (at JSON path `where`) from segment `k` on.
std::string CheckFrom(const json& value, const std::vector<std::string>& segments, std::size_t k,
                      const ShapeRule& rule, const std::string& where) {
  if (k == segments.size()) {
    if (HasType(value, rule.types)) return "";
    return (where.empty() ? std::string("the file") : where) + ": must be " +
           TypeNames(rule.types) + ", got " + DescribeJson(value);
  }
  const std::string& s = segments[k];
  if (s == "[]") {
    if (!value.is_array()) return "";  // the array's own rule reports it
    for (std::size_t i = 0; i < value.size(); ++i) {
      const std::string problem =
          CheckFrom(value[i], segments, k + 1, rule, where + "[" + std::to_string(i) + "]");
      if (!problem.empty()) return problem;
    }
    return "";
  }
  if (!value.is_object()) return "";
  if (s == "*") {
    for (const auto& [key, child] : value.items()) {
      const std::string problem = CheckFrom(child, segments, k + 1, rule, JoinPath(where, key));
      if (!problem.empty()) return problem;
    }
    return "";
  }
  if (!value.contains(s)) {
    return rule.required && k + 1 == segments.size()
               ? JoinPath(where, s) + ": is required but missing"
               : "";
  }
  return CheckFrom(value.at(s), segments, k + 1, rule, JoinPath(where, s));
}

}  // namespace

std::string ToString(ResultKind kind) {
  switch (kind) {
    case ResultKind::kOptimization:
      return "optimization_result.json";
    case ResultKind::kFinger:
      return "finger.json";
    case ResultKind::kPoincare:
      return "poincare --json output";
    case ResultKind::kSimulationSummary:
      return "simulation summary.json";
    case ResultKind::kSweepSummary:
      return "sweep_summary.json";
    case ResultKind::kPareto:
      return "pareto.json";
  }
  return "result file";
}

std::string CheckResultShape(ResultKind kind, const json& content) {
  for (const ShapeRule& rule : Shape(kind)) {
    const std::string problem = CheckFrom(content, Segments(rule.path), 0, rule, "");
    if (!problem.empty()) return problem;
  }
  return "";
}

std::string ReadResultFile(const std::string& path, ResultKind kind, json* out) {
  std::ifstream file(path);
  if (!file) return path + ": cannot read the " + ToString(kind);
  *out = json::parse(file, nullptr, false);
  if (out->is_discarded()) return path + ": not JSON (expected the " + ToString(kind) + ")";
  const std::string problem = CheckResultShape(kind, *out);
  return problem.empty() ? "" : path + ": " + problem;
}

std::string ResolveBeside(const std::string& result_file, const std::string& written_path) {
  const fs::path written(written_path);
  if (written.is_absolute()) return written_path;
  return (fs::path(result_file).parent_path() / written).lexically_normal().string();
}

std::string RelativeTo(const std::string& path, const std::string& dir) {
  std::error_code error;
  const fs::path from = fs::absolute(dir.empty() ? "." : dir, error).lexically_normal();
  const fs::path to = fs::absolute(path, error).lexically_normal();
  const fs::path relative = to.lexically_relative(from);
  return relative.empty() ? path : relative.generic_string();
}

}  // namespace dribble
