#pragma once
/// Everything that defines the physical system, constant once validated.
#include <Eigen/Core>

#include "model/core/validation.h"
#include "model/physics/ball.h"
#include "model/physics/finger.h"
#include "model/physics/floor.h"
#include "model/physics/hand.h"
#include "model/system/controller_params.h"

namespace dribble {

struct ModelParams {
  int dof = 1;            ///< 1 (vertical), 3 (y, z, rotation about x) or 6
  double gravity = 9.81;  ///< g [m/s^2], >= 0, along -z
  BallParams ball;
  FloorParams floor;
  FingerParams finger;
  HandParams hand;
  /// The closed loop (seed Section III); `controller.enabled` false: open loop.
  ControllerParams controller;
  /// Lateral distance [m] from the start beyond which the ball counts as lost
  /// (3- and 6-DoF).
  double lost_radius = 1.0;
};

/// Field names as in the study's "model" object.
ValidationReport Validate(const ModelParams& model);
/// Every number of the model with a physical range, by its path in the
/// study's "model" object ("ball.mass", "finger.friction.sigma0", ...);
/// Validate checks these besides the rules that relate two fields.
std::vector<Field<ModelParams>> ModelFields();
/// ModelFields' paths and ranges.
std::vector<NamedRange> ModelRanges();

/// Initial ball state in the world frame. The locked coordinates of reduced
/// models take their values from here (position) or are zero (velocities).
struct InitialState {
  Eigen::Vector3d position{0.0, 0.0, 0.5};          ///< ball centre [m]
  Eigen::Vector3d velocity{0.0, 0.0, 0.0};          ///< [m/s]
  Eigen::Vector3d angular_velocity{0.0, 0.0, 0.0};  ///< [rad/s], world axes
  double time = 0.0;                                ///< [s]
};

/// Field names as in the study's "initial_state" section; `model` gives the
/// ball and the finger: the ball may not overlap the floor or the finger by
/// more than kMaxInitialOverlapFraction of its radius (model/system/plausibility.h).
ValidationReport Validate(const InitialState& initial, const ModelParams& model);
/// The range of each initial-state number ("position[2]", "time", ...).
std::vector<NamedRange> InitialStateRanges();

}  // namespace dribble
