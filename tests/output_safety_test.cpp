// Nothing a user computed is lost, and results are never NaN, inf or a
// made-up 0 (issue 16): result files are replaced atomically (a file-size
// limit leaves the old file intact), --out is checked before any work,
// a study path that is not UTF-8 is refused before any work, SIGTERM stops
// in order as Ctrl-C does, `simulate --cycles 0` is bad input, and an
// optimisation without a successful evaluation or a cycle without load
// prints what it has, not nan, inf or 0.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/atomic_file.h"
#include "cli/exit_codes.h"
#include "cli/optimize_command.h"
#include "cli/output_writers.h"
#include "cli/progress_reporter.h"
#include "cli/study.h"
#include "optim/objective.h"
#include "optim/study_store.h"
#include "tests/run_dribble.h"
#include "tests/test_support.h"

namespace dribble {
namespace {

namespace fs = std::filesystem;
using testing::DribbleRun;
using testing::ReadWholeFile;
using testing::RunDribble;

// A command refused before it computes returns at once; the optimisation it
// would have run takes seconds of CPU time. Generous for ASan (CPU time: a
// loaded machine does not inflate it).
constexpr double kPreflightSeconds = 3.0;

// Names of the files in `dir` that a writer left behind as temporaries.
std::vector<std::string> TemporaryFiles(const std::string& dir) {
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp-") != std::string::npos) left.push_back(name);
  }
  return left;
}

TEST(AtomicFile, AWriteBeyondTheFileSizeLimitFailsAndLeavesTheOldFileIntact) {
  const std::string dir = testing::FreshTempDir("output_safety_atomic_limit");
  const std::string path = dir + "/optimization_result.json";
  const std::string old_content(2440, 'o');  // the probe's good earlier result
  WriteFileAtomically(path, old_content);
  // The limit applies to the child alone: 1000 bytes, as the probe saw.
  const pid_t pid = fork();
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);  // as dribble's main() does
    const rlimit limit{1000, 1000};
    setrlimit(RLIMIT_FSIZE, &limit);
    try {
      WriteFileAtomically(path, std::string(4000, 'n'));
    } catch (const std::runtime_error& e) {
      const bool named = std::string(e.what()).find("cannot write " + path) == 0 &&
                         std::string(e.what()).find("File too large") != std::string::npos;
      _exit(named ? 3 : 4);
    }
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3) << "the write must fail, naming the path and the reason";
  EXPECT_EQ(ReadWholeFile(path), old_content);
  EXPECT_TRUE(TemporaryFiles(dir).empty());
}

TEST(AtomicFile, ANewContentReplacesTheOldInOneStep) {
  const std::string dir = testing::FreshTempDir("output_safety_atomic_replace");
  const std::string path = dir + "/summary.json";
  WriteFileAtomically(path, "old");
  WriteFileAtomically(path, "new content");
  EXPECT_EQ(ReadWholeFile(path), "new content");
  EXPECT_TRUE(TemporaryFiles(dir).empty());
  EXPECT_THROW(WriteFileAtomically(dir + "/missing_folder/x.json", "x"), std::runtime_error);
}

