#include "cli/json_reader.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <set>

namespace dribble {

namespace {

using nlohmann::json;

// Longer values are cut in messages: a problem line should stay one line.
constexpr std::size_t kMaxDescribedLength = 60;

// Integers beyond 2^53 are not exact as JSON numbers (doubles).
constexpr double kMaxExactInteger = 9007199254740992.0;

// Problem messages are printed as JSON by `dribble validate --json`, whose
// dump() throws on text that is not UTF-8. They can quote raw bytes: the
// parser's error text shows the bytes it read ("last read: '\"\xC3('"), and
// a CSV error shows the field it could not read. Each byte that does not
// belong to a well-formed UTF-8 sequence (RFC 3629: no overlong forms, no
// surrogates, nothing above U+10FFFF) becomes the four characters "\xNN";
// valid text is unchanged.
std::string ValidUtf8(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  std::size_t i = 0;
  while (i < text.size()) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char c = byte(i);
    std::size_t length = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // range of the second byte
    if (c < 0x80) {
      length = 1;
    } else if (c >= 0xC2 && c <= 0xDF) {
      length = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      length = 3;
      if (c == 0xE0) lo = 0xA0;  // overlong
      if (c == 0xED) hi = 0x9F;  // surrogates
    } else if (c >= 0xF0 && c <= 0xF4) {
      length = 4;
      if (c == 0xF0) lo = 0x90;  // overlong
      if (c == 0xF4) hi = 0x8F;  // above U+10FFFF
    }
    bool valid = length > 0 && i + length <= text.size();
    for (std::size_t k = 1; valid && k < length; ++k) {
      const unsigned char low = k == 1 ? lo : 0x80, high = k == 1 ? hi : 0xBF;
      valid = byte(i + k) >= low && byte(i + k) <= high;
    }
    if (valid) {
      out.append(text, i, length);
      i += length;
    } else {
      static const char kHex[] = "0123456789ABCDEF";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xF];
      ++i;
    }
  }
  return out;
}

// Strips nlohmann's "[json.exception.parse_error.101] " prefix.
std::string WithoutExceptionId(const std::string& what) {
  const std::size_t end = what.find("] ");
  return (what.rfind("[json.exception.", 0) == 0 && end != std::string::npos) ? what.substr(end + 2)
                                                                              : what;
}

// One open object or array while parsing, to give duplicate keys a path.
struct ParseFrame {
  bool is_object = true;
  std::string path;
  std::set<std::string> keys;
  std::string current_key;
  std::size_t next_index = 0;
};

std::string ChildPath(const ParseFrame& parent) {
  return parent.is_object ? JoinPath(parent.path, parent.current_key)
                          : parent.path + "[" + std::to_string(parent.next_index) + "]";
}

}  // namespace

std::string DescribeJson(const json& value) {
  if (value.is_number()) return value.dump();
  std::string text = value.dump();
  if (text.size() > kMaxDescribedLength) {
    // Cut at a character boundary: never between the bytes of one UTF-8
    // character (continuation bytes are 10xxxxxx).
    std::size_t cut = kMaxDescribedLength;
    while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
    text = text.substr(0, cut) + "...";
  }
  if (value.is_null()) return text;
  return std::string(value.type_name()) + " " + text;
}

bool ParseJsonText(const std::string& text, const std::string& source, json* out,
                   ValidationReport* report) {
  std::vector<ParseFrame> frames;
  const json::parser_callback_t track_keys =
      [&frames, report](int /*depth*/, json::parse_event_t event, json& parsed) {
        switch (event) {
          case json::parse_event_t::object_start:
          case json::parse_event_t::array_start: {
            ParseFrame frame;
            frame.is_object = event == json::parse_event_t::object_start;
            frame.path = frames.empty() ? "" : ChildPath(frames.back());
            frames.push_back(std::move(frame));
            break;
          }
          case json::parse_event_t::key: {
            ParseFrame& frame = frames.back();
            frame.current_key = parsed.get<std::string>();
            if (!frame.keys.insert(frame.current_key).second) {
              report->Add(ChildPath(frame), "duplicate key (each key may appear once per object)");
            }
            break;
          }
          case json::parse_event_t::object_end:
          case json::parse_event_t::array_end:
            frames.pop_back();
            if (!frames.empty() && !frames.back().is_object) ++frames.back().next_index;
            break;
          case json::parse_event_t::value:
            if (!frames.empty() && !frames.back().is_object) ++frames.back().next_index;
            break;
        }
        return true;
      };
  try {
    *out = json::parse(text, track_keys);
    return true;
  } catch (const json::parse_error& e) {
    report->Add(source, "invalid JSON (byte " + std::to_string(e.byte) +
                            "): " + ValidUtf8(WithoutExceptionId(e.what())));
  } catch (const json::exception& e) {  // e.g. a number too large for a double
    report->Add(source, "invalid JSON: " + ValidUtf8(WithoutExceptionId(e.what())));
  }
  return false;
}

