#pragma once
/// The floor: a horizontal plane z = 0 with a normal contact law and LuGre friction.
#include "model/physics/lugre.h"
#include "model/physics/normal_contact.h"

namespace dribble {

struct FloorParams {
  /// K_F, D_F, n (docs/theory.md section 8: 4.1e4 N/m, 2.9e3 N s/m^2, 1)
  NormalContactParams contact;
  LuGreParams friction;
};

inline ValidationReport Validate(const FloorParams& floor) {
  ValidationReport report = Validate(floor.contact);
  report.Merge(Validate(floor.friction), "friction");
  return report;
}

}  // namespace dribble
