# Google Benchmark suite; run with scripts/bench.sh (prints medians).
add_executable(dribble_bench simulate_bench.cpp return_map_bench.cpp closed_loop_bench.cpp
  optimize_bench.cpp orbit_bench.cpp codesign_bench.cpp)
target_link_libraries(dribble_bench PRIVATE dribble_cli_lib benchmark::benchmark)
target_compile_definitions(dribble_bench PRIVATE DRIBBLE_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
dribble_warnings(dribble_bench)
