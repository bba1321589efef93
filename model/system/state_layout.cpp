#include "model/system/state_layout.h"

#include <stdexcept>

namespace dribble {

namespace {

int Add(StateLayout* layout, const std::string& name) {
  layout->names.push_back(name);
  return layout->size++;
}

}  // namespace

const char* HandCoordinateName(int coordinate) {
  static const char* const names[kNumHandCoordinates] = {"x", "y", "phi", "beta", "gamma"};
  return coordinate >= 0 && coordinate < kNumHandCoordinates ? names[coordinate] : "?";
}

StateLayout MakeStateLayout(const StateLayoutSpec& spec) {
  const int dof = spec.dof;
  const bool impedance_hand = spec.impedance_hand, floor_friction = spec.floor_friction,
             finger_friction = spec.finger_friction, commanded_hand = spec.commanded_hand;
  if (dof != 1 && dof != 3 && dof != 6) {
    throw std::invalid_argument("dof must be 1, 3 or 6, got " + std::to_string(dof));
  }
  StateLayout l;
  l.dof = dof;
  const char* axis[3] = {"x", "y", "z"};
  // Free translational axes: z only, y and z, or all.
  const int first_axis = dof == 1 ? 2 : dof == 3 ? 1 : 0;
  for (int i = first_axis; i < 3; ++i) l.position[i] = Add(&l, std::string("ball_") + axis[i]);
  if (dof == 6) {
    const char* q[4] = {"ball_qw", "ball_qx", "ball_qy", "ball_qz"};
    for (int i = 0; i < 4; ++i) l.quaternion[i] = Add(&l, q[i]);
  } else if (dof == 3) {
    l.angle_x = Add(&l, "ball_angle_x");
  }
  for (int i = first_axis; i < 3; ++i) l.velocity[i] = Add(&l, std::string("ball_v") + axis[i]);
  if (dof == 6) {
    for (int i = 0; i < 3; ++i) l.angular_velocity[i] = Add(&l, std::string("ball_w") + axis[i]);
  } else if (dof == 3) {
    l.angular_velocity[0] = Add(&l, "ball_wx");
  }
  // In 1-DoF the contact points do not slip (no tangential motion), so no
  // bristle state is needed. In 3-DoF only the in-plane components move.
  if (dof != 1 && floor_friction) {
    if (dof == 6) l.floor_bristle[0] = Add(&l, "floor_bristle_x");
    l.floor_bristle[1] = Add(&l, "floor_bristle_y");
  }
  if (dof != 1 && finger_friction) {
    if (dof == 6) l.finger_bristle[0] = Add(&l, "finger_bristle_yh");
    l.finger_bristle[1] = Add(&l, "finger_bristle_zh");
  }
  if (impedance_hand) {
    for (int i = first_axis; i < 3; ++i)
      l.hand_position[i] = Add(&l, std::string("hand_") + axis[i]);
    for (int i = first_axis; i < 3; ++i)
      l.hand_velocity[i] = Add(&l, std::string("hand_v") + axis[i]);
  }
  if (commanded_hand && dof != 1) {
    // The planar model can only take commands that keep the hand in the y-z
    // plane: y, and beta (about y_H = -x_W in the nominal pose).
    std::vector<int> commanded = {kHandY, kHandBeta};
    if (dof == 6) commanded = {kHandX, kHandY, kHandPhi, kHandBeta, kHandGamma};
    for (int k : commanded) {
      l.servo_position[k] = Add(&l, std::string("servo_") + HandCoordinateName(k));
    }
    for (int k : commanded) {
      l.servo_rate[k] = Add(&l, std::string("servo_rate_") + HandCoordinateName(k));
    }
    for (int k : commanded)
      l.setpoint[k] = Add(&l, std::string("setpoint_") + HandCoordinateName(k));
  }
  return l;
}

}  // namespace dribble
