#pragma once
/// The sampled closed loop: at every sample instant the wrist sensor
/// measures the plant, the controller steps, and its command becomes the
/// held set-points of the hand servo in the plant state (zero-order hold).
/// Owns the controller and the sensor; one per simulation thread.
#include <vector>

#include "model/control/controller.h"
#include "model/control/wrist_sensor.h"
#include "model/simulation/sampled_system.h"

namespace dribble {

/// One controller sample, for controller.csv and the tests.
struct ControllerSample {
  double t = 0.0;
  Eigen::Vector3d true_ball = Eigen::Vector3d::Zero();  ///< world [m]
  Eigen::Vector3d true_ball_velocity = Eigen::Vector3d::Zero();
  ContactWrench true_contact;  ///< hand frame, noise- and load-free
  ControllerMeasurement measurement;
  ControllerSignals signals;
  ControllerCommand command = ControllerCommand::Zero();
};

class ClosedLoop final : public SampledSystem {
 public:
  explicit ClosedLoop(const DribbleModel& model);
  ClosedLoop(DribbleModel&&) = delete;  // keeps a reference: no temporaries

  double sample_time() const override { return controller_.params().sample_time; }
  void Sample(double t, const ContactMode& mode, std::vector<double>* x) override;

  /// Starts the controller for the plant state x at t: the observer guesses
  /// the true ball plus controller.initial_estimate_offset, at rest relative
  /// to nothing (the true velocity: the robot released the ball), and the
  /// noise sequence restarts.
  void Reset(double t, const std::vector<double>& x, const ContactMode& mode);

  Controller& controller() { return controller_; }
  const Controller& controller() const { return controller_; }
  WristSensor& sensor() { return sensor_; }
  /// Appends every sample to `log` (nullable, not owned).
  void set_log(std::vector<ControllerSample>* log) { log_ = log; }

 private:
  const DribbleModel& model_;
  Controller controller_;
  WristSensor sensor_;
  std::vector<ControllerSample>* log_ = nullptr;
};

}  // namespace dribble
