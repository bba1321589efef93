#pragma once
/// What the controller knows of the plant: the same parameter structures and
/// model functions as the plant (one source of truth), with the mismatch
/// factors of ControllerParams::model applied. Built once from the study.
#include <Eigen/Core>

#include "model/control/ball_observer.h"
#include "model/system/model_params.h"

namespace dribble {

struct ControllerPlantModel {
  int dof = 1;                     ///< which hand coordinates exist (state_layout.h)
  FingerParams finger;             ///< geometry of the strip and the mount
  double flexural_rigidity = 0.0;  ///< E I the controller believes [N m^2]
  BallObserverModel ball;          ///< mass, radius, gravity, floor law
  HandParams hand;                 ///< trajectory (z), hand model, servo
  Eigen::Vector2d base{0.0, 0.0};  ///< hand origin (x, y) of the nominal pose: centre of eq. (19)
  double finger_offset = 0.0;      ///< Delta_H of eq. (19): dz + a_0 [m]
};

/// Throws std::invalid_argument when a restitution mismatch asks for e > 1.
ControllerPlantModel MakeControllerPlantModel(const ModelParams& params);

/// The controller's floor damping for a restitution `factor` times the true
/// one at `impact_speed` (exact HC relation, or the Kelvin-Voigt closed form
/// inverted by bisection). factor 1 returns the floor unchanged.
NormalContactParams MismatchedFloor(const NormalContactParams& floor, double ball_mass,
                                    double factor, double impact_speed);

}  // namespace dribble
