#include "model/system/model_params.h"

#include <cmath>
#include <stdexcept>

namespace dribble {

std::string ToString(IntegrationMethod method) {
  switch (method) {
    case IntegrationMethod::kAdams: return "adams";
    case IntegrationMethod::kBdf: return "bdf";
    case IntegrationMethod::kAuto: break;
  }
  return "auto";
}

IntegrationMethod IntegrationMethodFromString(const std::string& name) {
  if (name == "auto") return IntegrationMethod::kAuto;
  if (name == "bdf") return IntegrationMethod::kBdf;
  if (name == "adams") return IntegrationMethod::kAdams;
  throw std::invalid_argument("unknown integration method '" + name +
                              "' (expected auto, bdf or adams)");
}

namespace {

// Physical ranges. Gravity 0 is allowed here for contact experiments (a
// bounce with gravity neglected); a study needs gravity to bring the ball
// back (cli/study.cpp, kStudyGravity).
constexpr FieldRange<ModelParams> kModelRanges[] = {
    {"gravity", &ModelParams::gravity, NonNegative(100.0, "m/s^2")},
    {"lost_radius", &ModelParams::lost_radius, Positive(1e3, "m")},
};

// The ball starts within a kilometre of the origin, at speeds a hand can
// give it.
constexpr Range kInitialPosition = Symmetric(1e3, "m");
constexpr Range kInitialVelocity = Symmetric(1e3, "m/s");
constexpr Range kInitialAngularVelocity = Symmetric(1e4, "rad/s");
constexpr FieldRange<InitialState> kInitialStateRanges[] = {
    {"time", &InitialState::time, Symmetric(1e6, "s")},
};

// Tolerances CVODES can meet in double precision (an rtol below 1e-13 ends
// in CV_TOO_MUCH_ACC) and loose enough to still mean something.
constexpr FieldRange<SolverParams> kSolverRanges[] = {
    {"rtol", &SolverParams::rtol, {1e-13, 1e-2, "", false, true}},
    {"atol", &SolverParams::atol, {1e-20, 1e-2, "m"}},
    {"atol_bristle", &SolverParams::atol_bristle, {1e-20, 1e-2, "m"}},
    {"max_step", &SolverParams::max_step, NonNegative(1e3, "s")},
};
constexpr long kMaxStepsPerPeriod = 1000000000;  // a billion steps: hours of CPU time
constexpr int kMaxEventsPerPeriod = 10000000;

}  // namespace

std::vector<NamedRange> ModelRanges() {
  std::vector<NamedRange> rows = NamedRanges(kModelRanges);
  AppendRanges(BallRanges(), "ball", &rows);
  AppendRanges(NormalContactRanges(), "floor", &rows);
  AppendRanges(LuGreRanges(), "floor.friction", &rows);
  AppendRanges(MaterialRanges(), "finger.material", &rows);
  AppendRanges(FingerRanges(), "finger", &rows);
  AppendRanges(LuGreRanges(), "finger.friction", &rows);
  AppendRanges(HandRanges(), "hand", &rows);
  AppendRanges(ControllerRanges(), "controller", &rows);
  return rows;
}

std::vector<NamedRange> InitialStateRanges() {
  std::vector<NamedRange> rows = NamedRanges(kInitialStateRanges);
  for (int i = 0; i < 3; ++i) {
    const std::string index = "[" + std::to_string(i) + "]";
    rows.push_back({"position" + index, kInitialPosition});
    rows.push_back({"velocity" + index, kInitialVelocity});
    rows.push_back({"angular_velocity" + index, kInitialAngularVelocity});
  }
  return rows;
}

std::vector<NamedRange> SolverRanges() { return NamedRanges(kSolverRanges); }

ValidationReport Validate(const ModelParams& m) {
  ValidationReport report;
  if (m.dof != 1 && m.dof != 3 && m.dof != 6) {
    report.Add("dof", "must be 1, 3 or 6, got " + std::to_string(m.dof));
  }
  report.RequireInRanges(m, kModelRanges);
  report.Merge(Validate(m.ball), "ball");
  report.Merge(Validate(m.floor), "floor");
  report.Merge(Validate(m.finger), "finger");
  report.Merge(Validate(m.hand), "hand");
  if (m.controller.enabled) {
    report.Merge(Validate(m.controller), "controller");
    const ControllerModelMismatch& mismatch = m.controller.model;
    if (mismatch.restitution_factor > 0.0 && mismatch.reference_impact_speed > 0.0 &&
        Validate(m.floor.contact).ok() && m.ball.mass > 0.0) {
      const double restitution =
          ContactRestitution(m.floor.contact, m.ball.mass, mismatch.reference_impact_speed);
      const double wanted = mismatch.restitution_factor * restitution;
      if (!(wanted > 0.0 && wanted <= 1.0)) {
        report.Add("controller.model.restitution_factor",
                   "gives a restitution of " + FormatNumber(wanted) + " (true " +
                       FormatNumber(restitution) + " at " +
                       FormatNumber(mismatch.reference_impact_speed) +
                       " m/s); must stay in (0, 1]");
      }
    }
    if (m.hand.trajectory.type != TrajectoryType::kSine) {
      // The controller commands the lateral pose and the angles; z comes from
      // the sine of seed Fig. 6 (a measured CSV pose would fight it).
      report.Add("hand.trajectory.type", "must be sine when controller.enabled is true, got " +
                                             ToString(m.hand.trajectory.type));
    } else if (m.controller.sample_time > 0.0 && m.hand.trajectory.sine.period > 0.0) {
      // The stroboscopic map of the sampled closed loop needs the sample
      // instants to fall on the same phase every period.
      const double ratio = m.hand.trajectory.sine.period / m.controller.sample_time;
      if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || std::round(ratio) < 1.0) {
        report.Add("controller.sample_time",
                   "must divide hand.trajectory.period = " +
                       FormatNumber(m.hand.trajectory.sine.period) + " s into a whole number of samples, got " +
                       FormatNumber(m.controller.sample_time));
      }
    }
  }
  const CsvTrajectory& csv = m.hand.trajectory.csv;
  if (m.dof == 3 && m.hand.trajectory.type == TrajectoryType::kCsv && !csv.time.empty()) {
    // The 3-DoF model lives in the y-z plane: a hand that moves along x or
    // turns about anything but x would act through locked coordinates.
    bool planar = true;
    for (std::size_t k = 0; k < csv.position.size(); ++k) {
      if (std::abs(csv.position[k].x() - csv.position[0].x()) > 1e-12) planar = false;
      if (!csv.angles.empty() && (csv.angles[k][0] != 0.0 || csv.angles[k][2] != 0.0)) {
        planar = false;
      }
    }
    if (!planar) {
      report.Add("hand.trajectory.file",
                 "with dof 3 the hand must stay in the y-z plane (constant x, phi = gamma = 0)");
    }
  }
  return report;
}

