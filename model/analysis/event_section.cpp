#include "model/analysis/event_section.h"

#include <cmath>
#include <stdexcept>

#include "model/system/dynamics.h"
#include "model/system/saltation.h"

namespace dribble {

EventSection::EventSection(const DribbleModel& model, PoincareSection section)
    : model_(model), section_(section) {
  const StateLayout& L = model.layout();
  switch (section) {
    case PoincareSection::kApex:
      // g = v_z, falling (guards.cpp): the top of the ball's path, in flight
      // or pressed against the finger.
      stop_ = {Guard::kApex, EventAction::kApex};
      eliminated_ = L.velocity[2];
      break;
    case PoincareSection::kTouchdown:
      // g = d_H rising onto the strip. The touch-down by re-press (finger
      // force guard, foam only) and tip/side entries are other surfaces and
      // do not end the map.
      stop_ = {Guard::kFingerDeflection, EventAction::kTouchdown};
      eliminated_ = L.position[2];
      break;
    case PoincareSection::kTime:
      throw std::invalid_argument("the time section is not an event section");
  }
}

void EventSection::Normal(double t, const ContactMode& mode, const std::vector<double>& x,
                          Eigen::VectorXd* grad_x, double* dg_dt) const {
  GuardGradient(model_, mode, stop_.guard, t, x.data(), grad_x, dg_dt);
}

void EventSection::PlaceOnSection(double t, const ContactMode& mode, std::vector<double>* x) const {
  const int k = eliminated_;
  std::vector<double> g(kNumGuards);
  for (int it = 0; it < 20; ++it) {
    EvaluateGuards(model_, mode, t, x->data(), g.data());
    const double value = g[static_cast<int>(stop_.guard)];
    if (value == 0.0) return;
    Eigen::VectorXd grad;
    double dg_dt = 0.0;
    Normal(t, mode, *x, &grad, &dg_dt);
    if (grad[k] == 0.0) break;
    const double step = value / grad[k];
    (*x)[k] -= step;
    // Converged to roundoff in the eliminated coordinate (m or m/s).
    if (std::abs(step) <= 4e-16 * std::max(1.0, std::abs((*x)[k]))) return;
  }
  throw std::runtime_error("cannot place the state on the " + ToString(section_) +
                           " section: guard " + ToString(stop_.guard) + " = 0 has no solution in " +
                           model_.layout().names[k]);
}

ContactMode EventSection::GeometricMode(double t, const std::vector<double>& x) const {
  ContactMode mode = model_.ModeAt(t, x);
  if (section_ == PoincareSection::kTouchdown) {
    const ContactState<double> c =
        EvaluateContacts(model_, ContactMode{}, Unpack(model_, t, x.data()));
    // The strip's rule without the deflection, which is 0 on this section:
    // any d_H inside (0, r) stands for "just after the touch-down".
    const double r = model_.params().ball.radius;
    mode.finger = FingerContactAdmissible(model_.params().finger, r, c.arc_length,
                                          c.ball_in_hand.y(), 0.5 * r);
  }
  return mode;
}

Eigen::MatrixXd EventSection::StartSensitivities(double t, const ContactMode& mode,
                                                 const std::vector<double>& x,
                                                 const std::vector<int>& free) const {
  const int n = model_.layout().size;
  const int m = static_cast<int>(free.size());
  Eigen::VectorXd grad;
  double dg_dt = 0.0;
  Normal(t, mode, x, &grad, &dg_dt);
  const int k = eliminated_;
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(n, m + 1);
  for (int j = 0; j < m; ++j) {
    s(free[j], j) = 1.0;
    s(k, j) = -grad[free[j]] / grad[k];  // stay on g = 0 when x[free[j]] moves
  }
  s(k, m) = -dg_dt / grad[k];                   // stay on g = 0 when the time moves
  s.col(m) -= VectorField(model_, mode, t, x);  // dx(t)/dt0 = -Phi f(t0, x0)
  return s;
}

Eigen::MatrixXd EventSection::ProjectOntoSection(double t1, const ContactMode& mode,
                                                 const std::vector<double>& x1,
                                                 const Eigen::MatrixXd& sensitivities,
                                                 const std::vector<int>& free) const {
  // At the touch-down x1 and `mode` are after the crossing. The projection
  // with f+ is the exact derivative DR (I - f- grad^T / rate) S- of the
  // reset image because the guard does not depend on the reset coordinates
  // (bristles) and grad_x g . f+ = grad_x g . f- (g depends on positions and
  // time only; f+ and f- differ in accelerations and bristle rates).
  Eigen::VectorXd grad;
  double dg_dt = 0.0;
  Normal(t1, mode, x1, &grad, &dg_dt);
  const Eigen::VectorXd f = VectorField(model_, mode, t1, x1);
  const double rate = dg_dt + grad.dot(f);  // n . F
  if (rate == 0.0) {
    throw std::runtime_error("the orbit grazes the " + ToString(section_) +
                             " section (crossing rate 0)");
  }
  const Eigen::RowVectorXd time_shift = -grad.transpose() * sensitivities / rate;  // dt'/dq
  const Eigen::MatrixXd dx = sensitivities + f * time_shift;
  const int m = static_cast<int>(free.size());
  Eigen::MatrixXd out(m + 1, sensitivities.cols());
  for (int i = 0; i < m; ++i) out.row(i) = dx.row(free[i]);
  out.row(m) = time_shift;
  return out;
}

}  // namespace dribble
