#pragma once
/// The elastic finger: a massless Euler-Bernoulli cantilever strip, clamped
/// in the hand frame at (dx, 0, dz) and extending a free length L along +z_H
/// (seed eqs. 9-13, with eq. 13 corrected: K(a) = 3 E I_y / a^3).
#include <cmath>
#include <string>
#include <vector>

#include "model/core/validation.h"
#include "model/physics/lugre.h"
#include "model/physics/material.h"

namespace dribble {

struct FingerParams {
  Material material = {"C75S", 210e9, 7850, 1100e6, 0.0, ""};
  double width = 0.040;            ///< b [m], > 0
  double thickness = 2.34e-3;      ///< h [m], > 0 (bending through the thickness)
  double length = 0.17;            ///< free length L [m], > 0
  double contact_position = 0.15;  ///< nominal contact arc length a [m], 0 < a <= L
  double mount_dx = 0.0;           ///< clamp offset dx along x_H [m]
  double mount_dz = 0.0;           ///< clamp offset dz along z_H [m]
  double damping = 0.0;            ///< foam damping lambda [N s/m^2], >= 0 (HC term)
  /// Contact closer than this to the clamp [m] ends the simulation: there the
  /// ball meets the clamp and hand body, which are not modelled, and
  /// K(a) = 3EI/a^3 grows without bound. >= 0, < contact_position.
  double clamp_margin = 0.01;
  /// Add the beam-slope component of the contact force, -dU/da = 3 K d^2/(2a)
  /// along +z_H (the deflected strip's normal tilts by its slope 3d/(2a)).
  /// It makes the finger force conservative when the ball slides along the
  /// strip; off by default to match the seed's eq. (10).
  bool slope_force = false;
  /// Stiffness of the ball's own deformation at the finger contact [N/m],
  /// in series with the strip: K_eff = K K_b / (K + K_b). 0 = rigid ball, as
  /// in the seed's eq. (10). The floor contact stiffness is a fair value
  /// (the ball's shell deforms the same way against the strip).
  double ball_stiffness = 0.0;
  LuGreParams friction;
  /// Deflection ratio d/a above which linear beam theory errs by more than
  /// about 5 % in stiffness (elastica against linear theory, docs/theory.md
  /// section 4; Bisshopp & Drucker 1945): warned about.
  double deflection_ratio_limit = 0.15;
};

ValidationReport Validate(const FingerParams& finger);
/// The physical range of each material field ("youngs_modulus", ...) and
/// of each strip field ("width", "mount[0]", ...): what Validate checks
/// besides the rules that relate two fields.
std::vector<Field<Material>> MaterialFields();
std::vector<Field<FingerParams>> FingerFields();

/// I_y = b h^3 / 12 [m^4] of a strip bending through its thickness.
inline double StripAreaMoment(double width, double thickness) {
  return width * thickness * thickness * thickness / 12.0;
}

/// Flexural rigidity E I_y [N m^2].
inline double FlexuralRigidity(const FingerParams& f) {
  return f.material.youngs_modulus * StripAreaMoment(f.width, f.thickness);
}

/// Stiffness at the load point of a cantilever loaded at arc length a:
/// K = 3 E I / a^3 [N/m] (Timoshenko & Gere; Roark Table 8.1;
/// docs/theory.md section 4; the seed's EI/(3a^3) is 9x too small).
template <class T>
T CantileverStiffness(double flexural_rigidity, const T& a) {
  return 3.0 * flexural_rigidity / (a * a * a);
}

/// Contact stiffness at arc length a: the cantilever, in series with the
/// ball's own stiffness when that is given (> 0).
template <class T>
T FingerContactStiffness(const FingerParams& f, double flexural_rigidity, const T& a) {
  const T k_strip = CantileverStiffness(flexural_rigidity, a);
  if (f.ball_stiffness <= 0.0) return k_strip;
  return k_strip * f.ball_stiffness / (k_strip + f.ball_stiffness);
}

/// Bending stress at the clamp for a load F at arc length a: sigma = F a (h/2) / I_y [Pa].
inline double ClampStress(double force, double a, double thickness, double area_moment) {
  return force * a * 0.5 * thickness / area_moment;
}

/// First bending natural frequency of the free strip [Hz]:
/// f1 = (1.8751^2 / 2 pi) sqrt(E I / (rho A L^4)) (Blevins 1979;
/// docs/theory.md section 4).
double FirstNaturalFrequency(const FingerParams& f);

/// Mass of the free length [kg].
inline double FingerMass(const FingerParams& f) {
  return f.material.density * f.width * f.thickness * f.length;
}

}  // namespace dribble
