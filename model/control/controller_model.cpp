#include "model/control/controller_model.h"

#include <cmath>
#include <stdexcept>

#include "model/dribble_model.h"
#include "model/finger.h"

namespace dribble {

NormalContactParams MismatchedFloor(const NormalContactParams& floor, double ball_mass,
                                    double factor, double impact_speed) {
  NormalContactParams out = floor;
  if (factor == 1.0) return out;
  double restitution = 0.0;
  if (floor.law == NormalContactLaw::kHuntCrossley) {
    restitution = HuntCrossleyRestitutionForChi(floor.damping * impact_speed / floor.stiffness);
  } else {
    restitution = KelvinVoigtRestitution(floor.stiffness, floor.damping, ball_mass);
  }
  const double wanted = factor * restitution;
  if (!(wanted > 0.0 && wanted <= 1.0)) {
    throw std::invalid_argument(
        "controller.model.restitution_factor: gives a restitution of " + FormatNumber(wanted) +
        " (true " + FormatNumber(restitution) + " at " + FormatNumber(impact_speed) +
        " m/s); must stay in (0, 1]");
  }
  if (floor.law == NormalContactLaw::kHuntCrossley) {
    out.damping = HuntCrossleyDampingForRestitution(floor.stiffness, wanted, impact_speed);
    return out;
  }
  // Kelvin-Voigt: e(D) falls monotonically from 1 at D = 0; bisect on D.
  double lo = 0.0, hi = 2.0 * std::sqrt(floor.stiffness * ball_mass);
  while (KelvinVoigtRestitution(floor.stiffness, hi, ball_mass) > wanted) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-14 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (KelvinVoigtRestitution(floor.stiffness, mid, ball_mass) > wanted ? lo : hi) = mid;
  }
  out.damping = 0.5 * (lo + hi);
  return out;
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
