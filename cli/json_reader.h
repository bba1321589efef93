#pragma once
/// A small strict reader over nlohmann::json for study files. It knows the
/// JSON path of every value ("model.finger.thickness",
/// "initial_state.position[2]"), reads typed fields with defaults or as
/// required, reports wrong types, missing required values and unknown keys,
/// and collects every problem in a ValidationReport instead of stopping at
/// the first. Messages read "path: rule, got value", e.g.
/// `model.ball.mass: must be a number, got string "heavy"`. Messages are
/// valid UTF-8 (`validate --json` prints them): a byte of the input that is
/// not is shown as `\xNN`.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/core/enum_names.h"
#include "model/core/validation.h"

namespace dribble {

/// The deepest nesting of arrays and objects a JSON document may have
/// (docs/study_format.md, Limits). A study nests 6 levels; deeper input is
/// refused before it is parsed, in time linear in its size.
inline constexpr int kMaxJsonDepth = 64;

/// `text` with each byte that does not belong to a well-formed UTF-8
/// sequence shown as the four characters `\xNN`; valid text is unchanged.
std::string ValidUtf8(const std::string& text);

/// Whether `text` is well-formed UTF-8 (RFC 3629).
bool IsValidUtf8(const std::string& text);

/// Short text of a JSON value for messages: a number as written ("-0.001"),
/// otherwise its type and (shortened) text: `string "heavy"`, `boolean true`,
/// `null`, `array [0,0,0]`, `object {"a":1}`.
std::string DescribeJson(const nlohmann::json& value);

/// Parses JSON text into *out; false on a syntax error, which is added to
/// `report` under the path `source` (a file name, or "" for text) with the
/// parser's line, column and byte offset; so is nesting deeper than
/// kMaxJsonDepth (with its byte offset). A key that appears twice in one
/// object is added under the key's JSON path (the parser alone would keep
/// the last value silently); *out is still filled then. Comments are not
/// allowed (strict JSON).
bool ParseJsonText(const std::string& text, const std::string& source, nlohmann::json* out,
                   ValidationReport* report);

/// Reads the fields of one JSON object. Every key that is asked for (read,
/// tested, or ignored) becomes a known key; ReportUnknownKeys() then reports
/// the others, listing the known ones in the order they were asked for.
///
/// A reader over an absent value (nullptr) is inert: reads leave their
/// outputs at the defaults and report nothing, not even missing required
/// keys (the caller decides whether the object itself is required). A reader
/// over a value that is not an object reports that once and is inert too.
///
/// Reads never throw. A value of the wrong type is reported and leaves the
/// output unchanged, so later checks see the default and do not repeat it.
class JsonObjectReader {
 public:
  /// `value` may be nullptr (absent). `report` must outlive the reader.
  JsonObjectReader(const nlohmann::json* value, std::string path, ValidationReport* report);

  /// True when the object exists and is an object.
  bool present() const { return value_ != nullptr; }
  const std::string& path() const { return path_; }
  ValidationReport* report() const { return report_; }
  /// JSON path of one of this object's keys.
  std::string PathOf(const std::string& key) const { return JoinPath(path_, key); }

  /// Whether the key is present; marks it as known.
  bool Has(const std::string& key);
  /// The key's value, or nullptr when absent; marks it as known.
  const nlohmann::json* Get(const std::string& key);
  /// Marks a key as known without reading it (e.g. "$schema").
  void Ignore(const std::string& key) { Get(key); }

  /// Optional fields: true when a value of the right type was stored in
  /// *out. Integers accept integral numbers written as 2e5 or 3.0.
  bool Read(const std::string& key, double* out);
  bool Read(const std::string& key, int* out);
  bool Read(const std::string& key, long* out);
  bool Read(const std::string& key, bool* out);
  bool Read(const std::string& key, std::string* out);

  /// As Read, but an absent key (in a present object) is reported as
  /// "is required but missing".
  template <class T>
  bool ReadRequired(const std::string& key, T* out) {
    if (present() && !Has(key)) {
      Problem(key, "is required but missing");
      return false;
    }
    return Read(key, out);
  }

  /// An array of exactly `count` numbers into out[0..count-1]; elements are
  /// reported by index ("position[2]"). All or nothing: on any problem no
  /// element is stored.
  bool ReadNumbers(const std::string& key, std::size_t count, double* out);

  /// Each plain number of a parameter table (model/core/validation.h)
  /// whose path is `prefix` + a key of this object (no further '.' or
  /// '['), into `owner`: the keys come from the table, not a second list.
  template <class Owner>
  void ReadFields(const std::vector<Field<Owner>>& fields, const std::string& prefix,
                  Owner* owner) {
    for (const Field<Owner>& f : fields) {
      if (f.name.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string key = f.name.substr(prefix.size());
      if (key.find_first_of(".[") == std::string::npos) Read(key, f.get(owner));
    }
  }

  /// A string that must be one of `names`; stores its index.
  bool ReadChoice(const std::string& key, const std::vector<std::string>& names,
                  std::size_t* index);

  /// A string naming one of `choices`; stores the matching enumerator.
  template <class Enum>
  bool ReadEnum(const std::string& key, const std::vector<std::pair<std::string, Enum>>& choices,
                Enum* out) {
    std::vector<std::string> names;
    for (const auto& choice : choices) names.push_back(choice.first);
    std::size_t index = 0;
    if (!ReadChoice(key, names, &index)) return false;
    *out = choices[index].second;
    return true;
  }
  /// The same, from an enum's name table (model/core/enum_names.h).
  template <class Enum, std::size_t N>
  bool ReadEnum(const std::string& key, const EnumName<Enum> (&table)[N], Enum* out) {
    std::vector<std::pair<std::string, Enum>> choices;
    for (const EnumName<Enum>& entry : table) choices.emplace_back(entry.name, entry.value);
    return ReadEnum(key, choices, out);
  }

  /// Reader of a child object (inert when absent; a non-object is reported).
  JsonObjectReader Object(const std::string& key);
  /// As Object, and an absent key is reported as required.
  JsonObjectReader RequiredObject(const std::string& key);
  /// Copy of a child object kept unparsed for later use: {} when absent; a
  /// non-object is reported and gives {}.
  nlohmann::json RawObject(const std::string& key);

  /// Adds a problem at the path of `key` ("" = this object itself).
  void Problem(const std::string& key, const std::string& message);
  /// Reports each key of the object that was never asked for:
  /// "model.fingr: unknown key (expected one of: dof, gravity, ...)".
  void ReportUnknownKeys();

 private:
  /// Reports a wrong type: "<path>: must be <expected>, got <value>".
  void TypeProblem(const std::string& path, const std::string& expected,
                   const nlohmann::json& value);
  bool ReadNumber(const nlohmann::json& value, const std::string& path, double* out);
  bool ReadInteger(const std::string& key, double lo, double hi, double* out);

  const nlohmann::json* value_;
  std::string path_;
  ValidationReport* report_;
  std::vector<std::string> known_keys_;
};

}  // namespace dribble
