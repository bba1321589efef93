# cli/: commands and study parsing. Depends on optim/ and model/.
add_library(dribble_cli_lib
  json_reader.cpp
  study.cpp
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
  report_document.cpp
  report_command.cpp
)
target_link_libraries(dribble_cli_lib PUBLIC dribble_optim dribble_model nlohmann_json::nlohmann_json CLI11::CLI11)
dribble_warnings(dribble_cli_lib)
# dribble plot runs this script; an installed dribble finds its copy in
# ../share/dribble/ beside the executable first (cli/plot_command.h).
target_compile_definitions(dribble_cli_lib PRIVATE
  DRIBBLE_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot/dribble_plot.py"
  DRIBBLE_VERSION="${PROJECT_VERSION}")

# The MPI session is the executable's alone: the commands in dribble_cli_lib
# see it as a ProcessGroup (cli/process_group.h) and need no MPI.
add_executable(dribble main.cpp mpi_session.cpp)
if(DRIBBLE_MPI)
  # libmpi must come before Ipopt's libraries on the link line: Debian's
  # Ipopt links the sequential MUMPS, whose libdmumps_seq exports dummy
  # MPI_Init, MPI_Comm_rank and MPI_Finalize; listed first, it would win the
  # symbol lookup and MPI_Init would silently do nothing.
  target_link_libraries(dribble PRIVATE MPI::MPI_C)
  # mpi.h read by a C++ compiler would pull in the deprecated C++ bindings,
  # which MPI::MPI_C does not link; dribble calls the C API only.
  target_compile_definitions(dribble PRIVATE DRIBBLE_HAVE_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
endif()
target_link_libraries(dribble PRIVATE dribble_cli_lib)
dribble_warnings(dribble)

# Beside the installed executable's ../share/dribble/, where RunPlot looks
# first (the executable itself is installed with the package rules).
install(FILES plot/dribble_plot.py DESTINATION share/dribble)
