#pragma once
/// The basketball: a homogeneous sphere (seed eq. 1).
#include <string>
#include <vector>

#include "model/core/validation.h"

namespace dribble {

struct BallParams {
  double mass = 0.600;      ///< [kg], > 0 (FIBA 567-650 g)
  double radius = 0.1194;   ///< [m], > 0 (circumference 750 mm)
  double inertia = 5.5e-3;  ///< [kg m^2], > 0, isotropic (0.64 m r^2; thin shell 2/3 m r^2)
};

/// Thin spherical shell, I = (2/3) m r^2 (docs/theory.md section 1; the
/// default 0.64 m r^2 is a shell of 3-7 mm wall).
inline double ThinShellInertia(double mass, double radius) {
  return 2.0 / 3.0 * mass * radius * radius;
}

/// Field names as in the study file ("mass", "radius", "inertia").
ValidationReport Validate(const BallParams& ball);
/// The physical range of each field (what Validate checks).
std::vector<NamedRange> BallRanges();

}  // namespace dribble
