#pragma once
/// Normal contact force laws (seed eq. 4, sign corrected) and the calibration
/// of Hunt-Crossley damping from a coefficient of restitution
/// (Hunt & Crossley 1975; the exact relation is derived in docs/theory.md
/// section 2).
#include <string>

#include "model/core/enum_names.h"
#include "model/core/scalar.h"
#include "model/core/validation.h"

namespace dribble {

/// d^n continued as an odd function below zero. The integrator may evaluate
/// the contact law slightly past a lift-off guard (d < 0) while it locates the
/// root; the odd continuation keeps the force finite and C1 there (n >= 1).
template <class T>
T SignedPower(const T& d, double n) {
  using std::pow;
  if (n == 1.0) return d;
  return Value(d) >= 0.0 ? T(pow(d, n)) : T(-pow(-d, n));
}

enum class NormalContactLaw {
  kHuntCrossley,  ///< F = d^n (K + D d_dot): continuous at touch-down
  kKelvinVoigt,   ///< F = K d + D d_dot: jumps by D v at touch-down
};
inline constexpr EnumName<NormalContactLaw> kNormalContactLawNames[] = {
    {NormalContactLaw::kHuntCrossley, "hunt_crossley"},
    {NormalContactLaw::kKelvinVoigt, "kelvin_voigt"},
};
inline std::string ToString(NormalContactLaw law) { return NameOf(kNormalContactLawNames, law); }

struct NormalContactParams {
  NormalContactLaw law = NormalContactLaw::kHuntCrossley;
  double stiffness = 4.1e4;  ///< K [N/m^n], > 0
  double damping = 2.9e3;    ///< D [N s/m^(n+1)] (HC) or [N s/m] (KV), >= 0
  double exponent = 1.0;     ///< n [-], >= 1 for HC (continuity); KV ignores it
};

ValidationReport Validate(const NormalContactParams& contact);
/// The physical range of stiffness and damping (the exponent's rule depends
/// on the law: [1, 3] for Hunt-Crossley).
std::vector<Field<NormalContactParams>> NormalContactFields();

/// Normal force before clipping, for penetration d >= 0 and its rate d_dot
/// (positive while compressing). With the corrected sign, the damping term
/// opposes the motion: D d^n d_dot d_dot >= 0 is dissipated (Hunt & Crossley 1975).
template <class T>
T UnclippedNormalForce(const NormalContactParams& p, const T& d, const T& d_dot) {
  if (p.law == NormalContactLaw::kKelvinVoigt) return p.stiffness * d + p.damping * d_dot;
  return SignedPower(d, p.exponent) * (p.stiffness + p.damping * d_dot);
}

/// The factor of the normal force that vanishes when the contact would start
/// to pull: K + D d_dot for HC (the d^n factor is positive in contact), the
/// whole force K d + D d_dot for KV. Lift-off guard "force vanishes".
template <class T>
T NormalForceSignFactor(const NormalContactParams& p, const T& d, const T& d_dot) {
  if (p.law == NormalContactLaw::kKelvinVoigt) return p.stiffness * d + p.damping * d_dot;
  return p.stiffness + p.damping * d_dot;
}

/// Elastic energy stored at penetration d: K d^(n+1)/(n+1) (HC), K d^2/2 (KV).
template <class T>
T NormalContactElasticEnergy(const NormalContactParams& p, const T& d) {
  if (p.law == NormalContactLaw::kKelvinVoigt) return 0.5 * p.stiffness * d * d;
  return p.stiffness * SignedPower(d, p.exponent + 1.0) / (p.exponent + 1.0);
}

/// Power dissipated by the damping term: D d^n d_dot^2 (HC), D d_dot^2 (KV).
template <class T>
T NormalContactDampingPower(const NormalContactParams& p, const T& d, const T& d_dot) {
  if (p.law == NormalContactLaw::kKelvinVoigt) return p.damping * d_dot * d_dot;
  return p.damping * SignedPower(d, p.exponent) * d_dot * d_dot;
}

/// chi = D v_in / K of the Hunt-Crossley law that gives restitution e, the root
/// of ln[(1 + chi)/(1 - chi e)] = chi (1 + e) (docs/theory.md section 2, gravity neglected;
/// independent of n and of the mass). Requires 0 < e <= 1; chi = 0 for e = 1.
double HuntCrossleyChiForRestitution(double restitution);

/// Inverse: the restitution of an HC impact with chi = D v_in / K >= 0.
double HuntCrossleyRestitutionForChi(double chi);

/// Damping D [N s/m^(n+1)] that gives restitution e for an impact at speed
/// v_in > 0 with stiffness K: D = chi(e) K / v_in.
double HuntCrossleyDampingForRestitution(double stiffness, double restitution, double impact_speed);

/// Restitution of a Kelvin-Voigt contact with the force clipped at zero (the
/// ball leaves when K d + D d_dot = 0), mass m, gravity neglected: constant,
/// independent of impact speed. Underdamped and overdamped cases.
double KelvinVoigtRestitution(double stiffness, double damping, double mass);

/// Restitution of contact law `p` for a ball of mass m [kg] striking at
/// `impact_speed` [m/s] > 0: the exact Hunt-Crossley relation or the
/// Kelvin-Voigt closed form above.
double ContactRestitution(const NormalContactParams& p, double mass, double impact_speed);

/// `p` with the damping that gives restitution `restitution` in (0, 1] at
/// `impact_speed` (Hunt-Crossley: closed form; Kelvin-Voigt: bisection on
/// the monotone e(D)). The caller checks the range.
NormalContactParams WithRestitution(const NormalContactParams& p, double mass, double restitution,
                                    double impact_speed);

}  // namespace dribble
