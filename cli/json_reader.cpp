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

// Strips nlohmann's "[json.exception.parse_error.101] " prefix.
std::string WithoutExceptionId(const std::string& what) {
  const std::size_t end = what.find("] ");
  return (what.rfind("[json.exception.", 0) == 0 && end != std::string::npos) ? what.substr(end + 2)
                                                                              : what;
}

// One open object or array while parsing, to give duplicate keys a path.
// A frame keeps only its own key or index: the path is put together when a
// problem needs it, so deep or long input costs no copy per frame.
struct ParseFrame {
  bool is_object = true;
  std::set<std::string> keys;
  std::string current_key;
  std::size_t next_index = 0;
};

// The path of the current child of the innermost frame.
std::string ChildPath(const std::vector<ParseFrame>& frames) {
  std::string path;
  for (const ParseFrame& frame : frames) {
    path = frame.is_object ? JoinPath(path, frame.current_key)
                           : path + "[" + std::to_string(frame.next_index) + "]";
  }
  return path;
}

// A SAX pass that builds nothing: it reports keys that appear twice in one
// object and keeps the syntax error, if any. (nlohmann's parser callback,
// which could do the same while building the document, rescans the parent
// array at the end of every object: quadratic in the array's length.)
class KeyChecker : public json::json_sax_t {
 public:
  explicit KeyChecker(ValidationReport* report) : report_(report) {}

  bool null() override { return Value(); }
  bool boolean(bool) override { return Value(); }
  bool number_integer(json::number_integer_t) override { return Value(); }
  bool number_unsigned(json::number_unsigned_t) override { return Value(); }
  bool number_float(json::number_float_t, const std::string&) override { return Value(); }
  bool string(std::string&) override { return Value(); }
  bool binary(json::binary_t&) override { return Value(); }
  bool start_object(std::size_t) override { return Open(true); }
  bool start_array(std::size_t) override { return Open(false); }
  bool end_object() override { return Close(); }
  bool end_array() override { return Close(); }
  bool key(std::string& name) override {
    ParseFrame& frame = frames_.back();
    frame.current_key = name;
    if (!frame.keys.insert(name).second) {
      report_->Add(ChildPath(frames_), "duplicate key (each key may appear once per object)");
    }
    return true;
  }
  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception& e) override {
    error_ = ValidUtf8(WithoutExceptionId(e.what()));
    error_byte_ = position;
    syntax_error_ = dynamic_cast<const json::parse_error*>(&e) != nullptr;
    return false;
  }

  /// The syntax error as a problem message, "" when the text parsed.
  std::string Error() const {
    if (error_.empty()) return "";
    return syntax_error_ ? "invalid JSON (byte " + std::to_string(error_byte_) + "): " + error_
                         : "invalid JSON: " + error_;
  }

 private:
  bool Value() {
    if (!frames_.empty() && !frames_.back().is_object) ++frames_.back().next_index;
    return true;
  }
  bool Open(bool is_object) {
    ParseFrame frame;
    frame.is_object = is_object;
    frames_.push_back(std::move(frame));
    return true;
  }
  bool Close() {
    frames_.pop_back();
    return Value();
  }

  ValidationReport* report_;
  std::vector<ParseFrame> frames_;
  std::string error_;
  std::size_t error_byte_ = 0;
  bool syntax_error_ = false;
};

// The byte offset (from 1) where nesting first gets deeper than
// kMaxJsonDepth, 0 if it never does. Brackets inside strings do not count.
std::size_t TooDeepAt(const std::string& text) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) return i + 1;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return 0;
}

}  // namespace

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

bool IsValidUtf8(const std::string& text) { return ValidUtf8(text) == text; }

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
  if (const std::size_t at = TooDeepAt(text)) {
    report->Add(source, "invalid JSON (byte " + std::to_string(at) + "): nested deeper than " +
                            std::to_string(kMaxJsonDepth) + " arrays and objects (the limit)");
    return false;
  }
  // Two linear passes: the keys and the syntax, then the document.
  KeyChecker checker(report);
  json::sax_parse(text, &checker);
  if (const std::string error = checker.Error(); !error.empty()) {
    report->Add(source, error);
    return false;
  }
  try {
    *out = json::parse(text);
    return true;
  } catch (const json::exception& e) {  // the first pass would have seen it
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
