#include "cli/trajectory_csv.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "cli/input_file.h"
#include "model/core/validation.h"

namespace dribble {

namespace {

// A file with a systematic mistake would otherwise give one error a line.
constexpr std::size_t kMaxReportedErrors = 12;

const std::vector<std::string>& ColumnNames() {
  static const std::vector<std::string> names = {"time", "x", "y", "z", "phi", "beta", "gamma"};
  return names;
}

std::string Trim(const std::string& text) {
  const std::size_t begin = text.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t\r") - begin + 1);
}

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = line.find(',', begin);
    fields.push_back(Trim(line.substr(begin, comma - begin)));
    if (comma == std::string::npos) return fields;
    begin = comma + 1;
  }
}

// The whole field must be the number: strtod stops at a NUL byte, which
// must not hide what follows it ("0.8\0garbage").
bool ParseNumber(const std::string& field, double* out) {
  if (field.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *out = std::strtod(field.c_str(), &end);
  return errno == 0 && end == field.c_str() + field.size() && std::isfinite(*out);
}

// Error messages show at most this many bytes of the file's text: the file
// may be anything (a system file named by mistake), so a message quotes a
// field's first bytes only, never lines of it.
constexpr std::size_t kMaxQuotedBytes = 24;

// `text` for a message: its first kMaxQuotedBytes bytes, printable ASCII as
// is, every other byte as \xNN, then "..." when cut; in double quotes.
std::string Quote(const std::string& text) {
  static const char kHex[] = "0123456789ABCDEF";
  std::string out = "\"";
  for (std::size_t i = 0; i < text.size() && i < kMaxQuotedBytes; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7F && c != '"' && c != '\\') {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xF];
    }
  }
  if (text.size() > kMaxQuotedBytes) out += "...";
  return out + "\"";
}

// "Time [s]" -> "time".
std::string ColumnName(const std::string& field) {
  std::string name = Trim(field.substr(0, field.find_first_of("[(")));
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

std::string JoinFields(const std::vector<std::string>& fields) {
  std::string text;
  for (const auto& f : fields) text += (text.empty() ? "" : ", ") + f;
  return text;
}

class CsvParser {
 public:
  CsvParser(const std::string& source, TrajectoryCsvResult* result)
      : source_(source), result_(result) {}

  /// False once the file has shown it is not a trajectory CSV (a bad
  /// header): the rest is not read, so no more of it is quoted.
  bool readable() const { return readable_; }

  void Line(int number, const std::string& line) {
    const std::string text = Trim(line);
    if (text.empty() || text.front() == '#') return;
    const std::vector<std::string> fields = SplitFields(text);
    double first = 0.0;
    if (columns_ == 0 && !ParseNumber(fields.front(), &first)) {
      Header(number, fields);
      return;
    }
    if (fields.size() != 4 && fields.size() != 7) {
      Error(number, "must have 4 or 7 columns (time, x, y, z[, phi, beta, gamma]), got " +
                        std::to_string(fields.size()));
      return;
    }
    if (columns_ != 0 && fields.size() != columns_) {
      Error(number, "must have " + std::to_string(columns_) + " columns like the " +
                        (header_seen_ ? "header" : "first sample") + ", got " +
                        std::to_string(fields.size()));
      return;
    }
    columns_ = fields.size();
    double values[7];
    bool ok = true;
    for (std::size_t i = 0; i < columns_; ++i) {
      if (!ParseNumber(fields[i], &values[i])) {
        Error(number, "column " + std::to_string(i + 1) + " (" + ColumnNames()[i] +
                          ") must be a number, got " + Quote(fields[i]));
        ok = false;
      }
    }
    if (!ok) return;
    CsvTrajectory& trajectory = result_->trajectory;
    if (!trajectory.time.empty() && !(values[0] > trajectory.time.back())) {
      Error(number, "time must increase strictly, got " + FormatNumber(values[0]) + " after " +
                        FormatNumber(trajectory.time.back()) + " (line " +
                        std::to_string(last_sample_line_) + ")");
    }
    last_sample_line_ = number;
    trajectory.time.push_back(values[0]);
    trajectory.position.emplace_back(values[1], values[2], values[3]);
    if (columns_ == 7) trajectory.angles.emplace_back(values[4], values[5], values[6]);
  }

  void Error(int line, const std::string& message) {
    if (result_->errors.size() < kMaxReportedErrors) {
      result_->errors.push_back(source_ + (line > 0 ? ":" + std::to_string(line) : "") + ": " +
                                message);
    } else {
      ++suppressed_;
    }
  }

  void Finish() {
    if (suppressed_ > 0) {
      result_->errors.push_back(source_ + ": " + std::to_string(suppressed_) +
                                " more errors not shown");
    }
  }

 private:
  void Header(int number, const std::vector<std::string>& fields) {
    bool ok = fields.size() == 4 || fields.size() == 7;
    for (std::size_t i = 0; ok && i < fields.size(); ++i) {
      ok = ColumnName(fields[i]) == ColumnNames()[i];
    }
    if (!ok || header_seen_) {
      // Without a good header the file is not a trajectory CSV (it may be
      // any file): the rest is not read, so no more of it is quoted.
      Error(number, std::string(header_seen_ ? "a second header is not allowed"
                                             : "header must be time, x, y, z[, phi, beta, gamma]") +
                        ", got " + Quote(JoinFields(fields)) +
                        (header_seen_ ? "" : "; the rest of the file is not read"));
      readable_ = header_seen_;
    }
    header_seen_ = true;
    if (ok) columns_ = fields.size();
  }

  std::string source_;
  TrajectoryCsvResult* result_;
  std::size_t columns_ = 0;  // 0 until the header or the first sample fixes it
  bool header_seen_ = false;
  int last_sample_line_ = 0;
  std::size_t suppressed_ = 0;
  bool readable_ = true;
};

}  // namespace

TrajectoryCsvResult ParseTrajectoryCsv(std::istream& in, const std::string& source) {
  TrajectoryCsvResult result;
  result.trajectory.path = source;
  CsvParser parser(source, &result);
  std::string line;
  for (int number = 1; parser.readable() && std::getline(in, line); ++number) {
    parser.Line(number, line);
  }
  parser.Finish();
  return result;
}

TrajectoryCsvResult ReadTrajectoryCsv(const std::string& path) {
  std::string text, error;
  if (!ReadInputFile(path, kMaxTrajectoryCsvBytes, &text, &error)) {
    TrajectoryCsvResult result;
    result.trajectory.path = path;
    result.errors.push_back(path + ": cannot read the trajectory file: " + error);
    return result;
  }
  std::istringstream in(text);
  return ParseTrajectoryCsv(in, path);
}

}  // namespace dribble
