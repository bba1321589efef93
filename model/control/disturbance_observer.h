#pragma once
/// Velocity disturbance observer of seed eqs. (14)-(16), after Haddadin, for
/// the hand as it is simulated: a Cartesian point whose nominal acceleration
/// a_model is known to the controller (the sine's commanded acceleration, the
/// impedance law without the contact force). Mass-normalised form of eq. (15):
///
///   v_hat' = a_model + (v - v_hat) / tau,     a_hat = v_hat'
///
/// (K_O = M / tau). The unknown part d = a - a_model (the contact force on an
/// impedance hand, servo dynamics not in a_model) is recovered as
/// (v - v_hat)/tau with a first-order lag of time constant tau; a_hat is the
/// acceleration used to remove the load's inertial force from the wrench.
/// Forward Euler at the controller rate (error factor 1 - T/tau per sample).
#include <Eigen/Core>

namespace dribble {

class DisturbanceObserver {
 public:
  DisturbanceObserver() = default;
  DisturbanceObserver(double time_constant, double sample_time)
      : gain_(1.0 / time_constant), sample_time_(sample_time) {}

  /// Starts on the measured velocity with no disturbance estimate.
  void Reset(const Eigen::Vector3d& measured_velocity) { velocity_estimate_ = measured_velocity; }
  /// One sample: measured velocity v_k, model acceleration a_model at t_k and
  /// at t_k+1 (the controller knows its trajectory ahead). Returns a_hat,k.
  /// The estimate is propagated with the trapezoidal mean of a_model: with
  /// a_model,k alone its lag, a_model' T / 2 (0.14 m/s^2 for the default
  /// sine), would stay in a_hat and, through the load's inertial force, bias
  /// the contact point of eq. (17) at small contact forces.
  const Eigen::Vector3d& Update(const Eigen::Vector3d& measured_velocity,
                                const Eigen::Vector3d& model_acceleration,
                                const Eigen::Vector3d& next_model_acceleration) {
    const Eigen::Vector3d correction = gain_ * (measured_velocity - velocity_estimate_);
    acceleration_estimate_ = model_acceleration + correction;
    velocity_estimate_ +=
        sample_time_ * (0.5 * (model_acceleration + next_model_acceleration) + correction);
    return acceleration_estimate_;
  }
  const Eigen::Vector3d& Update(const Eigen::Vector3d& measured_velocity,
                                const Eigen::Vector3d& model_acceleration) {
    return Update(measured_velocity, model_acceleration, model_acceleration);
  }

  static constexpr int kStateSize = 3;
  void GetState(double* out) const { Eigen::Map<Eigen::Vector3d>{out} = velocity_estimate_; }
  void SetState(const double* in) { velocity_estimate_ = Eigen::Map<const Eigen::Vector3d>(in); }

 private:
  double gain_ = 0.0;         // 1 / tau [1/s]
  double sample_time_ = 0.0;  // [s]
  Eigen::Vector3d velocity_estimate_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_estimate_ = Eigen::Vector3d::Zero();
};

}  // namespace dribble
