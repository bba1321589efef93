#pragma once
/// Everything that defines the physical system, constant once validated.
#include <Eigen/Core>

#include "model/physics/ball.h"
#include "model/system/controller_params.h"
#include "model/physics/finger.h"
#include "model/physics/floor.h"
#include "model/physics/hand.h"
#include "model/core/validation.h"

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
/// The physical range of every number of the model, by its path in the
/// study's "model" object ("ball.mass", "finger.friction.sigma0", ...);
/// Validate checks these besides the rules that relate two fields.
std::vector<NamedRange> ModelRanges();

/// Initial ball state in the world frame. The locked coordinates of reduced
/// models take their values from here (position) or are zero (velocities).
struct InitialState {
  Eigen::Vector3d position{0.0, 0.0, 0.5};         ///< ball centre [m]
  Eigen::Vector3d velocity{0.0, 0.0, 0.0};         ///< [m/s]
  Eigen::Vector3d angular_velocity{0.0, 0.0, 0.0};  ///< [rad/s], world axes
  double time = 0.0;                               ///< [s]
};

/// Field names as in the study's "initial_state" section; `model` gives the
/// ball radius (the centre may not start deeper than r/2 into the floor,
/// outside the contact law's range).
ValidationReport Validate(const InitialState& initial, const ModelParams& model);
/// The range of each initial-state number ("position[2]", "time", ...).
std::vector<NamedRange> InitialStateRanges();

/// kAuto: Adams-Moulton, for every model. Chosen by measurement
/// (docs/model.md, Integrator): the steps are limited by accuracy, not by the
/// LuGre bristles' stiffness, up to sigma0 = 1e5 1/m; BDF stays selectable.
enum class IntegrationMethod { kAuto, kBdf, kAdams };
std::string ToString(IntegrationMethod method);
/// Throws std::invalid_argument for an unknown name ("auto", "bdf", "adams").
IntegrationMethod IntegrationMethodFromString(const std::string& name);

/// Integrator settings (CVODES).
struct SolverParams {
  IntegrationMethod method = IntegrationMethod::kAuto;
  double rtol = 1e-8;              ///< relative tolerance, > 0
  double atol = 1e-10;             ///< absolute tolerance of positions [m] and velocities, > 0
  double atol_bristle = 1e-11;     ///< absolute tolerance of LuGre bristle states [m], > 0
  double max_step = 0.0;           ///< [s], 0 = no limit
  long max_steps_per_period = 200000;
  int max_events_per_period = 200;  ///< more than this is reported as event chatter (Zeno)
  /// Let the energy quadratures steer the step size (tighter energy balance,
  /// ~25 % more steps). Off: they ride on the state's steps.
  bool energy_error_control = false;
};

ValidationReport Validate(const SolverParams& solver);
/// The range of each real solver setting ("rtol", "atol", ...).
std::vector<NamedRange> SolverRanges();

}  // namespace dribble
