#pragma once
/// The result-reader fuzzer's entry point (results_fuzzer.cpp), shared with
/// tests/fuzz_regression_test.cpp: the readers of `dribble export` and
/// `dribble report` over a result file. The first byte picks the file the
/// rest becomes (0 optimization_result.json, read by export and report;
/// 1 summary.json; 2 finger.json; 3 sweep_summary.json; 4 pareto.json;
/// anything else a poincare --json output), written alone into a fresh
/// folder with an empty plots/ (so report draws nothing). The oracle is
/// fuzz_oracle.h: a documented exit code, never a raw library error.
#include <string>

namespace dribble::fuzz {

struct ResultFuzzResult {
  int report_code = -1;  ///< RunReport's exit code (-1: an exit-1 exception)
  int export_code = -1;  ///< RunExport's, for an optimization_result.json
};

/// Runs with `source_dir` (the source tree) as the working folder, where the
/// seeds' study_path (tests/fuzz/seeds/data/...) resolves. Throws FuzzBug
/// for what the oracle calls a bug.
ResultFuzzResult RunResultFuzzInput(const std::string& bytes, const std::string& source_dir);

}  // namespace dribble::fuzz
