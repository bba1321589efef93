#include "model/simulation/hybrid_ode.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "model/system/dynamics.h"
#include "model/system/guards.h"

namespace dribble {

HybridOde::HybridOde(const DribbleModel& model, bool energy_quadratures, bool project_quaternion)
    : model_(model),
      energy_quadratures_(energy_quadratures),
      project_quaternion_(project_quaternion) {
  if (model.layout().size > kMaxStateSize) {
    throw std::invalid_argument(
        "state of " + std::to_string(model.layout().size) +
        " entries exceeds kMaxStateSize = " + std::to_string(kMaxStateSize));
  }
  set_servo_track(nullptr);
}

int HybridOde::NumQuadratures() const { return energy_quadratures_ ? kNumEnergyQuadratures : 0; }

void HybridOde::set_servo_track(const ServoTrack* track) {
  if (track != nullptr && parameters_ != nullptr) {
    throw std::invalid_argument("a servo track is not combined with parameter directions");
  }
  servo_track_ = track;
  integrated_entries_.clear();
  for (int i = 0; i < model_.layout().size; ++i) {
    if (track == nullptr || !track->IsServoEntry(i)) integrated_entries_.push_back(i);
  }
  sensitivity_rows_.clear();
  const StateLayout& L = model_.layout();
  for (int i = 0; track == nullptr && i < L.size; ++i) {
    const bool attitude = i == L.angle_x || std::find(L.quaternion.begin(), L.quaternion.end(),
                                                      i) != L.quaternion.end();
    if (!attitude) sensitivity_rows_.push_back(i);
  }
  // The layout puts the servo entries last (model/state_layout.h), so an
  // integrated entry keeps its plant index (Project relies on it).
  if (!integrated_entries_.empty() &&
      integrated_entries_.back() != static_cast<int>(integrated_entries_.size()) - 1) {
    throw std::logic_error("servo entries must follow every integrated entry of the layout");
  }
}

int HybridOde::StateSize() const { return static_cast<int>(integrated_entries_.size()); }

void HybridOde::Compress(const double* full, double* reduced) const {
  const int n = StateSize();
  for (int i = 0; i < n; ++i) reduced[i] = full[integrated_entries_[i]];
}

void HybridOde::Expand(double t, const double* reduced, double* full) const {
  const int n = StateSize();
  for (int i = 0; i < n; ++i) full[integrated_entries_[i]] = reduced[i];
  if (servo_track_ != nullptr) servo_track_->Fill(t, full);
}

const double* HybridOde::PlantState(double t, const double* x) {
  if (servo_track_ == nullptr) return x;
  Expand(t, x, plant_scratch_.data());
  return plant_scratch_.data();
}

int HybridOde::Rhs(double t, const double* x, double* xdot) {
  if (servo_track_ == nullptr) {
    EvaluateDynamics(model_, mode_, t, x, xdot);
  } else {
    EvaluateDynamics(model_, mode_, t, PlantState(t, x), plant_rate_scratch_.data());
    Compress(plant_rate_scratch_.data(), xdot);
  }
  for (int i = 0; i < StateSize(); ++i) {
    if (!std::isfinite(xdot[i])) return 1;  // recoverable: CVODES retries a smaller step
  }
  return 0;
}

namespace {

// Column-major df/dx of the integrated entries (`entries`: their plant
// indices; all of them in the open loop) by forward passes of at most N
// independent directions each: one pass for the open-loop models, blocks
// for a larger state.
template <class Scalar>
void DualJacobian(const DribbleModel& model, const ContactMode& mode, double t, const double* x,
                  const std::vector<int>& entries, double* jacobian) {
  constexpr int kDirections = static_cast<int>(Scalar::Derivatives::RowsAtCompileTime);
  std::array<Scalar, kMaxStateSize> xa, fa;
  const int n_plant = model.layout().size;
  const int n = static_cast<int>(entries.size());
  for (int first = 0; first < n; first += kDirections) {
    const int last = std::min(n, first + kDirections);
    for (int i = 0; i < n_plant; ++i) xa[i] = Scalar(x[i]);
    for (int j = first; j < last; ++j) xa[entries[j]] = Scalar::Variable(x[entries[j]], j - first);
    EvaluateDynamics(model, mode, Scalar(t), xa.data(), fa.data());
    for (int j = first; j < last; ++j) {
      double* column = jacobian + j * n;
      for (int i = 0; i < n; ++i) column[i] = fa[entries[i]].d[j - first];
    }
  }
}

// f and the directional derivatives J s_k of the ns <= N columns of s in one
// forward pass, each plant entry rows[r] seeded with row r of s (m x ns);
// the other entries are constants (no row depends on them).
template <class Scalar>
void DirectionalRhs(const DribbleModel& model, const ContactMode& mode, double t, const double* x,
                    int ns, const double* s, const int* rows, int m, double* xdot, double* sdot) {
  std::array<Scalar, kMaxStateSize> xa, fa;
  const int n = model.layout().size;
  for (int i = 0; i < n; ++i) xa[i] = Scalar(x[i]);
  for (int r = 0; r < m; ++r) {
    for (int k = 0; k < ns; ++k) xa[rows[r]].d[k] = s[k * m + r];
  }
  EvaluateDynamics(model, mode, Scalar(t), xa.data(), fa.data());
  for (int i = 0; i < n; ++i) xdot[i] = fa[i].v;
  for (int r = 0; r < m; ++r) {
    for (int k = 0; k < ns; ++k) sdot[k * m + r] = fa[rows[r]].d[k];
  }
}

bool AllFinite(const double* v, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace

int HybridOde::RhsWithSensitivities(double t, const double* x, int ns, const double* s,
                                    double* xdot, double* sdot) {
  if (servo_track_ != nullptr || ns > kMaxDerivatives) {
    return OdeSystem::RhsWithSensitivities(t, x, ns, s, xdot, sdot);
  }
  const int n = StateSize();
  if (static_cast<int>(all_rows_.size()) != n) {
    all_rows_.resize(n);
    for (int i = 0; i < n; ++i) all_rows_[i] = i;
  }
  return DirectionalSensitivities(t, x, ns, s, all_rows_.data(), n, xdot, sdot);
}

std::vector<int> HybridOde::SensitivityRows() const { return sensitivity_rows_; }

int HybridOde::RhsWithRowSensitivities(double t, const double* x, int ns, const double* s,
                                       double* xdot, double* sdot) {
  const std::vector<int>& rows = sensitivity_rows_;
  const int m = static_cast<int>(rows.size());
  if (ns <= kMaxDerivatives) {
    return DirectionalSensitivities(t, x, ns, s, rows.data(), m, xdot, sdot);
  }
  // More directions than one forward pass carries: J S on the full rows,
  // the others zero (nothing depends on them).
  const int n = StateSize();
  full_s_scratch_.assign(static_cast<std::size_t>(n) * ns, 0.0);
  full_sdot_scratch_.resize(static_cast<std::size_t>(n) * ns);
  for (int k = 0; k < ns; ++k) {
    for (int r = 0; r < m; ++r) full_s_scratch_[k * n + rows[r]] = s[k * m + r];
  }
  const int flag = OdeSystem::RhsWithSensitivities(t, x, ns, full_s_scratch_.data(), xdot,
                                                   full_sdot_scratch_.data());
  for (int k = 0; k < ns; ++k) {
    for (int r = 0; r < m; ++r) sdot[k * m + r] = full_sdot_scratch_[k * n + rows[r]];
  }
  return flag;
}

int HybridOde::DirectionalSensitivities(double t, const double* x, int ns, const double* s,
                                        const int* rows, int m, double* xdot, double* sdot) {
  if (ns <= kSmallDerivatives) {
    DirectionalRhs<SmallAutoDiff>(model_, mode_, t, x, ns, s, rows, m, xdot, sdot);
  } else if (ns <= kMediumDerivatives) {
    DirectionalRhs<MediumAutoDiff>(model_, mode_, t, x, ns, s, rows, m, xdot, sdot);
  } else {
    DirectionalRhs<AutoDiff>(model_, mode_, t, x, ns, s, rows, m, xdot, sdot);
  }
  const int n = StateSize();
  const int np = NumParameters();
  for (int k = 0; k < np; ++k) {
    // The parameter columns' forcing: s_k' = J s_k + df/dp_k.
    double* column = sdot + static_cast<std::size_t>(ns - np + k) * m;
    std::array<double, kMaxStateSize> dfdp{};
    parameters_->RhsDerivative(k, mode_, t, x, dfdp.data());
    for (int r = 0; r < m; ++r) column[r] += dfdp[rows[r]];
  }
  // Recoverable: the integrator retries a smaller step.
  const bool finite = AllFinite(xdot, n) && AllFinite(sdot, static_cast<std::size_t>(m) * ns);
  return finite ? 0 : 1;
}

int HybridOde::Jacobian(double t, const double* x, double* jacobian) {
  const double* plant = PlantState(t, x);
  if (StateSize() <= kSmallDerivatives) {
    DualJacobian<SmallAutoDiff>(model_, mode_, t, plant, integrated_entries_, jacobian);
  } else {
    DualJacobian<AutoDiff>(model_, mode_, t, plant, integrated_entries_, jacobian);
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

int HybridOde::Quadratures(double t, const double* x, double* qdot) {
  EnergyRates(ContactsAt(model_, mode_, t, PlantState(t, x)), qdot);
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