TEST(AtomicFile, SimulateUnderAFileSizeLimitExitsOneAndKeepsTheEarlierResults) {
  // `ulimit -f` used to leave a truncated trajectory.csv over a good one.
  const std::string dir = testing::FreshTempDir("output_safety_simulate_limit");
  ASSERT_EQ(RunDribble({"simulate", testing::DefaultStudyPath(), "--cycles", "1", "--out", dir})
                .exit_code,
            kExitSuccess);
  const std::string trajectory = ReadWholeFile(dir + "/trajectory.csv");
  const std::string summary = ReadWholeFile(dir + "/summary.json");
  ASSERT_GT(trajectory.size(), 4096u);
  testing::RunSettings limited;
  limited.file_size_limit = 4096;
  const DribbleRun run =
      RunDribble({"simulate", testing::DefaultStudyPath(), "--cycles", "2", "--out", dir}, limited);
  EXPECT_EQ(run.exit_code, kExitComputationFailed) << run.err;
  EXPECT_NE(run.err.find("cannot write " + dir + "/trajectory.csv"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("File too large"), std::string::npos) << run.err;
  EXPECT_EQ(ReadWholeFile(dir + "/trajectory.csv"), trajectory);
  EXPECT_EQ(ReadWholeFile(dir + "/summary.json"), summary);
  EXPECT_TRUE(TemporaryFiles(dir).empty());
}

TEST(OutputDirectory, EveryCommandRefusesAnOutThatIsAFileBeforeComputing) {
  const std::string dir = testing::FreshTempDir("output_safety_out_is_file");
  const std::string file = dir + "/not_a_folder";
  std::ofstream(file) << "keep me";
  const std::string study = testing::DefaultStudyPath();
  const std::vector<std::vector<std::string>> commands = {
      {"simulate", study, "--out", file},
      {"sweep", study, "--param", "model.finger.thickness", "--from", "0.002", "--to", "0.003",
       "--out", file},
      {"optimize", study, "--out", file},
      {"export", dir + "/optimization_result.json", "--out", file},
      {"plot", dir, "--out", file},
  };
  for (const auto& command : commands) {
    const DribbleRun run = RunDribble(command);
    EXPECT_EQ(run.exit_code, kExitBadInput) << command[0] << ": " << run.err;
    EXPECT_NE(run.err.find("--out " + file + ": exists and is not a folder"), std::string::npos)
        << command[0] << ": " << run.err;
    EXPECT_LT(run.cpu_s, kPreflightSeconds) << command[0];
  }
  EXPECT_EQ(ReadWholeFile(file), "keep me");
}

TEST(OutputDirectory, AnOutThatCannotBeCreatedOrWrittenIsBadInputAndNothingIsCreated) {
  const std::string dir = testing::FreshTempDir("output_safety_out_unwritable");
  std::ofstream(dir + "/file") << "x";
  const DribbleRun under_file =
      RunDribble({"optimize", testing::DefaultStudyPath(), "--out", dir + "/file/sub"});
  EXPECT_EQ(under_file.exit_code, kExitBadInput);
  EXPECT_NE(under_file.err.find("cannot be created: " + dir + "/file is not a folder"),
            std::string::npos)
      << under_file.err;
  // /proc/1 takes no new file, not even from root (a read-only folder would
  // not stop root, whom the tests may run as).
  const DribbleRun unwritable =
      RunDribble({"simulate", testing::DefaultStudyPath(), "--out", "/proc/1/x"});
  EXPECT_EQ(unwritable.exit_code, kExitBadInput);
  EXPECT_NE(unwritable.err.find("--out /proc/1/x: cannot be created in /proc/1: cannot create "
                                "files in it"),
            std::string::npos)
      << unwritable.err;
  EXPECT_LT(unwritable.cpu_s, kPreflightSeconds);
  // The check creates nothing: a missing folder is made by the command.
  const DribbleRun fresh = RunDribble(
      {"simulate", testing::DefaultStudyPath(), "--cycles", "1", "--out", dir + "/new/deep"});
  EXPECT_EQ(fresh.exit_code, kExitSuccess) << fresh.err;
  EXPECT_TRUE(fs::exists(dir + "/new/deep/summary.json"));
}

TEST(OutputDirectory, AStudyPathThatIsNotUtf8IsRefusedBeforeAnyWork) {
  // It used to run the whole optimisation and then fail with type_error.316.
  const std::string dir = testing::FreshTempDir("output_safety_latin1");
  const std::string path = dir + "/caf\xE9.json";
  fs::copy_file(testing::DefaultStudyPath(), path);
  const DribbleRun run = RunDribble({"optimize", path, "--out", dir});
  EXPECT_EQ(run.exit_code, kExitBadInput) << run.err;
  EXPECT_NE(run.err.find("caf\\xE9.json: the file name is not valid UTF-8"), std::string::npos)
      << run.err;
  EXPECT_LT(run.cpu_s, kPreflightSeconds);
  const DribbleRun validate = RunDribble({"validate", path, "--json"});
  EXPECT_EQ(validate.exit_code, kExitBadInput);
  const nlohmann::json report = nlohmann::json::parse(validate.out);
  EXPECT_EQ(report["study"], dir + "/caf\\xE9.json");
  EXPECT_FALSE(report["valid"].get<bool>());
  const DribbleRun out_latin1 =
      RunDribble({"simulate", testing::DefaultStudyPath(), "--out", dir + "/caf\xE9"});
  EXPECT_EQ(out_latin1.exit_code, kExitBadInput);
  EXPECT_NE(out_latin1.err.find("the path is not valid UTF-8"), std::string::npos);
}

TEST(Interrupt, SigtermStopsAnOptimisationInOrderWithEveryEvaluationStored) {
  // SIGTERM used to kill the process without the orderly stop of Ctrl-C.
  const std::string dir = testing::FreshTempDir("output_safety_sigterm");
  OptimizeCommandOptions options;
  options.study_path = testing::DefaultStudyPath();
  options.store_path = dir + "/store.sqlite";
  options.progress = false;
  options.on_evaluation = [](long done) {
    if (done == 3) std::raise(SIGTERM);  // the handler InterruptScope installed catches it
  };
  std::ostringstream out, err;
  EXPECT_EQ(RunOptimize(options, out, err), 128 + SIGTERM) << err.str();
  EXPECT_NE(err.str().find("interrupted after 3 evaluations; rerun with the same --store to "
                           "resume"),
            std::string::npos)
      << err.str();
  const StudyStore store(options.store_path,
                         LoadStudy(testing::DefaultStudyPath()).study.content_hash, "", "test");
  EXPECT_EQ(store.Count(), 3);
}

TEST(Interrupt, TheExitCodeIsOneHundredTwentyEightPlusTheFirstSignal) {
  ClearInterrupt();
  EXPECT_EQ(InterruptExitCode(), kExitInterrupted);
  RequestInterrupt(SIGTERM);
  RequestInterrupt(SIGINT);  // a second request does not change the first
  EXPECT_EQ(InterruptExitCode(), 143);
  ClearInterrupt();
}

TEST(ExitCodes, SimulateWithZeroOrNegativeCyclesIsBadInput) {
  // --cycles 0 silently ran the study's 20 cycles.
  for (const char* cycles : {"0", "-3"}) {
    const DribbleRun run =
        RunDribble({"simulate", testing::DefaultStudyPath(), "--cycles", cycles});
    EXPECT_EQ(run.exit_code, kExitBadInput) << cycles;
    EXPECT_NE(run.err.find(std::string("--cycles: must be in [1, 1000000], got ") + cycles),
              std::string::npos)
        << run.err;
  }
}

TEST(NoMadeUpResults, AnOptimisationWithoutASuccessfulEvaluationPrintsNoObjectiveOrNan) {
  // It printed "objective 0" and "spectral_radius = nan", and JSON 0.0.
  const std::string dir = testing::FreshTempDir("output_safety_no_success");
  nlohmann::json study = testing::DefaultStudy();
  study["model"]["hand"]["trajectory"]["center"] = 3.0;  // the ball never meets the finger
  study["optimize"]["max_evaluations"] = 1;
  std::ofstream(dir + "/study.json") << study.dump();
  OptimizeCommandOptions options;
  options.study_path = dir + "/study.json";
  options.out_dir = dir;
  std::ostringstream out, err;
  EXPECT_EQ(RunOptimize(options, out, err), kExitComputationFailed);
  EXPECT_NE(out.str().find("no successful evaluation: no design, objective or metrics to show"),
            std::string::npos)
      << out.str();
  for (const std::string& text : {out.str(), err.str()}) {
    EXPECT_EQ(text.find("nan"), std::string::npos) << text;
    EXPECT_EQ(text.find("objective 0"), std::string::npos) << text;
  }
  const nlohmann::json result =
      nlohmann::json::parse(ReadWholeFile(dir + "/optimization_result.json"));
  EXPECT_TRUE(result["objective"].is_null());
  EXPECT_TRUE(result["metrics"].empty());
  EXPECT_EQ(result["termination"], "failed");
}

TEST(NoMadeUpResults, AnInfiniteSafetyFactorMeetsALowerBoundAndFailsAnUpperOne) {
  // A cycle without hand contact: nothing stresses the strip. It showed as
  // nan and counted as VIOLATED.
  DesignEvaluation unloaded;
  unloaded.outcome = EvaluationOutcome::kOk;
  unloaded.metrics = {{"max_stress", 0.0}, {"contact_time_hand", 0.0}};
  EXPECT_EQ(ConstraintMetric(unloaded, "stress_safety_factor"),
            std::numeric_limits<double>::infinity());
  ObjectiveSpec spec;
  spec.terms.push_back({});
  MetricConstraint lower, upper;
  lower.metric = upper.metric = "stress_safety_factor";
  lower.lower = 1.5;
  upper.upper = 100.0;
  spec.constraints = {lower, upper};
  EXPECT_EQ(ConstraintValues(spec, unloaded), (std::vector<double>{-1.0, 1.0}));
  // A failed evaluation has no safety factor at all: violated, as before.
  DesignEvaluation failed;
  failed.outcome = EvaluationOutcome::kBallLost;
  EXPECT_TRUE(std::isnan(ConstraintMetric(failed, "stress_safety_factor")));
  EXPECT_EQ(ConstraintValues(spec, failed), (std::vector<double>{1.0, 1.0}));
}

TEST(NoMadeUpResults, TheSimulateTableShowsADashForAnInfiniteSafetyFactorAndAMissingApex) {
  PeriodMetrics unloaded;
  unloaded.stress_safety_factor = std::numeric_limits<double>::infinity();
  unloaded.apex_height = std::numeric_limits<double>::quiet_NaN();
  std::ostringstream table;
  PrintPeriodTable({unloaded}, table);
  EXPECT_EQ(table.str().find("inf"), std::string::npos) << table.str();
  EXPECT_EQ(table.str().find("nan"), std::string::npos) << table.str();
  EXPECT_NE(table.str().find("      -\n"), std::string::npos) << table.str();
  EXPECT_NE(table.str().find("SF -: no hand contact in the cycle, nothing stresses the strip"),
            std::string::npos);
}

}  // namespace
}  // namespace dribble
