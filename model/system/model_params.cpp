#include "model/system/model_params.h"

#include <cmath>
#include <stdexcept>

#include "model/system/plausibility.h"

namespace dribble {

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

}  // namespace

std::vector<Field<ModelParams>> ModelFields() {
  using M = ModelParams;
  std::vector<Field<M>> fields = Fields(kModelRanges);
  AppendFields(
      BallFields(), "ball", [](M* m) { return &m->ball; }, &fields);
  AppendFields(
      NormalContactFields(), "floor", [](M* m) { return &m->floor.contact; }, &fields);
  AppendFields(
      LuGreFields(), "floor.friction", [](M* m) { return &m->floor.friction; }, &fields);
  AppendFields(
      MaterialFields(), "finger.material", [](M* m) { return &m->finger.material; }, &fields);
  AppendFields(
      FingerFields(), "finger", [](M* m) { return &m->finger; }, &fields);
  AppendFields(
      LuGreFields(), "finger.friction", [](M* m) { return &m->finger.friction; }, &fields);
  AppendFields(
      HandFields(), "hand", [](M* m) { return &m->hand; }, &fields);
  AppendFields(
      ControllerFields(), "controller", [](M* m) { return &m->controller; }, &fields);
  return fields;
}

std::vector<NamedRange> ModelRanges() { return NamedRanges(ModelFields()); }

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
        report.Add(
            "controller.sample_time",
            "must divide hand.trajectory.period = " + FormatNumber(m.hand.trajectory.sine.period) +
                " s into a whole number of samples, got " + FormatNumber(m.controller.sample_time));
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
  if (!report.ok() || !Validate(m.ball).ok()) return report;
  // A contact closing at t0 is legal; a ball started deep inside the floor
  // or the finger is a mistake the contact laws would fire out.
  const double allowed = kMaxInitialOverlapFraction * m.ball.radius;
  const double floor = InitialFloorOverlap(s, m);
  if (floor > allowed) {
    report.Add("position[2]", "the ball overlaps the floor by " + MillimetreText(floor) +
                                  " mm, more than 10 % of its radius (" + MillimetreText(allowed) +
                                  " mm), got " + FormatNumber(s.position.z()));
  }
  if (Validate(m.finger).ok() && Validate(m.hand).ok()) {
    const double finger = InitialFingerOverlap(s, m);
    if (finger > allowed) {
      report.Add("position", "the ball overlaps the finger by " + MillimetreText(finger) +
                                 " mm at t = " + FormatNumber(s.time) +
                                 " s, more than 10 % of its radius (" + MillimetreText(allowed) +
                                 " mm)");
    }
  }
  return report;
}

}  // namespace dribble
