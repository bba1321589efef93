// libFuzzer target: see csv_fuzz_target.h for what an input is and what
// counts as a bug. Built with DRIBBLE_FUZZ=ON and clang; run by
// scripts/fuzz.sh (docs/fuzzing.md).
#include <cstddef>
#include <cstdint>
#include <string>

#include "tests/fuzz/csv_fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dribble::fuzz::RunCsvFuzzInput(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
