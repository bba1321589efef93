#pragma once
/// One name table per enum: the table is the only place an enum value's
/// external name (JSON, SQLite, CSV, the command line) is written. ToString,
/// the study reader and the schema test all read it.
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace dribble {

template <class Enum>
struct EnumName {
  Enum value;
  const char* name;
};

/// The name of `value` in `table` ("unknown" if the table lacks it, a bug
/// that the enum's own test catches).
template <class Enum, std::size_t N>
std::string NameOf(const EnumName<Enum> (&table)[N], Enum value) {
  for (const EnumName<Enum>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "unknown";
}

/// The value named `name` in `table`, or nothing.
template <class Enum, std::size_t N>
std::optional<Enum> ValueNamed(const EnumName<Enum> (&table)[N], std::string_view name) {
  for (const EnumName<Enum>& entry : table) {
    if (name == entry.name) return entry.value;
  }
  return std::nullopt;
}

/// "a, b or c": the names of `table`, for messages.
template <class Enum, std::size_t N>
std::string ListNames(const EnumName<Enum> (&table)[N]) {
  std::string out;
  for (std::size_t k = 0; k < N; ++k) {
    if (k > 0) out += k + 1 == N ? " or " : ", ";
    out += table[k].name;
  }
  return out;
}

/// The value named `name` in `table`; throws std::invalid_argument naming
/// `what`, the value and the accepted names otherwise.
template <class Enum, std::size_t N>
Enum ValueNamedOrThrow(const EnumName<Enum> (&table)[N], const std::string& name,
                       const char* what) {
  if (const std::optional<Enum> value = ValueNamed(table, name)) return *value;
  throw std::invalid_argument(std::string("unknown ") + what + " '" + name + "' (expected " +
                              ListNames(table) + ")");
}

}  // namespace dribble
