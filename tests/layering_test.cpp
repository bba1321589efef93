// The layers of the source tree (docs/architecture.md): every project
// include points down the stack, never up, and no header includes itself
// through a cycle. The linker enforces the direction for symbols; this test
// enforces it for headers, which the linker never sees.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "tests/test_support.h"

namespace dribble::testing {
namespace {

// Bottom to top: a file may include its own layer and those before it.
const std::vector<std::string>& Layers() {
  static const std::vector<std::string> layers = {
      "model/core",    "model/physics",  "model/system", "model/simulation",
      "model/control", "model/analysis", "optim",        "cli"};
  return layers;
}

// Rank of a project path such as "model/system/guards.h" (-1: not layered).
int LayerOf(const std::string& path) {
  const std::vector<std::string>& layers = Layers();
  for (int k = 0; k < static_cast<int>(layers.size()); ++k) {
    if (path.rfind(layers[k] + "/", 0) == 0) return k;
  }
  return -1;
}

// Project includes ("model/...", "optim/...", "cli/...") of every layered file.
std::map<std::string, std::vector<std::string>> IncludeGraph() {
  const std::regex include_line("^\\s*#\\s*include\\s+\"((model|optim|cli)/[^\"]+)\"");
  std::map<std::string, std::vector<std::string>> graph;
  for (const LibrarySource& source : LibrarySources()) {
    std::vector<std::string>& includes = graph[source.name];
    std::ifstream in(source.path);
    std::string line;
    std::smatch m;
    while (std::getline(in, line)) {
      if (std::regex_search(line, m, include_line)) includes.push_back(m[1]);
    }
  }
  return graph;
}

TEST(Layering, EveryModelFileSitsInALayer) {
  for (const auto& [file, includes] : IncludeGraph()) {
    EXPECT_GE(LayerOf(file), 0) << file << " is in no layer of docs/architecture.md";
  }
}

TEST(Layering, IncludesPointDownTheStack) {
  const auto graph = IncludeGraph();
  ASSERT_GT(graph.size(), 100u) << "the source tree was not found at " << SourceDir();
  for (const auto& [file, includes] : graph) {
    for (const std::string& included : includes) {
      EXPECT_TRUE(graph.count(included))
          << file << " includes " << included << ", which does not exist";
      EXPECT_LE(LayerOf(included), LayerOf(file))
          << file << " (" << Layers()[LayerOf(file)] << ") includes " << included
          << " from a higher layer";
    }
  }
}

TEST(Layering, NoHeaderIncludesItselfThroughACycle) {
  const auto graph = IncludeGraph();
  enum class Mark { kNone, kOpen, kDone };
  std::map<std::string, Mark> mark;
  std::vector<std::string> path;
  std::function<void(const std::string&)> visit = [&](const std::string& file) {
    mark[file] = Mark::kOpen;
    path.push_back(file);
    const auto it = graph.find(file);
    if (it != graph.end()) {
      for (const std::string& next : it->second) {
        if (mark[next] == Mark::kOpen) {
          std::string cycle;
          for (const std::string& p : path) cycle += p + " -> ";
          ADD_FAILURE() << "include cycle: " << cycle << next;
        } else if (mark[next] == Mark::kNone) {
          visit(next);
        }
      }
    }
    path.pop_back();
    mark[file] = Mark::kDone;
  };
  for (const auto& entry : graph) {
    if (mark[entry.first] == Mark::kNone) visit(entry.first);
  }
}

// The headers the package does not install (cmake/internal_headers.txt,
// read by cmake/DribblePackage.cmake).
std::set<std::string> InternalHeaders() {
  std::set<std::string> internal;
  std::ifstream in(std::filesystem::path(SourceDir()) / "cmake" / "internal_headers.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') internal.insert(line);
  }
  return internal;
}

TEST(Layering, NoInstalledHeaderIncludesAnInternalOne) {
  const std::set<std::string> internal = InternalHeaders();
  ASSERT_FALSE(internal.empty());
  const auto graph = IncludeGraph();
  for (const std::string& header : internal) {
    EXPECT_EQ(graph.count(header), 1u) << "cmake/internal_headers.txt names a missing " << header;
  }
  int installed = 0;
  for (const auto& [file, includes] : graph) {
    const bool is_header = file.size() > 2 && file.compare(file.size() - 2, 2, ".h") == 0;
    if (!is_header || internal.count(file) > 0) continue;
    ++installed;
    for (const std::string& included : includes) {
      EXPECT_EQ(internal.count(included), 0u)
          << "the installed " << file << " includes the internal " << included
          << ", which an installed package lacks";
    }
  }
  EXPECT_GT(installed, 50);  // the walk saw the libraries' headers (92 today), not an empty tree
}

}  // namespace
}  // namespace dribble::testing
