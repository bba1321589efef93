// No function of model/, optim/ or cli/ is longer than 80 lines
// (docs/architecture.md): a function a reader can take in at once. The
// count is of source lines from the line that opens the body to the line
// that closes it, found by brace depth with comments, string and character
// literals removed. Lambdas and type bodies count as part of their function.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "tests/test_support.h"

namespace fs = std::filesystem;

namespace dribble::testing {
namespace {

constexpr int kMaxFunctionLines = 80;

struct FunctionSpan {
  std::string file, signature;
  int first_line = 0, lines = 0;
};

// The line with comments and literals removed, so braces inside them do not count.
std::string CodeOf(const std::string& line) {
  static const std::regex string_literal(R"("(\\.|[^"\\])*")");
  static const std::regex char_literal(R"('(\\.|[^'\\])')");
  static const std::regex block_comment(R"(/\*.*?\*/)");
  std::string code = std::regex_replace(line, string_literal, "\"\"");
  code = std::regex_replace(code, char_literal, "''");
  code = std::regex_replace(code, block_comment, "");
  const std::size_t comment = code.find("//");
  return comment == std::string::npos ? code : code.substr(0, comment);
}

// Whether a code line opens a function body: it ends in ") {" (with
// qualifiers), and is no control statement, namespace, type or lambda.
bool OpensFunction(const std::string& code) {
  static const std::regex body_open(
      R"(\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->\s*[\w:<>]+\s*)?\{\s*$)");
  static const std::regex control(R"(^\s*(if|for|while|switch|else|do|catch|try)\b)");
  static const std::regex scope(R"(^\s*(inline\s+)?(namespace|struct|class)\b)");
  static const std::regex lambda(
      R"(\[[^\]]*\]\s*\([^)]*\)\s*(mutable\s*)?(->\s*[\w:<>]+\s*)?\{\s*$)");
  return std::regex_search(code, body_open) && !std::regex_search(code, control) &&
         !std::regex_search(code, scope) && !std::regex_search(code, lambda);
}

std::vector<FunctionSpan> FunctionsOf(const fs::path& path, const std::string& name) {
  std::vector<FunctionSpan> spans;
  std::ifstream in(path);
  std::string line;
  int depth = 0, line_number = 0, start_depth = 0;
  FunctionSpan open;
  bool inside = false;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string code = CodeOf(line);
    if (!inside && OpensFunction(code)) {
      inside = true;
      start_depth = depth;
      open = {name, line, line_number, 0};
    }
    for (char c : code) depth += c == '{' ? 1 : c == '}' ? -1 : 0;
    if (inside && depth == start_depth) {
      open.lines = line_number - open.first_line + 1;
      if (open.lines > 1) spans.push_back(open);
      inside = false;
    }
  }
  return spans;
}

std::vector<FunctionSpan> ProjectFunctions() {
  std::vector<FunctionSpan> spans;
  for (const LibrarySource& source : LibrarySources()) {
    for (const FunctionSpan& f : FunctionsOf(source.path, source.name)) spans.push_back(f);
  }
  return spans;
}

TEST(FunctionLength, NoFunctionOfTheLibrariesIsLongerThanEightyLines) {
  const std::vector<FunctionSpan> spans = ProjectFunctions();
  // The walk found the tree's functions (several hundred), not an empty folder.
  ASSERT_GT(spans.size(), 500u);
  for (const FunctionSpan& f : spans) {
    EXPECT_LE(f.lines, kMaxFunctionLines)
        << f.file << ":" << f.first_line << " is " << f.lines << " lines: " << f.signature;
  }
}

TEST(FunctionLength, TheCounterSkipsBracesInTextAndCountsLambdasWithTheirFunction) {
  // Two functions of 7 and 3 lines; the braces in the string, the
  // character, the comments and the lambda's body do not end the first.
  const fs::path file =
      fs::temp_directory_path() / ("function_length_probe_" + std::to_string(::getpid()) + ".cpp");
  {
    std::ofstream out(file);
    out << "int First(int x) {\n"
           "  const char* text = \"}}\";  // a comment with }\n"
           "  const char brace = '}';\n"
           "  auto twice = [](int y) {\n"
           "    return 2 * y; /* } */ };\n"
           "  return twice(x) + text[0] + brace;\n"
           "}\n"
           "namespace inner {\n"
           "int Second() {\n"
           "  return 1;\n"
           "}\n"
           "}  // namespace inner\n";
  }
  const std::vector<FunctionSpan> spans = FunctionsOf(file, "probe");
  fs::remove(file);
  ASSERT_EQ(spans.size(), 2u);
  EXPECT_EQ(spans[0].lines, 7);
  EXPECT_EQ(spans[0].first_line, 1);
  EXPECT_EQ(spans[1].lines, 3);
  EXPECT_EQ(spans[1].first_line, 9);
}

}  // namespace
}  // namespace dribble::testing
