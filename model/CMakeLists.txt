# model/: the physics, the hybrid system, its simulation, the closed loop and
# the analysis of its periodic orbits, in layers. Each layer is its own
# library and links only the layers below it, so the linker enforces the
# direction (docs/architecture.md); tests/layering_test.cpp checks the
# includes, which the linker does not see. Knows nothing of optim/, the CLI
# or JSON.
#
#   core <- physics <- system <- simulation <- control <- analysis

function(dribble_model_layer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PRIVATE_LIBS" ${ARGN})
  add_library(dribble_${name} ${ARG_SOURCES})
  target_include_directories(dribble_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:include/dribble>)
  target_link_libraries(dribble_${name} PUBLIC ${ARG_DEPENDS} PRIVATE ${ARG_PRIVATE_LIBS})
  dribble_warnings(dribble_${name})
endfunction()

dribble_model_layer(core
  SOURCES core/validation.cpp
  DEPENDS Eigen3::Eigen)

dribble_model_layer(physics
  SOURCES
    physics/ball.cpp
    physics/normal_contact.cpp
    physics/lugre.cpp
    physics/material.cpp
    physics/finger.cpp
    physics/pseudo_rigid_body_chain.cpp
    physics/periodic_spline.cpp
    physics/hand.cpp
  DEPENDS dribble_core)

dribble_model_layer(system
  SOURCES
    system/controller_params.cpp
    system/model_params.cpp
    system/state_layout.cpp
    system/dribble_model.cpp
    system/dynamics.cpp
    system/guards.cpp
    system/saltation.cpp
    system/parameter_family.cpp
    system/parameter_path.cpp
    system/plausibility.cpp
  DEPENDS dribble_physics)

dribble_model_layer(simulation
  SOURCES
    simulation/solver_params.cpp
    simulation/servo_track.cpp
    simulation/integrator.cpp
    simulation/cvodes_integrator.cpp
    simulation/verner_table.cpp
    simulation/erk_integrator.cpp
    simulation/small_vector_ops.cpp
    simulation/dense_lu_solver.cpp
    simulation/integrator_profile.cpp
    simulation/hybrid_ode.cpp
    simulation/guard_watch.cpp
    simulation/simulation_run.cpp
    simulation/simulator.cpp
    simulation/period_metrics.cpp
    simulation/trajectory_recorder.cpp
  DEPENDS dribble_system Threads::Threads
  # CVODES, not CVODE (the two clash); ARKODE links beside CVODES.
  PRIVATE_LIBS SUNDIALS::cvodes_shared SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared
               SUNDIALS::sunmatrixdense_shared)

dribble_model_layer(control
  SOURCES
    control/contact_locator.cpp
    control/ball_observer.cpp
    control/controller_model.cpp
    control/controller.cpp
    control/wrist_sensor.cpp
    control/closed_loop.cpp
    control/closed_loop_metrics.cpp
    control/closed_loop_trial.cpp
  DEPENDS dribble_simulation)

dribble_model_layer(analysis
  SOURCES
    analysis/event_section.cpp
    analysis/return_map.cpp
    analysis/floquet.cpp
    analysis/error_evolution.cpp
    analysis/periodic_orbit.cpp
    analysis/parameter_sweep.cpp
    analysis/flight_section.cpp
    analysis/impact_approximation.cpp
    analysis/orbit_discovery.cpp
    analysis/orbit_solver.cpp
  DEPENDS dribble_control)

# The whole model, for optim/, the CLI, the tests and library users.
add_library(dribble_model INTERFACE)
target_link_libraries(dribble_model INTERFACE dribble_analysis)
