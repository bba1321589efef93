#include "model/system/plausibility.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "model/physics/finger.h"
#include "model/physics/hand.h"
#include "model/system/dribble_model.h"

namespace dribble {

namespace {

// The limits of the rules (SI): a finger strip of 20 mm or a width of half
// a metre is no hand-held finger; a hand that comes lower than one ball
// diameter above the floor squashes the ball on it; a peak force of 100
// ball weights (about 590 N for a size-7 ball, where the shipped studies
// peak at 20-160 N on the finger) means a stiffness off by orders.
constexpr double kThicknessLimit = 0.02;  // [m]
constexpr double kWidthLimit = 0.5;       // [m]
constexpr double kHandClearanceDiameters = 1.0;
constexpr double kPeakForceWeights = 100.0;

// Four significant digits: a warning's numbers are for reading.
std::string Short(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return buffer;
}

PlausibilityWarning FingerThickness(const ModelParams& m, const InitialState&, bool* fired) {
  *fired = m.finger.thickness >= kThicknessLimit;
  return {"finger_thickness", "model.finger.thickness",
          "a strip " + Short(m.finger.thickness) + " m thick (>= " + Short(kThicknessLimit) +
              " m): a thickness in mm written as metres?"};
}

PlausibilityWarning FingerWidth(const ModelParams& m, const InitialState&, bool* fired) {
  *fired = m.finger.width >= kWidthLimit;
  return {"finger_width", "model.finger.width",
          "a strip " + Short(m.finger.width) + " m wide (>= " + Short(kWidthLimit) +
              " m): a width in mm or cm written as metres?"};
}

// The lowest height of the hand frame's origin over a period [m].
double HandLowestPoint(const TrajectoryParams& t) {
  if (t.type == TrajectoryType::kSine) return t.sine.center - t.sine.amplitude;
  double lowest = INFINITY;
  for (const Eigen::Vector3d& p : t.csv.position) lowest = std::min(lowest, p.z());
  return lowest;
}

PlausibilityWarning HandClearance(const ModelParams& m, const InitialState&, bool* fired) {
  const double lowest = HandLowestPoint(m.hand.trajectory);
  const double clearance = kHandClearanceDiameters * 2.0 * m.ball.radius;
  *fired = lowest < clearance;
  return {"hand_clearance", "model.hand.trajectory",
          "the hand comes down to z = " + Short(lowest) + " m, less than one ball diameter (" +
              Short(clearance) +
              " m) above the floor: an amplitude or centre in cm written as metres?"};
}

// The hand's peak vertical speed [m/s].
double HandPeakSpeed(const TrajectoryParams& t) {
  if (t.type == TrajectoryType::kSine) return 2.0 * M_PI * t.sine.amplitude / t.sine.period;
  double peak = 0.0;
  for (std::size_t k = 1; k < t.csv.time.size(); ++k) {
    const double dt = t.csv.time[k] - t.csv.time[k - 1];
    if (dt > 0.0)
      peak = std::max(peak, std::abs(t.csv.position[k].z() - t.csv.position[k - 1].z()) / dt);
  }
  return peak;
}

// The finger's peak force from an undamped contact of stiffness K with the
// ball's mass m hit at speed v: F = v sqrt(K m). v: the ball's speed at the
// floor (falling from its start) plus the hand's peak speed, an upper
// estimate of the speed at which ball and finger meet.
PlausibilityWarning PeakForce(const ModelParams& m, const InitialState& s, bool* fired) {
  const double g = m.gravity, r = m.ball.radius;
  const double v_floor =
      std::sqrt(s.velocity.squaredNorm() + 2.0 * g * std::max(0.0, s.position.z() - r));
  const double v = v_floor + HandPeakSpeed(m.hand.trajectory);
  const double k =
      FingerContactStiffness(m.finger, FlexuralRigidity(m.finger), m.finger.contact_position);
  const double force = v * std::sqrt(k * m.ball.mass), weight = m.ball.mass * g;
  *fired = force > kPeakForceWeights * weight;
  return {"peak_force", "model.finger",
          "the expected peak finger force v sqrt(K m) = " + Short(force) + " N (v = " + Short(v) +
              " m/s, K = " + Short(k) + " N/m) is above " + Short(kPeakForceWeights) +
              " ball weights (" + Short(kPeakForceWeights * weight) +
              " N): a finger dimension or modulus off by a unit?"};
}

}  // namespace

const std::vector<PlausibilityRule>& PlausibilityRules() {
  static const std::vector<PlausibilityRule> rules = {
      {"finger_thickness", "finger thickness >= 20 mm", FingerThickness},
      {"finger_width", "finger width >= 0.5 m", FingerWidth},
      {"hand_clearance", "hand's lowest point below one ball diameter above the floor",
       HandClearance},
      {"peak_force", "expected peak finger force v sqrt(K m) above 100 ball weights", PeakForce},
  };
  return rules;
}

std::vector<PlausibilityWarning> CheckPlausibility(const ModelParams& model,
                                                   const InitialState& initial) {
  std::vector<PlausibilityWarning> warnings;
  if (!Validate(model).ok()) return warnings;
  for (const PlausibilityRule& rule : PlausibilityRules()) {
    bool fired = false;
    PlausibilityWarning w = rule.check(model, initial, &fired);
    if (fired) warnings.push_back(std::move(w));
  }
  return warnings;
}

std::string MillimetreText(double metres) { return FormatNumber(std::round(metres * 1e5) / 100.0); }

double InitialFloorOverlap(const InitialState& initial, const ModelParams& model) {
  return model.ball.radius - initial.position.z();
}

double InitialFingerOverlap(const InitialState& initial, const ModelParams& model) {
  const FingerParams& f = model.finger;
  const HandTrajectory trajectory(model.hand.trajectory, NominalHandLateralOrigin(f));
  const HandPose<double> pose = trajectory.Evaluate(initial.time);
  const Eigen::Vector3d p = pose.rotation.transpose() * (initial.position - pose.position);
  const double r = model.ball.radius;
  const double d = f.mount_dx + r - p.x(), a = p.z() - f.mount_dz;
  const bool over_strip = a > 0.0 && a <= f.length && std::abs(p.y()) <= 0.5 * f.width;
  return over_strip && d > 0.0 && d < 2.0 * r ? d : 0.0;
}

}  // namespace dribble
