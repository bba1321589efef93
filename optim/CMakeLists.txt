# optim/: design variables, objectives, back-ends (NLopt, Ipopt), journal.
# Depends on model/ only.
add_library(dribble_optim
  study_store.cpp
  design_space.cpp
  metric_table.cpp
  design_evaluation.cpp
  evaluation_outcome.cpp
  objective.cpp
  design_problem.cpp
  sensitivity_gradient.cpp
  nlopt_backend.cpp
  ipopt_backend.cpp
  optimizer.cpp
  optimization_campaign.cpp
  rank_stores.cpp
  finger_part.cpp
  stock_part.cpp
  pareto_front.cpp
  robustness.cpp
  parallel_for.cpp
  plugin_loader.cpp
)
target_include_directories(dribble_optim PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/dribble>)
target_link_libraries(dribble_optim
  PUBLIC dribble_model
  PRIVATE SQLite::SQLite3 NLopt::nlopt ${CMAKE_DL_LIBS})
dribble_warnings(dribble_optim)

# Ipopt in a plug-in that RunIpopt loads on first use (optim/ipopt_plugin.h):
# linked into dribble_optim, its 13 libraries cost every command of the
# executable about 3.5 ms of start-up.
include(GNUInstallDirs)
add_library(dribble_ipopt MODULE ipopt_plugin.cpp)
target_include_directories(dribble_ipopt PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(dribble_ipopt PRIVATE PkgConfig::IPOPT)
dribble_warnings(dribble_ipopt)
install(TARGETS dribble_ipopt LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}/dribble")
target_compile_definitions(dribble_optim PRIVATE
  DRIBBLE_IPOPT_PLUGIN_BUILD_PATH="$<TARGET_FILE:dribble_ipopt>"
  DRIBBLE_IPOPT_PLUGIN_INSTALL_PATH="${CMAKE_INSTALL_FULL_LIBDIR}/dribble/libdribble_ipopt.so")
# Whatever links dribble_optim can run Ipopt: build the plug-in with it.
add_dependencies(dribble_optim dribble_ipopt)
