#pragma once
/// The hand: the pose of the hand frame H from a periodic trajectory, and the
/// hand model that turns the commanded pose into the actual one (`ideal`:
/// exact tracking; `impedance`: a Cartesian impedance on a hand mass).
#include <memory>
#include <string>
#include <vector>

#include "model/core/enum_names.h"
#include "model/core/scalar.h"
#include "model/core/validation.h"
#include "model/physics/euler_sequence.h"
#include "model/physics/periodic_spline.h"

namespace dribble {

enum class TrajectoryType { kSine, kCsv };
enum class HandModelType { kIdeal, kImpedance };
inline constexpr EnumName<TrajectoryType> kTrajectoryTypeNames[] = {
    {TrajectoryType::kSine, "sine"},
    {TrajectoryType::kCsv, "csv"},
};
inline constexpr EnumName<HandModelType> kHandModelTypeNames[] = {
    {HandModelType::kIdeal, "ideal"},
    {HandModelType::kImpedance, "impedance"},
};
inline std::string ToString(TrajectoryType type) { return NameOf(kTrajectoryTypeNames, type); }
inline std::string ToString(HandModelType type) { return NameOf(kHandModelTypeNames, type); }

/// z_H(t) = center + amplitude sin(2 pi t / period + phase) (the seed's z0, A, T).
struct SineTrajectory {
  double center = 0.85;     ///< z0 [m], height of the hand frame origin
  double amplitude = 0.10;  ///< A [m], >= 0
  double period = 0.45;     ///< T [s], > 0
  double phase = 0.0;       ///< phi0 [rad]
};

/// A measured periodic trajectory (e.g. Vicon): samples of time [s], hand
/// origin position [m] in the world and optionally the Euler angles
/// (phi, beta, gamma) [rad] of the sequence of Fig. 3. Interpolated by periodic
/// cubic splines; the last sample must repeat the first.
struct CsvTrajectory {
  std::string path;  ///< file it was read from (for reports)
  std::vector<double> time;
  std::vector<Eigen::Vector3d> position;
  std::vector<Eigen::Vector3d> angles;  ///< empty: nominal orientation
};

struct TrajectoryParams {
  TrajectoryType type = TrajectoryType::kSine;
  SineTrajectory sine;
  CsvTrajectory csv;
};

struct ImpedanceParams {
  double mass = 2.0;          ///< moving hand mass [kg], > 0
  double stiffness = 4000.0;  ///< Cartesian translational stiffness [N/m], > 0 (iiwa <= 5000)
  double damping = 120.0;     ///< [N s/m], >= 0
  /// Feed the commanded acceleration forward (m a_cmd), so the hand tracks
  /// exactly when nothing pushes on it.
  bool acceleration_feedforward = true;
};

/// The robot's position loop for the coordinates a closed-loop controller
/// commands (lateral x, y and the angles phi, beta, gamma): each follows its
/// zero-order-held set-point u as q'' = w^2 (u - q) - 2 zeta w q'. It keeps
/// the hand pose continuous (C1) across the controller's sample instants.
struct ServoParams {
  double frequency = 20.0;  ///< natural frequency w / 2 pi [Hz], > 0
  double damping = 1.0;     ///< zeta [-], > 0 (1: critically damped)
};

/// Servo acceleration toward the held set-point u.
template <class T>
T ServoAcceleration(const ServoParams& servo, const T& setpoint, const T& q, const T& q_dot) {
  const double w = 2.0 * M_PI * servo.frequency;
  return w * w * (setpoint - q) - 2.0 * servo.damping * w * q_dot;
}

/// Acceleration the impedance law gives a hand mass that nothing pushes on,
/// per axis (the contact force is what a disturbance observer must find).
template <class T>
T ImpedanceAcceleration(const ImpedanceParams& imp, const T& command_position,
                        const T& command_velocity, const T& command_acceleration, const T& position,
                        const T& velocity) {
  T a = (imp.stiffness * (command_position - position) +
         imp.damping * (command_velocity - velocity)) /
        imp.mass;
  if (imp.acceleration_feedforward) a += command_acceleration;
  return a;
}

struct HandParams {
  HandModelType model = HandModelType::kIdeal;
  TrajectoryParams trajectory;
  ImpedanceParams impedance;
  ServoParams servo;
};

ValidationReport Validate(const HandParams& hand);
/// The physical range of each field, by its path in the study's hand
/// object ("trajectory.period", "servo.frequency", "impedance.mass").
std::vector<Field<HandParams>> HandFields();

/// Pose and motion of the hand frame at one instant (world frame).
template <class T>
struct HandPose {
  Vec3<T> position, velocity, acceleration;  ///< origin of H [m], [m/s], [m/s^2]
  Mat3<T> rotation;                          ///< H -> W
  Vec3<T> angular_velocity;                  ///< [rad/s], world axes
};

/// Evaluates a trajectory with its splines built once. Constant after
/// construction; safe to share between threads.
class HandTrajectory {
 public:
  /// `lateral_origin` is the (x, y) of the hand origin for a sine trajectory.
  HandTrajectory(const TrajectoryParams& params, const Eigen::Vector2d& lateral_origin);

  double period() const;
  /// Whether the orientation is the nominal one at all times (a sine, or a
  /// CSV trajectory without angles).
  bool fixed_orientation() const { return angle_splines_.empty(); }

  /// Commanded pose at time t (t may be a Dual number, for d/dt).
  template <class T>
  HandPose<T> Evaluate(const T& t) const;

 private:
  TrajectoryParams params_;
  Eigen::Vector2d lateral_origin_;
  std::vector<PeriodicCubicSpline> position_splines_;  // x, y, z (csv)
  std::vector<PeriodicCubicSpline> angle_splines_;     // phi, beta, gamma (csv, optional)
};

template <class T>
HandPose<T> HandTrajectory::Evaluate(const T& t) const {
  using std::cos;
  using std::sin;
  HandPose<T> pose;
  Vec3<T> angles = Vec3<T>::Zero(), rates = Vec3<T>::Zero();
  if (params_.type == TrajectoryType::kSine) {
    const SineTrajectory& s = params_.sine;
    const double omega = 2.0 * M_PI / s.period;
    const T arg = omega * t + s.phase;
    pose.position =
        Vec3<T>(T(lateral_origin_.x()), T(lateral_origin_.y()), s.center + s.amplitude * sin(arg));
    pose.velocity = Vec3<T>(T(0), T(0), s.amplitude * omega * cos(arg));
    pose.acceleration = Vec3<T>(T(0), T(0), -s.amplitude * omega * omega * sin(arg));
  } else {
    for (int i = 0; i < 3; ++i) {
      position_splines_[i].Evaluate(t, &pose.position[i], &pose.velocity[i], &pose.acceleration[i]);
    }
    if (!angle_splines_.empty()) {
      T second;
      for (int i = 0; i < 3; ++i) angle_splines_[i].Evaluate(t, &angles[i], &rates[i], &second);
    }
  }
  if (angle_splines_.empty()) {
    // Fixed orientation: skip the trigonometry of the Euler sequence (it is
    // a sizeable part of a 1-DoF right-hand side).
    pose.rotation = NominalHandRotation<T>();
    pose.angular_velocity = Vec3<T>::Zero();
  } else {
    pose.rotation = HandRotation(angles);
    pose.angular_velocity = HandAngularVelocity(angles, rates);
  }
  return pose;
}

}  // namespace dribble
