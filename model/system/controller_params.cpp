#include "model/system/controller_params.h"

#include <cmath>

namespace dribble {

namespace {

// Physical ranges: a wrist sensor carries kilograms, not tonnes; filters and
// observers act within a dribble (well under 10 s); forces at the hand stay
// below a meganewton.
constexpr Range kTimeConstant = Positive(10.0, "s");
constexpr Range kForceThreshold = Positive(1e6, "N");
constexpr Range kGain = Symmetric(1e9, "");
constexpr Range kOffset = Symmetric(10.0, "m");

constexpr FieldRange<ControllerParams> kControllerRanges[] = {
    {"sample_time", &ControllerParams::sample_time, Positive(1.0, "s")},
    {"wrench_filter_time_constant", &ControllerParams::wrench_filter_time_constant, kTimeConstant},
    {"estimate_filter_time_constant", &ControllerParams::estimate_filter_time_constant,
     kTimeConstant},
    {"disturbance_observer_time_constant", &ControllerParams::disturbance_observer_time_constant,
     kTimeConstant},
    {"contact_force_threshold", &ControllerParams::contact_force_threshold, kForceThreshold},
    {"location_force_threshold", &ControllerParams::location_force_threshold, kForceThreshold},
    {"observer_gain_position", &ControllerParams::observer_gain_position,
     Positive(1e9, "m^(1/2)/s")},
    {"observer_gain_velocity", &ControllerParams::observer_gain_velocity, Positive(1e9, "m/s^2")},
    {"observer_boundary_layer", &ControllerParams::observer_boundary_layer, Positive(10.0, "m")},
    {"observer_lateral_factor", &ControllerParams::observer_lateral_factor, {1e-6, 1.0, ""}},
    {"max_tilt", &ControllerParams::max_tilt, {1e-6, 0.5 * M_PI, "rad"}},
};

constexpr FieldRange<WristSensorParams> kSensorRanges[] = {
    {"load_mass", &WristSensorParams::load_mass, NonNegative(100.0, "kg")},
    {"force_noise", &WristSensorParams::force_noise, NonNegative(1e6, "N")},
    {"torque_noise", &WristSensorParams::torque_noise, NonNegative(1e6, "N m")},
};
constexpr Range kForceBias = Symmetric(1e6, "N");
constexpr Range kTorqueBias = Symmetric(1e6, "N m");

constexpr FieldRange<PidGains> kPidRanges[] = {
    {"kp", &PidGains::kp, kGain},
    {"ki", &PidGains::ki, kGain},
    {"kd", &PidGains::kd, kGain},
};

constexpr FieldRange<ControllerModelMismatch> kMismatchRanges[] = {
    {"finger_stiffness_factor", &ControllerModelMismatch::finger_stiffness_factor,
     Positive(100.0, "")},
    {"ball_mass_factor", &ControllerModelMismatch::ball_mass_factor, Positive(100.0, "")},
    {"restitution_factor", &ControllerModelMismatch::restitution_factor, Positive(100.0, "")},
    {"reference_impact_speed", &ControllerModelMismatch::reference_impact_speed,
     Positive(100.0, "m/s")},
};

template <class Vector>
void RequireVectorInRange(ValidationReport* report, const std::string& path, const Vector& v,
                          const Range& range) {
  for (int i = 0; i < v.size(); ++i) {
    report->RequireInRange(path + "[" + std::to_string(i) + "]", v[i], range);
  }
}

template <class Params, std::size_t N>
void RequireInRangesAt(ValidationReport* report, const std::string& prefix, const Params& params,
                       const FieldRange<Params> (&table)[N]) {
  ValidationReport part;
  part.RequireInRanges(params, table);
  report->Merge(part, prefix);
}

}  // namespace

std::vector<Field<ControllerParams>> ControllerFields() {
  using C = ControllerParams;
  std::vector<Field<C>> fields = Fields(kControllerRanges);
  AppendFields(
      Fields(kSensorRanges), "sensor", [](C* c) { return &c->sensor; }, &fields);
  AppendFields(
      Fields(kPidRanges), "radial", [](C* c) { return &c->radial; }, &fields);
  AppendFields(
      Fields(kPidRanges), "tangential", [](C* c) { return &c->tangential; }, &fields);
  AppendFields(
      Fields(kMismatchRanges), "model", [](C* c) { return &c->model; }, &fields);
  for (int i = 0; i < 3; ++i) {
    const std::string index = "[" + std::to_string(i) + "]";
    fields.push_back(
        {"sensor.load_center" + index, kOffset, [i](C* c) { return &c->sensor.load_center[i]; }});
    fields.push_back(
        {"sensor.force_bias" + index, kForceBias, [i](C* c) { return &c->sensor.force_bias[i]; }});
    fields.push_back({"sensor.torque_bias" + index, kTorqueBias,
                      [i](C* c) { return &c->sensor.torque_bias[i]; }});
    fields.push_back({"initial_estimate_offset" + index, kOffset,
                      [i](C* c) { return &c->initial_estimate_offset[i]; }});
    if (i < 2)
      fields.push_back({"setpoint" + index, kOffset, [i](C* c) { return &c->setpoint[i]; }});
  }
  return fields;
}

ValidationReport Validate(const ControllerParams& c) {
  ValidationReport r;
  r.RequireInRanges(c, kControllerRanges);
  RequireInRangesAt(&r, "sensor", c.sensor, kSensorRanges);
  RequireVectorInRange(&r, "sensor.load_center", c.sensor.load_center, kOffset);
  RequireVectorInRange(&r, "sensor.force_bias", c.sensor.force_bias, kForceBias);
  RequireVectorInRange(&r, "sensor.torque_bias", c.sensor.torque_bias, kTorqueBias);
  if (c.sample_time > 0.0 && c.disturbance_observer_time_constant > 0.0 &&
      c.disturbance_observer_time_constant < 0.5 * c.sample_time) {
    // Forward-Euler observer: the error factor 1 - T/tau must stay above -1.
    r.Add("disturbance_observer_time_constant",
          "must be >= sample_time / 2 = " + FormatNumber(0.5 * c.sample_time) +
              " s for a stable discrete observer, got " +
              FormatNumber(c.disturbance_observer_time_constant));
  }
  if (!(c.location_force_threshold >= c.contact_force_threshold)) {
    r.Add("location_force_threshold",
          "must be >= contact_force_threshold = " + FormatNumber(c.contact_force_threshold) +
              ", got " + FormatNumber(c.location_force_threshold));
  }
  RequireVectorInRange(&r, "initial_estimate_offset", c.initial_estimate_offset, kOffset);
  RequireVectorInRange(&r, "setpoint", c.setpoint, kOffset);
  RequireInRangesAt(&r, "radial", c.radial, kPidRanges);
  RequireInRangesAt(&r, "tangential", c.tangential, kPidRanges);
  RequireInRangesAt(&r, "model", c.model, kMismatchRanges);
  return r;
}

}  // namespace dribble
