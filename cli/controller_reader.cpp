#include "cli/controller_reader.h"

namespace dribble {

void ReadController(JsonObjectReader r, ControllerParams* c) {
  r.Read("enabled", &c->enabled);
  r.ReadFields(ControllerFields(), "", c);  // sample_time, the time constants, ..., max_tilt
  JsonObjectReader sensor = r.Object("sensor");
  sensor.ReadFields(ControllerFields(), "sensor.", c);  // load_mass, force_noise, torque_noise
  sensor.ReadNumbers("load_center", 3, c->sensor.load_center.data());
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
  r.ReadNumbers("initial_estimate_offset", 3, c->initial_estimate_offset.data());
  r.ReadNumbers("setpoint", 2, c->setpoint.data());
  r.Read("track_ball", &c->track_ball);
  for (const char* loop : {"radial", "tangential"}) {
    JsonObjectReader pid = r.Object(loop);
    pid.ReadFields(ControllerFields(), std::string(loop) + ".", c);  // kp, ki, kd
    pid.ReportUnknownKeys();
  }
  JsonObjectReader model = r.Object("model");
  model.ReadFields(ControllerFields(), "model.", c);  // the model-mismatch factors
  model.ReportUnknownKeys();
  r.ReportUnknownKeys();
}

}  // namespace dribble
