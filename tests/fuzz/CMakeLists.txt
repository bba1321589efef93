# The study fuzzer (DRIBBLE_FUZZ=ON, clang): scripts/fuzz.sh builds and runs
# it. The top-level CMakeLists.txt already instruments every target
# (fuzzer-no-link, ASan, UBSan); only this executable links libFuzzer's main.
add_executable(study_fuzzer study_fuzzer.cpp study_fuzz_target.cpp study_mutator.cpp)
dribble_warnings(study_fuzzer)
target_link_libraries(study_fuzzer PRIVATE dribble_cli_lib)
target_include_directories(study_fuzzer PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(study_fuzzer PRIVATE
  DRIBBLE_FUZZ_STUDIES_DIR="${PROJECT_SOURCE_DIR}/studies")
target_link_options(study_fuzzer PRIVATE -fsanitize=fuzzer)

# The fuzzers of the trajectory CSV reader, of the result readers of export
# and report, and of the command line (argument vectors): see each
# *_fuzz_target.h. Seeds in tests/fuzz/seeds/<name>/.
foreach(target csv results cli)
  add_executable(${target}_fuzzer ${target}_fuzzer.cpp ${target}_fuzz_target.cpp)
  dribble_warnings(${target}_fuzzer)
  target_link_libraries(${target}_fuzzer PRIVATE dribble_cli_lib)
  target_include_directories(${target}_fuzzer PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${target}_fuzzer PRIVATE DRIBBLE_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
