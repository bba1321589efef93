// The tree stays in the layout of .clang-format: every C++ file of model/,
// optim/, cli/, tests/, bench/ and python/ is exactly what clang-format
// makes of it, so a change never mixes reformatting with its content.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "test_support.h"

namespace dribble {
namespace {

namespace fs = std::filesystem;

struct CommandResult {
  int status = -1;
  std::string output;
};

CommandResult RunCommand(const std::string& command) {
  CommandResult result;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) result.output += buffer.data();
  result.status = pclose(pipe);
  return result;
}

std::string Quoted(const std::string& text) { return "'" + text + "'"; }

std::vector<std::string> CxxSources() {
  std::vector<std::string> files;
  const fs::path root = testing::SourceDir();
  for (const char* top : {"model", "optim", "cli", "tests", "bench", "python"}) {
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      const std::string ext = entry.path().extension().string();
      if (entry.is_regular_file() && (ext == ".h" || ext == ".cpp")) {
        files.push_back(entry.path().string());
      }
    }
  }
  return files;
}

TEST(Format, EverySourceFileIsInTheProjectsLayout) {
  const std::vector<std::string> files = CxxSources();
  ASSERT_GT(files.size(), 300u);  // the tree has about 380 C++ files
  std::string command = std::string(DRIBBLE_CLANG_FORMAT) + " --dry-run -Werror --style=file";
  for (const std::string& f : files) command += " " + Quoted(f);
  const CommandResult result = RunCommand(command);
  EXPECT_EQ(result.status, 0) << "run clang-format -i on these files:\n" << result.output;
}

// The check itself: a misformatted line in a project file's place fails it.
TEST(Format, TheCheckFailsOnAMisformattedFile) {
  const std::string place = testing::SourceDir() + "/model/core/format_probe.cpp";
  const CommandResult result =
      RunCommand("printf 'int  probe ( ) {return 0 ;}\\n' | " + std::string(DRIBBLE_CLANG_FORMAT) +
                 " --dry-run -Werror --style=file --assume-filename=" + Quoted(place));
  EXPECT_NE(result.status, 0) << result.output;
}

}  // namespace
}  // namespace dribble
