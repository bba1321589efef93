#include "tests/fuzz/cli_fuzz_target.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "cli/command_line.h"
#include "cli/process_group.h"
#include "tests/fuzz/fuzz_oracle.h"

namespace dribble::fuzz {

namespace {

namespace fs = std::filesystem;

// An empty working folder of this process, with DRIBBLE_PYTHON=/bin/false;
// the environment is restored afterwards.
class Sandbox {
 public:
  Sandbox() : folder_(EmptyFolder()) {
    const char* python = std::getenv("DRIBBLE_PYTHON");
    had_python_ = python != nullptr;
    if (had_python_) previous_python_ = python;
    ::setenv("DRIBBLE_PYTHON", "/bin/false", 1);
  }
  ~Sandbox() {
    if (had_python_) {
      ::setenv("DRIBBLE_PYTHON", previous_python_.c_str(), 1);
    } else {
      ::unsetenv("DRIBBLE_PYTHON");
    }
  }
  Sandbox(const Sandbox&) = delete;
  Sandbox& operator=(const Sandbox&) = delete;

 private:
  static fs::path EmptyFolder() {
    const fs::path dir =
        fs::temp_directory_path() / ("dribble_cli_fuzz_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
  }

  ScopedWorkingFolder folder_;
  bool had_python_ = false;
  std::string previous_python_;
};

}  // namespace

std::vector<std::string> FuzzArguments(const std::string& bytes) {
  std::vector<std::string> words;
  std::size_t begin = 0;
  while (begin <= bytes.size() && words.size() < kMaxWords) {
    std::size_t end = bytes.find('\0', begin);
    if (end == std::string::npos) end = bytes.size();
    words.push_back(bytes.substr(begin, std::min(end - begin, kMaxWordBytes)));
    begin = end + 1;
  }
  return words;
}

int RunCliFuzzInput(const std::string& bytes) {
  std::vector<std::string> words = FuzzArguments(bytes);
  std::vector<const char*> argv = {"dribble"};
  for (const std::string& word : words) argv.push_back(word.c_str());
  const Sandbox sandbox;
  const SingleProcess group;
  std::ostringstream out, err;
  const CommandStreams streams{out, err, err};
  const int code = RunUnderOracle(
      [&] { return RunCommandLine(static_cast<int>(argv.size()), argv.data(), group, streams); });
  CheckMessages(err.str());
  return code;
}

}  // namespace dribble::fuzz
