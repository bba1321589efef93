#include "model/control/controller.h"

#include <algorithm>
#include <cmath>

#include "model/physics/euler_sequence.h"

namespace dribble {

namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

SlidingModeGains GainsOf(const ControllerParams& p) {
  return {p.observer_gain_position, p.observer_gain_velocity, p.observer_boundary_layer,
          p.observer_lateral_factor};
}

}  // namespace

Controller::Controller(const ControllerParams& params, const ControllerPlantModel& plant)
    : params_(params),
      plant_(plant),
      trajectory_(plant.hand.trajectory, plant.base),
      locator_(plant.finger, plant.flexural_rigidity, plant.ball.radius),
      wrench_filter_(params.wrench_filter_time_constant, params.sample_time),
      display_filter_(params.wrench_filter_time_constant, params.sample_time),
      disturbance_observer_(params.disturbance_observer_time_constant, params.sample_time),
      ball_observer_(plant.ball, GainsOf(params), params.sample_time),
      estimate_filter_(params.estimate_filter_time_constant, params.sample_time) {}

void Controller::Reset(const ControllerMeasurement& first,
                       const Eigen::Vector3d& ball_position_guess,
                       const Eigen::Vector3d& ball_velocity_guess) {
  wrench_filter_.Reset(Vector6d::Zero());
  display_filter_.Reset(Vector6d::Zero());
  disturbance_observer_.Reset(first.hand_velocity);
  ball_observer_.Reset(ball_position_guess, ball_velocity_guess);
  Vector6d estimate;
  estimate << ball_position_guess, ball_velocity_guess;
  estimate_filter_.Reset(estimate);
  radial_integral_ = tangential_integral_ = 0.0;
  command_ << first.hand_position.x(), first.hand_position.y(), first.hand_angles;
  signals_ = ControllerSignals{};
  signals_.ball_estimate = ball_position_guess;
  signals_.filtered_ball_estimate = ball_position_guess;
}

Eigen::Vector3d Controller::ModelHandAcceleration(const ControllerMeasurement& m) const {
  // The hand model that is simulated: z follows the sine (through the
  // impedance law if the hand has one); x and y follow the servo toward the
  // held command. The contact force on an impedance hand is the disturbance.
  const HandPose<double> reference = trajectory_.Evaluate(m.t);
  Eigen::Vector3d a = reference.acceleration;
  const bool impedance = plant_.hand.model == HandModelType::kImpedance;
  for (int axis = 0; axis < 2; ++axis) {
    a[axis] = impedance ? 0.0
                        : ServoAcceleration(plant_.hand.servo, command_[axis],
                                            m.hand_position[axis], m.hand_velocity[axis]);
  }
  if (impedance) {
    a.z() =
        ImpedanceAcceleration(plant_.hand.impedance, reference.position.z(), reference.velocity.z(),
                              reference.acceleration.z(), m.hand_position.z(), m.hand_velocity.z());
  }
  return a;
}

double Controller::Pid(const PidGains& gains, double error, double error_rate,
                       double* integral) const {
  const double unclamped = gains.kp * error + gains.ki * *integral + gains.kd * error_rate;
  const double limit = params_.max_tilt;
  // Conditional integration: the integrator stops while the output is
  // saturated in the direction the error pushes (no wind-up).
  const bool saturated_same_way =
      std::abs(unclamped) >= limit && unclamped * error * gains.ki > 0.0;
  // Without an integral gain the integrator is not part of the controller
  // (left running it would be a neutral, multiplier-1 state of the loop).
  if (gains.ki != 0.0 && !saturated_same_way) *integral += params_.sample_time * error;
  return std::clamp(unclamped, -limit, limit);
}

const ControllerCommand& Controller::Step(const ControllerMeasurement& m) {
  const Mat3<double> rotation = HandRotation(Vec3<double>(m.hand_angles));
  const Eigen::Vector3d raw_contact_force = CompensateWrench(m, rotation);
  const bool was_locating = signals_.locating;
  DetectContact();
  EstimateBall(m, rotation, raw_contact_force, was_locating);
  return Command();
}

