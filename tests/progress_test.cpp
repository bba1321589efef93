// Progress lines of long commands and their Ctrl-C (cli/progress_reporter.h):
// the non-terminal output, the ETA arithmetic, and an interrupted optimisation
// that leaves the store consistent and resumes to the uninterrupted result.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/optimize_command.h"
#include "cli/progress_reporter.h"
#include "cli/sweep_command.h"
#include "test_support.h"

namespace dribble {
namespace {

std::string TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("dribble_progress_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

long CountEvaluations(const std::string& path) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* statement = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, "SELECT COUNT(*) FROM evaluations", -1, &statement, nullptr),
            SQLITE_OK);
  long count = -1;
  if (sqlite3_step(statement) == SQLITE_ROW) count = sqlite3_column_int64(statement, 0);
  sqlite3_finalize(statement);
  sqlite3_close(db);
  return count;
}

TEST(Progress, EtaIsMinutesAndSeconds) {
  EXPECT_EQ(FormatEta(0.0), "00:00");
  EXPECT_EQ(FormatEta(59.4), "00:59");
  EXPECT_EQ(FormatEta(61.0), "01:01");
  EXPECT_EQ(FormatEta(3600.0), "60:00");
  EXPECT_EQ(FormatEta(-3.0), "00:00");
  EXPECT_EQ(FormatEta(NAN), "--:--");
  // 30 of 120 in 12 s: 2.5/s, 90 left -> 36 s.
  EXPECT_EQ(ProgressReporter::Line("opt", 30, 120, 12.0), "opt: 30/120 (2.5/s, ETA 00:36)");
  // 1 of 1000 in 2 s: 999 left at 0.5/s -> 1998 s = 33:18.
  EXPECT_EQ(ProgressReporter::Line("opt", 1, 1000, 2.0, "best 3"),
            "opt: 1/1000 (0.5/s, ETA 33:18) best 3");
  // Past an upper-bound total the ETA is zero, not negative.
  EXPECT_EQ(ProgressReporter::Line("opt", 12, 10, 4.0), "opt: 12/10 (3/s, ETA 00:00)");
  // No time elapsed or nothing done: no rate, no ETA.
  EXPECT_EQ(ProgressReporter::Line("opt", 0, 10, 0.0), "opt: 0/10 (-/s, ETA --:--)");
  EXPECT_EQ(ProgressReporter::Line("opt", 0, 10, 5.0), "opt: 0/10 (0/s, ETA --:--)");
  EXPECT_EQ(ProgressReporter::Line("sweep", 7, 0, 3.5), "sweep: 7 (2/s)");
  EXPECT_EQ(ProgressReporter::Line("opt", 66, 200, 0.5, "", /*finished=*/true),
            "opt: 66/200 (132/s, done)");
}

TEST(Progress, NotATerminalPrintsOneLinePerTenthOfTheTotal) {
  std::ostringstream out;
  ProgressReporter progress(out, "fit", 20, /*terminal=*/false);
  for (long done = 1; done <= 20; ++done) progress.UpdateAt(done, 0.5 * done);
  progress.FinishAt(10.0);  // the last line was already printed
  EXPECT_EQ(out.str(),
            "fit: 2/20 (2/s, ETA 00:09)\n"
            "fit: 4/20 (2/s, ETA 00:08)\n"
            "fit: 6/20 (2/s, ETA 00:07)\n"
            "fit: 8/20 (2/s, ETA 00:06)\n"
            "fit: 10/20 (2/s, ETA 00:05)\n"
            "fit: 12/20 (2/s, ETA 00:04)\n"
            "fit: 14/20 (2/s, ETA 00:03)\n"
            "fit: 16/20 (2/s, ETA 00:02)\n"
            "fit: 18/20 (2/s, ETA 00:01)\n"
            "fit: 20/20 (2/s, ETA 00:00)\n");
}

