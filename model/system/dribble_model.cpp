#include "model/system/dribble_model.h"

#include "model/system/dynamics.h"
#include "model/system/guards.h"

namespace dribble {

Eigen::Vector2d NominalHandLateralOrigin(const FingerParams& finger) {
  // z_H = +y_W in the nominal pose: the ball at y = 0 sits at z_H = dz + a.
  return Eigen::Vector2d(0.0, -(finger.mount_dz + finger.contact_position));
}

namespace {

const ModelParams& Validated(const ModelParams& params) {
  ValidationReport report = Validate(params);
  if (!report.ok()) throw InvalidParameters(report);
  return params;
}

StateLayoutSpec LayoutSpec(const ModelParams& params) {
  StateLayoutSpec spec;
  spec.dof = params.dof;
  spec.impedance_hand = params.hand.model == HandModelType::kImpedance;
  spec.floor_friction = params.floor.friction.enabled;
  spec.finger_friction = params.finger.friction.enabled;
  spec.commanded_hand = params.controller.enabled;
  return spec;
}

}  // namespace

DribbleModel::DribbleModel(const ModelParams& params, const Eigen::Vector3d& locked_position)
    : params_(Validated(params)),
      layout_(MakeStateLayout(LayoutSpec(params))),
      trajectory_(params.hand.trajectory, NominalHandLateralOrigin(params.finger)),
      flexural_rigidity_(FlexuralRigidity(params.finger)),
      area_moment_(StripAreaMoment(params.finger.width, params.finger.thickness)),
      locked_position_(locked_position) {}

std::vector<double> DribbleModel::MakeState(const InitialState& initial) const {
  const StateLayout& L = layout_;
  std::vector<double> x(L.size, 0.0);
  for (int i = 0; i < 3; ++i) {
    if (L.position[i] >= 0) x[L.position[i]] = initial.position[i];
    if (L.velocity[i] >= 0) x[L.velocity[i]] = initial.velocity[i];
    if (L.angular_velocity[i] >= 0) x[L.angular_velocity[i]] = initial.angular_velocity[i];
  }
  if (L.quaternion[0] >= 0) x[L.quaternion[0]] = 1.0;
  // Closed loop: the servo starts at rest on the nominal pose, which is also
  // the first held set-point (the controller overwrites it at t0).
  const Eigen::Vector2d lateral = NominalHandLateralOrigin(params_.finger);
  for (int k = 0; k < kNumHandCoordinates; ++k) {
    if (L.setpoint[k] < 0) continue;
    const double nominal = k == kHandX ? lateral.x() : k == kHandY ? lateral.y() : 0.0;
    x[L.servo_position[k]] = nominal;
    x[L.setpoint[k]] = nominal;
  }
  if (L.HasImpedanceHand()) {
    const HandPose<double> cmd = Unpack(*this, initial.time, x.data()).hand_command;
    for (int i = 0; i < 3; ++i) {
      if (L.hand_position[i] < 0) continue;
      x[L.hand_position[i]] = cmd.position[i];
      x[L.hand_velocity[i]] = cmd.velocity[i];
    }
  }
  return x;
}

ContactMode DribbleModel::ModeAt(double t, const std::vector<double>& x) const {
  const PhysicalState<double> s = Unpack(*this, t, x.data());
  const ContactState<double> c = EvaluateContacts(*this, ContactMode{}, s);
  ContactMode mode;
  mode.floor = c.floor_penetration > 0.0;
  mode.finger = FingerContactAdmissible(params_.finger, params_.ball.radius, c.arc_length,
                                        c.ball_in_hand.y(), c.deflection);
  return mode;
}

}  // namespace dribble
