#pragma once
/// Parameters of the closed loop of the seed's Section III: the wrist
/// force/torque sensor (plant side), the signal chain and observer, the
/// controller, and the controller's own (possibly mismatched) model of the
/// plant. Constant once validated; field names as in the study's
/// "model.controller" object.
#include <cstdint>

#include <Eigen/Core>

#include "model/core/validation.h"

namespace dribble {

/// The wrist force/torque sensor. Its frame is the hand frame H (origin at the
/// hand origin, axes x_H, y_H, z_H).
struct WristSensorParams {
  /// Mass between the sensor and the contact [kg] (flange, clamp, strip):
  /// its weight and inertial force are in every measurement. >= 0
  double load_mass = 0.35;
  /// Centre of mass of that load in the hand frame [m].
  Eigen::Vector3d load_center{0.0, 0.0, 0.05};
  double force_noise = 0.0;   ///< standard deviation of white noise per force component [N], >= 0
  double torque_noise = 0.0;  ///< per torque component [N m], >= 0
  Eigen::Vector3d force_bias{0.0, 0.0, 0.0};   ///< constant offset [N]
  Eigen::Vector3d torque_bias{0.0, 0.0, 0.0};  ///< [N m]
  std::uint64_t seed = 1;                      ///< of the noise generator (runs are reproducible)
};

/// PID gains of seed eqs. (20)-(21).
struct PidGains {
  double kp = 0.0;  ///< [rad per unit error]
  double ki = 0.0;  ///< [rad per unit error and second]
  double kd = 0.0;  ///< [rad per unit error rate, i.e. rad s per unit]
};

/// The controller's model of the plant, as factors on the true parameters
/// (1 = exact): the mismatch studies of issue 5.
struct ControllerModelMismatch {
  double finger_stiffness_factor = 1.0;  ///< on E I, hence on K(a) in eq. (18), > 0
  double ball_mass_factor = 1.0;         ///< on the ball mass of the observer, > 0
  /// On the floor's coefficient of restitution at `reference_impact_speed`
  /// (the flight predictor's floor damping is recalibrated to it), > 0, and
  /// the product with the true restitution must stay <= 1.
  double restitution_factor = 1.0;
  double reference_impact_speed = 5.0;  ///< [m/s], > 0
};

struct ControllerParams {
  bool enabled = false;       ///< closed loop on (else the hand follows its trajectory open loop)
  double sample_time = 1e-3;  ///< controller period [s] (1 kHz); the hand period must be a multiple
  WristSensorParams sensor;
  /// PT2 on the wrench: two equal first-order lags of this time constant [s], > 0.
  double wrench_filter_time_constant = 0.5e-3;
  /// PT3 on the ball estimate: three equal lags [s], > 0.
  double estimate_filter_time_constant = 1e-3;
  /// Time constant of the velocity disturbance observer, eq. (15): 1/K_O in
  /// mass-normalised form [s], >= sample_time / 2 for a stable discretisation.
  double disturbance_observer_time_constant = 5e-3;
  /// Filtered contact normal force above which the ball observer treats the
  /// ball as in contact [N], > 0.
  double contact_force_threshold = 3.0;
  /// The contact point of eq. (17) is a ratio M/F: at small forces the
  /// sensor's residual torque errors move it by millimetres. Below this
  /// filtered normal force [N] (>= contact_force_threshold) the observer in
  /// contact integrates the measured force without a position correction.
  double location_force_threshold = 20.0;
  /// Super-twisting sliding-mode observer in contact:
  ///   p' = v + l1 e/(|e|+eps)^(1/2),  v' = a + l2 e/(|e|+eps)
  /// (e = measured - estimated position; eps: boundary layer).
  double observer_gain_position = 25.0;   ///< l1 [m^(1/2)/s], > 0
  double observer_gain_velocity = 300.0;  ///< l2 [m/s^2], > 0
  double observer_boundary_layer = 1e-3;  ///< eps [m], > 0
  /// Factor on l1 and l2 for the horizontal axes (0, 1]: the lateral
  /// position from M/F is noisier and its velocity nearly constant in contact.
  double observer_lateral_factor = 0.1;
  /// The observer starts this far from the true initial ball position [m]
  /// (a blind robot's guess; zero velocity error).
  Eigen::Vector3d initial_estimate_offset{0.0, 0.0, 0.0};
  /// Desired ball position (x, y) in the world [m].
  Eigen::Vector2d setpoint{0.0, 0.0};
  /// Hand tracks the estimate, eq. (19). Off: the hand stays at its nominal
  /// lateral place and yaw.
  bool track_ball = true;
  PidGains radial;         ///< beta from the radial error d_des - d_B [m], eq. (20)
  PidGains tangential;     ///< gamma from the azimuth error phi_des - phi_B [rad], eq. (21)
  double max_tilt = 0.15;  ///< |beta|, |gamma| limit [rad], > 0 (integrators stop at it)
  ControllerModelMismatch model;
};

/// Checks every field; `path` is the study path of the object.
ValidationReport Validate(const ControllerParams& controller);
/// The physical range of each number, by its path in the study's
/// controller object ("sample_time", "sensor.load_center[2]", ...).
std::vector<Field<ControllerParams>> ControllerFields();

}  // namespace dribble
