#include "model/physics/ball.h"

namespace dribble {

namespace {

// Physical ranges, generous around any ball a hand could dribble (a size-7
// basketball is 0.6 kg, r = 0.12 m): beyond them a study is a typo.
constexpr FieldRange<BallParams> kBallRanges[] = {
    {"mass", &BallParams::mass, Positive(100.0, "kg")},
    {"radius", &BallParams::radius, Positive(10.0, "m")},
    {"inertia", &BallParams::inertia, Positive(1e4, "kg m^2")},
};

}  // namespace

std::vector<Field<BallParams>> BallFields() { return Fields(kBallRanges); }

ValidationReport Validate(const BallParams& ball) {
  ValidationReport report;
  report.RequireInRanges(ball, kBallRanges);
  // A sphere's inertia lies between the solid (2/5) and thin-shell (2/3) values.
  if (report.ok()) {
    const double ratio = ball.inertia / (ball.mass * ball.radius * ball.radius);
    if (ratio < 0.4 - 1e-12 || ratio > 2.0 / 3.0 + 1e-12) {
      report.Add("inertia", "must lie between 2/5 and 2/3 of m r^2 (" +
                                FormatNumber(ball.mass * ball.radius * ball.radius) +
                                " kg m^2) for a sphere, got " + FormatNumber(ball.inertia));
    }
  }
  return report;
}

}  // namespace dribble
