#pragma once
/// Result folders for the plot and report tests, made by the commands
/// themselves (in-process) so the tests read the real formats: the main
/// job's layout (scripts/run_default.sh) and one folder per example study.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/export_command.h"
#include "cli/optimize_command.h"
#include "cli/poincare_command.h"
#include "cli/simulate_command.h"
#include "test_support.h"

namespace dribble::testing {

inline std::string StudyFile(const std::string& name) { return SourceDir() + "/studies/" + name; }

/// An empty folder of its own under the system's temporary folder. CTest
/// runs every test case as its own process, two at a time, so the folder is
/// named after the running test too (after the process, in a suite's
/// set-up): two cases of one file never share it.
inline std::string FreshDir(const std::string& name) {
  std::string owner = "_" + std::to_string(::getpid());
  if (const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info()) {
    owner = std::string("_") + test->test_suite_name() + "." + test->name();
    for (char& c : owner) {
      if (c == '/') c = '_';  // parameterised names
    }
  }
  const auto dir = std::filesystem::temp_directory_path() / ("dribble_" + name + owner);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

/// A command's exit code and what it printed.
struct CommandRun {
  int code = -1;
  std::string out, err;
};

/// Runs a command function `run(out, err)` and keeps what it printed.
inline CommandRun RunCommand(const std::function<int(std::ostream&, std::ostream&)>& run) {
  std::ostringstream out, err;
  CommandRun r;
  r.code = run(out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

/// The shipped study `base` edited by `edit` (its "$schema" dropped), as
/// `dir`/study.json; returns that path.
inline std::string EditedStudy(const std::string& dir, const std::string& base,
                               const std::function<void(nlohmann::json*)>& edit) {
  nlohmann::json study = ReadJsonFile(StudyFile(base));
  study.erase("$schema");
  edit(&study);
  const std::string path = dir + "/study.json";
  std::ofstream(path) << study.dump(2);
  return path;
}

/// `simulate STUDY --cycles N --out DIR`.
inline void Simulate(const std::string& study, int cycles, const std::string& out_dir) {
  SimulateOptions sim;
  sim.study_path = study;
  sim.cycles = cycles;
  sim.out_dir = out_dir;
  std::ostringstream out, err;
  ASSERT_EQ(RunSimulate(sim, out, err), kExitSuccess) << study << ": " << err.str();
}

/// `poincare STUDY --cycles N --json > FILE`; any status (a non-converged
/// orbit still writes its JSON).
inline void PoincareJson(const std::string& study, int cycles, const std::string& file) {
  PoincareCommandOptions options;
  options.study_path = study;
  options.cycles = cycles;
  options.json = true;
  std::ostringstream out, err;
  const int code = RunPoincare(options, out, err);
  ASSERT_TRUE(code == kExitSuccess || code == kExitComputationFailed) << study << ": " << err.str();
  std::ofstream(file) << out.str();
}

/// The main job's folder (scripts/run_default.sh): optimize (and --pareto),
/// export, then poincare and simulate of the optimum (optimized_study.json)
/// and of the study's own design, the baseline.
inline void MainJobResults(const std::string& study, const std::string& dir, bool pareto) {
  OptimizeCommandOptions optimize;
  optimize.study_path = study;
  optimize.out_dir = dir;
  optimize.progress = false;
  std::ostringstream out, err;
  ASSERT_EQ(RunOptimize(optimize, out, err), kExitSuccess) << err.str();
  if (pareto) {
    optimize.pareto = true;
    ASSERT_EQ(RunOptimize(optimize, out, err), kExitSuccess) << err.str();
  }
  ExportCommandOptions export_options;
  export_options.result_path = dir + "/optimization_result.json";
  ASSERT_EQ(RunExport(export_options, out, err), kExitSuccess) << err.str();
  PoincareJson(dir + "/optimized_study.json", 5, dir + "/poincare_optimum.json");
  PoincareJson(study, 5, dir + "/poincare_baseline.json");
  // 3: enough for the per-cycle figure.
  Simulate(dir + "/optimized_study.json", 3, dir + "/simulation_optimum");
  Simulate(study, 3, dir + "/simulation_baseline");
}

/// Width and height from a PNG's IHDR chunk; {0, 0} when the file does not
/// start with the PNG signature and an IHDR chunk.
inline std::pair<std::uint32_t, std::uint32_t> PngSize(const std::string& path) {
  const std::string data = ReadFile(path);
  const std::string signature = "\x89PNG\r\n\x1a\n";
  if (data.size() < 24 || data.compare(0, 8, signature) != 0 || data.compare(12, 4, "IHDR") != 0) {
    return {0, 0};
  }
  auto be32 = [&data](std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(data[at + i]);
    return v;
  };
  return {be32(16), be32(20)};
}

/// A minimal check that a file is an SVG document.
inline bool LooksLikeSvg(const std::string& path) {
  const std::string text = ReadFile(path);
  return (text.rfind("<?xml", 0) == 0 || text.rfind("<svg", 0) == 0) &&
         text.find("</svg>") != std::string::npos;
}

}  // namespace dribble::testing
