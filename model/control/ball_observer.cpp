#include "model/control/ball_observer.h"

#include <algorithm>
#include <cmath>

namespace dribble {

BallObserver::BallObserver(const BallObserverModel& model, const SlidingModeGains& gains,
                           double sample_time)
    : model_(model), gains_(gains), sample_time_(sample_time) {}

void BallObserver::Reset(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity) {
  position_ = position;
  velocity_ = velocity;
}

void BallObserver::UpdateInContact(const Eigen::Vector3d& measured_position,
                                   const Eigen::Vector3d& contact_force_on_ball) {
  const double eps = gains_.boundary_layer;
  Eigen::Vector3d acceleration = contact_force_on_ball / model_.mass;
  acceleration.z() -= model_.gravity;
  Eigen::Vector3d position_rate, velocity_rate;
  for (int i = 0; i < 3; ++i) {
    const double e = measured_position[i] - position_[i];
    const double factor = i < 2 ? gains_.lateral_factor : 1.0;
    // Smooth stand-ins for |e|^(1/2) sign(e) and sign(e) (boundary layer eps).
    position_rate[i] = velocity_[i] + factor * gains_.position * e / std::sqrt(std::abs(e) + eps);
    velocity_rate[i] = acceleration[i] + factor * gains_.velocity * e / (std::abs(e) + eps);
  }
  // The measured acceleration over the sample enters the position exactly
  // (a h^2 / 2): at 250 m/s^2 that term is 0.1 mm per sample, and without it
  // the corrections would have to carry a velocity bias through the contact.
  position_ += sample_time_ * position_rate + 0.5 * sample_time_ * sample_time_ * acceleration;
  velocity_ += sample_time_ * velocity_rate;
}

void BallObserver::PropagateInContact(const Eigen::Vector3d& contact_force_on_ball) {
  Eigen::Vector3d acceleration = contact_force_on_ball / model_.mass;
  acceleration.z() -= model_.gravity;
  position_ += sample_time_ * velocity_ + 0.5 * sample_time_ * sample_time_ * acceleration;
  velocity_ += sample_time_ * acceleration;
}

double BallObserver::VerticalAcceleration(double z, double vz) const {
  double a = -model_.gravity;
  const double penetration = model_.radius - z;
  if (penetration > 0.0) {
    // The floor pushes only (the plant's lift-off rule: the force vanishes).
    a += std::max(0.0, UnclippedNormalForce(model_.floor, penetration, -vz)) / model_.mass;
  }
  return a;
}

void BallObserver::Predict() {
  const double h = sample_time_;
  const double g = model_.gravity;
  position_.x() += h * velocity_.x();
  position_.y() += h * velocity_.y();
  double z = position_.z(), vz = velocity_.z();
  // Lowest height reachable in this sample without the floor: if the ball
  // stays above the floor it flies a parabola, exactly.
  const double reach = z - model_.radius + std::min(0.0, vz) * h - 0.5 * g * h * h;
  if (z > model_.radius && reach > 0.0) {
    position_.z() = z + vz * h - 0.5 * g * h * h;
    velocity_.z() = vz - g * h;
    return;
  }
  // Floor contact in the sample: RK4 on (z, vz) with substeps much shorter
  // than the contact period pi sqrt(m/K) (about 12 ms for the default floor).
  if (z > model_.radius && z + vz * h - 0.5 * g * h * h <= model_.radius) {
    const double mr2 = model_.mass * model_.radius * model_.radius;
    const double rolling = mr2 / (mr2 + model_.inertia);
    position_.x() += h * velocity_.x() * (rolling - 1.0) * 0.5;
    position_.y() += h * velocity_.y() * (rolling - 1.0) * 0.5;
    velocity_.x() *= rolling;
    velocity_.y() *= rolling;
  }
  constexpr int kSubsteps = 16;
  const double dt = h / kSubsteps;
  for (int k = 0; k < kSubsteps; ++k) {
    const double k1z = vz, k1v = VerticalAcceleration(z, vz);
    const double k2z = vz + 0.5 * dt * k1v, k2v = VerticalAcceleration(z + 0.5 * dt * k1z, k2z);
    const double k3z = vz + 0.5 * dt * k2v, k3v = VerticalAcceleration(z + 0.5 * dt * k2z, k3z);
    const double k4z = vz + dt * k3v, k4v = VerticalAcceleration(z + dt * k3z, k4z);
    z += dt / 6.0 * (k1z + 2.0 * k2z + 2.0 * k3z + k4z);
    vz += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  }
  position_.z() = z;
  velocity_.z() = vz;
}

void BallObserver::GetState(double* out) const {
  Eigen::Map<Eigen::Vector3d>{out} = position_;
  Eigen::Map<Eigen::Vector3d>(out + 3) = velocity_;
}

void BallObserver::SetState(const double* in) {
  position_ = Eigen::Map<const Eigen::Vector3d>(in);
  velocity_ = Eigen::Map<const Eigen::Vector3d>(in + 3);
}

}  // namespace dribble
