#pragma once
/// The one entry point of the study fuzzer (study_fuzzer.cpp) and of its
/// regression test (tests/fuzz_regression_test.cpp), so a crashing input
/// kept in tests/fuzz/regressions/ replays exactly what the fuzzer ran.
///
/// The parser's documented error channel is the ValidationReport: it "never
/// throws" (cli/json_reader.h, cli/study.h). So any exception out of this
/// function is a bug: one from the parser; one from printing the report as
/// `dribble validate --json` does (every message must be valid UTF-8); and
/// one from the first things a command builds from an accepted study (the
/// model, the initial hybrid state, the design space), which means the
/// validator let through what it should have named.
#include <cstddef>
#include <string>

namespace dribble::fuzz {

struct StudyFuzzResult {
  bool accepted = false;     ///< the study parsed and validated
  std::size_t problems = 0;  ///< reported problems when rejected (>= 1 then)
};

/// Parses `text` as a study file in `base_dir` (where relative CSV paths
/// resolve), prints its problems as JSON and, if it is accepted, builds the
/// DribbleModel, the initial hybrid state and, with an optimize section, the
/// design space. Exceptions are not caught: the fuzzer reports them as
/// crashes.
StudyFuzzResult RunStudyFuzzInput(const std::string& text, const std::string& base_dir);

}  // namespace dribble::fuzz
