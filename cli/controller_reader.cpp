#include "cli/controller_reader.h"

namespace dribble {

namespace {

void ReadPid(JsonObjectReader r, PidGains* gains) {
  r.Read("kp", &gains->kp);
  r.Read("ki", &gains->ki);
  r.Read("kd", &gains->kd);
  r.ReportUnknownKeys();
}

}  // namespace

void ReadController(JsonObjectReader r, ControllerParams* c) {
  r.Read("enabled", &c->enabled);
  r.Read("sample_time", &c->sample_time);
  JsonObjectReader sensor = r.Object("sensor");
  sensor.Read("load_mass", &c->sensor.load_mass);
  sensor.ReadNumbers("load_center", 3, c->sensor.load_center.data());
  sensor.Read("force_noise", &c->sensor.force_noise);
  sensor.Read("torque_noise", &c->sensor.torque_noise);
  sensor.ReadNumbers("force_bias", 3, c->sensor.force_bias.data());
  sensor.ReadNumbers("torque_bias", 3, c->sensor.torque_bias.data());
  long seed = static_cast<long>(c->sensor.seed);
  if (sensor.Read("seed", &seed)) {
    if (seed < 0) {
      sensor.Problem("seed", "must be >= 0, got " + std::to_string(seed));
    } else {
      c->sensor.seed = static_cast<std::uint64_t>(seed);
    }
  }
  sensor.ReportUnknownKeys();
  r.Read("wrench_filter_time_constant", &c->wrench_filter_time_constant);
  r.Read("estimate_filter_time_constant", &c->estimate_filter_time_constant);
  r.Read("disturbance_observer_time_constant", &c->disturbance_observer_time_constant);
  r.Read("contact_force_threshold", &c->contact_force_threshold);
  r.Read("location_force_threshold", &c->location_force_threshold);
  r.Read("observer_gain_position", &c->observer_gain_position);
  r.Read("observer_gain_velocity", &c->observer_gain_velocity);
  r.Read("observer_boundary_layer", &c->observer_boundary_layer);
  r.Read("observer_lateral_factor", &c->observer_lateral_factor);
  r.ReadNumbers("initial_estimate_offset", 3, c->initial_estimate_offset.data());
  r.ReadNumbers("setpoint", 2, c->setpoint.data());
  r.Read("track_ball", &c->track_ball);
  ReadPid(r.Object("radial"), &c->radial);
  ReadPid(r.Object("tangential"), &c->tangential);
  r.Read("max_tilt", &c->max_tilt);
  JsonObjectReader model = r.Object("model");
  model.Read("finger_stiffness_factor", &c->model.finger_stiffness_factor);
  model.Read("ball_mass_factor", &c->model.ball_mass_factor);
  model.Read("restitution_factor", &c->model.restitution_factor);
  model.Read("reference_impact_speed", &c->model.reference_impact_speed);
  model.ReportUnknownKeys();
  r.ReportUnknownKeys();
}

}  // namespace dribble
