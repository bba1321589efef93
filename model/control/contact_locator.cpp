#include "model/control/contact_locator.h"

#include <algorithm>
#include <cmath>

namespace dribble {

ContactLocator::ContactLocator(const FingerParams& finger, double flexural_rigidity,
                               double ball_radius)
    : finger_(finger), flexural_rigidity_(flexural_rigidity), ball_radius_(ball_radius) {}

ContactLocation ContactLocator::Locate(const Eigen::Vector3d& force,
                                       const Eigen::Vector3d& moment) const {
  ContactLocation out;
  const double normal_force = -force.x();  // the ball pushes the finger toward -x_H
  const double force_norm2 = force.squaredNorm();
  if (!(normal_force > 0.0) || force_norm2 <= 0.0) return out;
  // Point of the line of action closest to the origin (eq. 17 solved).
  const Eigen::Vector3d closest = force.cross(moment) / force_norm2;
  // Fixed point on the surface height: x_s = dx - F_n / K(a(x_s)). K varies
  // slowly with a, so a few iterations reach machine precision.
  double surface = finger_.mount_dx;
  Eigen::Vector3d point = closest;
  double a = 0.0, deflection = 0.0;
  for (int iteration = 0; iteration < 50; ++iteration) {
    const double lambda = (surface - closest.x()) / force.x();
    point = closest + lambda * force;
    a = point.z() - finger_.mount_dz;
    // The stiffness is evaluated on the strip (a clamped to its extent) so
    // a noisy wrench near the clamp cannot blow K up.
    const double a_on_strip = std::clamp(a, std::max(finger_.clamp_margin, 1e-6), finger_.length);
    deflection = normal_force / FingerContactStiffness(finger_, flexural_rigidity_, a_on_strip);
    const double next = finger_.mount_dx - deflection;
    if (std::abs(next - surface) <= 1e-15 * std::max(1.0, std::abs(next))) {
      surface = next;
      break;
    }
    surface = next;
  }
  const double lambda = (surface - closest.x()) / force.x();
  out.contact_point = closest + lambda * force;
  out.arc_length = out.contact_point.z() - finger_.mount_dz;
  out.ball_center = out.contact_point + Eigen::Vector3d(ball_radius_, 0.0, 0.0);
  out.normal_force = normal_force;
  out.deflection = deflection;
  out.valid = std::isfinite(out.ball_center.squaredNorm());
  return out;
}

}  // namespace dribble
