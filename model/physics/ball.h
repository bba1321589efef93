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

/// Field names as in the study file ("mass", "radius", "inertia").
ValidationReport Validate(const BallParams& ball);
/// Each number with its physical range (what Validate checks).
std::vector<Field<BallParams>> BallFields();

}  // namespace dribble