TEST(Progress, NotATerminalWithAnUnknownTotalPrintsEveryNAndAFinalLine) {
  std::ostringstream out;
  ProgressReporter progress(out, "eval", 0, /*terminal=*/false, /*every=*/3);
  for (long done = 1; done <= 7; ++done) progress.UpdateAt(done, 1.0 * done, "x");
  progress.FinishAt(7.0);
  EXPECT_EQ(out.str(), "eval: 3 (1/s) x\neval: 6 (1/s) x\neval: 7 (1/s) x\n");
}

TEST(Progress, ATerminalLineOverwritesItselfAtMostFiveTimesASecond) {
  std::ostringstream out;
  ProgressReporter progress(out, "fit", 100, /*terminal=*/true);
  for (int k = 0; k <= 10; ++k) progress.UpdateAt(k + 1, 0.05 * k);  // 0 .. 0.5 s
  progress.FinishAt(0.5);
  const std::string s = out.str();
  // Redraws at 0, 0.2 (or 0.25) and 0.4 (or 0.45) s, then the final line.
  EXPECT_EQ(std::count(s.begin(), s.end(), '\r'), 4) << s;
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 1) << s;
  EXPECT_EQ(s.substr(0, 1), "\r");
  EXPECT_NE(s.find("fit: 11/100 (22/s, done)\x1b[K\n"), std::string::npos) << s;
}

TEST(Progress, AnInterruptedOptimisationLeavesTheStoreConsistentAndResumes) {
  const std::string dir = TempDir("interrupt");
  const std::string study = testing::SourceDir() + "/studies/default.json";
  auto run = [&](const std::string& store, long interrupt_after, nlohmann::json* result,
                 std::string* errors) {
    OptimizeCommandOptions options;
    options.study_path = study;
    options.store_path = store;
    options.json = true;
    options.progress = true;  // the reporter runs too (stderr is a stringstream)
    options.on_evaluation = [interrupt_after](long done) {
      if (done == interrupt_after) RequestInterrupt();
    };
    std::ostringstream out, err;
    const int code = RunOptimize(options, out, err);
    *errors = err.str();
    if (code != kExitInterrupted && !out.str().empty()) *result = nlohmann::json::parse(out.str());
    return code;
  };
  nlohmann::json reference, interrupted, resumed;
  std::string err;
  ASSERT_EQ(run(dir + "/reference.sqlite", -1, &reference, &err), kExitSuccess) << err;
  const long total = reference["evaluations"].get<long>();
  const long k = 7;
  ASSERT_GT(total, k);
  EXPECT_EQ(CountEvaluations(dir + "/reference.sqlite"), total);

  const std::string store = dir + "/interrupted.sqlite";
  ASSERT_EQ(run(store, k, &interrupted, &err), kExitInterrupted) << err;
  EXPECT_NE(err.find("interrupted after 7 evaluations; rerun with the same --store to resume"),
            std::string::npos)
      << err;
  EXPECT_EQ(CountEvaluations(store), k);

  ASSERT_EQ(run(store, -1, &resumed, &err), kExitSuccess) << err;
  EXPECT_EQ(resumed["replayed"].get<long>(), k);
  EXPECT_EQ(resumed["evaluations"].get<long>(), total);
  EXPECT_EQ(resumed["design"].dump(), reference["design"].dump());
  EXPECT_EQ(resumed["objective"].dump(), reference["objective"].dump());
  EXPECT_EQ(CountEvaluations(store), total);
}

TEST(Progress, AnInterruptedSweepExitsWith130AndWritesNothing) {
  const std::string dir = TempDir("sweep");
  SweepCommandOptions options;
  options.study_path = testing::SourceDir() + "/studies/default.json";
  options.param = "model.finger.youngs_modulus";
  options.from = 150e9;
  options.to = 210e9;
  options.steps = 6;
  options.threads = 1;  // exactly the points before the flag
  options.out_dir = dir;
  options.on_point = [](int done) {
    if (done == 2) RequestInterrupt();
  };
  std::ostringstream out, err;
  EXPECT_EQ(RunSweepCommand(options, out, err), kExitInterrupted) << err.str();
  EXPECT_NE(err.str().find("interrupted after 2 points"), std::string::npos) << err.str();
  EXPECT_FALSE(std::filesystem::exists(dir + "/sweep.csv"));
}

}  // namespace
}  // namespace dribble