Eigen::Vector3d Controller::CompensateWrench(const ControllerMeasurement& m,
                                             const Mat3<double>& rotation) {
  ControllerSignals& s = signals_;
  Vector6d raw;
  raw << m.force, m.torque;
  s.filtered_wrench = display_filter_.Update(raw);  // logs only
  // Load weight and inertial force, with the observed hand acceleration.
  ControllerMeasurement ahead = m;
  ahead.t += params_.sample_time;
  s.hand_acceleration_estimate = disturbance_observer_.Update(
      m.hand_velocity, ModelHandAcceleration(m), ModelHandAcceleration(ahead));
  const Eigen::Vector3d gravity(0.0, 0.0, -plant_.ball.gravity);
  const Eigen::Vector3d load_force =
      params_.sensor.load_mass * (rotation.transpose() * (gravity - s.hand_acceleration_estimate));
  // The load is compensated before the PT2, not after it: the PT2 is linear,
  // so PT2(F) - PT2(F_L) = PT2(F - F_L), i.e. this is the estimate filtered
  // with the same PT2, in phase with the filtered wrench. Subtracting the
  // unfiltered F_L from PT2(F) left the PT2's lag of the load's inertial
  // force in the contact wrench, m_L A Omega^3 x lag, and its torque
  // c_L x that in M/F (eq. 17). The filter then holds the contact wrench
  // alone, which is zero in flight: its start at zero is exact.
  Vector6d compensated;
  compensated << m.force - load_force, m.torque - params_.sensor.load_center.cross(load_force);
  s.compensated_wrench = wrench_filter_.Update(compensated);
  return compensated.head<3>();
}

void Controller::DetectContact() {
  ControllerSignals& s = signals_;
  const Eigen::Vector3d contact_force = s.compensated_wrench.head<3>();
  // Hand contact when the finger is pressed harder than the threshold; the
  // wrench locates the ball only well above it.
  const double normal_force = -contact_force.x();
  s.in_contact = normal_force > params_.contact_force_threshold;
  s.locating = false;
  if (normal_force > params_.location_force_threshold) {
    s.location = locator_.Locate(contact_force, s.compensated_wrench.tail<3>());
    s.locating = s.location.valid;
  }
}

void Controller::EstimateBall(const ControllerMeasurement& m, const Mat3<double>& rotation,
                              const Eigen::Vector3d& raw_contact_force, bool was_locating) {
  ControllerSignals& s = signals_;
  // The observer's dynamics take the unfiltered (compensated) force: the
  // PT2's lag would otherwise add an impulse F(t) * 2 tau at every lift-off,
  // which becomes a velocity error of the whole flight; its white noise only
  // random-walks the velocity by sigma T sqrt(n) / m (mm/s).
  const Eigen::Vector3d force_on_ball =
      s.in_contact ? Eigen::Vector3d(-(rotation * raw_contact_force)) : Eigen::Vector3d::Zero();
  if (s.locating) {
    s.measured_ball = m.hand_position + rotation * s.location.ball_center;
    // When the wrench first locates the ball, the observer restarts there
    // (keeping its predicted velocity), so the sliding mode starts inside
    // its boundary layer instead of spending the short contact on a large
    // flight-prediction error.
    if (!was_locating) ball_observer_.Reset(s.measured_ball, ball_observer_.velocity());
  }
  // The estimate at this sample is the observer's state before it advances.
  s.ball_estimate = ball_observer_.position();
  s.ball_velocity_estimate = ball_observer_.velocity();
  if (s.locating) {
    ball_observer_.UpdateInContact(s.measured_ball, force_on_ball);
  } else if (s.in_contact) {
    ball_observer_.PropagateInContact(force_on_ball);
  } else {
    ball_observer_.Predict();
  }
  Vector6d estimate;
  estimate << s.ball_estimate, s.ball_velocity_estimate;
  s.filtered_ball_estimate = estimate_filter_.Update(estimate).head<3>();
}

