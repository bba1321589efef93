# model/: physics, hybrid simulator, return map, control. Knows nothing of
# optim/, the CLI or JSON.
add_library(dribble_model
  validation.cpp
  ball.cpp
  normal_contact.cpp
  lugre.cpp
  material.cpp
  finger.cpp
  periodic_spline.cpp
  hand.cpp
  servo_track.cpp
  model_params.cpp
  state_layout.cpp
  dribble_model.cpp
  dynamics.cpp
  guards.cpp
  cvodes_integrator.cpp
  dense_lu_solver.cpp
  integrator_profile.cpp
  hybrid_ode.cpp
  saltation.cpp
  parameter_family.cpp
  event_section.cpp
  return_map.cpp
  floquet.cpp
  periodic_orbit.cpp
  parameter_path.cpp
  parameter_sweep.cpp
  simulator.cpp
  period_metrics.cpp
  trajectory_recorder.cpp
  control/controller_params.cpp
  control/contact_locator.cpp
  control/ball_observer.cpp
  control/controller_model.cpp
  control/controller.cpp
  control/wrist_sensor.cpp
  control/closed_loop.cpp
  control/closed_loop_metrics.cpp
)
target_include_directories(dribble_model PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/dribble>)
target_link_libraries(dribble_model
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared)
dribble_warnings(dribble_model)
