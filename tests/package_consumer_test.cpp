// The installed package as a downstream project sees it: `cmake --install`
// of this build into a fresh prefix, then tests/package_consumer/ (a project
// of its own, find_package(dribble CONFIG REQUIRED)) configured, built and run
// against that prefix alone. It fails when a header, a library, the studies
// or a transitive dependency is missing from the installation or the config
// file, and when the installed library does not reproduce the default orbit.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

std::string Quote(const std::string& s) { return "'" + s + "'"; }

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs a shell command with its output in `log`; returns its exit status.
int Shell(const std::string& command, const std::string& log) {
  const int status = std::system((command + " > " + Quote(log) + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// "key value" lines of the consumer's output.
std::map<std::string, std::string> ParseKeyValues(const std::string& text) {
  std::map<std::string, std::string> values;
  std::istringstream in(text);
  std::string key, value;
  while (in >> key && std::getline(in >> std::ws, value)) values[key] = value;
  return values;
}

double Number(const std::map<std::string, std::string>& values, const std::string& key) {
  const auto it = values.find(key);
  return it == values.end() ? std::nan("") : std::stod(it->second);
}

}  // namespace

TEST(PackageConsumer, InstallsAndBuildsAnExternalProjectThatSimulatesAndOptimises) {
  const fs::path work = fs::path(DRIBBLE_TEST_WORK_DIR);
  fs::remove_all(work);
  fs::create_directories(work / "store");
  const fs::path prefix = work / "prefix";
  const std::string cmake = Quote(DRIBBLE_CMAKE_COMMAND);

  // 1. Install this build.
  const std::string install_log = (work / "install.log").string();
  ASSERT_EQ(Shell(cmake + " --install " + Quote(DRIBBLE_BINARY_DIR) + " --prefix " +
                      Quote(prefix.string()) + " --config " + Quote(DRIBBLE_BUILD_TYPE),
                  install_log),
            0)
      << ReadFile(install_log);
  for (const char* file :
       {"include/dribble/model/simulation/simulator.h",
        "include/dribble/model/system/dribble_model.h", "include/dribble/optim/optimizer.h",
        "include/dribble/cli/study.h", "bin/dribble", "share/dribble/studies/study.schema.json",
        "share/dribble/studies/default.json", "share/dribble/studies/hand_trajectory_example.csv",
        "lib/cmake/dribble/dribbleConfig.cmake", "lib/cmake/dribble/dribbleConfigVersion.cmake",
        "lib/cmake/dribble/dribbleTargets.cmake"}) {
    EXPECT_TRUE(fs::exists(prefix / file)) << file;
  }
  // The installed executable reads the installed studies (a CSV trajectory
  // study needs its CSV beside it).
  for (const char* study : {"default.json", "csv_trajectory_1dof.json"}) {
    const std::string log = (work / (std::string("validate_") + study + ".log")).string();
    EXPECT_EQ(Shell(Quote((prefix / "bin/dribble").string()) + " validate " +
                        Quote((prefix / "share/dribble/studies" / study).string()),
                    log),
              0)
        << ReadFile(log);
  }

  // 2. Configure and build the consumer against the prefix only.
  const fs::path build = work / "build";
  const std::string configure_log = (work / "configure.log").string();
  ASSERT_EQ(Shell(cmake + " -S " + Quote(DRIBBLE_CONSUMER_SOURCE_DIR) + " -B " +
                      Quote(build.string()) + " -G " + Quote(DRIBBLE_CMAKE_GENERATOR) +
                      " -DCMAKE_PREFIX_PATH=" + Quote(prefix.string()) +
                      " -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON" +
                      " -DCMAKE_CXX_COMPILER=" + Quote(DRIBBLE_CXX_COMPILER) +
                      " -DCMAKE_BUILD_TYPE=" + Quote(DRIBBLE_BUILD_TYPE) +
                      // A sanitizer build's libraries need the runtime at link time.
                      " -DCMAKE_CXX_FLAGS=" + Quote(DRIBBLE_CONSUMER_FLAGS) +
                      " -DCMAKE_EXE_LINKER_FLAGS=" + Quote(DRIBBLE_CONSUMER_FLAGS),
                  configure_log),
            0)
      << ReadFile(configure_log);
  // It found the package in the prefix, not some other installation.
  EXPECT_NE(ReadFile((build / "CMakeCache.txt").string())
                .find("dribble_DIR:PATH=" + (prefix / "lib/cmake/dribble").string()),
            std::string::npos);
  const std::string build_log = (work / "build.log").string();
  ASSERT_EQ(
      Shell(cmake + " --build " + Quote(build.string()) + " --config " + Quote(DRIBBLE_BUILD_TYPE),
            build_log),
      0)
      << ReadFile(build_log);

  // 3. Run it.
  const std::string run_log = (work / "run.log").string();
  const int code =
      Shell(Quote((build / "package_consumer").string()) + " " + Quote((work / "store").string()),
            run_log);
  const std::string output = ReadFile(run_log);
  ASSERT_EQ(code, 0) << output;
  const auto values = ParseKeyValues(output);
  EXPECT_EQ(values.count("outcome") ? values.at("outcome") : "", "completed") << output;
  EXPECT_EQ(Number(values, "periods_completed"), 2.0) << output;

  // The apex is the highest ball centre of a period, reached on the finger
  // (one hand contact per period): the ball top touches the strip, r below
  // the hand frame, lifted by the strip's deflection d. So with the default
  // hand z = 0.85 +- 0.10 m and r = 0.1194 m,
  //   0.75 - r <= apex <= 0.95 - r + d.
  // (README: 0.8271 m, d = 20.2 mm.)
  const double radius = 0.1194, z_low = 0.75, z_high = 0.95;
  for (int i = 0; i < 2; ++i) {
    const std::string n = std::to_string(i);
    const double apex = Number(values, "apex_height_" + n);
    const double deflection = Number(values, "peak_deflection_" + n);
    EXPECT_EQ(Number(values, "hand_contacts_" + n), 1.0) << output;
    // Linear beam theory's range (deflection_ratio_limit 0.15 at a = 0.15 m).
    EXPECT_GT(deflection, 0.0) << output;
    EXPECT_LT(deflection, 0.15 * 0.15) << output;
    EXPECT_GE(apex, z_low - radius) << output;
    EXPECT_LE(apex, z_high - radius + deflection) << output;
  }
  constexpr double kFiveDigits_m = 1e-4;  // 5 digits of an apex height ~1 m
  // Near the stable period-1 orbit, the two periods repeat (README: to 5 digits).
  EXPECT_NEAR(Number(values, "apex_height_0"), Number(values, "apex_height_1"), kFiveDigits_m)
      << output;

  // The shipped default study optimises to a feasible finger (exit 0) and
  // journals into SQLite.
  EXPECT_EQ(Number(values, "optimize_exit"), 0.0) << output;
  EXPECT_EQ(Number(values, "store_written"), 1.0) << output;
}
