#pragma once
/// The trajectory-CSV fuzzer's entry point (csv_fuzzer.cpp), shared with
/// tests/fuzz_regression_test.cpp: the bytes are a CSV file. The reader
/// reports problems as messages and never throws; a trajectory it accepts
/// goes through the model's checks, and one they accept builds the hand's
/// periodic splines, which must not throw either.
#include <string>

namespace dribble::fuzz {

struct CsvFuzzResult {
  bool read = false;      ///< the reader found no problem
  bool accepted = false;  ///< the model's checks found none either
};

CsvFuzzResult RunCsvFuzzInput(const std::string& bytes);

}  // namespace dribble::fuzz
