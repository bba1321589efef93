#include "model/hybrid_ode.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "model/dynamics.h"
#include "model/guards.h"

namespace dribble {

HybridOde::HybridOde(const DribbleModel& model, bool energy_quadratures,
                     bool project_quaternion)
    : model_(model),
      energy_quadratures_(energy_quadratures),
      project_quaternion_(project_quaternion) {
  if (model.layout().size > kMaxStateSize) {
    throw std::invalid_argument("state of " + std::to_string(model.layout().size) +
                                " entries exceeds kMaxStateSize = " + std::to_string(kMaxStateSize));
  }
}

int HybridOde::StateSize() const { return model_.layout().size; }
int HybridOde::NumRoots() const { return kNumGuards; }
int HybridOde::NumQuadratures() const { return energy_quadratures_ ? kNumEnergyQuadratures : 0; }

int HybridOde::Rhs(double t, const double* x, double* xdot) {
  EvaluateDynamics(model_, mode_, t, x, xdot);
  for (int i = 0; i < StateSize(); ++i) {
    if (!std::isfinite(xdot[i])) return 1;  // recoverable: CVODES retries a smaller step
  }
  return 0;
}

namespace {

// Column-major df/dx by forward passes of at most N independent directions
// each: one pass for the open-loop models; the closed loop's servo and
// set-point states can make n larger than N, and then the columns are seeded
// in blocks.
template <class Scalar>
void DualJacobian(const DribbleModel& model, const ContactMode& mode, double t, const double* x,
                  int n, double* jacobian) {
  constexpr int kDirections = static_cast<int>(Scalar::Derivatives::RowsAtCompileTime);
  std::array<Scalar, kMaxStateSize> xa, fa;
  for (int first = 0; first < n; first += kDirections) {
    const int last = std::min(n, first + kDirections);
    for (int i = 0; i < n; ++i) {
      xa[i] = i >= first && i < last ? Scalar::Variable(x[i], i - first) : Scalar(x[i]);
    }
    EvaluateDynamics(model, mode, Scalar(t), xa.data(), fa.data());
    for (int i = 0; i < n; ++i) {
      for (int j = first; j < last; ++j) jacobian[j * n + i] = fa[i].d[j - first];
    }
  }
}

}  // namespace

int HybridOde::Jacobian(double t, const double* x, double* jacobian) {
  const int n = StateSize();
  if (n <= kSmallDerivatives) {
    DualJacobian<SmallAutoDiff>(model_, mode_, t, x, n, jacobian);
  } else {
    DualJacobian<AutoDiff>(model_, mode_, t, x, n, jacobian);
  }
  return 0;
}

int HybridOde::NumParameters() const { return parameters_ ? parameters_->size() : 0; }

int HybridOde::ParameterDerivative(double t, const double* x, int k, double* dfdp) {
  parameters_->RhsDerivative(k, mode_, t, x, dfdp);
  for (int i = 0; i < StateSize(); ++i) {
    if (!std::isfinite(dfdp[i])) return 1;
  }
  return 0;
}

int HybridOde::Roots(double t, const double* x, double* g) {
  EvaluateGuards(model_, mode_, t, x, g);
  return 0;
}

int HybridOde::Quadratures(double t, const double* x, double* qdot) {
  const PhysicalState<double> s = Unpack(model_, t, x);
  EnergyRates(EvaluateContacts(model_, mode_, s), qdot);
  return 0;
}

bool HybridOde::HasProjection() const {
  return project_quaternion_ && model_.layout().quaternion[0] >= 0;
}

void HybridOde::Project(double /*t*/, const double* x, double* corr) {
  const auto& q = model_.layout().quaternion;
  for (int i = 0; i < StateSize(); ++i) corr[i] = 0.0;
  double norm2 = 0.0;
  for (int i = 0; i < 4; ++i) norm2 += x[q[i]] * x[q[i]];
  const double scale = 1.0 / std::sqrt(norm2) - 1.0;
  for (int i = 0; i < 4; ++i) corr[q[i]] = x[q[i]] * scale;
}

void NormaliseQuaternion(const DribbleModel& model, double* x) {
  const auto& q = model.layout().quaternion;
  if (q[0] < 0) return;
  double norm2 = 0.0;
  for (int i = 0; i < 4; ++i) norm2 += x[q[i]] * x[q[i]];
  const double inv = 1.0 / std::sqrt(norm2);
  for (int i = 0; i < 4; ++i) x[q[i]] *= inv;
}

}  // namespace dribble
