// Bounded work on any input (issue 16, "Bounded work on any input" and the
// CSV items of "Values"): a study or trajectory CSV costs time and memory
// linear in at most its size limit; devices, FIFOs and oversized files are
// refused before they are read, deep nesting before it is parsed; a CSV
// field is read whole (a NUL byte does not hide what follows) and a message
// quotes a file's first bytes only, escaped.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/input_file.h"
#include "cli/json_reader.h"
#include "cli/study.h"
#include "cli/trajectory_csv.h"
#include "tests/run_dribble.h"
#include "tests/test_support.h"

namespace dribble {
namespace {

namespace fs = std::filesystem;
using testing::DribbleRun;
using testing::RunDribble;

// The probe measured more than 30 s and 6 GB for the inputs below (4.2 s
// for the 100 000-term objective); after the fix they take at most 0.3 s
// and tens of MiB, 2.2 s and 256 MiB under ASan. The bounds are generous
// for ASan and still below the bug; they bound CPU time, which a loaded
// machine does not inflate as it does the wall time.
constexpr double kMaxSeconds = 5.0;
constexpr double kMaxMemoryMib = 600.0;

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

void ExpectBoundedRefusal(const DribbleRun& run, const std::string& message) {
  EXPECT_EQ(run.exit_code, kExitBadInput) << run.err;
  EXPECT_NE(run.err.find(message), std::string::npos) << run.err;
  EXPECT_LT(run.cpu_s, kMaxSeconds);
  EXPECT_LT(run.max_rss_mib, kMaxMemoryMib);
}

TEST(InputLimits, AHundredThousandNestedArraysAreRefusedInMillisecondsNamingTheLimit) {
  // The probe's 100 KB study: 100 000 nested arrays took > 30 s and > 6 GB.
  const std::string dir = testing::FreshTempDir("input_limits_nesting");
  WriteText(dir + "/deep.json", std::string(100000, '[') + std::string(100000, ']'));
  ExpectBoundedRefusal(RunDribble({"validate", dir + "/deep.json"}),
                       "nested deeper than 64 arrays and objects (the limit)");
}

TEST(InputLimits, NestingWithinTheLimitParsesAndOneLevelMoreIsRefused) {
  ValidationReport ok_report, deep_report;
  nlohmann::json value;
  const std::string at_limit = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  EXPECT_TRUE(ParseJsonText(at_limit, "a.json", &value, &ok_report)) << ok_report.ToString();
  const std::string deeper = "[" + at_limit + "]";
  EXPECT_FALSE(ParseJsonText(deeper, "a.json", &value, &deep_report));
  EXPECT_NE(deep_report.ToString().find("a.json: invalid JSON (byte 65): nested deeper than 64"),
            std::string::npos)
      << deep_report.ToString();
  // Brackets inside strings are text, not nesting.
  ValidationReport string_report;
  EXPECT_TRUE(ParseJsonText("\"" + std::string(1000, '[') + "\"", "", &value, &string_report));
}

TEST(InputLimits, AnObjectiveOfAHundredThousandTermsIsRefusedUnreadNamingTheLimit) {
  // 100 000 terms took 4.2 s (200 000: 14.4 s): nlohmann's parser callback
  // rescanned the array at every element. Now the list is refused unread.
  nlohmann::json study = testing::DefaultStudy();
  study["optimize"]["objective"] = nlohmann::json::array();
  for (int i = 0; i < 100000; ++i) {
    study["optimize"]["objective"].push_back({{"metric", "peak_power"}, {"weight", 1}});
  }
  const std::string dir = testing::FreshTempDir("input_limits_long_array");
  WriteText(dir + "/long.json", study.dump());
  ASSERT_LT(fs::file_size(dir + "/long.json"), kMaxStudyFileBytes);
  const DribbleRun run = RunDribble({"validate", dir + "/long.json"});
  ExpectBoundedRefusal(run, "optimize.objective: has 100000 items, more than the limit of 64");
  // The one problem, not a second one about the list it did not read.
  EXPECT_EQ(run.err.find("needs at least one term"), std::string::npos) << run.err;
}

TEST(InputLimits, DuplicateKeysAreFoundInTimeLinearInALongArrayOfObjects) {
  // 200 000 objects in one array: quadratic scanning took 14 s here.
  std::string text = "[";
  for (int i = 0; i < 200000; ++i) text += "{\"a\":1},";
  text += "{\"a\":1,\"a\":2}]";
  ValidationReport report;
  nlohmann::json value;
  const std::clock_t start = std::clock();  // CPU time of this process
  EXPECT_TRUE(ParseJsonText(text, "", &value, &report));
  EXPECT_LT(static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC, kMaxSeconds);
  EXPECT_EQ(report.ToString(), "[200000].a: duplicate key (each key may appear once per object)\n");
}

TEST(InputLimits, ADeviceIsRefusedAsAStudyAndAsATrajectoryCsvBeforeAByteIsRead) {
  // `validate /dev/zero` never ended; a CSV at /dev/zero reached 1.4 GB in 8 s.
  ExpectBoundedRefusal(RunDribble({"validate", "/dev/zero"}),
                       "/dev/zero: cannot read the study file: not a regular file "
                       "(a character device)");
  nlohmann::json study = testing::DefaultStudy();
  study["model"]["hand"]["trajectory"] = {{"type", "csv"}, {"file", "/dev/zero"}};
  const std::string dir = testing::FreshTempDir("input_limits_device_csv");
  WriteText(dir + "/study.json", study.dump());
  ExpectBoundedRefusal(RunDribble({"validate", dir + "/study.json"}),
                       "model.hand.trajectory.file: /dev/zero: cannot read the trajectory "
                       "file: not a regular file (a character device)");
}

TEST(InputLimits, AFifoAndAFolderAreRefusedWithoutBlocking) {
  const std::string dir = testing::FreshTempDir("input_limits_fifo");
  const std::string fifo = dir + "/pipe.json";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::string text, error;
  // Opening a FIFO without a writer would block forever without O_NONBLOCK.
  EXPECT_FALSE(ReadInputFile(fifo, kMaxStudyFileBytes, &text, &error));
  EXPECT_EQ(error, "not a regular file (a FIFO)");
  EXPECT_FALSE(ReadInputFile(dir, kMaxStudyFileBytes, &text, &error));
  EXPECT_EQ(error, "not a regular file (a folder)");
  EXPECT_FALSE(ReadInputFile(dir + "/missing.json", kMaxStudyFileBytes, &text, &error));
  EXPECT_EQ(error, "cannot open (No such file or directory)");
}

TEST(InputLimits, FilesAboveTheSizeLimitsAreRefusedNamingTheLimit) {
  const std::string dir = testing::FreshTempDir("input_limits_size");
  // Sparse files: the size is what is checked, before any byte is read.
  const auto sparse = [&](const std::string& name, std::size_t bytes) {
    const std::string path = dir + "/" + name;
    std::ofstream(path).close();
    fs::resize_file(path, bytes);
    return path;
  };
  std::string text, error;
  EXPECT_FALSE(
      ReadInputFile(sparse("big.json", kMaxStudyFileBytes + 1), kMaxStudyFileBytes, &text, &error));
  EXPECT_EQ(error, "larger than the limit of 4194304 bytes (4 MiB): 4194305 bytes");
  const std::string csv = sparse("big.csv", kMaxTrajectoryCsvBytes + 1);
  const TrajectoryCsvResult result = ReadTrajectoryCsv(csv);
  ASSERT_EQ(result.errors.size(), 1u);
  EXPECT_NE(result.errors[0].find("cannot read the trajectory file: larger than the limit of "
                                  "16777216 bytes (16 MiB)"),
            std::string::npos)
      << result.errors[0];
  // At the limit a file is read whole.
  EXPECT_TRUE(
      ReadInputFile(sparse("at_limit.json", kMaxStudyFileBytes), kMaxStudyFileBytes, &text, &error))
      << error;
  EXPECT_EQ(text.size(), kMaxStudyFileBytes);
}

TEST(InputLimits, ACsvFieldWithTextAfterANulByteIsNotANumber) {
  const std::string nul_field("0.8\0garbage", 11);
  std::istringstream in("time,x,y,z\n0,0,0," + nul_field + "\n");
  const TrajectoryCsvResult result = ParseTrajectoryCsv(in, "m.csv");
  ASSERT_EQ(result.errors.size(), 1u);
  EXPECT_EQ(result.errors[0], "m.csv:2: column 4 (z) must be a number, got \"0.8\\x00garbage\"");
}

TEST(InputLimits, ACsvErrorQuotesTheFirstBytesOfAFileOnlyEscaped) {
  // A system file named as the trajectory by mistake: one message, with the
  // first 24 bytes of its first line, escaped; nothing of the lines after.
  const std::string dir = testing::FreshTempDir("input_limits_system_file");
  WriteText(dir + "/shadow",
            "root:$6$secret-salt\x01\xff:19000:0:99999:7:::\n"
            "daemon:*:19000:0:99999:7:::second-line-secret\n");
  const TrajectoryCsvResult result = ReadTrajectoryCsv(dir + "/shadow");
  ASSERT_EQ(result.errors.size(), 1u) << result.errors[1];
  const std::string& message = result.errors[0];
  EXPECT_NE(message.find(":1: header must be time, x, y, z[, phi, beta, gamma], got "
                         "\"root:$6$secret-salt\\x01\\xFF:19...\"; the rest of the file is "
                         "not read"),
            std::string::npos)
      << message;
  EXPECT_EQ(message.find("99999"), std::string::npos) << message;
  EXPECT_EQ(message.find("second-line-secret"), std::string::npos) << message;
}

// An axis option without --param would be dropped for the study's own axis:
// the command line refuses it instead of running another sweep than asked.
TEST(InputLimits, SweepAxisOptionsWithoutParamAreRefusedNotIgnored) {
  for (const std::vector<std::string>& axis :
       {std::vector<std::string>{"--steps", "3"}, {"--log"}, {"--from", "1"}, {"--to", "2"}}) {
    std::vector<std::string> args = {"sweep", testing::DefaultStudyPath()};
    args.insert(args.end(), axis.begin(), axis.end());
    const testing::DribbleRun run = testing::RunDribble(args);
    EXPECT_EQ(run.exit_code, kExitBadInput) << axis.front() << ": " << run.err;
    EXPECT_NE(run.err.find("requires --param"), std::string::npos)
        << axis.front() << ": " << run.err;
  }
}

}  // namespace
}  // namespace dribble
