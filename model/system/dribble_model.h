#pragma once
/// The validated hybrid system: parameters plus what is derived from them once
/// (state layout, hand trajectory splines, flexural rigidity). Immutable and
/// shareable between threads; every simulation owns its own workspace.
#include <vector>

#include "model/physics/hand.h"
#include "model/system/contact_mode.h"
#include "model/system/model_params.h"
#include "model/system/state_layout.h"

namespace dribble {

class DribbleModel {
 public:
  /// Throws InvalidParameters naming every field that breaks a rule.
  explicit DribbleModel(const ModelParams& params,
                        const Eigen::Vector3d& locked_position = Eigen::Vector3d(0, 0, 0));

  const ModelParams& params() const { return params_; }
  const StateLayout& layout() const { return layout_; }
  const HandTrajectory& trajectory() const { return trajectory_; }
  double period() const { return trajectory_.period(); }
  double flexural_rigidity() const { return flexural_rigidity_; }
  double area_moment() const { return area_moment_; }
  /// Values of the locked ball coordinates (x in 3-DoF, x and y in 1-DoF).
  const Eigen::Vector3d& locked_position() const { return locked_position_; }

  /// Integrator state for an initial condition (quaternion = identity, bristles
  /// zero, impedance hand on its command).
  std::vector<double> MakeState(const InitialState& initial) const;
  /// Contacts closed in state x at time t (used only to start a simulation).
  ContactMode ModeAt(double t, const std::vector<double>& x) const;

 private:
  ModelParams params_;
  StateLayout layout_;
  HandTrajectory trajectory_;
  double flexural_rigidity_ = 0.0;
  double area_moment_ = 0.0;
  Eigen::Vector3d locked_position_;
};

/// Hand origin (x, y) that puts a ball at world (x, y) = locked (0, 0) under the
/// finger at its nominal contact position: y = -(dz + a) in the nominal pose.
Eigen::Vector2d NominalHandLateralOrigin(const FingerParams& finger);

}  // namespace dribble
