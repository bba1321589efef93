// dribble plot: the figures of every kind of result, the files they are
// written to, and the failures (bad input, no matplotlib) with their codes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/plot_command.h"
#include "cli/python_runner.h"
#include "cli/sweep_command.h"
#include "result_fixtures.h"

namespace dribble {
namespace {

using testing::FreshDir;
using testing::StudyFile;
namespace fs = std::filesystem;

// matplotlib's figures at 120 dpi are a few hundred to ~2000 pixels a side;
// outside these bounds something is wrong (an empty or runaway canvas).
constexpr std::uint32_t kMinPixels = 200, kMaxPixels = 4000;

// Sets an environment variable for one scope (the plotting script inherits it).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_)
      setenv(name_, old_->c_str(), 1);
    else
      unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

int Plot(const std::string& input, std::string* out_text = nullptr, std::string* err_text = nullptr,
         const std::string& out_dir = "") {
  PlotOptions options;
  options.input = input;
  options.out_dir = out_dir;
  std::ostringstream out, err;
  const int code = RunPlot(options, out, err);
  if (out_text) *out_text = out.str();
  if (err_text) *err_text = err.str();
  if (code != kExitSuccess && !err_text) ADD_FAILURE() << input << ":\n" << err.str();
  return code;
}

// NAME.png and NAME.svg exist, are images of a sane size, and the title
// (an SVG comment matplotlib keeps beside the drawn text) names the study.
void ExpectFigure(const std::string& plots, const std::string& name, const std::string& study) {
  const std::string png = plots + "/" + name + ".png", svg = plots + "/" + name + ".svg";
  ASSERT_TRUE(fs::is_regular_file(png)) << png;
  ASSERT_TRUE(fs::is_regular_file(svg)) << svg;
  const auto [width, height] = testing::PngSize(png);
  EXPECT_GE(width, kMinPixels) << png;
  EXPECT_LE(width, kMaxPixels) << png;
  EXPECT_GE(height, kMinPixels) << png;
  EXPECT_LE(height, kMaxPixels) << png;
  EXPECT_TRUE(testing::LooksLikeSvg(svg)) << svg;
  EXPECT_NE(testing::ReadFile(svg).find(study + ": "), std::string::npos)
      << svg << " has no title naming " << study;
}

nlohmann::json Index(const std::string& plots) {
  std::ifstream in(plots + "/plots.json");
  return nlohmann::json::parse(in);
}

TEST(Plot, DebiansPython3HasMatplotlib) {
  // Not a skip: a machine without it cannot plot, and scripts/install_deps.sh
  // installs python3-matplotlib.
  std::ostringstream out, err;
  const ProcessResult r =
      RunProcess({PythonInterpreter(), "-c", "import matplotlib, numpy; print('ok')"}, out, err);
  ASSERT_TRUE(r.exited()) << PythonInterpreter() << " does not run";
  EXPECT_EQ(r.exit_code, 0) << PythonInterpreter()
                            << " lacks matplotlib: apt-get install python3-matplotlib\n"
                            << err.str();
}

TEST(Plot, DrawsTheSimulationAndOrbitOfEveryExampleStudy) {
  for (const char* shipped : {"default", "paper_1dof", "paper_3dof", "paper_6dof"}) {
    const std::string study = shipped;
    SCOPED_TRACE(study);
    const std::string dir = FreshDir("plot_study_" + study);
    // The main job's layout: the orbit JSON at the top, simulate in simulation/.
    testing::Simulate(StudyFile(study + ".json"), 2, dir + "/simulation");
    testing::PoincareJson(StudyFile(study + ".json"), 5, dir + "/poincare.json");
    std::string printed;
    ASSERT_EQ(Plot(dir, &printed), kExitSuccess);
    const std::string plots = dir + "/plots";
    nlohmann::json poincare;
    std::ifstream(dir + "/poincare.json") >> poincare;
    const std::string name = poincare["study"];
    for (const char* figure : {"simulation_trajectory_positions", "simulation_trajectory_forces",
                               "simulation_trajectory_contact_zoom", "poincare_multipliers",
                               "poincare_error_evolution"}) {
      ExpectFigure(plots, figure, name);
      EXPECT_NE(printed.find("wrote " + plots + "/" + figure + ".png"), std::string::npos)
          << printed;
    }
    const nlohmann::json index = Index(plots);
    // Two cycles: no per-cycle figure (that needs three, see below); the
    // first hand contact is whole, so there is a contact zoom.
    ASSERT_EQ(index["figures"].size(), 5u);
    for (const auto& f : index["figures"]) EXPECT_EQ(f["study"], name);
  }
}

TEST(Plot, DrawsTheObserverAndControllerOfTheClosedLoopStudies) {
  // simulate writes controller.csv for a closed-loop study; one plot run
  // over a folder with one subfolder per study (their names prefix the files).
  const std::string dir = FreshDir("plot_closed_loop");
  for (const char* study : {"paper_3dof_closed_loop", "paper_6dof_closed_loop"}) {
    testing::Simulate(StudyFile(std::string(study) + ".json"), 2, dir + "/" + study);
    ASSERT_TRUE(fs::is_regular_file(dir + "/" + study + "/controller.csv")) << study;
  }
  ASSERT_EQ(Plot(dir), kExitSuccess);
  for (const std::string study : {"paper_3dof_closed_loop", "paper_6dof_closed_loop"}) {
    for (const char* figure : {"_trajectory_positions", "_controller_ball_estimate",
                               "_controller_forces", "_controller_commands"}) {
      ExpectFigure(dir + "/plots", study + figure, study);
    }
  }
}

TEST(Plot, AddsLateralPanelsWhenTheBallMovesSideways) {
  // The shipped 6-DoF study stays on the axis; a sideways push makes y move.
  nlohmann::json study;
  std::ifstream(StudyFile("paper_6dof.json")) >> study;
  study.erase("$schema");
  study["initial_state"]["velocity"][1] = 0.02;
  const std::string dir = FreshDir("plot_lateral");
  std::ofstream(dir + "/lateral.json") << study.dump();
  testing::Simulate(dir + "/lateral.json", 2, dir + "/lateral");
  testing::Simulate(StudyFile("paper_6dof.json"), 2, dir + "/axial");
  ASSERT_EQ(Plot(dir), kExitSuccess);
  const auto axial = testing::PngSize(dir + "/plots/axial_trajectory_positions.png");
  const auto lateral = testing::PngSize(dir + "/plots/lateral_trajectory_positions.png");
  // One more panel, about 2.4 in at 120 dpi, for the moving y.
  EXPECT_GT(lateral.second, axial.second + 200) << axial.second << " vs " << lateral.second;
}

TEST(Plot, DrawsASweepWithItsStableIntervalsAndATwoParameterStabilityMap) {
  const std::string dir = FreshDir("plot_sweep");
  SweepCommandOptions sweep;
  sweep.study_path = StudyFile("default.json");
  sweep.param = "model.hand.trajectory.amplitude";
  sweep.from = 0.08;
  sweep.to = 0.16;
  sweep.steps = 5;  // crosses the period doubling at 0.133
  sweep.out_dir = dir + "/amplitude";
  std::ostringstream out, err;
  ASSERT_EQ(RunSweepCommand(sweep, out, err), kExitSuccess) << err.str();

  nlohmann::json study;
  std::ifstream(StudyFile("default.json")) >> study;
  study.erase("$schema");
  study["sweep"] = {
      {"param", "model.finger.youngs_modulus"},
      {"from", 5e10},
      {"to", 3e11},
      {"steps", 3},
      {"log", true},
      {"second",
       {{"param", "model.hand.trajectory.amplitude"}, {"from", 0.1}, {"to", 0.16}, {"steps", 3}}}};
  std::ofstream(dir + "/sweep2d.json") << study.dump();
  SweepCommandOptions sweep2d;
  sweep2d.study_path = dir + "/sweep2d.json";
  sweep2d.out_dir = dir + "/map";
  ASSERT_EQ(RunSweepCommand(sweep2d, out, err), kExitSuccess) << err.str();

  ASSERT_EQ(Plot(dir), kExitSuccess);
  ExpectFigure(dir + "/plots", "amplitude_sweep_spectral_radius", "default_1dof");
  ExpectFigure(dir + "/plots", "amplitude_sweep_metrics", "default_1dof");
  ExpectFigure(dir + "/plots", "map_sweep_stability_map", "default_1dof");
  EXPECT_FALSE(fs::exists(dir + "/plots/map_sweep_spectral_radius.png"));
}

TEST(Plot, DrawsTheOptimumItsParetoFrontAndTheExportedFinger) {
  const std::string dir = FreshDir("plot_optimize");
  testing::MainJobResults(StudyFile("default.json"), dir, /*pareto=*/true);
  ASSERT_EQ(Plot(dir), kExitSuccess);
  for (const char* figure :
       {"optimization_constraints", "pareto_front", "finger_views", "poincare_baseline_multipliers",
        "simulation_baseline_trajectory_positions", "simulation_baseline_cycle_metrics"}) {
    ExpectFigure(dir + "/plots", figure, "default_1dof");
  }
  // The optimum's own figures, of the optimum's study.
  for (const char* figure : {"poincare_optimum_multipliers", "simulation_optimum_cycle_metrics"}) {
    ExpectFigure(dir + "/plots", figure, "default_1dof_optimum");
  }
}

TEST(Plot, DrawsControllerEstimatesAndForcesFromTheColumnsThatExist) {
  // A synthetic closed-loop run: y and the commands are missing on purpose.
  const std::string dir = FreshDir("plot_controller");
  std::ofstream csv(dir + "/controller.csv");
  csv << "time_s,true_ball_x_m,true_ball_z_m,est_ball_x_m,est_ball_z_m,"
         "true_force_x_N,meas_force_x_N,filt_force_x_N,filt_force_z_N,in_contact\n";
  for (int i = 0; i < 300; ++i) {
    const double t = 0.003 * i, contact = std::fmod(t, 0.45) < 0.03 ? 1.0 : 0.0;
    const double z = 0.5 + 0.3 * std::cos(2 * M_PI * t / 0.45);
    csv << t << ",0.01," << z << ",0.012," << z + 0.002 << ',' << 20 * contact << ','
        << 20 * contact + std::sin(300 * t) << ',' << 18 * contact << ',' << 4 * contact << ','
        << contact << '\n';
  }
  csv.close();
  std::ofstream(dir + "/summary.json") << R"({"study": "closed_loop_example", "cycles": []})";
  ASSERT_EQ(Plot(dir), kExitSuccess);
  ExpectFigure(dir + "/plots", "controller_ball_estimate", "closed_loop_example");
  ExpectFigure(dir + "/plots", "controller_forces", "closed_loop_example");
  EXPECT_FALSE(fs::exists(dir + "/plots/controller_commands.png"));
}

TEST(Plot, PlotsASingleResultFileIntoItsFoldersPlots) {
  const std::string dir = FreshDir("plot_file");
  testing::PoincareJson(StudyFile("default.json"), 5, dir + "/orbit.json");
  ASSERT_EQ(Plot(dir + "/orbit.json"), kExitSuccess);
  ExpectFigure(dir + "/plots", "orbit_multipliers", "default_1dof");
  ExpectFigure(dir + "/plots", "orbit_error_evolution", "default_1dof");
  const std::string elsewhere = FreshDir("plot_file_out");
  ASSERT_EQ(Plot(dir + "/orbit.json", nullptr, nullptr, elsewhere), kExitSuccess);
  EXPECT_TRUE(fs::is_regular_file(elsewhere + "/orbit_multipliers.png"));
}

TEST(Plot, RejectsMissingPathsEmptyFoldersAndMalformedResultsWithExitCodeTwo) {
  std::string err;
  EXPECT_EQ(Plot("/nonexistent/dribble/results", nullptr, &err), kExitBadInput);
  EXPECT_NE(err.find("/nonexistent/dribble/results: no such file or folder"), std::string::npos)
      << err;
  const std::string empty = FreshDir("plot_empty");
  EXPECT_EQ(Plot(empty, nullptr, &err), kExitBadInput);
  EXPECT_NE(err.find(empty + ": no dribble result found"), std::string::npos) << err;
  const std::string bad = FreshDir("plot_bad");
  std::ofstream(bad + "/sweep.csv") << "model.ball.mass,status,spectral_radius\n0.6,converged\n";
  EXPECT_EQ(Plot(bad, nullptr, &err), kExitBadInput);
  EXPECT_NE(err.find(bad + "/sweep.csv:2: expected 3 fields"), std::string::npos) << err;
}

TEST(Plot, FailsNamingTheDebianPackageWhenMatplotlibOrPythonIsMissing) {
  // A module named matplotlib that refuses to import stands in for a Python
  // without it.
  const std::string fake = FreshDir("plot_no_matplotlib");
  fs::create_directories(fake + "/matplotlib");
  std::ofstream(fake + "/matplotlib/__init__.py") << "raise ImportError('no matplotlib here')\n";
  const std::string dir = FreshDir("plot_no_matplotlib_results");
  testing::PoincareJson(StudyFile("default.json"), 2, dir + "/orbit.json");
  std::string err;
  {
    ScopedEnv path("PYTHONPATH", fake);
    EXPECT_EQ(Plot(dir, nullptr, &err), kExitComputationFailed);
  }
  EXPECT_NE(err.find("apt-get install python3-matplotlib"), std::string::npos) << err;
  {
    ScopedEnv python("DRIBBLE_PYTHON", "/nonexistent/python3");
    EXPECT_EQ(Plot(dir, nullptr, &err), kExitComputationFailed);
  }
  EXPECT_NE(err.find("/nonexistent/python3"), std::string::npos) << err;
  EXPECT_NE(err.find("python3-matplotlib"), std::string::npos) << err;
}

TEST(Plot, FindsTheScriptInstalledBesideTheExecutableBeforeTheSourceTree) {
  const std::string prefix = FreshDir("plot_install");
  fs::create_directories(prefix + "/bin");
  fs::create_directories(prefix + "/share/dribble");
  const std::string source = testing::SourceDir() + "/cli/plot/dribble_plot.py";
  ASSERT_TRUE(fs::is_regular_file(source));
  EXPECT_EQ(LocatePlotScript(prefix + "/bin/dribble", source), source);
  std::ofstream(prefix + "/share/dribble/dribble_plot.py") << "# installed copy\n";
  EXPECT_EQ(LocatePlotScript(prefix + "/bin/dribble", source),
            prefix + "/share/dribble/dribble_plot.py");
  EXPECT_EQ(LocatePlotScript(prefix + "/elsewhere/dribble", prefix + "/missing.py"), "");
}

TEST(Plot, DefaultOutputIsThePlotsFolderOfTheResultFolder) {
  const std::string dir = FreshDir("plot_default_dir");
  std::ofstream(dir + "/x.json") << "{}";
  EXPECT_EQ(DefaultPlotDir(dir), (fs::path(dir) / "plots").string());
  EXPECT_EQ(DefaultPlotDir(dir + "/x.json"), (fs::path(dir) / "plots").string());
}

}  // namespace
}  // namespace dribble
