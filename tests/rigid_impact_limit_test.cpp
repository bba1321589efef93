// Rigid-contact limit of the 1-DoF model (docs/theory.md sections 2 and 5; Holmes 1982).
//
// The reference is built here, independently of model/: the exact impact map
// of a ball that flies ballistically between a fixed floor (restitution law
// of the floor contact model) and a rigid, sinusoidally moving hand surface
// (elastic impact: the relative velocity is reversed). Its stroboscopic map
// over one hand period, its fixed point and its Jacobian (flows and saltation
// matrices; the Hunt-Crossley floor needs d(e(v) v)/dv, not e) are computed
// to machine precision. The compliant model, with floor and finger stiffness
// K and damping scaled so that the restitution law stays the same, must
// converge to it as K grows: its contacts last ~pi sqrt(m/K), during which
// the hand moves, so the multipliers differ by O(K^-1/2).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/analysis/periodic_orbit.h"
#include "model/physics/normal_contact.h"
#include "test_support.h"

namespace dribble {
namespace {

using testing::kPaperOrbitHeight_m;
using testing::kPaperOrbitVelocity_mps;
using testing::kRelativeRoundOff;
using testing::kRoundOff;
using testing::kUlpRoundOff;
using testing::UnitInLastDigit;

// ---------------------------------------------------------------------------
// Reference: the rigid impact map (no model/ code below this line until the
// compliant section).

using Vec2 = std::array<double, 2>;
using Mat2 = std::array<std::array<double, 2>, 2>;

Mat2 Mul(const Mat2& a, const Mat2& b) {
  Mat2 c{};
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
  }
  return c;
}

Mat2 Identity2() { return Mat2{{{1.0, 0.0}, {0.0, 1.0}}}; }

// Bisection to the floating-point limit on a bracket with f(lo) < 0 <= f(hi).
template <class F>
double BisectRoot(F f, double lo, double hi) {
  for (int i = 0; i < 400; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (f(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Hunt-Crossley impact (F = d^n (K + D d'), gravity neglected): with
// chi = D v_in / K, the restitution e solves (docs/theory.md section 2)
//   G(chi, e) = ln[(1 + chi)/(1 - chi e)] - chi (1 + e) = 0.
// Derivation: m v dv/dd = -d^n (K + D v) and v_out = e v_in integrate to it.
double HcResidual(double chi, double e) {
  return std::log1p(chi) - std::log1p(-chi * e) - chi * (1.0 + e);
}

// G(chi, .) rises on (0, min(1, 1/chi)) (dG/de = chi^2 e/(1 - chi e) > 0)
// from G(chi, 0) = ln(1 + chi) - chi < 0.
double HcRestitution(double chi) {
  if (chi <= 0.0) return 1.0;
  const double hi = std::min(1.0, 1.0 / chi);
  if (HcResidual(chi, hi) <= 0.0) return hi;  // chi below rounding
  return BisectRoot([&](double e) { return HcResidual(chi, e); }, 0.0, hi);
}

// Inverse: for fixed e < 1, G(0, e) = 0 with dG/dchi = 0 and
// d2G/dchi2 = e^2 - 1 < 0 there, so G(., e) < 0 on (0, chi*) and rises to
// +infinity at chi = 1/e.
double HcChi(double e) {
  if (e >= 1.0) return 0.0;
  return BisectRoot([&](double chi) { return HcResidual(chi, e); }, 1e-12, 1.0 / e);
}

// de/dchi by implicit differentiation of G.
double HcRestitutionSlope(double chi) {
  const double e = HcRestitution(chi);
  const double g_chi = 1.0 / (1.0 + chi) + e / (1.0 - chi * e) - (1.0 + e);
  const double g_e = chi * chi * e / (1.0 - chi * e);
  return -g_chi / g_e;
}

// Clipped Kelvin-Voigt impact (F = K d + D d', the ball leaves where F = 0),
// gravity neglected, unit impact speed: closed-form damped motion, lift-off
// time by bisection on the force. Constant restitution (independent of v).
double KvRestitution(double zeta) {
  const double root = std::sqrt(1.0 - zeta * zeta);  // underdamped, w0 = 1
  const double wd = root, sigma = zeta;
  auto d = [&](double t) { return std::exp(-sigma * t) * std::sin(wd * t) / wd; };
  auto rate = [&](double t) {
    return std::exp(-sigma * t) * (std::cos(wd * t) - sigma / wd * std::sin(wd * t));
  };
  auto force = [&](double t) { return d(t) + 2.0 * zeta * rate(t); };  // over K
  // Positive at t -> 0+ (2 zeta), negative at the end of the half wave t = pi/wd.
  const double t = BisectRoot([&](double s) { return -force(s); }, 1e-9, M_PI / wd);
  return -rate(t);
}

double KvDampingRatioFor(double e) {  // e falls as zeta rises
  return BisectRoot([&](double z) { return e - KvRestitution(z); }, 1e-9, 0.7);
}

struct RigidSystem {
  double g = 9.81, radius = 0.1194;
  double center = 0.85, amplitude = 0.10, period = 0.45, phase = M_PI;
  bool hunt_crossley = false;
  double restitution = 0.8;    ///< constant e (Kelvin-Voigt floor)
  double damping_ratio = 0.0;  ///< c = D/K [s/m] (Hunt-Crossley floor): chi = c v_in

  double omega() const { return 2.0 * M_PI / period; }
  // Finger contact surface s(t) = z_H(t) (dx = 0): the ball's top touches it.
  double S(double t) const { return center + amplitude * std::sin(omega() * t + phase); }
  double Sd(double t) const { return amplitude * omega() * std::cos(omega() * t + phase); }
  double Sdd(double t) const {
    return -amplitude * omega() * omega() * std::sin(omega() * t + phase);
  }
  // Rebound speed phi(u) = e(u) u for impact speed u > 0, and dphi/du.
  double Phi(double u) const {
    return (hunt_crossley ? HcRestitution(damping_ratio * u) : restitution) * u;
  }
  double PhiSlope(double u) const {
    if (!hunt_crossley) return restitution;
    const double chi = damping_ratio * u;
    return HcRestitution(chi) + chi * HcRestitutionSlope(chi);
  }
};

struct RigidImpact {
  double t;
  bool at_hand;
  double v_before, v_after;
};

struct RigidMap {
  Vec2 image;
  Mat2 jacobian;  ///< d image / d (z, v)
  std::vector<RigidImpact> impacts;
};

// The stroboscopic map (z, v)(t0) -> (z, v)(t0 + T) with its Jacobian: the
// flow's [[1, tau], [0, 1]] between impacts and at each impact the saltation
// matrix S = DR + (f+ - DR f- - dR/dt) grad(g)^T / (dg/dt + grad(g) f-):
//  floor, g = z - r, R = (z, phi(-v)):
//    S = [[v+/v-, 0], [-g (1 + phi')/v-, -phi']];
//  hand, g = z + r - s(t), R = (z, 2 s' - v):
//    S = [[-1, 0], [-2 (g + s'')/(v- - s'), -1]].
RigidMap EvaluateRigid(const RigidSystem& p, const Vec2& y0) {
  RigidMap out;
  double t = 0.0, z = y0[0], v = y0[1];
  Mat2 jac = Identity2();
  const double t_end = p.period;
  const double scan = p.period / 4000.0;  // hand-guard bracketing step
  bool after_hand = false;
  auto flow = [&](double tau) {
    z += v * tau - 0.5 * p.g * tau * tau;
    v -= p.g * tau;
    jac = Mul(Mat2{{{1.0, tau}, {0.0, 1.0}}}, jac);
    t += tau;
  };
  for (int k = 0; k < 40; ++k) {
    // Floor: the descending root of z + v tau - g tau^2/2 = r.
    const double disc = v * v + 2.0 * p.g * (z - p.radius);
    if (z < p.radius - 1e-12 || disc < 0.0) throw std::runtime_error("ball below the floor");
    const double tau_floor = (v + std::sqrt(disc)) / p.g;
    // Hand: first rise through 0 of h(tau) = z(tau) + r - s(t + tau). The
    // scan step bounds a missed grazing excursion to (g + A w^2) scan^2 / 8
    // ~ 5e-8 m.
    const double z0 = z, v0 = v, tb = t;
    auto h = [&](double tau) {
      return z0 + v0 * tau - 0.5 * p.g * tau * tau + p.radius - p.S(tb + tau);
    };
    double tau_hand = INFINITY;
    const double horizon = std::min(tau_floor, t_end - t);
    double a = 0.0, ha = after_hand ? -1.0 : h(0.0);
    if (ha >= 0.0) throw std::runtime_error("ball above the hand surface");
    while (a < horizon) {
      const double b = std::min(a + scan, horizon), hb = h(b);
      if (hb >= 0.0) {
        tau_hand = BisectRoot(h, a, b);
        break;
      }
      a = b;
    }
    const double tau = std::min(tau_floor, tau_hand);
    if (t + tau > t_end) {
      flow(t_end - t);
      break;
    }
    flow(tau);
    const double vm = v;
    if (tau_hand < tau_floor) {
      const double sd = p.Sd(t), sdd = p.Sdd(t);
      if (vm - sd <= 0.0) throw std::runtime_error("grazing hand impact");
      v = 2.0 * sd - vm;
      z = p.S(t) - p.radius;
      jac = Mul(Mat2{{{-1.0, 0.0}, {-2.0 * (p.g + sdd) / (vm - sd), -1.0}}}, jac);
      after_hand = true;
    } else {
      const double u = -vm, dphi = p.PhiSlope(u);
      v = p.Phi(u);
      z = p.radius;
      jac = Mul(Mat2{{{v / vm, 0.0}, {-p.g * (1.0 + dphi) / vm, -dphi}}}, jac);
      after_hand = false;
    }
    out.impacts.push_back({t, tau_hand < tau_floor, vm, v});
  }
  out.image = {z, v};
  out.jacobian = jac;
  return out;
}

// Newton on P(y) - y with the analytic Jacobian.
Vec2 RigidFixedPoint(const RigidSystem& p, Vec2 y) {
  for (int it = 0; it < 50; ++it) {
    const RigidMap m = EvaluateRigid(p, y);
    const double r0 = m.image[0] - y[0], r1 = m.image[1] - y[1];
    if (std::hypot(r0, r1) < 1e-14) break;
    Mat2 a = m.jacobian;
    a[0][0] -= 1.0;
    a[1][1] -= 1.0;
    const double det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    y[0] -= (a[1][1] * r0 - a[0][1] * r1) / det;
    y[1] -= (-a[1][0] * r0 + a[0][0] * r1) / det;
  }
  return y;
}

using Pair = std::array<std::complex<double>, 2>;

Pair Eigenvalues(double trace, double det) {
  const std::complex<double> s = std::sqrt(std::complex<double>(0.25 * trace * trace - det));
  return {0.5 * trace + s, 0.5 * trace - s};
}

Pair Eigenvalues(const Mat2& m) {
  return Eigenvalues(m[0][0] + m[1][1], m[0][0] * m[1][1] - m[0][1] * m[1][0]);
}

// max |a_i - b_pi(i)| over the better of the two matchings.
double PairDistance(const Pair& a, const Pair& b) {
  const double same = std::max(std::abs(a[0] - b[0]), std::abs(a[1] - b[1]));
  const double swapped = std::max(std::abs(a[0] - b[1]), std::abs(a[1] - b[0]));
  return std::min(same, swapped);
}

// ---------------------------------------------------------------------------
// The cases: the paper's hand (z_H = 0.85 + 0.10 sin(2 pi t/0.45 + pi)),
// ball r = 0.1194 m, m = 0.6 kg.

constexpr double kMass = 0.6;
constexpr double kKvRestitution = 0.8;
// Hunt-Crossley: the paper's D/K = 2.9e3/4.1e4 s/m, kept for every K, keeps
// e(v) (chi = (D/K) v).
constexpr double kHcDampingOverStiffness = 2.9e3 / 4.1e4;

RigidSystem MakeRigid(bool hunt_crossley) {
  RigidSystem p;
  p.hunt_crossley = hunt_crossley;
  p.restitution = kKvRestitution;
  p.damping_ratio = kHcDampingOverStiffness;
  return p;
}

// Reference: the rigid impact map's Jacobian is right (central differences of
// the map itself) and the restitution helpers are consistent.
// Central differences at h = 1e-5 (eps / h = 2e-11 of round-off, h^2 times
// the third derivative of truncation), and the model's helpers against this
// file's independent root solves: bounds with margin, not derived.
constexpr double kCentralDifference = 1e-8, kIndependentSolution = 1e-9;

TEST(RigidImpactMap, RestitutionRelationsMatchTheirDefinitions) {
  // docs/theory.md section 2 table (exact row): 0.167, 0.373, 0.975 for e = 0.9,
  // 0.8, 0.6. The first is the root 0.166482 rounded up (G(0.167, 0.9) =
  // 8e-6 > 0, G(0.1665, 0.9) = 3e-7 > 0, G(0.1664, 0.9) < 0).
  EXPECT_NEAR(HcChi(0.9), 0.16648, UnitInLastDigit(0.16648, 5));
  EXPECT_NEAR(HcChi(0.8), 0.37315, UnitInLastDigit(0.37315, 5));
  EXPECT_NEAR(HcChi(0.6), 0.97487, UnitInLastDigit(0.97487, 5));
  for (double e : {0.9, 0.8, 0.6}) EXPECT_NEAR(HcResidual(HcChi(e), e), 0.0, kUlpRoundOff);
  for (double chi : {0.05, 0.2, 0.373, 0.8, 1.5}) {
    EXPECT_NEAR(HcChi(HcRestitution(chi)), chi, kRelativeRoundOff * std::max(1.0, chi));
    const double h = 1e-5;
    const double fd = (HcRestitution(chi + h) - HcRestitution(chi - h)) / (2 * h);
    EXPECT_NEAR(HcRestitutionSlope(chi), fd, kCentralDifference) << "chi " << chi;
    // The model's helpers agree with this independent solution.
    EXPECT_NEAR(HuntCrossleyRestitutionForChi(chi), HcRestitution(chi), kIndependentSolution);
  }
  // Kelvin-Voigt: the damping ratio for e = 0.8 and the model's closed form.
  const double zeta = KvDampingRatioFor(kKvRestitution);
  EXPECT_NEAR(KvRestitution(zeta), kKvRestitution,
              100.0 * kUlpRoundOff);  // a root solve, then the closed form
  const double k = 1e5;
  EXPECT_NEAR(KelvinVoigtRestitution(k, 2 * zeta * std::sqrt(k * kMass), kMass), kKvRestitution,
              kIndependentSolution);
}

// The impact map's central differences at h = 1e-5: its third derivative is larger
// at the impacts (a bound, not derived).
constexpr double kMapCentralDifference = 1e-7;

TEST(RigidImpactMap, JacobianEqualsFiniteDifferencesAtTheFixedPoint) {
  for (bool hc : {false, true}) {
    const RigidSystem p = MakeRigid(hc);
    const Vec2 y = RigidFixedPoint(p, {kPaperOrbitHeight_m, kPaperOrbitVelocity_mps});
    const RigidMap m = EvaluateRigid(p, y);
    EXPECT_LT(std::hypot(m.image[0] - y[0], m.image[1] - y[1]), 1e-13);
    // One floor impact, then one hand impact per period.
    ASSERT_EQ(m.impacts.size(), 2u);
    EXPECT_FALSE(m.impacts[0].at_hand);
    EXPECT_TRUE(m.impacts[1].at_hand);
    for (int j = 0; j < 2; ++j) {
      const double h = 1e-5;
      Vec2 yp = y, ym = y;
      yp[j] += h;
      ym[j] -= h;
      const RigidMap mp = EvaluateRigid(p, yp), mm = EvaluateRigid(p, ym);
      for (int i = 0; i < 2; ++i) {
        const double fd = (mp.image[i] - mm.image[i]) / (2 * h);
        EXPECT_NEAR(m.jacobian[i][j], fd, kMapCentralDifference)
            << (hc ? "HC" : "KV") << " d" << i << "/d" << j;
      }
    }
    const Mat2& jm = m.jacobian;
    const double det = jm[0][0] * jm[1][1] - jm[0][1] * jm[1][0];
    if (!hc) {
      // Area: e^2 from the floor impact (flux ratio times e), 1 from the
      // elastic hand impact.
      EXPECT_NEAR(det, kKvRestitution * kKvRestitution, kRoundOff);
    } else {
      // phi'(u) e(u) at the floor impact speed u.
      const double u = -m.impacts[0].v_before;
      EXPECT_NEAR(det, p.PhiSlope(u) * p.Phi(u) / u, kRoundOff);
      // d(e v)/dv differs markedly from e: a Jacobian built with e would
      // fail the finite-difference check above.
      EXPECT_GT(p.Phi(u) / u - p.PhiSlope(u), 0.05);
    }
    const Pair lam = Eigenvalues(m.jacobian);
    EXPECT_LT(std::abs(lam[0]), 1.0);
    EXPECT_LT(std::abs(lam[1]), 1.0);
  }
}

// ---------------------------------------------------------------------------
// The compliant model at stiffness K.

ModelParams CompliantModel(bool hunt_crossley, double stiffness) {
  ModelParams p = testing::PaperModel(1);
  NormalContactParams& floor = p.floor.contact;
  floor.stiffness = stiffness;
  if (hunt_crossley) {
    floor.law = NormalContactLaw::kHuntCrossley;
    floor.exponent = 1.0;
    floor.damping = kHcDampingOverStiffness * stiffness;
  } else {
    floor.law = NormalContactLaw::kKelvinVoigt;
    floor.damping = 2.0 * KvDampingRatioFor(kKvRestitution) * std::sqrt(stiffness * kMass);
  }
  // Finger contact stiffness 3 E I / a^3 = K, elastic.
  FingerParams& f = p.finger;
  const double area_moment = f.width * std::pow(f.thickness, 3) / 12.0;
  f.material.youngs_modulus = stiffness * std::pow(f.contact_position, 3) / (3.0 * area_moment);
  f.damping = 0.0;
  return p;
}

struct CompliantResult {
  bool ok = false;
  std::string message;
  Pair multipliers;
  Eigen::VectorXd fixed_point;
  PeriodMetrics metrics;
};

CompliantResult SolveCompliant(bool hunt_crossley, double stiffness, const Vec2& guess,
                               double rtol) {
  CompliantResult out;
  const ModelParams params = CompliantModel(hunt_crossley, stiffness);
  InitialState init = testing::PaperInitialState();
  init.position.z() = guess[0];
  init.velocity.z() = guess[1];
  const DribbleModel model(params, init.position);
  const std::vector<double> x0 = model.MakeState(init);
  ReturnMap map(model, testing::TightSolver(rtol), ReturnMapOptions(), x0);
  OrbitOptions options;
  options.tolerance = 1e-9;
  const PeriodicOrbit orbit = FindPeriodicOrbit(map, map.Reduce(x0), options);
  out.ok = orbit.ok() && orbit.floquet.multipliers.size() == 2;
  out.message = ToString(orbit.status) + ": " + orbit.message;
  if (!out.ok) return out;
  out.multipliers = {orbit.floquet.multipliers[0], orbit.floquet.multipliers[1]};
  out.fixed_point = orbit.fixed_point;
  out.metrics = orbit.metrics;
  return out;
}

void CheckConvergence(bool hunt_crossley) {
  const char* law = hunt_crossley ? "Hunt-Crossley" : "Kelvin-Voigt";
  const RigidSystem rigid = MakeRigid(hunt_crossley);
  const Vec2 y_star = RigidFixedPoint(rigid, {kPaperOrbitHeight_m, kPaperOrbitVelocity_mps});
  const RigidMap m = EvaluateRigid(rigid, y_star);
  const Pair lam_rigid = Eigenvalues(m.jacobian);
  std::printf("%s rigid: y* = (%.6f, %.6f), multipliers %.6f%+.6fi, %.6f%+.6fi\n", law, y_star[0],
              y_star[1], lam_rigid[0].real(), lam_rigid[0].imag(), lam_rigid[1].real(),
              lam_rigid[1].imag());
  // Half decades from 1e4 to 1e7 N/m.
  std::vector<double> stiffnesses;
  for (int i = 0; i <= 6; ++i) stiffnesses.push_back(1e4 * std::pow(10.0, 0.5 * i));
  std::vector<double> errors, fixed_point_errors;
  std::vector<Pair> multipliers;
  for (double k : stiffnesses) {
    const CompliantResult c = SolveCompliant(hunt_crossley, k, y_star, 1e-10);
    ASSERT_TRUE(c.ok) << law << " K = " << k << ": " << c.message;
    // The same kind of orbit as the rigid map's: one floor contact, then
    // one hand contact per period.
    EXPECT_EQ(c.metrics.floor_contacts, 1) << law << " K = " << k;
    EXPECT_EQ(c.metrics.hand_contacts, 1) << law << " K = " << k;
    // The elastic finger contact lasts about half a period of the ball on
    // the spring, pi sqrt(m/K): the time scale of the error.
    const double half_wave = M_PI * std::sqrt(kMass / k);
    std::printf("%s K = %.3e: contact time hand %.4f, floor %.4f x pi sqrt(m/K) = %.3e s\n", law, k,
                c.metrics.contact_time_hand / half_wave, c.metrics.contact_time_floor / half_wave,
                half_wave);
    // The stiff finger's contact time against pi sqrt(m/K): 5 % (not derived).
    constexpr double kHalfWave = 0.05;
    if (k >= 1e6) {
      EXPECT_NEAR(c.metrics.contact_time_hand / half_wave, 1.0, kHalfWave) << law;
    }
    multipliers.push_back(c.multipliers);
    errors.push_back(PairDistance(c.multipliers, lam_rigid));
    fixed_point_errors.push_back(
        std::hypot(c.fixed_point[0] - y_star[0], c.fixed_point[1] - y_star[1]) /
        std::hypot(y_star[0], y_star[1]));
    std::printf(
        "%s K = %.3e: y* = (%.6f, %.6f) multipliers %.6f%+.6fi, %.6f%+.6fi, "
        "multiplier error %.3e, fixed-point error %.3e\n",
        law, k, c.fixed_point[0], c.fixed_point[1], c.multipliers[0].real(),
        c.multipliers[0].imag(), c.multipliers[1].real(), c.multipliers[1].imag(), errors.back(),
        fixed_point_errors.back());
  }
  const int n = static_cast<int>(stiffnesses.size());

  // The integration error is not what is measured: at the stiffest contact,
  // rtol 1e-12 moves the multipliers by far less than their distance to the
  // rigid map's.
  const CompliantResult fine = SolveCompliant(hunt_crossley, stiffnesses.back(), y_star, 1e-12);
  ASSERT_TRUE(fine.ok) << fine.message;
  const double solver_effect = PairDistance(fine.multipliers, multipliers.back());
  std::printf("%s K = %.0e: rtol 1e-10 -> 1e-12 moves the multipliers by %.2e\n", law,
              stiffnesses.back(), solver_effect);
  EXPECT_LT(solver_effect, 1e-2 * errors.back());

  // The error falls monotonically and is below 1e-2 at 1e7 N/m.
  for (int i = 1; i < n; ++i) {
    EXPECT_LT(errors[i], errors[i - 1]) << law << " K = " << stiffnesses[i];
    EXPECT_LT(fixed_point_errors[i], fixed_point_errors[i - 1]) << law << " K = " << stiffnesses[i];
  }
  EXPECT_LT(errors.back(), 1e-2) << law;
  EXPECT_LT(fixed_point_errors.back(), 1e-2) << law;

  // Rate: least-squares slope of log(error) over log(K) on the last decade
  // (three points). The contacts last t_c = pi sqrt(m/K) (linear spring;
  // the floor damping and the finger only shift the constant), and the
  // impact map is exact to first order in t_c (the hand moves by s' t_c and
  // gravity acts for t_c during a contact), so error = a K^-1/2 + b K^-1 + ...
  // and the local slope is -1/2 + O(sqrt(K_0/K)): its departure from -1/2
  // shrinks by sqrt(10) per decade. A band of +-0.1 around -1/2 on the last
  // decade tolerates a second-order term as large as the first at 1e5 N/m,
  // and excludes both a first-order (K^-1) and a square-root-of-error
  // (K^-1/4, e.g. a double multiplier) convergence.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = n - 3; i < n; ++i) {
    const double x = std::log(stiffnesses[i]), y = std::log(errors[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double slope = (3 * sxy - sx * sy) / (3 * sxx - sx * sx);
  const double first_decade_slope = std::log(errors[2] / errors[0]) / std::log(10.0);
  std::printf("%s: error ~ K^%.3f on 1e6..1e7 (K^%.3f on 1e4..1e5)\n", law, slope,
              first_decade_slope);
  ::testing::Test::RecordProperty(std::string(hunt_crossley ? "hc" : "kv") + "_rate",
                                  std::to_string(slope));
  EXPECT_GT(slope, -0.6) << law << ": observed rate K^" << slope;
  EXPECT_LT(slope, -0.4) << law << ": observed rate K^" << slope;

  // The limit is the rigid impact map itself, not merely something near it:
  // eliminating the K^-1/2 term (Richardson, K and 10 K) leaves a remainder
  // of the second order, well below the error at 1e7.
  const double q = std::sqrt(10.0);
  const Pair& a = multipliers[n - 3];  // 1e6
  const Pair& b = multipliers[n - 1];  // 1e7
  Pair extrapolated;
  // Match b's ordering to a's before combining.
  const bool swap = std::abs(a[0] - b[1]) < std::abs(a[0] - b[0]);
  for (int i = 0; i < 2; ++i) {
    extrapolated[i] = (q * b[swap ? 1 - i : i] - a[i]) / (q - 1.0);
  }
  const double extrapolated_error = PairDistance(extrapolated, lam_rigid);
  std::printf("%s: Richardson (1e6, 1e7) error %.2e\n", law, extrapolated_error);
  EXPECT_LT(extrapolated_error, 0.1 * errors.back()) << law;
}

TEST(RigidImpactLimit, KelvinVoigtFloorMultipliersConverge) { CheckConvergence(false); }
TEST(RigidImpactLimit, HuntCrossleyFloorMultipliersConverge) { CheckConvergence(true); }

}  // namespace
}  // namespace dribble
