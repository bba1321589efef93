// Replays every input the study fuzzer found a bug with (tests/fuzz/
// regressions/, docs/fuzzing.md) through the fuzzer's own entry point: each
// must now end as the parser documents, accepted or rejected with at least
// one problem, and throw nothing. The shipped studies, the fuzzer's seeds,
// must be accepted, so the entry point is shown to reach the model and the
// design space and not only the JSON syntax check.
#include <gtest/gtest.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/study.h"
#include "tests/fuzz/cli_fuzz_target.h"
#include "tests/fuzz/csv_fuzz_target.h"
#include "tests/fuzz/fuzz_oracle.h"
#include "tests/fuzz/results_fuzz_target.h"
#include "tests/fuzz/study_fuzz_target.h"
#include "tests/test_support.h"

namespace {

namespace fs = std::filesystem;

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Files of `dir` with the extension `ext` ("" = any but README.md), sorted.
std::vector<fs::path> FilesIn(const fs::path& dir, const std::string& ext) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file() || entry.path().filename() == "README.md") continue;
    if (ext.empty() || entry.path().extension() == ext) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Runs `run` on every file of tests/fuzz/<folder>/ (at least one); a thrown
// exception (the oracle's FuzzBug among them) is a failure naming the file.
template <class Run>
void ReplayEach(const std::string& folder, Run run) {
  const auto inputs = FilesIn(dribble::testing::SourceDir() + "/tests/fuzz/" + folder, "");
  ASSERT_FALSE(inputs.empty()) << "tests/fuzz/" << folder << " holds no input";
  for (const auto& input : inputs) {
    try {
      run(input, ReadBytes(input));
    } catch (const std::exception& e) {
      ADD_FAILURE() << folder << "/" << input.filename().string() << ": threw " << e.what();
    }
  }
}

// Runs one input; a thrown exception becomes a test failure naming the file.
bool RunCleanly(const fs::path& input, dribble::fuzz::StudyFuzzResult* result) {
  const std::string studies = dribble::testing::SourceDir() + "/studies";
  try {
    *result = dribble::fuzz::RunStudyFuzzInput(ReadBytes(input), studies);
    return true;
  } catch (const std::exception& e) {
    ADD_FAILURE() << input.filename() << ": threw " << e.what();
  } catch (...) {
    ADD_FAILURE() << input.filename() << ": threw a non-std exception";
  }
  return false;
}

}  // namespace

TEST(FuzzRegression, EveryKeptCrashInputNowEndsInAReportedOutcome) {
  const auto inputs = FilesIn(dribble::testing::SourceDir() + "/tests/fuzz/regressions", "");
  ASSERT_FALSE(inputs.empty()) << "tests/fuzz/regressions/ holds no input";
  for (const auto& input : inputs) {
    dribble::fuzz::StudyFuzzResult result;
    if (!RunCleanly(input, &result)) continue;
    EXPECT_TRUE(result.accepted || result.problems >= 1) << input.filename();
  }
}

TEST(FuzzRegression, TheSeedCorpusIsAcceptedThroughTheWholeEntryPoint) {
  const auto seeds = FilesIn(dribble::testing::SourceDir() + "/studies", ".json");
  std::size_t studies = 0;
  for (const auto& seed : seeds) {
    if (seed.filename() == "study.schema.json") continue;  // a schema, not a study
    ++studies;
    dribble::fuzz::StudyFuzzResult result;
    ASSERT_TRUE(RunCleanly(seed, &result));
    EXPECT_TRUE(result.accepted) << seed.filename() << ": " << result.problems << " problem(s)";
  }
  EXPECT_GE(studies, 5u);  // default, paper_{1,3,6}dof, csv_trajectory_1dof
}

TEST(FuzzRegression, ABrokenStudyIsRejectedWithProblemsNotAnException) {
  // The shape of what the fuzzer produces most: truncated JSON, wrong types.
  for (const char* text : {"", "{", "[]", "{\"schema_version\": \"1\"}", "{\"model\": 7}",
                           "{\"schema_version\":1,\"name\":\"x\",\"model\":{\"dof\":1e400}}"}) {
    dribble::fuzz::StudyFuzzResult result;
    EXPECT_NO_THROW(result = dribble::fuzz::RunStudyFuzzInput(text, "")) << text;
    EXPECT_FALSE(result.accepted) << text;
    EXPECT_GE(result.problems, 1u) << text;
  }
}

