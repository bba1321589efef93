#include "model/simulation/guard_watch.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>

#include "model/simulation/hybrid_ode.h"

namespace dribble {

namespace {

// Halvings of a watch interval before a guard's sign is taken as settled:
// T/100 / 2^14 is about 0.3 us for a 0.45 s hand period, far below any
// contact the beam model describes.
constexpr int kMaxDepth = 14;
// The curvature a guard may have inside an interval, as a multiple of the
// largest second difference seen around it: the hand's acceleration varies
// smoothly on the watch's scale (T/100), so the estimate of the previous
// interval is good to far better than this factor.
constexpr double kCurvatureSafety = 4.0;
constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

// Second derivative through three samples at t0 < t1 < t2.
double SecondDifference(double t0, double g0, double t1, double g1, double t2, double g2) {
  const double left = (g1 - g0) / (t1 - t0), right = (g2 - g1) / (t2 - t1);
  return 2.0 * (right - left) / (t2 - t0);
}

}  // namespace

GuardWatch::GuardWatch(const DribbleModel& model, double max_spacing_s)
    : model_(model), max_spacing_(max_spacing_s), x_(model.layout().size) {
  for (int k = 0; k < kNumGuards; ++k) moves_with_hand_[k] = IsFingerGuard(static_cast<Guard>(k));
}

void GuardWatch::Start(double t, const ContactMode& mode, const double* x,
                       const std::array<int, kNumGuards>* crossed_here) {
  mode_ = mode;
  directions_ = GuardDirections(model_, mode);
  t_ = t;
  std::copy(x, x + model_.layout().size, x_.begin());
  NormaliseQuaternion(model_, x_.data());
  EvaluateGuards(model_, mode_, t, x_.data(), g_.data());
  for (int k = 0; crossed_here && k < kNumGuards; ++k) {
    if ((*crossed_here)[k] != 0) g_[k] = 0.0;
  }
  history_size_ = 0;
  Remember({t_, g_});
}

GuardWatch::Values GuardWatch::Evaluate(double t, const StepInterpolant& interpolant) {
  interpolant.StateAt(t, x_.data());
  NormaliseQuaternion(model_, x_.data());
  Values g{};
  EvaluateGuards(model_, mode_, t, x_.data(), g.data());
  ++evaluations_;
  return g;
}

std::array<int, kNumGuards> GuardWatch::Crossings(const Values& a, const Values& b) const {
  // A value reaching zero counts; one leaving zero (a restart on the guard)
  // does not.
  std::array<int, kNumGuards> crossed{};
  for (int k = 0; k < kNumGuards; ++k) {
    if (directions_[k] >= 0 && a[k] < 0.0 && b[k] >= 0.0) crossed[k] = +1;
    if (directions_[k] <= 0 && a[k] > 0.0 && b[k] <= 0.0) crossed[k] = -1;
  }
  return crossed;
}

void GuardWatch::Remember(const Sample& s) {
  if (history_size_ == 3) {
    history_[0] = history_[1];
    history_[1] = history_[2];
    history_size_ = 2;
  }
  history_[history_size_++] = s;
}

bool GuardWatch::MayCrossInside(int k, const Sample& a, const Sample& b) const {
  // Guards that do not move with the hand cannot: in flight the ball's
  // height is concave and its vertical velocity linear in time, and in
  // contact the steps are short on the contact's own time scale.
  if (!moves_with_hand_[k]) return false;
  const double ga = a.g[k], gb = b.g[k];
  if ((ga > 0.0 && gb < 0.0) || (ga < 0.0 && gb > 0.0)) return false;  // one (odd) crossing
  if (history_size_ < 3) return true;  // curvature unknown: look inside
  const Sample* h = history_.data();
  const double curvature =
      kCurvatureSafety *
      std::abs(SecondDifference(h[0].t, h[0].g[k], h[1].t, h[1].g[k], h[2].t, h[2].g[k]));
  if (!(curvature > 0.0)) return false;
  // The lowest a function with |g''| <= curvature can go between two
  // values of one sign (taken positive): the parabola below the chord,
  // g(s) = A + (B - A) s / dt - curvature s (dt - s) / 2, at its minimum.
  const double A = std::abs(ga), B = std::abs(gb), dt = b.t - a.t;
  const double s_min = 0.5 * dt - (B - A) / (curvature * dt);
  if (!(s_min > 0.0 && s_min < dt)) return false;
  return A + (B - A) * s_min / dt - 0.5 * curvature * s_min * (dt - s_min) < 0.0;
}

std::optional<GuardCrossing> GuardWatch::Search(const Sample& a, const Sample& b,
                                                const StepInterpolant& interpolant, int depth) {
  const std::array<int, kNumGuards> crossed = Crossings(a.g, b.g);
  if (std::any_of(crossed.begin(), crossed.end(), [](int d) { return d != 0; })) {
    return Locate(a, b, crossed, interpolant);
  }
  if (depth >= kMaxDepth) return std::nullopt;
  // Below the root tolerance of LocateOne an interval is one instant: a
  // guard near zero there (just after a restart on it, a first step of
  // 1e-13 s) changes sign by rounding only, which is no crossing.
  if (b.t - a.t <= 100.0 * DBL_EPSILON * (std::abs(b.t) + (b.t - a.t))) return std::nullopt;
  bool look_inside = false;
  for (int k = 0; k < kNumGuards && !look_inside; ++k) look_inside = MayCrossInside(k, a, b);
  if (!look_inside) return std::nullopt;
  const Sample m{0.5 * (a.t + b.t), Evaluate(0.5 * (a.t + b.t), interpolant)};
  // The three samples give the curvature inside (a, b) for the halves.
  const std::array<Sample, 3> saved = history_;
  const int saved_size = history_size_;
  history_ = {a, m, b};
  history_size_ = 3;
  std::optional<GuardCrossing> found = Search(a, m, interpolant, depth + 1);
  if (!found) found = Search(m, b, interpolant, depth + 1);
  history_ = saved;
  history_size_ = saved_size;
  return found;
}

std::optional<GuardCrossing> GuardWatch::Advance(double t1, const StepInterpolant& interpolant) {
  if (!(t1 > t_)) return std::nullopt;
  const int pieces = std::max(1, static_cast<int>(std::ceil((t1 - t_) / max_spacing_ - 1e-9)));
  Sample a{t_, g_};
  for (int i = 1; i <= pieces; ++i) {
    const double tb = i == pieces ? t1 : t_ + (t1 - t_) * i / pieces;
    const Sample b{tb, Evaluate(tb, interpolant)};
    if (std::optional<GuardCrossing> found = Search(a, b, interpolant, 0)) return found;
    Remember(b);
    a = b;
  }
  t_ = t1;
  g_ = a.g;
  // The searches inside the last piece may have evaluated after t1.
  interpolant.StateAt(t1, x_.data());
  NormaliseQuaternion(model_, x_.data());
  return std::nullopt;
}

GuardCrossing GuardWatch::Locate(const Sample& a, const Sample& b,
                                 const std::array<int, kNumGuards>& crossed,
                                 const StepInterpolant& interpolant) {
  GuardCrossing out;
  out.t = b.t;
  for (int k = 0; k < kNumGuards; ++k) {
    if (crossed[k] == 0) continue;
    const double t_root = LocateOne(k, crossed[k], a, b, interpolant);
    if (t_root <= out.t) {
      out.t = t_root;
      out.first = static_cast<Guard>(k);
    }
  }
  // Every guard that has its new sign at the located instant crossed there
  // (within the location tolerance), the located one included.
  out.directions = Crossings(a.g, Evaluate(out.t, interpolant));
  out.directions[static_cast<int>(out.first)] = crossed[static_cast<int>(out.first)];
  t_ = out.t;
  return out;
}

double GuardWatch::LocateOne(int k, int direction, Sample a, Sample b,
                             const StepInterpolant& interpolant) {
  // Illinois (modified regula falsi) to 100 eps (|t| + interval), as CVODES
  // locates its roots; returns the end where the guard has crossed, so the
  // event sees the new sign.
  double ga = a.g[k], gb = b.g[k];
  const double tolerance = 100.0 * DBL_EPSILON * (std::abs(b.t) + (b.t - a.t));
  int retained = 0;  // which end kept its value last time: -1 a, +1 b
  for (int it = 0; it < 200 && b.t - a.t > tolerance; ++it) {
    double tm = (a.t * gb - b.t * ga) / (gb - ga);
    const double margin = 0.1 * tolerance;
    if (!(tm > a.t + margin && tm < b.t - margin)) tm = 0.5 * (a.t + b.t);
    const double gm = Evaluate(tm, interpolant)[k];
    const bool crossed_by_m = direction > 0 ? (ga < 0.0 && gm >= 0.0) : (ga > 0.0 && gm <= 0.0);
    if (crossed_by_m) {
      b.t = tm;
      gb = gm;
      if (retained == -1) ga *= 0.5;
      retained = -1;
    } else {
      a.t = tm;
      ga = gm;
      if (retained == +1) gb *= 0.5;
      retained = +1;
    }
  }
  return b.t;
}

}  // namespace dribble
