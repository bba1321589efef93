#include "model/system/saltation.h"

#include <array>
#include <stdexcept>

#include "model/system/dynamics.h"

namespace dribble {

Eigen::MatrixXd ResetJacobian(const DribbleModel& model, const ContactMode& before,
                              const ContactMode& after) {
  const StateLayout& L = model.layout();
  Eigen::MatrixXd dr = Eigen::MatrixXd::Identity(L.size, L.size);
  if (before.floor != after.floor) {
    for (int i : L.floor_bristle) {
      if (i >= 0) dr(i, i) = 0.0;
    }
  }
  if (before.finger != after.finger) {
    for (int i : L.finger_bristle) {
      if (i >= 0) dr(i, i) = 0.0;
    }
  }
  return dr;
}

namespace {

template <class Scalar>
void GuardGradientWith(const DribbleModel& model, const ContactMode& mode, Guard guard, double t,
                       const double* x, int n, Eigen::VectorXd* grad_x, double* dg_dt) {
  std::array<Scalar, kMaxDerivatives> xa;
  std::array<Scalar, kNumGuards> g;
  for (int i = 0; i < n; ++i) xa[i] = Scalar::Variable(x[i], i);
  const Scalar ta = Scalar::Variable(t, n);
  EvaluateGuards(model, mode, ta, xa.data(), g.data());
  const Scalar& value = g[static_cast<int>(guard)];
  grad_x->resize(n);
  for (int i = 0; i < n; ++i) (*grad_x)[i] = value.d[i];
  *dg_dt = value.d[n];
}

}  // namespace

Eigen::VectorXd VectorField(const DribbleModel& model, const ContactMode& mode, double t,
                            const std::vector<double>& x) {
  Eigen::VectorXd f(x.size());
  EvaluateDynamics(model, mode, t, x.data(), f.data());
  return f;
}

void GuardGradient(const DribbleModel& model, const ContactMode& mode, Guard guard, double t,
                   const double* x, Eigen::VectorXd* grad_x, double* dg_dt) {
  const int n = model.layout().size;
  if (n + 1 <= kSmallDerivatives) {
    GuardGradientWith<SmallAutoDiff>(model, mode, guard, t, x, n, grad_x, dg_dt);
  } else if (n + 1 <= kMaxDerivatives) {
    GuardGradientWith<AutoDiff>(model, mode, guard, t, x, n, grad_x, dg_dt);
  } else {
    throw std::logic_error("state too large for the guard gradient");
  }
}

Eigen::MatrixXd SaltationTerms::Matrix() const {
  return reset_jacobian + jump * guard_gradient.transpose() / rate;
}

SaltationTerms ComputeSaltation(const DribbleModel& model, Guard guard, double t,
                                const std::vector<double>& x_minus, const ContactMode& before,
                                const std::vector<double>& x_plus, const ContactMode& after) {
  SaltationTerms terms;
  terms.reset_jacobian = ResetJacobian(model, before, after);
  double dg_dt = 0.0;
  GuardGradient(model, before, guard, t, x_minus.data(), &terms.guard_gradient, &dg_dt);
  const Eigen::VectorXd f_minus = VectorField(model, before, t, x_minus);
  const Eigen::VectorXd f_plus = VectorField(model, after, t, x_plus);
  terms.rate = dg_dt + terms.guard_gradient.dot(f_minus);
  if (terms.rate == 0.0)
    throw std::runtime_error("guard " + ToString(guard) + " grazes (dg/dt = 0)");
  terms.jump = f_plus - terms.reset_jacobian * f_minus;
  return terms;
}

Eigen::MatrixXd SaltationMatrix(const DribbleModel& model, Guard guard, double t,
                                const std::vector<double>& x_minus, const ContactMode& before,
                                const std::vector<double>& x_plus, const ContactMode& after) {
  return ComputeSaltation(model, guard, t, x_minus, before, x_plus, after).Matrix();
}

}  // namespace dribble
