include(GoogleTest)

add_library(dribble_test_support INTERFACE)
target_include_directories(dribble_test_support INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_definitions(dribble_test_support INTERFACE
  DRIBBLE_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")

set(model_libs dribble_model dribble_test_support)
set(cli_libs dribble_cli_lib dribble_test_support)

dribble_add_test(layering_test SOURCES layering_test.cpp LIBS ${model_libs})
dribble_add_test(function_length_test SOURCES function_length_test.cpp LIBS ${model_libs})
# The tree in .clang-format's layout (scripts/install_deps.sh installs clang-format).
find_program(DRIBBLE_CLANG_FORMAT NAMES clang-format clang-format-14 REQUIRED)
dribble_add_test(format_test SOURCES format_test.cpp LIBS ${model_libs})
target_compile_definitions(format_test PRIVATE DRIBBLE_CLANG_FORMAT="${DRIBBLE_CLANG_FORMAT}")
dribble_add_test(ballistic_flight_test SOURCES ballistic_flight_test.cpp LIBS ${model_libs})
dribble_add_test(floor_contact_test SOURCES floor_contact_test.cpp LIBS ${model_libs})
dribble_add_test(cantilever_test SOURCES cantilever_test.cpp LIBS ${model_libs})
dribble_add_test(lugre_test SOURCES lugre_test.cpp LIBS ${model_libs})
dribble_add_test(friction_slip_test SOURCES friction_slip_test.cpp LIBS ${cli_libs})
dribble_add_test(quaternion_test SOURCES quaternion_test.cpp LIBS ${model_libs})
dribble_add_test(event_location_test SOURCES event_location_test.cpp LIBS ${model_libs})
dribble_add_test(dof_consistency_test SOURCES dof_consistency_test.cpp LIBS ${model_libs})
dribble_add_test(energy_balance_test SOURCES energy_balance_test.cpp LIBS ${model_libs})
dribble_add_test(hand_trajectory_test SOURCES hand_trajectory_test.cpp LIBS ${model_libs})
dribble_add_test(jacobian_test SOURCES jacobian_test.cpp LIBS ${model_libs})
dribble_add_test(erk_table_test SOURCES erk_table_test.cpp LIBS ${model_libs}
  SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared)
dribble_add_test(vertical_contacts_test SOURCES vertical_contacts_test.cpp LIBS ${model_libs})
dribble_add_test(integrator_test SOURCES integrator_test.cpp LIBS ${model_libs}
  SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared)
dribble_add_test(rigid_impact_limit_test SOURCES rigid_impact_limit_test.cpp LIBS ${model_libs})
dribble_add_test(hybrid_events_test SOURCES hybrid_events_test.cpp LIBS ${model_libs})
dribble_add_test(return_map_test SOURCES return_map_test.cpp LIBS ${model_libs})
dribble_add_test(newton_broyden_test SOURCES newton_broyden_test.cpp LIBS ${model_libs})
dribble_add_test(parameter_sensitivity_test SOURCES parameter_sensitivity_test.cpp LIBS ${model_libs})
dribble_add_test(event_section_test SOURCES event_section_test.cpp LIBS ${model_libs})
dribble_add_test(sweep_test SOURCES sweep_test.cpp LIBS ${model_libs})
dribble_add_test(flight_section_test SOURCES flight_section_test.cpp LIBS ${model_libs})
dribble_add_test(closed_loop_test SOURCES closed_loop_test.cpp LIBS ${cli_libs})
dribble_add_test(shipped_studies_test SOURCES shipped_studies_test.cpp LIBS ${cli_libs})
dribble_add_test(hertz_sensitivity_test SOURCES hertz_sensitivity_test.cpp LIBS ${model_libs})
dribble_add_test(guard_watch_test SOURCES guard_watch_test.cpp LIBS ${cli_libs})
dribble_add_test(gentle_dribble_test SOURCES gentle_dribble_test.cpp LIBS ${cli_libs})
dribble_add_test(closed_loop_codesign_test SOURCES closed_loop_codesign_test.cpp LIBS ${cli_libs})
dribble_add_test(exact_servo_test SOURCES exact_servo_test.cpp LIBS ${cli_libs})
dribble_add_test(study_store_test SOURCES study_store_test.cpp LIBS dribble_optim dribble_test_support SQLite::SQLite3)
dribble_add_test(study_test SOURCES study_test.cpp LIBS ${cli_libs})
dribble_add_test(schema_consistency_test SOURCES schema_consistency_test.cpp LIBS ${cli_libs})
dribble_add_test(cli_test SOURCES cli_test.cpp LIBS ${cli_libs})
dribble_add_test(rank_messages_test SOURCES rank_messages_test.cpp LIBS ${cli_libs})
dribble_add_test(progress_test SOURCES progress_test.cpp LIBS ${cli_libs} SQLite::SQLite3)
dribble_add_test(finger_part_test SOURCES finger_part_test.cpp LIBS ${cli_libs})
dribble_add_test(export_test SOURCES export_test.cpp LIBS ${cli_libs})
dribble_add_test(pseudo_rigid_body_chain_test SOURCES pseudo_rigid_body_chain_test.cpp LIBS ${model_libs})
# The exported URDF and MJCF read by the simulators' own parsers (Debian's
# libmujoco-dev and liburdfdom-dev). urdfdom's CMake config is used as
# shipped; Debian 12's mujocoConfig.cmake names /usr/include/libqhull_r/,
# which only libqhull-dev installs, so MuJoCo is found by its header and
# library instead.
find_package(urdfdom REQUIRED CONFIG)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
dribble_add_test(simulator_export_test SOURCES simulator_export_test.cpp
  LIBS ${cli_libs} ${MUJOCO_LIBRARY} urdfdom::urdfdom_model)
target_include_directories(simulator_export_test SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
dribble_add_test(plausibility_test SOURCES plausibility_test.cpp LIBS ${cli_libs})
dribble_add_test(command_output_test SOURCES command_output_test.cpp LIBS ${cli_libs})
dribble_add_test(orbit_discovery_test SOURCES orbit_discovery_test.cpp LIBS ${cli_libs})
dribble_add_test(stock_part_test SOURCES stock_part_test.cpp LIBS dribble_optim dribble_test_support)
dribble_add_test(optimization_test SOURCES optimization_test.cpp LIBS dribble_optim dribble_test_support)
dribble_add_test(metric_table_test SOURCES metric_table_test.cpp LIBS dribble_optim dribble_test_support)
dribble_add_test(options_validation_test SOURCES options_validation_test.cpp LIBS dribble_optim dribble_test_support)
dribble_add_test(evaluation_outcome_test SOURCES evaluation_outcome_test.cpp LIBS dribble_optim)
dribble_add_test(sensitivity_gradient_test SOURCES sensitivity_gradient_test.cpp LIBS dribble_optim dribble_test_support)
dribble_add_test(python_runner_test SOURCES python_runner_test.cpp LIBS ${cli_libs})
dribble_add_test(report_document_test SOURCES report_document_test.cpp LIBS ${cli_libs})
dribble_add_test(plot_test SOURCES plot_test.cpp LIBS ${cli_libs})
dribble_add_test(report_test SOURCES report_test.cpp LIBS ${cli_libs})
# report_test also runs the executable, to check the subcommands' wiring.
target_compile_definitions(report_test PRIVATE DRIBBLE_EXECUTABLE="$<TARGET_FILE:dribble>")
add_dependencies(report_test dribble)
# The main job on the youth study runs scripts/run_default.sh with this
# build's executable.
dribble_add_test(main_job_test SOURCES main_job_test.cpp LIBS ${cli_libs})
target_compile_definitions(main_job_test PRIVATE DRIBBLE_EXECUTABLE="$<TARGET_FILE:dribble>")
add_dependencies(main_job_test dribble)
# Issue 16: hostile input, failing disks and killed processes. These run the
# executable too (tests/run_dribble.h), to measure its time and memory.
foreach(reliability_test input_limits_test parameter_ranges_test output_safety_test
    store_safety_test plot_names_test store_browse_test animate_test)
  dribble_add_test(${reliability_test} SOURCES ${reliability_test}.cpp LIBS ${cli_libs} SQLite::SQLite3)
  target_compile_definitions(${reliability_test} PRIVATE DRIBBLE_EXECUTABLE="$<TARGET_FILE:dribble>")
  add_dependencies(${reliability_test} dribble)
endforeach()
# The MP4 test of `dribble animate` exists only where ffmpeg (which writes
# it) and ffprobe (which counts its frames) are found: dribble does not
# depend on ffmpeg, and a test that cannot run is not registered.
find_program(DRIBBLE_FFMPEG ffmpeg)
find_program(DRIBBLE_FFPROBE ffprobe)
if(DRIBBLE_FFMPEG AND DRIBBLE_FFPROBE)
  target_compile_definitions(animate_test PRIVATE DRIBBLE_FFPROBE="${DRIBBLE_FFPROBE}")
endif()

# The study fuzzer's entry point over its kept crash inputs (docs/fuzzing.md).
dribble_add_test(fuzz_regression_test SOURCES fuzz_regression_test.cpp fuzz/study_fuzz_target.cpp
  fuzz/csv_fuzz_target.cpp fuzz/results_fuzz_target.cpp fuzz/cli_fuzz_target.cpp
  LIBS ${cli_libs})

# The installed package from outside: installs this build into a temporary
# prefix and builds tests/package_consumer/ against it (ctest -L package).
# Not dribble_add_test: it links no dribble library and needs the label.
if(DRIBBLE_SANITIZE)
  set(package_consumer_flags "-fsanitize=address,undefined")
else()
  set(package_consumer_flags "")
endif()
add_executable(package_consumer_test package_consumer_test.cpp)
dribble_warnings(package_consumer_test)
target_link_libraries(package_consumer_test PRIVATE GTest::gtest GTest::gtest_main)
target_compile_definitions(package_consumer_test PRIVATE
  DRIBBLE_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/package_consumer_work"
  DRIBBLE_BINARY_DIR="${PROJECT_BINARY_DIR}"
  DRIBBLE_CMAKE_COMMAND="${CMAKE_COMMAND}"
  DRIBBLE_CMAKE_GENERATOR="${CMAKE_GENERATOR}"
  DRIBBLE_CXX_COMPILER="${CMAKE_CXX_COMPILER}"
  DRIBBLE_BUILD_TYPE="$<CONFIG>"
  DRIBBLE_CONSUMER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/package_consumer"
  DRIBBLE_CONSUMER_FLAGS="${package_consumer_flags}")
# Everything that `cmake --install` copies must be built first.
add_dependencies(package_consumer_test dribble dribble_model dribble_optim dribble_cli_lib)
gtest_discover_tests(package_consumer_test DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS package TIMEOUT 600)

# Two MPI ranks of the dribble executable against one process (ctest -L mpi;
# docs/parallel.md). Not dribble_add_test: it needs the label and the launcher.
if(DRIBBLE_MPI AND MPIEXEC_EXECUTABLE)
  add_executable(mpi_test mpi_test.cpp)
  dribble_warnings(mpi_test)
  target_link_libraries(mpi_test PRIVATE ${cli_libs} GTest::gtest GTest::gtest_main)
  target_compile_definitions(mpi_test PRIVATE
    DRIBBLE_EXECUTABLE="$<TARGET_FILE:dribble>"
    DRIBBLE_MPIEXEC="${MPIEXEC_EXECUTABLE}"
    DRIBBLE_MPIEXEC_NUMPROC_FLAG="${MPIEXEC_NUMPROC_FLAG}")
  add_dependencies(mpi_test dribble)
  gtest_discover_tests(mpi_test DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS mpi TIMEOUT 120
               ENVIRONMENT "DRIBBLE_SOURCE_DIR=${PROJECT_SOURCE_DIR};TMPDIR=${DRIBBLE_TEST_TMPDIR}")
endif()

# Issue 17 items 2 and 4: the figures' data and the self-contained report,
# from the shipped studies through the built executable (pytest, Debian's
# python3-pytest, run by the interpreter `dribble plot` uses).
add_test(NAME figures_pytest
  COMMAND /usr/bin/python3 -m pytest -q -s -p no:cacheprovider
          ${CMAKE_CURRENT_SOURCE_DIR}/figures/test_figures.py)
set_tests_properties(figures_pytest PROPERTIES
  LABELS python
  TIMEOUT 300
  ENVIRONMENT "DRIBBLE_EXE=$<TARGET_FILE:dribble>;DRIBBLE_SOURCE_DIR=${PROJECT_SOURCE_DIR};TMPDIR=${DRIBBLE_TEST_TMPDIR}")