JsonObjectReader::JsonObjectReader(const json* value, std::string path, ValidationReport* report)
    : value_(value), path_(std::move(path)), report_(report) {
  if (value_ != nullptr && !value_->is_object()) {
    TypeProblem(path_, "an object", *value_);
    value_ = nullptr;
  }
}

bool JsonObjectReader::Has(const std::string& key) { return Get(key) != nullptr; }

const json* JsonObjectReader::Get(const std::string& key) {
  bool known = false;
  for (const auto& k : known_keys_) known = known || k == key;
  if (!known) known_keys_.push_back(key);
  if (value_ == nullptr) return nullptr;
  const auto it = value_->find(key);
  return it == value_->end() ? nullptr : &*it;
}

void JsonObjectReader::Problem(const std::string& key, const std::string& message) {
  report_->Add(PathOf(key), ValidUtf8(message));
}

void JsonObjectReader::TypeProblem(const std::string& path, const std::string& expected,
                                   const json& value) {
  report_->Add(path, "must be " + expected + ", got " + DescribeJson(value));
}

bool JsonObjectReader::ReadNumber(const json& value, const std::string& path, double* out) {
  if (!value.is_number()) {
    TypeProblem(path, "a number", value);
    return false;
  }
  *out = value.get<double>();
  return true;
}

bool JsonObjectReader::Read(const std::string& key, double* out) {
  const json* value = Get(key);
  return value != nullptr && ReadNumber(*value, PathOf(key), out);
}

bool JsonObjectReader::ReadInteger(const std::string& key, double lo, double hi, double* out) {
  const json* value = Get(key);
  if (value == nullptr) return false;
  const double number = value->is_number() ? value->get<double>() : 0.0;
  if (!value->is_number() || number != std::floor(number) || number < lo || number > hi) {
    TypeProblem(PathOf(key), "an integer", *value);
    return false;
  }
  *out = number;
  return true;
}

bool JsonObjectReader::Read(const std::string& key, int* out) {
  double number = 0.0;
  if (!ReadInteger(key, INT_MIN, INT_MAX, &number)) return false;
  *out = static_cast<int>(number);
  return true;
}

bool JsonObjectReader::Read(const std::string& key, long* out) {
  double number = 0.0;
  if (!ReadInteger(key, -kMaxExactInteger, kMaxExactInteger, &number)) return false;
  *out = static_cast<long>(number);
  return true;
}

bool JsonObjectReader::Read(const std::string& key, bool* out) {
  const json* value = Get(key);
  if (value == nullptr) return false;
  if (!value->is_boolean()) {
    TypeProblem(PathOf(key), "true or false", *value);
    return false;
  }
  *out = value->get<bool>();
  return true;
}

bool JsonObjectReader::Read(const std::string& key, std::string* out) {
  const json* value = Get(key);
  if (value == nullptr) return false;
  if (!value->is_string()) {
    TypeProblem(PathOf(key), "a string", *value);
    return false;
  }
  *out = value->get<std::string>();
  return true;
}

bool JsonObjectReader::ReadNumbers(const std::string& key, std::size_t count, double* out) {
  const json* value = Get(key);
  if (value == nullptr) return false;
  if (!value->is_array() || value->size() != count) {
    TypeProblem(PathOf(key), "an array of " + std::to_string(count) + " numbers", *value);
    return false;
  }
  std::vector<double> numbers(count);
  bool ok = true;
  for (std::size_t i = 0; i < count; ++i) {
    ok = ReadNumber((*value)[i], PathOf(key) + "[" + std::to_string(i) + "]", &numbers[i]) && ok;
  }
  if (ok) std::copy(numbers.begin(), numbers.end(), out);
  return ok;
}

bool JsonObjectReader::ReadChoice(const std::string& key, const std::vector<std::string>& names,
                                  std::size_t* index) {
  const json* value = Get(key);
  if (value == nullptr) return false;
  for (std::size_t i = 0; value->is_string() && i < names.size(); ++i) {
    if (value->get<std::string>() == names[i]) {
      *index = i;
      return true;
    }
  }
  std::string list;
  for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
  TypeProblem(PathOf(key), "one of " + list, *value);
  return false;
}

JsonObjectReader JsonObjectReader::Object(const std::string& key) {
  return JsonObjectReader(Get(key), PathOf(key), report_);
}

JsonObjectReader JsonObjectReader::RequiredObject(const std::string& key) {
  if (present() && !Has(key)) Problem(key, "is required but missing");
  return Object(key);
}

json JsonObjectReader::RawObject(const std::string& key) {
  const json* value = Get(key);
  if (value == nullptr) return json::object();
  if (!value->is_object()) {
    TypeProblem(PathOf(key), "an object", *value);
    return json::object();
  }
  return *value;
}

void JsonObjectReader::ReportUnknownKeys() {
  if (value_ == nullptr) return;
  std::string expected;
  for (const auto& key : known_keys_) expected += (expected.empty() ? "" : ", ") + key;
  for (const auto& item : value_->items()) {
    bool known = false;
    for (const auto& key : known_keys_) known = known || key == item.key();
    if (!known) Problem(item.key(), "unknown key (expected one of: " + expected + ")");
  }
}

}  // namespace dribble
