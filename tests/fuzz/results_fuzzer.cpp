// libFuzzer target: see results_fuzz_target.h for what an input is and what
// counts as a bug. Built with DRIBBLE_FUZZ=ON and clang; run by
// scripts/fuzz.sh (docs/fuzzing.md).
#include <cstddef>
#include <cstdint>
#include <string>

#include "tests/fuzz/results_fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dribble::fuzz::RunResultFuzzInput(std::string(reinterpret_cast<const char*>(data), size),
                                    DRIBBLE_FUZZ_SOURCE_DIR);
  return 0;
}
