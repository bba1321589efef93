#pragma once
/// Where each physical coordinate sits in the integrator's state vector for a
/// given reduced model. Locked coordinates have index -1.
///   dof 1: z, vz                       (no rotation, no friction: no slip)
///   dof 3: y, z, theta_x, vy, vz, wx  (+ floor bristle y, finger bristle z_H)
///   dof 6: p(3), q(4, w first), v(3), w(3) (+ floor bristle xy, finger bristle y_H z_H)
/// plus, for the impedance hand, the hand position and velocity components
/// that are free in the same model, and, in closed loop, the servo state and
/// the held (zero-order-hold) set-point of each commanded hand coordinate:
///   dof 3: y, beta;  dof 6: x, y, phi, beta, gamma;  dof 1: none.
#include <array>
#include <string>
#include <vector>

namespace dribble {

/// Hand coordinates a closed-loop controller commands (seed eqs. 19-21).
enum HandCoordinate { kHandX = 0, kHandY, kHandPhi, kHandBeta, kHandGamma, kNumHandCoordinates };
/// "x", "y", "phi", "beta", "gamma".
const char* HandCoordinateName(int coordinate);

struct StateLayout {
  int dof = 1;
  int size = 0;
  std::array<int, 3> position{-1, -1, -1};
  std::array<int, 3> velocity{-1, -1, -1};
  std::array<int, 4> quaternion{-1, -1, -1, -1};  ///< dof 6 only
  int angle_x = -1;                               ///< dof 3 only: rotation about x [rad]
  std::array<int, 3> angular_velocity{-1, -1, -1};
  std::array<int, 2> floor_bristle{-1, -1};   ///< world x, y
  std::array<int, 2> finger_bristle{-1, -1};  ///< hand y_H, z_H
  std::array<int, 3> hand_position{-1, -1, -1};
  std::array<int, 3> hand_velocity{-1, -1, -1};
  std::array<int, kNumHandCoordinates> servo_position{-1, -1, -1, -1, -1};
  std::array<int, kNumHandCoordinates> servo_rate{-1, -1, -1, -1, -1};
  std::array<int, kNumHandCoordinates> setpoint{-1, -1, -1, -1, -1};  ///< d/dt = 0 (held)
  std::vector<std::string> names;  ///< one per state entry, for CSV headers and reports

  bool HasFloorBristle() const { return floor_bristle[0] >= 0 || floor_bristle[1] >= 0; }
  bool HasFingerBristle() const { return finger_bristle[0] >= 0 || finger_bristle[1] >= 0; }
  bool HasImpedanceHand() const { return hand_position[2] >= 0; }
  bool HasCommandedHand() const {
    for (int i : setpoint) {
      if (i >= 0) return true;
    }
    return false;
  }
};

/// Which states a model carries (what MakeStateLayout lays out).
struct StateLayoutSpec {
  int dof = 1;                   ///< 1, 3 or 6
  bool impedance_hand = false;   ///< the hand's position and velocity are states
  bool floor_friction = false;   ///< LuGre bristles at the floor
  bool finger_friction = false;  ///< LuGre bristles on the finger
  bool commanded_hand = false;   ///< the closed loop's servo states
};

/// Throws std::invalid_argument for a dof other than 1, 3 or 6.
StateLayout MakeStateLayout(const StateLayoutSpec& spec);

}  // namespace dribble
