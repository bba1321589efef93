#include "model/physics/normal_contact.h"

#include <cmath>
#include <stdexcept>

namespace dribble {

namespace {

// Physical ranges: 1e12 N/m is stiffer than a steel anvil under a ball
// (the default floor is 4.1e4 N/m).
constexpr FieldRange<NormalContactParams> kNormalContactRanges[] = {
    {"stiffness", &NormalContactParams::stiffness, Positive(1e12, "N/m^n")},
    {"damping", &NormalContactParams::damping, NonNegative(1e12, "N s/m^(n+1)")},
};

}  // namespace

std::vector<Field<NormalContactParams>> NormalContactFields() {
  return Fields(kNormalContactRanges);
}

ValidationReport Validate(const NormalContactParams& contact) {
  ValidationReport report;
  report.RequireInRanges(contact, kNormalContactRanges);
  if (contact.law == NormalContactLaw::kHuntCrossley) {
    // n >= 1 keeps the force and its derivative continuous at d = 0, which is
    // what makes the saltation matrix the identity at touch-down.
    report.RequireInRange("exponent", contact.exponent, 1.0, 3.0);
  }
  return report;
}

namespace {

// ln[(1+chi)/(1-chi e)] - chi (1+e): negative between 0 and the root,
// positive beyond (docs/theory.md section 2).
double RestitutionResidual(double chi, double e) {
  return std::log1p(chi) - std::log1p(-chi * e) - chi * (1.0 + e);
}

template <class F>
double Bisect(F f, double lo, double hi) {
  for (int i = 0; i < 200 && hi - lo > 1e-15 * std::max(1.0, std::abs(hi)); ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double HuntCrossleyChiForRestitution(double e) {
  if (!(e > 0.0 && e <= 1.0)) {
    throw std::invalid_argument("restitution must be in (0, 1], got " + FormatNumber(e));
  }
  if (e == 1.0) return 0.0;
  // The root lies in (0, 1/e); the residual tends to +inf at 1/e.
  return Bisect([e](double chi) { return RestitutionResidual(chi, e); }, 0.0,
                (1.0 / e) * (1.0 - 1e-15));
}

double HuntCrossleyRestitutionForChi(double chi) {
  if (!(chi >= 0.0) || !std::isfinite(chi)) {
    throw std::invalid_argument("chi must be >= 0, got " + FormatNumber(chi));
  }
  if (chi == 0.0) return 1.0;
  // For fixed chi the residual rises monotonically in e: negative at e = 0
  // (ln(1+chi) < chi), positive at e = min(1, 1/chi).
  const double hi = std::min(1.0, (1.0 / chi) * (1.0 - 1e-15));
  return Bisect([chi](double e) { return RestitutionResidual(chi, e); }, 0.0, hi);
}

double HuntCrossleyDampingForRestitution(double stiffness, double restitution,
                                         double impact_speed) {
  if (!(impact_speed > 0.0)) {
    throw std::invalid_argument("impact speed must be > 0, got " + FormatNumber(impact_speed));
  }
  return HuntCrossleyChiForRestitution(restitution) * stiffness / impact_speed;
}

double KelvinVoigtRestitution(double stiffness, double damping, double mass) {
  const double w0 = std::sqrt(stiffness / mass);
  const double zeta = damping / (2.0 * std::sqrt(stiffness * mass));
  if (zeta == 0.0) return 1.0;
  if (zeta < 1.0) {
    // d = (v/wd) e^{-s t} sin(wd t); the force K d + D d' vanishes where
    // tan(wd t) = -2 zeta sqrt(1-zeta^2) / (1 - 2 zeta^2).
    const double root = std::sqrt(1.0 - zeta * zeta);
    const double wd = w0 * root;
    const double sigma = zeta * w0;
    const double theta = M_PI - std::atan2(2.0 * zeta * root, 1.0 - 2.0 * zeta * zeta);
    const double t = theta / wd;
    return -std::exp(-sigma * t) * (std::cos(theta) - sigma / wd * std::sin(theta));
  }
  // Overdamped or critical: d = (e^{r1 t} - e^{r2 t})/(r1 - r2) per unit speed
  // (critical: t e^{-w0 t}); find the first zero of the force by bisection.
  const double sigma = zeta * w0;
  const double disc = std::sqrt(std::max(0.0, sigma * sigma - w0 * w0));
  const double r1 = -sigma + disc, r2 = -sigma - disc;
  auto displacement = [&](double t) {
    return disc > 0.0 ? (std::exp(r1 * t) - std::exp(r2 * t)) / (r1 - r2) : t * std::exp(-w0 * t);
  };
  auto rate = [&](double t) {
    return disc > 0.0 ? (r1 * std::exp(r1 * t) - r2 * std::exp(r2 * t)) / (r1 - r2)
                      : (1.0 - w0 * t) * std::exp(-w0 * t);
  };
  auto force = [&](double t) { return stiffness * displacement(t) + damping * rate(t); };
  double hi = 1.0 / w0;
  while (force(hi) > 0.0) hi *= 2.0;
  const double t = Bisect([&](double s) { return -force(s); }, 0.0, hi);
  return -rate(t);
}

double ContactRestitution(const NormalContactParams& p, double mass, double impact_speed) {
  if (p.law == NormalContactLaw::kHuntCrossley) {
    return HuntCrossleyRestitutionForChi(p.damping * impact_speed / p.stiffness);
  }
  return KelvinVoigtRestitution(p.stiffness, p.damping, mass);
}

NormalContactParams WithRestitution(const NormalContactParams& p, double mass, double restitution,
                                    double impact_speed) {
  NormalContactParams out = p;
  if (p.law == NormalContactLaw::kHuntCrossley) {
    out.damping = HuntCrossleyDampingForRestitution(p.stiffness, restitution, impact_speed);
    return out;
  }
  // Kelvin-Voigt: e(D) falls monotonically from 1 at D = 0; bisect on D.
  double lo = 0.0, hi = 2.0 * std::sqrt(p.stiffness * mass);
  while (KelvinVoigtRestitution(p.stiffness, hi, mass) > restitution) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-14 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (KelvinVoigtRestitution(p.stiffness, mid, mass) > restitution ? lo : hi) = mid;
  }
  out.damping = 0.5 * (lo + hi);
  return out;
}

}  // namespace dribble