ValidationReport Validate(const InitialState& s, const ModelParams& m) {
  ValidationReport report;
  for (int i = 0; i < 3; ++i) {
    const std::string index = "[" + std::to_string(i) + "]";
    report.RequireInRange("position" + index, s.position[i], kInitialPosition);
    report.RequireInRange("velocity" + index, s.velocity[i], kInitialVelocity);
    report.RequireInRange("angular_velocity" + index, s.angular_velocity[i],
                          kInitialAngularVelocity);
  }
  report.RequireInRanges(s, kInitialStateRanges);
  if (std::isfinite(s.position.z()) && !(s.position.z() >= 0.5 * m.ball.radius)) {
    report.Add("position[2]", "must be >= radius / 2 = " + FormatNumber(0.5 * m.ball.radius) +
                                  " (ball centre above the floor), got " +
                                  FormatNumber(s.position.z()));
  }
  return report;
}

ValidationReport Validate(const SolverParams& s) {
  ValidationReport report;
  report.RequireInRanges(s, kSolverRanges);
  if (s.max_steps_per_period < 100 || s.max_steps_per_period > kMaxStepsPerPeriod) {
    report.Add("max_steps_per_period", "must be in [100, " + std::to_string(kMaxStepsPerPeriod) +
                                           "], got " + std::to_string(s.max_steps_per_period));
  }
  if (s.max_events_per_period < 4 || s.max_events_per_period > kMaxEventsPerPeriod) {
    report.Add("max_events_per_period", "must be in [4, " + std::to_string(kMaxEventsPerPeriod) +
                                            "], got " + std::to_string(s.max_events_per_period));
  }
  return report;
}

}  // namespace dribble
