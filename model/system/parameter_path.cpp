#include "model/system/parameter_path.h"

#include <functional>
#include <utility>

namespace dribble {

namespace {

using Accessor = std::function<double*(ModelParams*)>;

const std::vector<std::pair<std::string, Accessor>>& Table() {
  static const std::vector<std::pair<std::string, Accessor>> table = {
      {"gravity", [](ModelParams* p) { return &p->gravity; }},
      {"lost_radius", [](ModelParams* p) { return &p->lost_radius; }},
      {"ball.mass", [](ModelParams* p) { return &p->ball.mass; }},
      {"ball.radius", [](ModelParams* p) { return &p->ball.radius; }},
      {"ball.inertia", [](ModelParams* p) { return &p->ball.inertia; }},
      {"floor.stiffness", [](ModelParams* p) { return &p->floor.contact.stiffness; }},
      {"floor.damping", [](ModelParams* p) { return &p->floor.contact.damping; }},
      {"floor.exponent", [](ModelParams* p) { return &p->floor.contact.exponent; }},
      {"floor.friction.sigma0", [](ModelParams* p) { return &p->floor.friction.sigma0; }},
      {"floor.friction.sigma1", [](ModelParams* p) { return &p->floor.friction.sigma1; }},
      {"floor.friction.sigma2", [](ModelParams* p) { return &p->floor.friction.sigma2; }},
      {"floor.friction.mu_c", [](ModelParams* p) { return &p->floor.friction.mu_c; }},
      {"floor.friction.mu_s", [](ModelParams* p) { return &p->floor.friction.mu_s; }},
      {"floor.friction.v_s", [](ModelParams* p) { return &p->floor.friction.v_s; }},
      {"finger.youngs_modulus", [](ModelParams* p) { return &p->finger.material.youngs_modulus; }},
      {"finger.material.youngs_modulus",
       [](ModelParams* p) { return &p->finger.material.youngs_modulus; }},
      {"finger.material.density", [](ModelParams* p) { return &p->finger.material.density; }},
      {"finger.material.yield_strength",
       [](ModelParams* p) { return &p->finger.material.yield_strength; }},
      {"finger.width", [](ModelParams* p) { return &p->finger.width; }},
      {"finger.thickness", [](ModelParams* p) { return &p->finger.thickness; }},
      {"finger.length", [](ModelParams* p) { return &p->finger.length; }},
      {"finger.contact_position", [](ModelParams* p) { return &p->finger.contact_position; }},
      {"finger.mount[0]", [](ModelParams* p) { return &p->finger.mount_dx; }},
      {"finger.mount[1]", [](ModelParams* p) { return &p->finger.mount_dz; }},
      {"finger.damping", [](ModelParams* p) { return &p->finger.damping; }},
      {"finger.ball_stiffness", [](ModelParams* p) { return &p->finger.ball_stiffness; }},
      {"finger.friction.mu_c", [](ModelParams* p) { return &p->finger.friction.mu_c; }},
      {"finger.friction.mu_s", [](ModelParams* p) { return &p->finger.friction.mu_s; }},
      {"hand.trajectory.center", [](ModelParams* p) { return &p->hand.trajectory.sine.center; }},
      {"hand.trajectory.amplitude",
       [](ModelParams* p) { return &p->hand.trajectory.sine.amplitude; }},
      {"hand.trajectory.period", [](ModelParams* p) { return &p->hand.trajectory.sine.period; }},
      {"hand.trajectory.phase", [](ModelParams* p) { return &p->hand.trajectory.sine.phase; }},
      {"hand.impedance.mass", [](ModelParams* p) { return &p->hand.impedance.mass; }},
      {"hand.impedance.stiffness", [](ModelParams* p) { return &p->hand.impedance.stiffness; }},
      {"hand.impedance.damping", [](ModelParams* p) { return &p->hand.impedance.damping; }},
      // The closed loop's tunable numbers (co-design variables, noise sweeps).
      {"controller.sensor.force_noise",
       [](ModelParams* p) { return &p->controller.sensor.force_noise; }},
      {"controller.sensor.torque_noise",
       [](ModelParams* p) { return &p->controller.sensor.torque_noise; }},
      {"controller.wrench_filter_time_constant",
       [](ModelParams* p) { return &p->controller.wrench_filter_time_constant; }},
      {"controller.estimate_filter_time_constant",
       [](ModelParams* p) { return &p->controller.estimate_filter_time_constant; }},
      {"controller.disturbance_observer_time_constant",
       [](ModelParams* p) { return &p->controller.disturbance_observer_time_constant; }},
      {"controller.contact_force_threshold",
       [](ModelParams* p) { return &p->controller.contact_force_threshold; }},
      {"controller.location_force_threshold",
       [](ModelParams* p) { return &p->controller.location_force_threshold; }},
      {"controller.observer_gain_position",
       [](ModelParams* p) { return &p->controller.observer_gain_position; }},
      {"controller.observer_gain_velocity",
       [](ModelParams* p) { return &p->controller.observer_gain_velocity; }},
      {"controller.observer_boundary_layer",
       [](ModelParams* p) { return &p->controller.observer_boundary_layer; }},
      {"controller.observer_lateral_factor",
       [](ModelParams* p) { return &p->controller.observer_lateral_factor; }},
      {"controller.radial.kp", [](ModelParams* p) { return &p->controller.radial.kp; }},
      {"controller.radial.ki", [](ModelParams* p) { return &p->controller.radial.ki; }},
      {"controller.radial.kd", [](ModelParams* p) { return &p->controller.radial.kd; }},
      {"controller.tangential.kp", [](ModelParams* p) { return &p->controller.tangential.kp; }},
      {"controller.tangential.ki", [](ModelParams* p) { return &p->controller.tangential.ki; }},
      {"controller.tangential.kd", [](ModelParams* p) { return &p->controller.tangential.kd; }},
      {"controller.max_tilt", [](ModelParams* p) { return &p->controller.max_tilt; }},
  };
  return table;
}

}  // namespace

double* FindParameter(ModelParams* params, const std::string& path) {
  const std::string key = path.rfind("model.", 0) == 0 ? path.substr(6) : path;
  for (const auto& [name, accessor] : Table()) {
    if (name == key) return accessor(params);
  }
  return nullptr;
}

std::vector<std::string> ParameterPaths() {
  std::vector<std::string> paths;
  for (const auto& entry : Table()) paths.push_back(entry.first);
  return paths;
}

}  // namespace dribble
