#pragma once
/// What the fuzz targets beyond the study parser count as a bug: a command
/// ends with one of its documented exit codes, or throws what main() turns
/// into exit 1 by design (a std::runtime_error: a store that cannot be
/// opened, a write that fails) or exit 2 (InvalidParameters). An nlohmann
/// json exception (type_error.302 "type must be number" and the like), any
/// other std::logic_error (std::out_of_range from at(), stoi's
/// std::invalid_argument) and std::bad_alloc escaping a command are bugs:
/// bad input must be exit 2 with a message, not a raw library error.
#include <exception>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "model/core/validation.h"

namespace dribble::fuzz {

/// A bug the oracle found: the fuzzers let it escape (libFuzzer reports an
/// uncaught exception as a crash), the regression test names it.
class FuzzBug : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// Makes `dir` the working folder for its lifetime (the regression test
/// runs other tests in the same process afterwards).
class ScopedWorkingFolder {
 public:
  explicit ScopedWorkingFolder(const std::filesystem::path& dir)
      : previous_(std::filesystem::current_path()) {
    std::filesystem::current_path(dir);
  }
  ~ScopedWorkingFolder() { std::filesystem::current_path(previous_); }
  ScopedWorkingFolder(const ScopedWorkingFolder&) = delete;
  ScopedWorkingFolder& operator=(const ScopedWorkingFolder&) = delete;

 private:
  std::filesystem::path previous_;
};

/// A message that shows a raw nlohmann type or range error
/// ("[json.exception.type_error.302] type must be number, but is string")
/// is a bug too: it names neither the path nor the rule (issue 16, "Exit
/// codes"). A syntax error may quote the parser (it gives the file, line
/// and column).
inline void CheckMessages(const std::string& text) {
  for (const char* raw : {"[json.exception.type_error", "[json.exception.out_of_range",
                          "[json.exception.invalid_iterator", "[json.exception.other_error"}) {
    const std::size_t at = text.find(raw);
    if (at != std::string::npos) {
      throw FuzzBug("raw JSON library error in a message: " + text.substr(at, 120));
    }
  }
}

/// Runs `command` (returning an exit code) and applies the oracle; returns
/// the exit code, or -1 for an exception main() would report as exit 1.
inline int RunUnderOracle(const std::function<int()>& command) {
  int code = -1;
  try {
    code = command();
  } catch (const nlohmann::json::exception& e) {
    throw FuzzBug(std::string("raw JSON library error escaped: ") + e.what());
  } catch (const InvalidParameters&) {
    return 2;
  } catch (const std::logic_error& e) {
    throw FuzzBug(std::string("std::logic_error escaped: ") + e.what());
  } catch (const std::runtime_error&) {
    return -1;
  }
  if (code != 0 && code != 1 && code != 2 && code != 130 && code != 143) {
    throw FuzzBug("undocumented exit code " + std::to_string(code));
  }
  return code;
}

}  // namespace dribble::fuzz
