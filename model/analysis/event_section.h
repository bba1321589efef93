#pragma once
/// Event (state-dependent) Poincaré sections of the return map: the ball's
/// apex and the finger touch-down (docs/model.md section 8.9; docs/theory.md section 6).
///
/// The hand follows a T-periodic trajectory, so the system is not autonomous.
/// It becomes autonomous with the time as one more state, taken modulo T:
/// X = (x, t mod T), dX/ds = (f(t, x), 1). An event section is a hypersurface
///   Sigma = {(x, t) : g(t, x) = 0}
/// of that extended space, g a guard of the hybrid system (guards.h), crossed
/// in the guard's direction with the given action. Its map coordinates are
///  - the stroboscopic map's plant coordinates (return_map.h) WITHOUT the one
///    coordinate that Sigma fixes, `eliminated()`: the ball's v_z at the apex
///    (g = v_z), the ball's z at the touch-down (g = d_H, whose gradient is
///    dominated by z in every model: the strip faces down onto the ball);
///    on Sigma it is the solution of g(t, x) = 0, not a free coordinate;
///  - plus the crossing time modulo T ("hand_phase_time" [s]): the hand's
///    phase at the crossing, which a time section fixes and an event section
///    does not.
/// So both maps have the same dimension (the extended system's minus one),
/// and at a periodic orbit both have the non-trivial Floquet multipliers of
/// the orbit (the trivial multiplier 1, along the flow, is what a section
/// removes; the multipliers do not depend on the section).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/core/enum_names.h"
#include "model/simulation/simulator.h"
#include "model/system/contact_mode.h"
#include "model/system/dribble_model.h"
#include "model/system/guards.h"

namespace dribble {

/// Which Poincaré section the return map uses (study key poincare.section).
enum class PoincareSection {
  kTime,       ///< stroboscopic: t = t0 + k T (default)
  kApex,       ///< ball apex: v_z falls through zero (guard apex, also inside a contact)
  kTouchdown,  ///< finger touch-down: d_H rises through zero onto the strip (guard
               ///< finger_deflection)
};
inline constexpr EnumName<PoincareSection> kPoincareSectionNames[] = {
    {PoincareSection::kTime, "time"},
    {PoincareSection::kApex, "apex"},
    {PoincareSection::kTouchdown, "touchdown"},
};
inline std::string ToString(PoincareSection section) {
  return NameOf(kPoincareSectionNames, section);
}
/// Throws std::invalid_argument naming the value and the accepted names.
inline PoincareSection PoincareSectionFromString(const std::string& name) {
  return ValueNamedOrThrow(kPoincareSectionNames, name, "Poincare section");
}

/// One event section (not kTime) of one model, and the calculus on it.
class EventSection {
 public:
  /// Throws std::invalid_argument for PoincareSection::kTime.
  EventSection(const DribbleModel& model, PoincareSection section);
  EventSection(DribbleModel&&, PoincareSection) = delete;  // keeps a reference

  PoincareSection section() const { return section_; }
  /// The crossing that ends the map's run.
  SectionStop stop() const { return stop_; }
  /// Index in the integrator state of the coordinate that Sigma fixes.
  int eliminated() const { return eliminated_; }
  /// Whether bristle states just reset at the crossing: the touch-down
  /// zeroes the finger's bristle, so it is 0 on Sigma, not a map coordinate.
  bool resets_finger_bristle() const { return section_ == PoincareSection::kTouchdown; }

  /// Puts (t, x) on Sigma by solving g(t, x) = 0 for x[eliminated()]
  /// (Newton with the guard's exact gradient: g is linear in v_z, and d_H
  /// nearly linear in z). Throws std::runtime_error if that fails.
  void PlaceOnSection(double t, const ContactMode& mode, std::vector<double>* x) const;

  /// The contact mode that the geometry of (t, x) on Sigma implies
  /// (DribbleModel::ModeAt), with the finger closed at the touch-down when
  /// the contact point lies on the strip (there d_H = 0, where ModeAt would
  /// call it open). A start whose mode differs from the section's is not a
  /// point of the section's branch (e.g. an apex state pulled off the strip).
  ContactMode GeometricMode(double t, const std::vector<double>& x) const;

  /// Initial forward sensitivities dx(t)/dq (n x (free + 1)) for CVODES
  /// started at the FIXED time t from the point x on Sigma, q = (x[free],
  /// hand_phase_time). Column j < free: the chart of Sigma,
  ///   e_j - e_k (dg/dx_j) / (dg/dx_k)         (k = eliminated()),
  /// last column (the crossing time): the chart's time column minus f(t, x),
  ///   -e_k (dg/dt) / (dg/dx_k) - f(t, x),
  /// because starting later by dt from the same point equals starting at t
  /// from x - f dt (the flow's dependence on its initial time).
  Eigen::MatrixXd StartSensitivities(double t, const ContactMode& mode,
                                     const std::vector<double>& x,
                                     const std::vector<int>& free) const;

  /// The section map's Jacobian d(x'[free], t')/dq from the sensitivities S
  /// = dx(t1)/dq at the crossing (t1, x1) in `mode` (after the crossing's
  /// reset and saltation): the projection along the flow onto Sigma,
  ///   dx' = (I - f n_x^T / (n . F)) S,   dt' = -n_x^T S / (n . F),
  /// with the extended field F = (f(t1, x1), 1), the section normal
  /// n = (grad_x g, dg/dt) (the time component because the finger moves with
  /// the hand) and n . F = dg/dt + grad_x g . f the crossing rate. It is
  /// M = (I - F n^T / (n^T F)) Phi_ext restricted to the section coordinates;
  /// S carries no time row (the run starts at a fixed time, see
  /// StartSensitivities), so Phi_ext's time row is 0 here.
  Eigen::MatrixXd ProjectOntoSection(double t1, const ContactMode& mode,
                                     const std::vector<double>& x1,
                                     const Eigen::MatrixXd& sensitivities,
                                     const std::vector<int>& free) const;

 private:
  // Guard gradient and crossing-rate ingredients at (t, x) in `mode`.
  void Normal(double t, const ContactMode& mode, const std::vector<double>& x,
              Eigen::VectorXd* grad_x, double* dg_dt) const;

  const DribbleModel& model_;
  PoincareSection section_;
  SectionStop stop_;
  int eliminated_ = -1;
};

}  // namespace dribble
