// libFuzzer target for the study parser and validator: the bytes are a study
// file (seed corpus: studies/*.json). Built with DRIBBLE_FUZZ=ON and clang;
// run by scripts/fuzz.sh (docs/fuzzing.md). A crash, a sanitizer report or an
// exception out of RunStudyFuzzInput is a bug (study_fuzz_target.h).
#include <cstddef>
#include <cstdint>
#include <string>

#include "tests/fuzz/study_fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The shipped studies' folder, so the CSV-trajectory seed finds its CSV.
  dribble::fuzz::RunStudyFuzzInput(std::string(reinterpret_cast<const char*>(data), size),
                                   DRIBBLE_FUZZ_STUDIES_DIR);
  return 0;
}
