#pragma once
/// Collecting parameter problems: every rule broken is reported with the path
/// of the field (JSON-style, e.g. "model.finger.thickness"), the value and the
/// rule, so a user sees all mistakes of a study at once.
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace dribble {

/// Shortest decimal text that reads back as the same double ("-0.001", "1e+07").
std::string FormatNumber(double value);

/// The physical range of one parameter: finite values between lo and hi,
/// each end closed unless marked open, in `unit` ("" = dimensionless).
struct Range {
  double lo;
  double hi;
  const char* unit;
  bool lo_open = false;
  bool hi_open = false;
  bool Contains(double value) const;  ///< false for NaN and infinities
  std::string ToString() const;       ///< "(0, 10] m", "[1, 3]"
};

/// The most periods or iterations a count may ask for: a million periods is
/// days of simulation, more than any study needs, and the bound keeps a
/// mistyped count from running for ever.
inline constexpr long kMaxPeriodCount = 1000000;

/// (0, hi] in `unit`: a positive quantity with a physical upper bound.
constexpr Range Positive(double hi, const char* unit) { return {0.0, hi, unit, true, false}; }
/// [0, hi] in `unit`.
constexpr Range NonNegative(double hi, const char* unit) { return {0.0, hi, unit}; }
/// [-bound, bound] in `unit`.
constexpr Range Symmetric(double bound, const char* unit) { return {-bound, bound, unit}; }

/// One row of a parameter table: the field's name as in the study file
/// (relative to the struct), the member and its range. Each struct keeps one
/// such table in its .cpp, so a value's name, unit and range are written once.
template <class Params>
struct FieldRange {
  const char* name;
  double Params::*field;
  Range range;
};

/// A table row with the struct left out, for documentation and tests.
struct NamedRange {
  std::string name;  ///< path relative to the struct's study object
  Range range;
};

/// A number of `Owner` with its path (relative to Owner's study object),
/// range and place: the rows of the tables of Owner and of the structs it
/// holds, composed once (ModelFields() is every number of a model). What
/// the documentation lists, a design variable or sweep axis names
/// (parameter_path.h) and Validate checks.
template <class Owner>
struct Field {
  std::string name;
  Range range;
  std::function<double*(Owner*)> get;
};

struct ValidationProblem {
  std::string path;     ///< dotted path of the field, e.g. "model.ball.mass"
  std::string message;  ///< the rule and the value, e.g. "must be > 0, got -1"
  std::string ToString() const { return path + ": " + message; }
};

class ValidationReport {
 public:
  void Add(const std::string& path, const std::string& message);
  void RequireFinite(const std::string& path, double value);
  void RequirePositive(const std::string& path, double value);
  void RequireNonNegative(const std::string& path, double value);
  /// lo <= value <= hi (closed interval).
  void RequireInRange(const std::string& path, double value, double lo, double hi);
  /// A finite value inside `range`: "must be in (0, 10] m, got 1e+308".
  void RequireInRange(const std::string& path, double value, const Range& range);
  /// A whole number inside the closed `range` (a count of periods or
  /// iterations): "must be in [1, 1000000], got 0".
  void RequireCount(const std::string& path, long long value, const Range& range);
  /// Every row of a parameter table, at its name.
  template <class Params, std::size_t N>
  void RequireInRanges(const Params& params, const FieldRange<Params> (&table)[N]) {
    for (const FieldRange<Params>& row : table)
      RequireInRange(row.name, params.*row.field, row.range);
  }
  /// Appends every problem of `other`, with `prefix.` before its paths.
  void Merge(const ValidationReport& other, const std::string& prefix = "");

  bool ok() const { return problems_.empty(); }
  const std::vector<ValidationProblem>& problems() const { return problems_; }
  std::string ToString() const;  ///< one problem a line

 private:
  std::vector<ValidationProblem> problems_;
};

/// Thrown by model constructors given parameters that fail validation.
class InvalidParameters : public std::invalid_argument {
 public:
  explicit InvalidParameters(ValidationReport report);
  const ValidationReport& report() const { return report_; }

 private:
  ValidationReport report_;
};

/// The rows of a parameter table as names and ranges, each name after
/// `prefix` (JoinPath).
template <class Params, std::size_t N>
std::vector<NamedRange> NamedRanges(const FieldRange<Params> (&table)[N],
                                    const std::string& prefix = "");

/// The rows of a struct's table as its fields.
template <class Params, std::size_t N>
std::vector<Field<Params>> Fields(const FieldRange<Params> (&table)[N]) {
  std::vector<Field<Params>> fields;
  for (const FieldRange<Params>& row : table) {
    double Params::*member = row.field;
    fields.push_back({row.name, row.range, [member](Params* p) { return &(p->*member); }});
  }
  return fields;
}

/// Appends the fields of a struct that `reach` finds in Owner (e.g. the
/// ball of a model), each name after `prefix`.
template <class Owner, class Part, class Reach>
void AppendFields(const std::vector<Field<Part>>& fields, const std::string& prefix, Reach reach,
                  std::vector<Field<Owner>>* out);

/// The fields' paths and ranges.
template <class Owner>
std::vector<NamedRange> NamedRanges(const std::vector<Field<Owner>>& fields) {
  std::vector<NamedRange> rows;
  for (const Field<Owner>& f : fields) rows.push_back({f.name, f.range});
  return rows;
}

/// Appends `rows` to *out, each name after `prefix` (JoinPath): the tables of
/// a struct's members under the member's name.
void AppendRanges(const std::vector<NamedRange>& rows, const std::string& prefix,
                  std::vector<NamedRange>* out);

/// Joins a path prefix and a field name ("a.b" + "c" -> "a.b.c").
std::string JoinPath(const std::string& prefix, const std::string& field);

template <class Owner, class Part, class Reach>
void AppendFields(const std::vector<Field<Part>>& fields, const std::string& prefix, Reach reach,
                  std::vector<Field<Owner>>* out) {
  for (const Field<Part>& f : fields) {
    std::function<double*(Part*)> get = f.get;
    out->push_back({JoinPath(prefix, f.name), f.range,
                    [get, reach](Owner* owner) { return get(reach(owner)); }});
  }
}

template <class Params, std::size_t N>
std::vector<NamedRange> NamedRanges(const FieldRange<Params> (&table)[N],
                                    const std::string& prefix) {
  std::vector<NamedRange> rows;
  for (const FieldRange<Params>& row : table)
    rows.push_back({JoinPath(prefix, row.name), row.range});
  return rows;
}

}  // namespace dribble
