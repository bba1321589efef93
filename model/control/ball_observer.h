#pragma once
/// The hybrid ball observer of seed Section III-A, in the world frame:
///  - in hand contact, a super-twisting sliding-mode observer [16] driven by
///    the ball centre from eqs. (17)-(18) and the measured contact force,
///      p' = v + l1 e/(|e|+eps)^(1/2),   v' = g + F/m + l2 e/(|e|+eps),
///    with a boundary layer eps instead of sign(e), so the sampled observer
///    does not chatter and the closed-loop return map stays differentiable;
///  - out of hand contact, prediction with the model's flight dynamics:
///    gravity and the floor's own normal contact law (the controller's copy,
///    possibly mismatched), integrated by RK4 through a floor contact, in
///    closed form (a parabola) when the floor cannot be reached in the sample.
/// Lateral floor friction: the ball is taken to arrive without spin and to
/// leave the floor rolling (the high-friction limit of the LuGre floor), so
/// each bounce scales the lateral velocity by m r^2 / (m r^2 + I) (0.61 for
/// the default ball); the real spin left by the finger is not observed, and
/// the next hand contact corrects what this misses.
#include <Eigen/Core>

#include "model/physics/normal_contact.h"

namespace dribble {

struct BallObserverModel {
  double mass = 0.6;          ///< the controller's ball mass [kg]
  double radius = 0.1194;     ///< [m]
  double gravity = 9.81;      ///< [m/s^2]
  double inertia = 5.5e-3;    ///< [kg m^2], for the floor's effect on the lateral velocity
  NormalContactParams floor;  ///< the controller's floor law
};

struct SlidingModeGains {
  double position = 25.0;        ///< l1 [m^(1/2)/s]
  double velocity = 300.0;       ///< l2 [m/s^2]
  double boundary_layer = 1e-3;  ///< eps [m]
  /// Factor on l1, l2 for the horizontal axes. The lateral position comes
  /// from the ratio M/F (torque noise / F per sample) and the lateral
  /// velocity hardly changes in a contact, so its gains are lower than the
  /// vertical ones, where the deflection F_n/K is nearly noise-free.
  double lateral_factor = 0.1;
};

class BallObserver {
 public:
  BallObserver() = default;
  BallObserver(const BallObserverModel& model, const SlidingModeGains& gains, double sample_time);

  void Reset(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity);
  /// One sample in contact: `measured_position` from eqs. (17)-(18) and the
  /// contact force on the ball (world); advances the estimate by one sample.
  void UpdateInContact(const Eigen::Vector3d& measured_position,
                       const Eigen::Vector3d& contact_force_on_ball);
  /// One sample in contact without a usable position (small force): the
  /// measured contact force and gravity only.
  void PropagateInContact(const Eigen::Vector3d& contact_force_on_ball);
  /// One sample of prediction (no hand contact).
  void Predict();

  const Eigen::Vector3d& position() const { return position_; }
  const Eigen::Vector3d& velocity() const { return velocity_; }

  static constexpr int kStateSize = 6;
  void GetState(double* out) const;
  void SetState(const double* in);

 private:
  // Vertical acceleration from gravity and the floor law at (z, vz).
  double VerticalAcceleration(double z, double vz) const;

  BallObserverModel model_;
  SlidingModeGains gains_;
  double sample_time_ = 1e-3;
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
};

}  // namespace dribble
