#include "model/core/validation.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace dribble {

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  // The shortest text that reads back exactly: "50" rather than "5e+01".
  std::string best;
  char buffer[40];
  int found_at = 0;
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) != value) continue;
    if (best.empty() || std::strlen(buffer) < best.size()) best = buffer;
    if (found_at == 0) found_at = precision;
    if (precision >= found_at + 2) break;
  }
  return best;
}

std::string JoinPath(const std::string& prefix, const std::string& field) {
  if (prefix.empty()) return field;
  if (field.empty()) return prefix;
  if (field.front() == '[') return prefix + field;
  return prefix + "." + field;
}

void ValidationReport::Add(const std::string& path, const std::string& message) {
  problems_.push_back({path, message});
}

void ValidationReport::RequireFinite(const std::string& path, double value) {
  if (!std::isfinite(value)) Add(path, "must be a finite number, got " + FormatNumber(value));
}

void ValidationReport::RequirePositive(const std::string& path, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    Add(path, "must be > 0, got " + FormatNumber(value));
  }
}

void ValidationReport::RequireNonNegative(const std::string& path, double value) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    Add(path, "must be >= 0, got " + FormatNumber(value));
  }
}

void ValidationReport::RequireInRange(const std::string& path, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi)) {
    Add(path, "must be in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "], got " +
                  FormatNumber(value));
  }
}

bool Range::Contains(double value) const {
  if (!std::isfinite(value)) return false;
  const bool above_lo = lo_open ? value > lo : value >= lo;
  const bool below_hi = hi_open ? value < hi : value <= hi;
  return above_lo && below_hi;
}

std::string Range::ToString() const {
  std::string text = std::string(lo_open ? "(" : "[") + FormatNumber(lo) + ", " + FormatNumber(hi) +
                     (hi_open ? ")" : "]");
  if (unit != nullptr && *unit != '\0') text += std::string(" ") + unit;
  return text;
}

void ValidationReport::RequireInRange(const std::string& path, double value, const Range& range) {
  if (!range.Contains(value)) {
    Add(path, "must be in " + range.ToString() + ", got " + FormatNumber(value));
  }
}

void ValidationReport::RequireCount(const std::string& path, long long value, const Range& range) {
  const auto lo = static_cast<long long>(range.lo), hi = static_cast<long long>(range.hi);
  if (value < lo || value > hi) {
    Add(path, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                  std::to_string(value));
  }
}

void AppendRanges(const std::vector<NamedRange>& rows, const std::string& prefix,
                  std::vector<NamedRange>* out) {
  for (const NamedRange& row : rows) out->push_back({JoinPath(prefix, row.name), row.range});
}

void ValidationReport::Merge(const ValidationReport& other, const std::string& prefix) {
  for (const auto& p : other.problems_) Add(JoinPath(prefix, p.path), p.message);
}

std::string ValidationReport::ToString() const {
  std::string text;
  for (const auto& p : problems_) text += p.ToString() + "\n";
  return text;
}

InvalidParameters::InvalidParameters(ValidationReport report)
    : std::invalid_argument("invalid parameters:\n" + report.ToString()),
      report_(std::move(report)) {}

}  // namespace dribble
