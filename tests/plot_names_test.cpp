// Plots and names (issue 16): a study name with matplotlib mathtext or of
// 5000 characters is drawn verbatim, a result folder whose name begins with
// a dash reaches the plotting script as a path, and a plot that fails
// leaves no (empty) plots/ folder behind, so that `report` does not then
// pass without figures.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "tests/run_dribble.h"
#include "tests/test_support.h"

namespace dribble {
namespace {

namespace fs = std::filesystem;
using testing::DribbleRun;
using testing::ReadWholeFile;
using testing::RunDribble;

const std::string kMathtextName = "finger $\\undefinedmacro$ v2, x^{$y";
const std::string kLongName(5000, 'n');

// A one-cycle simulation of the default study named `name` into `out`.
void Simulate(const std::string& name, const std::string& out) {
  std::ifstream in(testing::SourceDir() + "/studies/default.json");
  nlohmann::json study = nlohmann::json::parse(in);
  study["name"] = name;
  const std::string path = out + ".study.json";
  std::ofstream(path) << study.dump();
  const DribbleRun run = RunDribble({"simulate", path, "--cycles", "1", "--out", out});
  ASSERT_EQ(run.exit_code, kExitSuccess) << run.err;
}

std::vector<std::string> Leftovers(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name == "plots" || name.find("staging") != std::string::npos) names.push_back(name);
  }
  return names;
}

TEST(PlotNames, MathtextAndVeryLongNamesAreDrawnVerbatimFromAFolderNamedLikeAnOption) {
  // Both names made plot fail; `dribble plot -- -h` printed the script's
  // help, exited 0 and drew nothing.
  const std::string parent = testing::FreshTempDir("plot_names_verbatim");
  fs::create_directories(parent + "/-h");
  Simulate(kMathtextName, parent + "/-h/mathtext");
  Simulate(kLongName, parent + "/-h/long");
  testing::RunSettings in_parent;
  in_parent.cwd = parent;
  const DribbleRun plot = RunDribble({"plot", "--", "-h"}, in_parent);
  ASSERT_EQ(plot.exit_code, kExitSuccess) << plot.err;
  EXPECT_EQ(plot.out.find("usage:"), std::string::npos) << plot.out;
  const nlohmann::json index =
      nlohmann::json::parse(ReadWholeFile(parent + "/-h/plots/plots.json"));
  std::set<std::string> studies;
  for (const auto& figure : index["figures"]) {
    studies.insert(figure["study"].get<std::string>());
    EXPECT_TRUE(fs::exists(parent + "/-h/plots/" + figure["png"].get<std::string>()));
  }
  EXPECT_EQ(studies, (std::set<std::string>{kMathtextName, kLongName}));
  // The SVG title shows the mathtext name as written.
  EXPECT_NE(
      ReadWholeFile(parent + "/-h/plots/mathtext_trajectory_positions.svg").find("undefinedmacro"),
      std::string::npos);
  const DribbleRun report = RunDribble({"report", "--", "-h"}, in_parent);
  EXPECT_EQ(report.exit_code, kExitSuccess) << report.err;
  EXPECT_TRUE(fs::exists(parent + "/-h/report.html"));
}

TEST(PlotNames, AFailedPlotLeavesNoPlotsFolderAndReportDoesNotPassWithoutFigures) {
  const std::string dir = testing::FreshTempDir("plot_names_failed");
  Simulate("default", dir + "/run");
  // An interpreter whose matplotlib fails at every savefig: the figures fail
  // after the script has started drawing.
  const std::string python = dir + "/failing_python";
  std::ofstream(python) << "#!/bin/sh\n"
                           "exec /usr/bin/python3 -c \"import matplotlib.figure as f, runpy, sys; "
                           "f.Figure.savefig = lambda *a, **k: 1 / 0; sys.argv = sys.argv[1:]; "
                           "runpy.run_path(sys.argv[0], run_name='__main__')\" \"$@\"\n";
  fs::permissions(python, fs::perms::owner_all);
  setenv("DRIBBLE_PYTHON", python.c_str(), 1);
  const DribbleRun plot = RunDribble({"plot", dir + "/run"});
  const DribbleRun report = RunDribble({"report", dir + "/run"});
  unsetenv("DRIBBLE_PYTHON");
  EXPECT_EQ(plot.exit_code, kExitComputationFailed) << plot.err;
  EXPECT_NE(plot.err.find("ZeroDivisionError"), std::string::npos) << plot.err;
  EXPECT_TRUE(Leftovers(dir + "/run").empty()) << Leftovers(dir + "/run").front();
  EXPECT_NE(report.exit_code, kExitSuccess) << report.err;
  EXPECT_FALSE(fs::exists(dir + "/run/report.md"));
  EXPECT_TRUE(Leftovers(dir + "/run").empty());
}

}  // namespace
}  // namespace dribble
