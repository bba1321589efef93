#include "model/physics/hand.h"

namespace dribble {

namespace {

// Physical ranges: a robot's hand moves within metres of the floor (a hand
// 1 km up is how the tests take it out of reach) at a dribbling period of
// well under 100 s.
constexpr Range kHandPosition = Symmetric(1e3, "m");
constexpr Range kHandPeriod = Positive(100.0, "s");
constexpr Range kHandAngle = Symmetric(1e3, "rad");

constexpr FieldRange<SineTrajectory> kSineRanges[] = {
    {"center", &SineTrajectory::center, kHandPosition},
    {"amplitude", &SineTrajectory::amplitude, NonNegative(10.0, "m")},
    {"period", &SineTrajectory::period, kHandPeriod},
    {"phase", &SineTrajectory::phase, kHandAngle},
};

constexpr FieldRange<ServoParams> kServoRanges[] = {
    {"frequency", &ServoParams::frequency, Positive(1e4, "Hz")},
    {"damping", &ServoParams::damping, Positive(100.0, "")},
};

constexpr FieldRange<ImpedanceParams> kImpedanceRanges[] = {
    {"mass", &ImpedanceParams::mass, Positive(1e3, "kg")},
    {"stiffness", &ImpedanceParams::stiffness, Positive(1e12, "N/m")},
    {"damping", &ImpedanceParams::damping, NonNegative(1e12, "N s/m")},
};

// The samples of a measured trajectory: the period they span and every
// coordinate within the ranges of the sine's.
void ValidateCsvSamples(const CsvTrajectory& csv, ValidationReport* report) {
  const double span = csv.time.back() - csv.time.front();
  if (!kHandPeriod.Contains(span)) {
    report->Add("trajectory.file", "the samples must span a period in " + kHandPeriod.ToString() +
                                       ", got " + FormatNumber(span));
  }
  for (std::size_t k = 0; k < csv.time.size(); ++k) {
    bool inside = true;
    for (int i = 0; i < 3; ++i) {
      inside = inside && kHandPosition.Contains(csv.position[k][i]);
      inside = inside && (csv.angles.empty() || kHandAngle.Contains(csv.angles[k][i]));
    }
    if (!inside) {
      report->Add("trajectory.file", "sample " + std::to_string(k + 1) + ": positions must be in " +
                                         kHandPosition.ToString() + ", angles in " +
                                         kHandAngle.ToString());
      return;
    }
  }
}

}  // namespace

std::vector<Field<HandParams>> HandFields() {
  std::vector<Field<HandParams>> fields;
  AppendFields(
      Fields(kSineRanges), "trajectory", [](HandParams* h) { return &h->trajectory.sine; },
      &fields);
  AppendFields(
      Fields(kServoRanges), "servo", [](HandParams* h) { return &h->servo; }, &fields);
  AppendFields(
      Fields(kImpedanceRanges), "impedance", [](HandParams* h) { return &h->impedance; }, &fields);
  return fields;
}

ValidationReport Validate(const HandParams& hand) {
  ValidationReport report;
  const TrajectoryParams& tr = hand.trajectory;
  if (tr.type == TrajectoryType::kSine) {
    ValidationReport sine;
    sine.RequireInRanges(tr.sine, kSineRanges);
    report.Merge(sine, "trajectory");
  } else {
    const std::size_t n = tr.csv.time.size();
    if (n >= 1) ValidateCsvSamples(tr.csv, &report);
    if (n < 4) {
      report.Add("trajectory.file", "needs at least 4 samples, got " + std::to_string(n));
    } else {
      try {
        for (int i = 0; i < 3; ++i) {
          std::vector<double> v(n);
          for (std::size_t k = 0; k < n; ++k) v[k] = tr.csv.position[k][i];
          PeriodicCubicSpline(tr.csv.time, v);
          if (!tr.csv.angles.empty()) {
            for (std::size_t k = 0; k < n; ++k) v[k] = tr.csv.angles[k][i];
            PeriodicCubicSpline(tr.csv.time, v);
          }
        }
      } catch (const std::invalid_argument& e) {
        report.Add("trajectory.file", e.what());
      }
    }
  }
  ValidationReport servo;
  servo.RequireInRanges(hand.servo, kServoRanges);
  report.Merge(servo, "servo");
  if (hand.model == HandModelType::kImpedance) {
    ValidationReport impedance;
    impedance.RequireInRanges(hand.impedance, kImpedanceRanges);
    report.Merge(impedance, "impedance");
  }
  return report;
}

HandTrajectory::HandTrajectory(const TrajectoryParams& params,
                               const Eigen::Vector2d& lateral_origin)
    : params_(params), lateral_origin_(lateral_origin) {
  if (params_.type != TrajectoryType::kCsv) return;
  const auto& csv = params_.csv;
  const std::size_t n = csv.time.size();
  for (int i = 0; i < 3; ++i) {
    std::vector<double> v(n);
    for (std::size_t k = 0; k < n; ++k) v[k] = csv.position[k][i];
    position_splines_.emplace_back(csv.time, v);
  }
  if (!csv.angles.empty()) {
    for (int i = 0; i < 3; ++i) {
      std::vector<double> v(n);
      for (std::size_t k = 0; k < n; ++k) v[k] = csv.angles[k][i];
      angle_splines_.emplace_back(csv.time, v);
    }
  }
}

double HandTrajectory::period() const {
  return params_.type == TrajectoryType::kSine ? params_.sine.period
                                               : position_splines_.front().period();
}

}  // namespace dribble