const ControllerCommand& Controller::Command() {
  ControllerSignals& s = signals_;
  // Eq. (19): cylindrical coordinates of the ball about the nominal hand
  // origin (phi from +y_W toward -x_W, the sense of the yaw phi).
  const Vector6d& filtered = estimate_filter_.output();
  const Eigen::Vector2d rel = filtered.head<2>() - plant_.base;
  const Eigen::Vector2d rel_velocity = filtered.segment<2>(3);
  const double d = std::max(rel.norm(), 1e-9);
  const double phi = std::atan2(-rel.x(), rel.y());
  const double d_rate = rel.dot(rel_velocity) / d;
  const double phi_rate = (rel.x() * rel_velocity.y() - rel.y() * rel_velocity.x()) / (d * d);
  s.radial_distance = d;
  s.azimuth = phi;
  const Eigen::Vector2d rel_desired = params_.setpoint - plant_.base;
  const double d_desired = rel_desired.norm();
  const double phi_desired = std::atan2(-rel_desired.x(), rel_desired.y());

  ControllerCommand& u = command_;
  if (s.in_contact) {
    // Eq. (19) is applied in flight only: moving the hand under a ball that
    // sits on the finger drags it along by friction (the estimate's
    // correction at touch-down would become a lateral kick). The lateral
    // set-points are held through the contact.
  } else if (params_.track_ball) {
    const double reach = d - plant_.finger_offset;
    u[kHandX] = plant_.base.x() - reach * std::sin(phi);
    u[kHandY] = plant_.base.y() + reach * std::cos(phi);
    u[kHandPhi] = plant_.dof == 6 ? phi : 0.0;
  } else {
    u[kHandX] = plant_.base.x();
    u[kHandY] = plant_.base.y();
    u[kHandPhi] = 0.0;
  }
  // Eqs. (20)-(21). Signs (docs/controller.md section 10.6): beta < 0 tilts the normal toward
  // +z_H and pushes the ball outward (larger d); gamma > 0 pushes it toward
  // larger phi. With positive gains both terms restore.
  u[kHandBeta] = -Pid(params_.radial, d_desired - d, -d_rate, &radial_integral_);
  u[kHandGamma] = plant_.dof == 6
                      ? Pid(params_.tangential, phi_desired - phi, -phi_rate, &tangential_integral_)
                      : 0.0;
  return u;
}

void Controller::GetState(double* out) const {
  wrench_filter_.GetState(out);
  out += LagFilter<6, 2>::kStateSize;
  disturbance_observer_.GetState(out);
  out += DisturbanceObserver::kStateSize;
  ball_observer_.GetState(out);
  out += BallObserver::kStateSize;
  estimate_filter_.GetState(out);
  out += LagFilter<6, 3>::kStateSize;
  out[0] = radial_integral_;
  out[1] = tangential_integral_;
  Eigen::Map<ControllerCommand>(out + 2) = command_;
}

void Controller::SetState(const double* in) {
  wrench_filter_.SetState(in);
  in += LagFilter<6, 2>::kStateSize;
  disturbance_observer_.SetState(in);
  in += DisturbanceObserver::kStateSize;
  ball_observer_.SetState(in);
  in += BallObserver::kStateSize;
  estimate_filter_.SetState(in);
  in += LagFilter<6, 3>::kStateSize;
  // An integrator without gain is not a state of the controller: it stays 0.
  radial_integral_ = params_.radial.ki != 0.0 ? in[0] : 0.0;
  tangential_integral_ = params_.tangential.ki != 0.0 ? in[1] : 0.0;
  command_ = Eigen::Map<const ControllerCommand>(in + 2);
}

const char* Controller::StateName(int index) {
  static const char* const names[kStateSize] = {
      // PT2 stages, column-major: stage 1 (fx fy fz mx my mz), stage 2
      "pt2_1_fx",
      "pt2_1_fy",
      "pt2_1_fz",
      "pt2_1_mx",
      "pt2_1_my",
      "pt2_1_mz",
      "pt2_2_fx",
      "pt2_2_fy",
      "pt2_2_fz",
      "pt2_2_mx",
      "pt2_2_my",
      "pt2_2_mz",
      "dob_vx",
      "dob_vy",
      "dob_vz",
      "obs_x",
      "obs_y",
      "obs_z",
      "obs_vx",
      "obs_vy",
      "obs_vz",
      "pt3_1_x",
      "pt3_1_y",
      "pt3_1_z",
      "pt3_1_vx",
      "pt3_1_vy",
      "pt3_1_vz",
      "pt3_2_x",
      "pt3_2_y",
      "pt3_2_z",
      "pt3_2_vx",
      "pt3_2_vy",
      "pt3_2_vz",
      "pt3_3_x",
      "pt3_3_y",
      "pt3_3_z",
      "pt3_3_vx",
      "pt3_3_vy",
      "pt3_3_vz",
      "pid_radial_integral",
      "pid_tangential_integral",
      "held_x",
      "held_y",
      "held_phi",
      "held_beta",
      "held_gamma"};
  return index >= 0 && index < kStateSize ? names[index] : "?";
}

}  // namespace dribble
