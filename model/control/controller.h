#pragma once
/// The blind-dribbling controller of seed Section III, as it would run on the
/// robot: one Step per sample with the wrist wrench and the robot's own hand
/// pose, returning the next set-points. Signal chain (seed Fig. 6):
///
///   wrench -> minus load weight and inertia (acceleration from the
///   disturbance observer, eqs. 14-16) -> PT2 -> contact point and ball centre
///   (eqs. 17-18) -> sliding-mode observer in contact / model prediction in
///   flight -> PT3 -> hand tracking (eq. 19) and PID tilts (eqs. 20-21).
///
/// Step depends only on the controller's state and the measurement, and
/// allocates no memory (all members are fixed-size).
#include <utility>

#include <Eigen/Core>

#include "model/control/ball_observer.h"
#include "model/control/contact_locator.h"
#include "model/control/controller_model.h"
#include "model/control/disturbance_observer.h"
#include "model/control/lag_filter.h"
#include "model/physics/hand.h"
#include "model/system/controller_params.h"
#include "model/system/state_layout.h"

namespace dribble {

/// What the robot measures at one sample.
struct ControllerMeasurement {
  double t = 0.0;                                    ///< [s]
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< wrist force, hand frame [N]
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  ///< about the hand origin, hand frame [N m]
  Eigen::Vector3d hand_position = Eigen::Vector3d::Zero();  ///< world [m] (joint encoders)
  Eigen::Vector3d hand_velocity = Eigen::Vector3d::Zero();  ///< world [m/s]
  Eigen::Vector3d hand_angles = Eigen::Vector3d::Zero();    ///< phi, beta, gamma [rad]
};

/// Set-points for the hand coordinates (HandCoordinate order: x, y [m],
/// phi, beta, gamma [rad]); the plant uses those its model has.
using ControllerCommand = Eigen::Matrix<double, kNumHandCoordinates, 1>;

/// Internal signals of the last step, for logs and plots.
struct ControllerSignals {
  /// PT2 of the measured wrench, load included (logs and plots only).
  Eigen::Matrix<double, 6, 1> filtered_wrench = Eigen::Matrix<double, 6, 1>::Zero();
  /// PT2 of the measured wrench minus the load's weight and inertia: the
  /// contact wrench that detects and locates the ball (eqs. 17-18).
  Eigen::Matrix<double, 6, 1> compensated_wrench = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Vector3d hand_acceleration_estimate = Eigen::Vector3d::Zero();
  bool in_contact = false;   ///< filtered normal force above contact_force_threshold
  bool locating = false;     ///< ... and above location_force_threshold: eq. (18) in use
  ContactLocation location;  ///< eqs. (17)-(18), hand frame
  Eigen::Vector3d measured_ball = Eigen::Vector3d::Zero();  ///< from eq. (18), world (in contact)
  Eigen::Vector3d ball_estimate = Eigen::Vector3d::Zero();  ///< observer, world
  Eigen::Vector3d ball_velocity_estimate = Eigen::Vector3d::Zero();
  Eigen::Vector3d filtered_ball_estimate = Eigen::Vector3d::Zero();  ///< after PT3
  double radial_distance = 0.0, azimuth = 0.0;  ///< d_B [m], phi_B [rad] of eq. (19)
};

class Controller {
 public:
  Controller(const ControllerParams& params, const ControllerPlantModel& plant);

  /// Starts the chain: filters empty (no contact), observer at the guess,
  /// disturbance observer on the measured hand velocity, integrators zero,
  /// held command = the hand's measured pose.
  void Reset(const ControllerMeasurement& first, const Eigen::Vector3d& ball_position_guess,
             const Eigen::Vector3d& ball_velocity_guess);
  /// One controller sample.
  const ControllerCommand& Step(const ControllerMeasurement& measurement);

  const ControllerCommand& command() const { return command_; }
  const ControllerSignals& signals() const { return signals_; }
  const ControllerParams& params() const { return params_; }

  /// Continuous state (filters, observers, integrators, held command), for
  /// the closed-loop return map. The observer's contact flag is discrete and
  /// kept apart.
  static constexpr int kStateSize = LagFilter<6, 2>::kStateSize + DisturbanceObserver::kStateSize +
                                    BallObserver::kStateSize + LagFilter<6, 3>::kStateSize + 2 +
                                    kNumHandCoordinates;
  void GetState(double* out) const;
  void SetState(const double* in);
  /// The observer's discrete mode (in contact, locating), for the return map.
  std::pair<bool, bool> mode() const { return {signals_.in_contact, signals_.locating}; }
  void set_mode(const std::pair<bool, bool>& mode) {
    signals_.in_contact = mode.first;
    signals_.locating = mode.second;
  }
  /// Names of the state entries (for reports), kStateSize of them.
  static const char* StateName(int index);

 private:
  // Nominal hand acceleration a_model of the disturbance observer.
  Eigen::Vector3d ModelHandAcceleration(const ControllerMeasurement& m) const;
  // The steps of one sample, in order (seed Section III):
  // load compensation and PT2 of the wrench (eqs. 15-17); returns the
  // compensated contact force before the PT2, in hand axes.
  Eigen::Vector3d CompensateWrench(const ControllerMeasurement& m, const Mat3<double>& rotation);
  // Contact detection and, well above the threshold, the wrench's ball location (eq. 18).
  void DetectContact();
  // The super-twisting observer and the PT3 on its estimate.
  void EstimateBall(const ControllerMeasurement& m, const Mat3<double>& rotation,
                    const Eigen::Vector3d& raw_contact_force, bool was_locating);
  // The hand's set-points from the filtered estimate (eqs. 19-21).
  const ControllerCommand& Command();
  // PID with conditional integration (anti-windup at max_tilt).
  double Pid(const PidGains& gains, double error, double error_rate, double* integral) const;

  ControllerParams params_;
  ControllerPlantModel plant_;
  HandTrajectory trajectory_;
  ContactLocator locator_;
  LagFilter<6, 2> wrench_filter_;  // PT2 on the load-compensated wrench
  // PT2 on the raw wrench for ControllerSignals::filtered_wrench only: no
  // control decision reads it, so it is not part of GetState.
  LagFilter<6, 2> display_filter_;
  DisturbanceObserver disturbance_observer_;
  BallObserver ball_observer_;
  LagFilter<6, 3> estimate_filter_;
  double radial_integral_ = 0.0, tangential_integral_ = 0.0;
  ControllerCommand command_ = ControllerCommand::Zero();
  ControllerSignals signals_;
};

}  // namespace dribble
