# cli/: commands and study parsing. Depends on optim/ and model/.
add_library(dribble_cli_lib
  json_reader.cpp
  study.cpp
  study_evaluation.cpp
  design_sweep.cpp
  controller_reader.cpp
  trajectory_csv.cpp
  output_writers.cpp
  multiplier_output.cpp
  study_writer.cpp
  orbit_command.cpp
  atomic_file.cpp
  input_file.cpp
  output_directory.cpp
  store_lock.cpp
  command_line.cpp
  controller_csv.cpp
  part_writers.cpp
  simulator_writers.cpp
  urdf_writer.cpp
  mjcf_writer.cpp
  simulate_command.cpp
  validate_command.cpp
  poincare_command.cpp
  sweep_command.cpp
  rank_messages.cpp
  progress_reporter.cpp
  optimize_command.cpp
  export_command.cpp
  optimized_study.cpp
  result_readers.cpp
  version.cpp
  model_warnings.cpp
  python_runner.cpp
  plot_command.cpp
  store_command.cpp
  animate_command.cpp
  report_document.cpp
  report_command.cpp
)
target_link_libraries(dribble_cli_lib PUBLIC dribble_optim dribble_model nlohmann_json::nlohmann_json CLI11::CLI11)
dribble_warnings(dribble_cli_lib)
# dribble plot runs this script; an installed dribble finds its copy in
# ../share/dribble/ beside the executable first (cli/plot_command.h).
target_compile_definitions(dribble_cli_lib PRIVATE
  DRIBBLE_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot/dribble_plot.py"
  DRIBBLE_STORE_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot/dribble_store_plot.py"
  DRIBBLE_ANIMATE_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot/dribble_animate.py"
  DRIBBLE_VERSION="${PROJECT_VERSION}")

# The MPI session is the executable's alone: the commands in dribble_cli_lib
# see it as a ProcessGroup (cli/process_group.h) and need no MPI.
add_executable(dribble main.cpp mpi_session.cpp)
if(DRIBBLE_MPI)
  # MPI lives in a plug-in that MpiSession loads only under an MPI launcher
  # (cli/mpi_world.h): linked into the executable, Open MPI's seven
  # libraries cost every command about 1.5 ms of start-up. The plug-in sits
  # beside the executable in the build tree and in lib/dribble/ installed.
  add_library(dribble_mpi MODULE mpi_world.cpp)
  target_include_directories(dribble_mpi PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(dribble_mpi PRIVATE MPI::MPI_C)
  set_target_properties(dribble_mpi PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # mpi.h read by a C++ compiler would pull in the deprecated C++ bindings,
  # which MPI::MPI_C does not link; dribble calls the C API only.
  target_compile_definitions(dribble_mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  dribble_warnings(dribble_mpi)
  install(TARGETS dribble_mpi LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}/dribble")
  file(RELATIVE_PATH mpi_plugin_dir "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBDIR}/dribble")
  target_compile_definitions(dribble PRIVATE DRIBBLE_HAVE_MPI
    DRIBBLE_MPI_PLUGIN_RELATIVE_DIR="${mpi_plugin_dir}")
  target_link_libraries(dribble PRIVATE ${CMAKE_DL_LIBS})
  add_dependencies(dribble dribble_mpi)
endif()
target_link_libraries(dribble PRIVATE dribble_cli_lib)
dribble_warnings(dribble)

# Beside the installed executable's ../share/dribble/, where RunPlot looks
# first (the executable itself is installed with the package rules).
install(FILES plot/dribble_plot.py plot/dribble_store_plot.py plot/dribble_animate.py
  DESTINATION share/dribble)
