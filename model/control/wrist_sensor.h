#pragma once
/// The wrist force/torque sensor of the plant (seed Section III-A): what it
/// measures at a sample instant, in the hand frame H, about the hand origin:
///
///   F = -F_c + m_L R^T (g - a_H) + bias + noise
///   M = r_C x (-F_c) + c_L x m_L R^T (g - a_H) + bias + noise
///
/// F_c: the finger's whole contact force on the ball (normal, slope and
/// friction), acting on the finger at the contact point r_C = r_B - r x_H;
/// m_L, c_L: mass and centre of the load between sensor and finger; a_H:
/// acceleration of the hand origin (its rotational acceleration is not
/// modelled, nor in the controller's compensation). Noise is white Gaussian,
/// from a seeded generator. Also reports the robot's own hand pose.
#include <random>

#include "model/control/controller.h"
#include "model/system/contact_mode.h"
#include "model/system/dribble_model.h"

namespace dribble {

/// The noise-free contact part of a measurement, hand frame.
struct ContactWrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();          ///< -F_c on the finger [N]
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();         ///< r_C x force [N m]
  Eigen::Vector3d contact_point = Eigen::Vector3d::Zero();  ///< r_C [m]
};

class WristSensor {
 public:
  explicit WristSensor(const DribbleModel& model);
  WristSensor(DribbleModel&&) = delete;  // keeps a reference: no temporaries

  /// Measurement at time t of plant state x in `mode`; draws noise.
  ControllerMeasurement Measure(double t, const ContactMode& mode, const double* x);
  /// The contact wrench alone (for logs and the locator's tests).
  ContactWrench Contact(double t, const ContactMode& mode, const double* x) const;
  /// Restarts the noise sequence (a return map evaluates every period with
  /// the same realisation, so that it is a deterministic function).
  void Reseed() { generator_.seed(params_.seed); }

 private:
  const DribbleModel& model_;
  WristSensorParams params_;
  std::mt19937_64 generator_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace dribble
