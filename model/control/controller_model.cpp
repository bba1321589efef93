#include "model/control/controller_model.h"

#include <cmath>
#include <stdexcept>

#include "model/core/check.h"
#include "model/physics/finger.h"
#include "model/system/dribble_model.h"

namespace dribble {

NormalContactParams MismatchedFloor(const NormalContactParams& floor, double ball_mass,
                                    double factor, double impact_speed) {
  if (factor == 1.0) return floor;
  const double restitution = ContactRestitution(floor, ball_mass, impact_speed);
  const double wanted = factor * restitution;
  DRIBBLE_CHECK(wanted > 0.0 && wanted <= 1.0);  // Validate(ModelParams) rules it out
  return WithRestitution(floor, ball_mass, wanted, impact_speed);
}

ControllerPlantModel MakeControllerPlantModel(const ModelParams& params) {
  const ControllerModelMismatch& mismatch = params.controller.model;
  ControllerPlantModel m;
  m.dof = params.dof;
  m.finger = params.finger;
  m.flexural_rigidity = FlexuralRigidity(params.finger) * mismatch.finger_stiffness_factor;
  m.ball.mass = params.ball.mass * mismatch.ball_mass_factor;
  m.ball.radius = params.ball.radius;
  m.ball.gravity = params.gravity;
  m.ball.inertia = params.ball.inertia;
  m.ball.floor = MismatchedFloor(params.floor.contact, params.ball.mass,
                                 mismatch.restitution_factor, mismatch.reference_impact_speed);
  m.hand = params.hand;
  m.base = NominalHandLateralOrigin(params.finger);
  m.finger_offset = params.finger.mount_dz + params.finger.contact_position;
  return m;
}

}  // namespace dribble
