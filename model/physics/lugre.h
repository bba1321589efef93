#pragma once
/// Lumped LuGre friction, normalised by the normal force (seed eqs. 5-7;
/// Canudas de Wit et al. 2003), in vector form on the 2-D tangent plane:
///   ds/dt = v_r - sigma0 |v_r| s / g(|v_r|)
///   mu    = -(sigma0 s + sigma1 ds/dt + sigma2 v_r),  F_t = mu F_n
///   g(v)  = mu_c + (mu_s - mu_c) exp(-|v / v_s|^alpha)
/// The vector form keeps presliding memory through reversals of v_r, which
/// the magnitude form of some re-implementations does not (docs/model.md
/// section 4, row 4; Canudas de Wit et al. 1995 give the signed form).
#include <cmath>
#include <vector>

#include "model/core/scalar.h"
#include "model/core/validation.h"

namespace dribble {

struct LuGreParams {
  double sigma0 = 1000.0;  ///< bristle stiffness per unit load [1/m], > 0
  double sigma1 = 0.2;     ///< bristle damping per unit load [s/m], >= 0
  double sigma2 = 0.03;    ///< viscous term per unit load [s/m], >= 0
  double mu_c = 0.8;       ///< Coulomb level [-], > 0
  double mu_s = 0.9;       ///< static level [-], >= mu_c
  double v_s = 0.1;        ///< Stribeck speed [m/s], > 0
  double alpha = 1.0;      ///< Stribeck exponent [-], > 0
  bool enabled = true;     ///< false: frictionless contact, no bristle state
};

ValidationReport Validate(const LuGreParams& friction);
/// Each number with its physical range (what Validate checks when enabled).
std::vector<Field<LuGreParams>> LuGreFields();

/// |v_r| below this [m/s] is regularised (SmoothNorm): the bristle law has no
/// derivative at zero slip. 1e-9 m/s changes forces by < 1e-9 relative.
inline constexpr double kSlipSpeedRegularisation = 1e-9;

/// Stribeck curve g(v) for a slip speed v >= 0 (seed eq. 7).
template <class T>
T StribeckCoefficient(const LuGreParams& p, const T& speed) {
  using std::exp;
  using std::pow;
  const T ratio = speed / p.v_s;
  const T shaped = (p.alpha == 1.0) ? ratio : T(pow(ratio, p.alpha));
  return p.mu_c + (p.mu_s - p.mu_c) * exp(-shaped);
}

/// Bristle rate ds/dt for bristle state s and slip velocity v_r (seed eq. 5).
template <class T>
Vec2<T> BristleRate(const LuGreParams& p, const Vec2<T>& s, const Vec2<T>& v_r) {
  const T speed = SmoothNorm(v_r, kSlipSpeedRegularisation);
  const T g = StribeckCoefficient(p, speed);
  return v_r - (p.sigma0 * speed / g) * s;
}

/// Friction coefficient vector mu (force per unit normal load, opposing slip;
/// seed eq. 6 with the sign that makes it dissipative).
template <class T>
Vec2<T> FrictionCoefficient(const LuGreParams& p, const Vec2<T>& s, const Vec2<T>& s_dot,
                            const Vec2<T>& v_r) {
  return -(p.sigma0 * s + p.sigma1 * s_dot + p.sigma2 * v_r);
}

/// Steady-state sliding coefficient g(v) sgn(v) + sigma2 v for a constant
/// scalar slip speed v (magnitude of the opposing coefficient).
double SteadyStateFrictionCoefficient(const LuGreParams& p, double slip_speed);

}  // namespace dribble
