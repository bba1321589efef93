#pragma once
/// The ball from the wrench alone, seed eqs. (17)-(18).
///
/// Eq. (17): the contact wrench (F, M) on the finger, M = r_C x F about the
/// sensor origin, fixes the line of action r = (F x M)/|F|^2 + lambda F. The
/// contact point is where that line meets the finger's surface. Unlike the
/// seed, which intersects the undeflected surface and then steps along F by
/// r_B - |F|/K (eq. 18), the point is taken on the *deflected* surface
/// x_H = dx - F_n/K(a), found by a fixed-point iteration on a, and the ball
/// centre is r_C + r_B x_H (the contact normal of linear beam theory). Both
/// agree for a frictionless normal contact; this form stays exact when
/// friction or the slope force tilt F away from x_H, because the line of
/// action always passes through the true contact point.
/// K(a) is the model's own FingerContactStiffness (one source of truth).
#include <Eigen/Core>

#include "model/physics/finger.h"

namespace dribble {

struct ContactLocation {
  bool valid = false;                                       ///< a pressing contact force was found
  Eigen::Vector3d contact_point = Eigen::Vector3d::Zero();  ///< r_C in the hand frame [m]
  Eigen::Vector3d ball_center = Eigen::Vector3d::Zero();    ///< r_B in the hand frame [m]
  double arc_length = 0.0;                                  ///< a = r_C,z - dz [m]
  double normal_force = 0.0;                                ///< F_n = -F . x_H [N]
  double deflection = 0.0;                                  ///< F_n / K(a) [m]
};

class ContactLocator {
 public:
  /// `flexural_rigidity`: the controller's E I (possibly mismatched).
  ContactLocator(const FingerParams& finger, double flexural_rigidity, double ball_radius);

  /// `force`, `moment`: the contact wrench on the finger in the hand frame,
  /// moment about the hand origin. Invalid when the force does not press the
  /// finger (F_n <= 0) or is parallel to the surface.
  ContactLocation Locate(const Eigen::Vector3d& force, const Eigen::Vector3d& moment) const;

 private:
  FingerParams finger_;
  double flexural_rigidity_;
  double ball_radius_;
};

}  // namespace dribble
