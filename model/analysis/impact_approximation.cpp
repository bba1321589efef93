#include "model/analysis/impact_approximation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "model/physics/finger.h"
#include "model/physics/normal_contact.h"
#include "model/system/dynamics.h"

namespace dribble {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Instants of the touch-height table over one period.
constexpr int kTableSize = 1024;

// One contact along its normal: penetration d >= 0 from touch at rate
// `speed` > 0, d'' = -force(d, d')/m - pull(t), where pull [m/s^2] is the
// acceleration away from the surface (gravity, the hand frame's). Classical
// RK4 at 100 steps of the contact's linear time scale: its error (~1e-8
// relative) is far below the approximation's own.
template <class Pull, class Force>
ImpactResult IntegrateContact(double speed, double mass, double stiffness_scale, Pull pull,
                              Force force) {
  const double dt = M_PI * std::sqrt(mass / stiffness_scale) / 100.0;
  auto rate = [&](double t, double d, double v) {
    return -std::max(0.0, force(d, v)) / mass - pull(t);
  };
  double d = 0.0, v = speed, t = 0.0;
  for (int step = 0; step < 10000; ++step) {
    const double a1 = rate(t, d, v);
    const double a2 = rate(t + 0.5 * dt, d + 0.5 * dt * v, v + 0.5 * dt * a1);
    const double a3 = rate(t + 0.5 * dt, d + 0.5 * dt * (v + 0.5 * dt * a1), v + 0.5 * dt * a2);
    const double a4 = rate(t + dt, d + dt * (v + 0.5 * dt * a2), v + dt * a3);
    const double d_next = d + dt * (v + dt * (a1 + a2 + a3) / 6.0);
    const double v_next = v + dt * (a1 + 2.0 * a2 + 2.0 * a3 + a4) / 6.0;
    // Release: back through the surface, or the force gone (lift-off by
    // tension of a damped law) while moving out.
    const bool out = d_next <= 0.0 || (v_next < 0.0 && force(d_next, v_next) <= 0.0);
    if (out) {
      const double s = d_next <= 0.0 ? d / (d - d_next) : 1.0;  // linear inside the step
      return {t + s * dt, -(v + s * (v_next - v)), true};
    }
    d = d_next;
    v = v_next;
    t += dt;
  }
  return {t, 0.0, false};
}

// A root of f in [lo, hi], where f(lo) = f_lo and f(hi) have opposite signs.
template <class F>
double Bisect(F f, double lo, double hi, double f_lo, int iterations) {
  for (int i = 0; i < iterations; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double f_mid = f(mid);
    if (!std::isfinite(f_mid)) return kNaN;
    if ((f_mid < 0.0) == (f_lo < 0.0)) {
      lo = mid;
      f_lo = f_mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

ImpactApproximation::ImpactApproximation(const DribbleModel& model)
    : model_(model),
      period_(model.period()),
      gravity_(model.params().gravity),
      mass_(model.params().ball.mass),
      radius_(model.params().ball.radius) {
  const FingerParams& f = model.params().finger;
  finger_stiffness_ = FingerContactStiffness(f, model.flexural_rigidity(), f.contact_position);
  // The touch height over one period, and its rate and acceleration by
  // periodic central differences (error (2 pi dt / T)^2 / 12 ~ 3e-6 of the
  // hand's own: far below the approximation's).
  table_.resize(kTableSize);
  const double dt = period_ / kTableSize;
  for (int k = 0; k < kTableSize; ++k) table_[k].height = TouchHeight(k * dt);
  for (int k = 0; k < kTableSize; ++k) {
    const double before = table_[(k + kTableSize - 1) % kTableSize].height;
    const double after = table_[(k + 1) % kTableSize].height;
    table_[k].rate = (after - before) / (2.0 * dt);
    table_[k].acceleration = (after - 2.0 * table_[k].height + before) / (dt * dt);
  }
}

double ImpactApproximation::TouchHeight(double t) const {
  // The deflection d_H of a ball on the locked vertical line is affine in
  // its height (a plane in the hand frame): two evaluations give the root.
  auto contact_at = [&](double z) {
    InitialState s;
    s.position = model_.locked_position();
    s.position.z() = z;
    s.time = t;
    const std::vector<double> x = model_.MakeState(s);
    return EvaluateContacts(model_, ContactMode{}, Unpack(model_, t, x.data()));
  };
  const double d0 = contact_at(0.0).deflection, d1 = contact_at(1.0).deflection;
  if (!(std::abs(d1 - d0) > 1e-12)) return kNaN;  // the strip stands vertical
  const double z = -d0 / (d1 - d0);
  const ContactState<double> c = contact_at(z);
  const FingerParams& f = model_.params().finger;
  if (c.arc_length <= f.clamp_margin || c.arc_length > f.length ||
      std::abs(c.ball_in_hand.y()) > 0.5 * f.width) {
    return kNaN;
  }
  return z;
}

ImpactApproximation::Touch ImpactApproximation::TouchAt(double t) const {
  const double u = t / period_ * kTableSize;
  const double cell = std::floor(u);
  const double s = u - cell;
  const int k = ((static_cast<int>(cell) % kTableSize) + kTableSize) % kTableSize;
  const Touch& a = table_[k];
  const Touch& b = table_[(k + 1) % kTableSize];
  return {a.height + s * (b.height - a.height), a.rate + s * (b.rate - a.rate),
          a.acceleration + s * (b.acceleration - a.acceleration)};
}

ImpactResult ImpactApproximation::FloorImpact(double speed) const {
  const NormalContactParams& p = model_.params().floor.contact;
  // The stiffness at the penetration of an undamped impact, for the step.
  const double n = p.law == NormalContactLaw::kKelvinVoigt ? 1.0 : p.exponent;
  const double d_max =
      std::pow((n + 1.0) * mass_ * speed * speed / (2.0 * p.stiffness), 1.0 / (n + 1.0));
  const double scale = p.stiffness * std::pow(std::max(d_max, 1e-9), n - 1.0);
  return IntegrateContact(
      speed, mass_, scale, [&](double) { return gravity_; },
      [&](double d, double v) { return UnclippedNormalForce(p, d, v); });
}

ImpactResult ImpactApproximation::FingerImpact(double speed, double touch) const {
  const double foam = model_.params().finger.damping;
  // In the hand's frame the ball is pulled off the finger by gravity and by
  // the frame's own upward acceleration, followed through the contact.
  return IntegrateContact(
      speed, mass_, finger_stiffness_,
      [&](double t) { return gravity_ + TouchAt(touch + t).acceleration; },
      [&](double d, double v) { return finger_stiffness_ * d + foam * d * v; });
}

ApproximateCycle ImpactApproximation::Cycle(double theta, double incoming,
                                            ApproximationFailure* failure) const {
  ApproximateCycle c;
  c.theta = theta;
  c.incoming = incoming;
  c.returning = kNaN;
  auto fail = [&](ApproximationFailure why) {
    if (failure) *failure = why;
    return c;
  };
  if (failure) *failure = ApproximationFailure::kNone;
  const Touch touch = TouchAt(theta);
  if (!std::isfinite(touch.height) || !std::isfinite(touch.acceleration)) {
    return fail(ApproximationFailure::kNotUnderStrip);
  }
  c.touch_height = touch.height;
  c.hand_rate = touch.rate;
  if (!(incoming > touch.rate) || touch.height <= radius_) {
    return fail(ApproximationFailure::kApexBelowFinger);
  }
  const ImpactResult finger = FingerImpact(incoming - touch.rate, theta);
  c.finger_contact_s = finger.duration_s;
  // Released with the surface's velocity then, minus the exit speed relative to it.
  const Touch release = TouchAt(theta + finger.duration_s);
  c.release_velocity = release.rate - finger.exit_speed;
  if (!finger.released || c.release_velocity >= 0.0 || !std::isfinite(release.height)) {
    return fail(ApproximationFailure::kStaysOnFinger);
  }
  const double drop = release.height - radius_;
  if (drop <= 0.0) return fail(ApproximationFailure::kNotUnderStrip);
  c.floor_speed = std::sqrt(c.release_velocity * c.release_velocity + 2.0 * gravity_ * drop);
  c.fall_s = (c.release_velocity + c.floor_speed) / gravity_;
  const ImpactResult floor = FloorImpact(c.floor_speed);
  c.floor_contact_s = floor.duration_s;
  if (!floor.released) return fail(ApproximationFailure::kNoEnergyBalance);
  // Back up to the touch height one period on (the hand is periodic).
  const double climb = touch.height - radius_;
  const double u2 = floor.exit_speed * floor.exit_speed - 2.0 * gravity_ * climb;
  if (u2 <= 0.0) return fail(ApproximationFailure::kApexBelowFinger);
  c.returning = std::sqrt(u2);
  c.rise_s = (floor.exit_speed - c.returning) / gravity_;
  return c;
}

double ImpactApproximation::TimedIncoming(double theta, ApproximationFailure* failure) const {
  // The cycle's duration minus T over a grid of incoming speeds, then
  // bisection on the first bracket where it changes sign.
  auto residual = [&](double w, ApproximationFailure* why) {
    const ApproximateCycle c = Cycle(theta, w, why);
    return *why == ApproximationFailure::kNone ? c.duration() - period_ : kNaN;
  };
  const Touch touch = TouchAt(theta);
  if (!std::isfinite(touch.height)) {
    if (failure) *failure = ApproximationFailure::kNotUnderStrip;
    return kNaN;
  }
  // Geometric in the speed relative to the finger, from 1 cm/s to 20 m/s:
  // slow approaches need the finer steps.
  constexpr int kSpeeds = 16;
  const double w_min = std::max(0.0, touch.rate);  // [m/s]
  double w_prev = kNaN, r_prev = kNaN;
  ApproximationFailure last = ApproximationFailure::kApexBelowFinger;
  bool any_cycle = false;
  for (int k = 0; k < kSpeeds; ++k) {
    const double w = w_min + 0.01 * std::pow(2000.0, static_cast<double>(k) / (kSpeeds - 1));
    ApproximationFailure why;
    const double r = residual(w, &why);
    if (why != ApproximationFailure::kNone) last = why;
    any_cycle = any_cycle || std::isfinite(r);
    if (!std::isfinite(r)) continue;  // a bracket may span speeds without a cycle
    if (std::isfinite(r_prev) && (r < 0.0) != (r_prev < 0.0)) {
      ApproximationFailure ignored;
      const double root =
          Bisect([&](double x) { return residual(x, &ignored); }, w_prev, w, r_prev, 30);
      if (std::isfinite(root)) {
        if (failure) *failure = ApproximationFailure::kNone;
        return root;
      }
    }
    w_prev = w;
    r_prev = r;
  }
  // Cycles that never last one period: the hand's timing admits none.
  if (failure) *failure = any_cycle ? ApproximationFailure::kNoEnergyBalance : last;
  return kNaN;
}

ApproximationSurvey ImpactApproximation::Survey(int grid) const {
  ApproximationSurvey out;
  out.period = period_;
  // The energy mismatch of the timed cycle at each phase of the grid.
  std::vector<double> mismatch(grid, kNaN);
  for (int k = 0; k < grid; ++k) {
    const double theta = period_ * k / grid;
    ApproximationFailure why;
    const double w = TimedIncoming(theta, &why);
    out.phases.push_back(theta);
    out.failures.push_back(why);
    out.cycles.push_back(why == ApproximationFailure::kNone ? Cycle(theta, w, nullptr)
                                                            : ApproximateCycle{});
    if (why == ApproximationFailure::kNone) mismatch[k] = out.cycles.back().returning - w;
  }
  auto mismatch_at = [&](double theta) {
    const double w = TimedIncoming(theta, nullptr);
    return std::isfinite(w) ? Cycle(theta, w, nullptr).returning - w : kNaN;
  };
  // Brackets between valid phases, across at most two without a cycle.
  for (int k = 0; k < grid; ++k) {
    if (!std::isfinite(mismatch[k])) continue;
    int next = (k + 1) % grid, gap = 0;
    while (!std::isfinite(mismatch[next]) && gap < 2) {
      next = (next + 1) % grid;
      ++gap;
    }
    if (!std::isfinite(mismatch[next])) continue;
    if ((mismatch[k] < 0.0) == (mismatch[next] < 0.0)) continue;
    const double hi = next <= k ? out.phases[next] + period_ : out.phases[next];
    double theta = Bisect(mismatch_at, out.phases[k], hi, mismatch[k], 30);
    if (!std::isfinite(theta)) {
      // A phase without a cycle inside the bracket: the linear root of the
      // mismatch, or failing that the bracket's end nearer to it; a seed
      // need only be near.
      const double s = mismatch[k] / (mismatch[k] - mismatch[next]);
      theta = out.phases[k] + s * (hi - out.phases[k]);
      if (!std::isfinite(TimedIncoming(theta, nullptr))) theta = s < 0.5 ? out.phases[k] : hi;
    }
    const double w = TimedIncoming(theta, nullptr);
    if (!std::isfinite(w)) continue;
    ApproximateOrbit orbit;
    orbit.cycle = Cycle(theta, w, nullptr);
    // Mid-fall from the finger: in flight, far from both contacts.
    const ApproximateCycle& c = orbit.cycle;
    const double half = 0.5 * c.fall_s;
    const double release_height = TouchAt(c.theta + c.finger_contact_s).height;
    orbit.section_time = c.theta + c.finger_contact_s + half;
    orbit.height = release_height + c.release_velocity * half - 0.5 * gravity_ * half * half;
    orbit.velocity = c.release_velocity - gravity_ * half;
    out.orbits.push_back(orbit);
  }
  return out;
}

std::string ApproximationSurvey::Explain() const {
  int missing = 0, timed = 0, below = 0, stays = 0;
  double least = std::numeric_limits<double>::infinity();
  double most = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < failures.size(); ++k) {
    switch (failures[k]) {
      case ApproximationFailure::kNotUnderStrip:
        ++missing;
        break;
      case ApproximationFailure::kApexBelowFinger:
        ++below;
        break;
      case ApproximationFailure::kStaysOnFinger:
        ++stays;
        break;
      case ApproximationFailure::kNoEnergyBalance:
        break;
      case ApproximationFailure::kNone: {
        ++timed;
        const double ratio = cycles[k].returning / cycles[k].incoming;
        least = std::min(least, ratio);
        most = std::max(most, ratio);
        break;
      }
    }
  }
  std::ostringstream why;
  const int n = static_cast<int>(failures.size());
  if (missing == n) {
    why << "the ball's vertical line misses the finger strip at every hand phase "
           "(check finger.contact_position, finger.mount and the hand's lateral position)";
  } else if (timed > 0 && most < 1.0) {
    why << "the hand cannot inject what the floor dissipates at this amplitude: timed to the "
           "hand period, the ball comes back to the finger with at most "
        << FormatNumber(100.0 * most) << " % of the speed it met it with";
  } else if (timed > 0 && least > 1.0) {
    why << "the finger injects more than the floor dissipates at every hand phase: the ball "
           "comes back at least "
        << FormatNumber(100.0 * (least - 1.0)) << " % faster than it met the finger";
  } else if (timed > 0) {
    why << "the energy balance changes sign only across hand phases where no bounce lasts one "
           "hand period";
  } else if (below >= stays) {
    why << "the ball's apex cannot reach the finger: at no hand phase does a bounce from the "
           "floor that lasts one hand period carry it up to the finger's touch height";
  } else {
    why << "the finger does not release the ball: at every hand phase the ball rides the "
           "finger (the hand accelerates down faster than gravity, or moves up after the touch)";
  }
  return why.str();
}

}  // namespace dribble
