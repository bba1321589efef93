#pragma once
/// Saltation matrices: how a perturbation of the state jumps across an
/// event (Kong et al., Proc. IEEE 112(6), 2024; docs/theory.md section 6):
///   S = DR + (f+ - DR f- - dR/dt) grad_x g^T / (dg/dt + grad_x g . f-)
/// with the guard g of the mode before the event, its time derivative (the
/// finger moves with the hand, so finger guards depend on t), the reset R
/// and the vector fields f- before and f+ after. dR/dt = 0 for our resets.
#include <vector>

#include <Eigen/Core>

#include "model/system/contact_mode.h"
#include "model/system/dribble_model.h"
#include "model/system/guards.h"

namespace dribble {

/// Jacobian of the reset applied when the mode goes from `before` to
/// `after`: the bristle state of each contact that opened or closed is zeroed.
Eigen::MatrixXd ResetJacobian(const DribbleModel& model, const ContactMode& before,
                              const ContactMode& after);

/// The vector field f(t, x) of `mode` (EvaluateDynamics) as a vector.
Eigen::VectorXd VectorField(const DribbleModel& model, const ContactMode& mode, double t,
                            const std::vector<double>& x);

/// Gradient of guard `guard` (in mode `mode`) with respect to x, and dg/dt.
void GuardGradient(const DribbleModel& model, const ContactMode& mode, Guard guard, double t,
                   const double* x, Eigen::VectorXd* grad_x, double* dg_dt);

/// The pieces of a saltation matrix, S = DR + jump grad^T / rate:
/// jump = f+ - DR f-, grad = grad_x g, rate = dg/dt + grad . f- (the
/// crossing speed). A parameter direction p whose guard value moves by
/// dg/dp adds jump (dg/dp) / rate to its sensitivity column (the event
/// time moves by -(grad . s + dg/dp) / rate).
struct SaltationTerms {
  Eigen::MatrixXd reset_jacobian;
  Eigen::VectorXd jump, guard_gradient;
  double rate = 0.0;
  Eigen::MatrixXd Matrix() const;
};

/// Throws std::runtime_error if the guard grazes (rate = 0).
SaltationTerms ComputeSaltation(const DribbleModel& model, Guard guard, double t,
                                const std::vector<double>& x_minus, const ContactMode& before,
                                const std::vector<double>& x_plus, const ContactMode& after);

/// Saltation matrix of the transition through `guard` at time t from state
/// x_minus in mode `before` to x_plus in mode `after`.
Eigen::MatrixXd SaltationMatrix(const DribbleModel& model, Guard guard, double t,
                                const std::vector<double>& x_minus, const ContactMode& before,
                                const std::vector<double>& x_plus, const ContactMode& after);

}  // namespace dribble