TEST(FuzzRegression, ProblemMessagesShowBytesThatAreNotUtf8AsEscapes) {
  const std::string dir = dribble::testing::SourceDir();
  const auto message_of = [&](const std::string& input) {
    const dribble::StudyParseResult parsed = dribble::ParseStudyText(
        ReadBytes(dir + "/tests/fuzz/regressions/" + input), dir + "/studies", input);
    return parsed.report.ToString();
  };
  // The parser's own text quotes the lone byte 0xEF it stopped at.
  EXPECT_NE(message_of("parse_error_quotes_invalid_utf8_byte").find("\\xEF"), std::string::npos);
  // A CSV field "caf\xE9" (Latin-1) quoted in a CSV error.
  EXPECT_NE(message_of("csv_error_quotes_a_latin1_field.json").find("got \"caf\\xE9\""),
            std::string::npos)
      << message_of("csv_error_quotes_a_latin1_field.json");
  // A long value of the wrong type is cut between two characters, not inside
  // one: 29 whole "é" after the opening quote fill the first 59 bytes.
  std::string cut = "\"";
  for (int i = 0; i < 29; ++i) cut += "\xC3\xA9";
  EXPECT_NE(message_of("describe_json_cuts_inside_a_character.json").find(cut + "..."),
            std::string::npos)
      << message_of("describe_json_cuts_inside_a_character.json");
}

TEST(FuzzRegression, EveryKeptCsvInputIsReadWithoutAnException) {
  ReplayEach("regressions/csv", [](const fs::path&, const std::string& bytes) {
    dribble::fuzz::RunCsvFuzzInput(bytes);
  });
}

TEST(FuzzRegression, TheCsvSeedsAreReadAndAcceptedThroughTheModel) {
  ReplayEach("seeds/csv", [](const fs::path& input, const std::string& bytes) {
    const dribble::fuzz::CsvFuzzResult result = dribble::fuzz::RunCsvFuzzInput(bytes);
    EXPECT_TRUE(result.read && result.accepted) << input.filename();
  });
}

TEST(FuzzRegression, EveryKeptResultFileEndsInADocumentedExitCode) {
  // A file named open_* reproduces a bug of the report and export readers
  // that this branch does not own (tests/fuzz/regressions/README.md): it
  // must still reproduce it, so that the fix is noticed here and the file
  // renamed without the prefix, after which it must pass like the others.
  ReplayEach("regressions/results", [](const fs::path& input, const std::string& bytes) {
    const bool open = input.filename().string().rfind("open_", 0) == 0;
    if (!open) {
      dribble::fuzz::RunResultFuzzInput(bytes, dribble::testing::SourceDir());
      return;
    }
    EXPECT_THROW(dribble::fuzz::RunResultFuzzInput(bytes, dribble::testing::SourceDir()),
                 dribble::fuzz::FuzzBug)
        << input.filename() << " passes now: drop the open_ prefix";
  });
}

TEST(FuzzRegression, TheResultSeedsAreReportedAndTheOptimumExported) {
  // The seeds reach the readers' whole path: each is reported, and the
  // optimisation result (whose study is tests/fuzz/seeds/data/) exported.
  ReplayEach("seeds/results", [](const fs::path& input, const std::string& bytes) {
    const dribble::fuzz::ResultFuzzResult result =
        dribble::fuzz::RunResultFuzzInput(bytes, dribble::testing::SourceDir());
    EXPECT_EQ(result.report_code, 0) << input.filename();
    if (bytes[0] == 0) {
      EXPECT_EQ(result.export_code, 0) << input.filename();
    }
  });
}

TEST(FuzzRegression, EveryKeptArgumentVectorEndsInADocumentedExitCode) {
  ReplayEach("regressions/cli", [](const fs::path&, const std::string& bytes) {
    dribble::fuzz::RunCliFuzzInput(bytes);
  });
}

TEST(FuzzRegression, TheArgumentVectorSeedsEndAsTheCommandLineDocuments) {
  ReplayEach("seeds/cli", [](const fs::path& input, const std::string& bytes) {
    const int code = dribble::fuzz::RunCliFuzzInput(bytes);
    // In the empty working folder the seeds name no file but "." (plot then
    // runs DRIBBLE_PYTHON=/bin/false, which fails: 1); --help is 0.
    const std::string name = input.filename().string();
    EXPECT_EQ(code, name == "00_help" ? 0 : name == "09_plot" ? 1 : 2) << name;
  });
  EXPECT_EQ(dribble::fuzz::FuzzArguments(std::string("a\0\0b", 4)),
            (std::vector<std::string>{"a", "", "b"}));
}
