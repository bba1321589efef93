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
  set_servo_track(nullptr);
}

int HybridOde::StateSize() const { return model_.layout().size; }
int HybridOde::NumRoots() const { return kNumGuards; }
int HybridOde::NumQuadratures() const { return energy_quadratures_ ? kNumEnergyQuadratures : 0; }

void HybridOde::set_servo_track(const ServoTrack* track) {
  servo_track_ = track;
  integrated_entries_.clear();
  for (int i = 0; i < StateSize(); ++i) {
    if (track == nullptr || !track->IsServoEntry(i)) integrated_entries_.push_back(i);
  }
}

const double* HybridOde::WithServo(double t, const double* x) {
  if (servo_track_ == nullptr) return x;
  std::copy(x, x + StateSize(), servo_scratch_.begin());
  servo_track_->Fill(t, servo_scratch_.data());
  return servo_scratch_.data();
}

int HybridOde::Rhs(double t, const double* x, double* xdot) {
  EvaluateDynamics(model_, mode_, t, WithServo(t, x), xdot);
  if (servo_track_ != nullptr) {
    for (int i = 0; i < StateSize(); ++i) {
      if (servo_track_->IsServoEntry(i)) xdot[i] = 0.0;  // held inside CVODES
    }
  }
  for (int i = 0; i < StateSize(); ++i) {
    if (!std::isfinite(xdot[i])) return 1;  // recoverable: CVODES retries a smaller step
  }
  return 0;
}

namespace {

// Column-major df/dx by forward passes of at most N independent directions
// each, seeded on the `columns` entries only (the others are inputs held by
// CVODES: their columns are zero). One pass for the open-loop models; a
// closed loop whose servo is integrated can have more columns than N, and
// then they are seeded in blocks.
template <class Scalar>
void DualJacobian(const DribbleModel& model, const ContactMode& mode, double t, const double* x,
                  int n, const std::vector<int>& columns, double* jacobian) {
  constexpr int kDirections = static_cast<int>(Scalar::Derivatives::RowsAtCompileTime);
  std::array<Scalar, kMaxStateSize> xa, fa;
  std::fill(jacobian, jacobian + n * n, 0.0);
  const int nc = static_cast<int>(columns.size());
  for (int first = 0; first < nc; first += kDirections) {
    const int last = std::min(nc, first + kDirections);
    for (int i = 0; i < n; ++i) xa[i] = Scalar(x[i]);
    for (int j = first; j < last; ++j) xa[columns[j]] = Scalar::Variable(x[columns[j]], j - first);
    EvaluateDynamics(model, mode, Scalar(t), xa.data(), fa.data());
    for (int j = first; j < last; ++j) {
      double* column = jacobian + columns[j] * n;
      for (int i = 0; i < n; ++i) column[i] = fa[i].d[j - first];
    }
  }
}

}  // namespace

int HybridOde::Jacobian(double t, const double* x, double* jacobian) {
  const int n = StateSize();
  const double* xs = WithServo(t, x);
  if (static_cast<int>(integrated_entries_.size()) <= kSmallDerivatives) {
    DualJacobian<SmallAutoDiff>(model_, mode_, t, xs, n, integrated_entries_, jacobian);
  } else {
    DualJacobian<AutoDiff>(model_, mode_, t, xs, n, integrated_entries_, jacobian);
  }
  // With a track the held entries' rows are zero too: their right-hand side
  // (zeroed in Rhs) depends on the track's constants only.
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
  EvaluateGuards(model_, mode_, t, WithServo(t, x), g);
  if (!finger_guards_) {
    for (int k = 0; k < kNumGuards; ++k) {
      if (IsFingerGuard(static_cast<Guard>(k))) g[k] = 1.0;
    }
  }
  return 0;
}

int HybridOde::Quadratures(double t, const double* x, double* qdot) {
  const PhysicalState<double> s = Unpack(model_, t, WithServo(t, x));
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
