// Values that look like a unit slip: validate warns (stderr, --json, exit 0);
// an initial ball deep in the floor or the finger is an error naming the
// overlap (exit 2). Each number against a hand calculation.
#include "model/system/plausibility.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/study.h"
#include "cli/validate_command.h"
#include "result_fixtures.h"
#include "tolerances.h"

namespace dribble {
namespace {

using nlohmann::json;
using testing::FreshDir;
using testing::StudyFile;

using Validated = testing::CommandRun;

// validate on default.json edited by `edit`.
Validated ValidateEdited(const std::string& name, const std::function<void(json*)>& edit,
                         bool as_json = false) {
  const std::string path =
      testing::EditedStudy(FreshDir("plausibility_" + name), "default.json", edit);
  return testing::RunCommand(
      [&](std::ostream& out, std::ostream& err) { return RunValidate(path, as_json, out, err); });
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Plausibility, NoShippedStudyLooksLikeAUnitSlip) {
  for (const char* name :
       {"default.json", "paper_1dof.json", "paper_3dof.json", "paper_6dof.json",
        "paper_3dof_closed_loop.json", "paper_6dof_closed_loop.json",
        "paper_6dof_closed_loop_gentle.json", "csv_trajectory_1dof.json", "youth_gfrp_1dof.json"}) {
    const StudyParseResult parsed = LoadStudy(StudyFile(name));
    ASSERT_TRUE(parsed.ok()) << name << parsed.report.ToString();
    EXPECT_TRUE(CheckPlausibility(parsed.study.model, parsed.study.initial_state).empty()) << name;
  }
}

TEST(Plausibility, AThicknessInMillimetresWrittenAsMetresIsWarnedAbout) {
  // 23.4 mm: 2.34 mm with the decimal point one place off.
  const Validated v =
      ValidateEdited("thickness", [](json* s) { (*s)["model"]["finger"]["thickness"] = 0.0234; });
  EXPECT_EQ(v.code, kExitSuccess);
  EXPECT_NE(v.err.find("warning: model.finger.thickness: a strip 0.0234 m thick (>= 0.02 m)"),
            std::string::npos)
      << v.err;
  EXPECT_NE(v.out.find("valid study"), std::string::npos);
}

TEST(Plausibility, AWidthInMillimetresIsAnErrorAndAWidthInDecimetresAWarning) {
  // 40 mm written as 40: beyond the physical range of a width (1 m).
  const Validated mm =
      ValidateEdited("width_mm", [](json* s) { (*s)["model"]["finger"]["width"] = 40.0; });
  EXPECT_EQ(mm.code, kExitBadInput);
  EXPECT_NE(mm.err.find("model.finger.width: must be in (0, 1] m, got 40"), std::string::npos)
      << mm.err;
  // 6 dm written as 0.6: in range, but no finger is that wide.
  const Validated v =
      ValidateEdited("width", [](json* s) { (*s)["model"]["finger"]["width"] = 0.6; });
  EXPECT_EQ(v.code, kExitSuccess);
  EXPECT_NE(v.err.find("warning: model.finger.width: a strip 0.6 m wide (>= 0.5 m)"),
            std::string::npos)
      << v.err;
}

TEST(Plausibility, AnAmplitudeInCentimetresMovesTheHandThroughTheFloor) {
  // 13 cm written as 13: beyond the physical range of an amplitude (10 m).
  const Validated cm = ValidateEdited(
      "amplitude_cm", [](json* s) { (*s)["model"]["hand"]["trajectory"]["amplitude"] = 13.0; });
  EXPECT_EQ(cm.code, kExitBadInput);
  EXPECT_NE(cm.err.find("model.hand.trajectory.amplitude: must be in [0, 10] m, got 13"),
            std::string::npos)
      << cm.err;
  // 1.3 dm written as 1.3: in range, and the hand goes through the floor.
  const Validated v = ValidateEdited(
      "amplitude", [](json* s) { (*s)["model"]["hand"]["trajectory"]["amplitude"] = 1.3; });
  EXPECT_EQ(v.code, kExitSuccess);
  // Lowest point z0 - A = 0.85 - 1.3 m; one diameter 2 r = 0.2388 m.
  EXPECT_NE(v.err.find("warning: model.hand.trajectory: the hand comes down to z = -0.45 m, "
                       "less than one ball diameter (0.2388 m)"),
            std::string::npos)
      << v.err;
  // A hand 0.20 m above the floor at its lowest also squashes the ball.
  const Validated low = ValidateEdited("low_hand", [](json* s) {
    (*s)["model"]["hand"]["trajectory"]["center"] = 0.30;
    (*s)["initial_state"]["position"][2] = 0.15;
  });
  EXPECT_EQ(Count(low.err, "warning: model.hand.trajectory"), 1) << low.err;
}

TEST(Plausibility, TheExpectedPeakForceIsVTimesTheRootOfKm) {
  // A contact position of 15 mm for 150 mm: K = 3 E b h^3 / (12 a^3) is 1000
  // times the default's 7.97 kN/m, so F = v sqrt(K m) is 31.6 times larger.
  const Validated v = ValidateEdited(
      "force", [](json* s) { (*s)["model"]["finger"]["contact_position"] = 0.015; },
      /*as_json=*/true);
  EXPECT_EQ(v.code, kExitSuccess);
  // v: the ball's speed at the floor from its start plus the hand's peak speed.
  const double g = 9.81, r = 0.1194, m = 0.6, z0 = testing::kPaperOrbitHeight_m,
               v0 = -testing::kPaperOrbitVelocity_mps;
  const double speed = std::sqrt(v0 * v0 + 2 * g * (z0 - r)) + 2 * M_PI * 0.10 / 0.45;
  const double k = 3 * 210e9 * (0.04 * std::pow(2.34e-3, 3) / 12) / std::pow(0.015, 3);
  const double force = speed * std::sqrt(k * m);
  ASSERT_GT(force, 100 * m * g);
  const json report = json::parse(v.out);
  ASSERT_EQ(report["warnings"].size(), 1u) << v.out;
  EXPECT_EQ(report["warnings"][0]["rule"], "peak_force");
  EXPECT_EQ(report["warnings"][0]["path"], "model.finger");
  char expected[64];
  std::snprintf(expected, sizeof expected, "v sqrt(K m) = %.4g N", force);
  EXPECT_NE(report["warnings"][0]["message"].get<std::string>().find(expected), std::string::npos)
      << report["warnings"][0]["message"] << " vs " << expected;
  EXPECT_TRUE(report["valid"].get<bool>());
}

TEST(Plausibility, ABallStartedInsideTheFloorIsAnErrorNamingTheOverlap) {
  // The case: a size-5 ball (r = 0.11 m) with its centre at 0.08 m
  // is 30 mm into the floor; 10 % of the radius is 11 mm.
  const Validated v = ValidateEdited("floor", [](json* s) {
    (*s)["model"]["ball"] = {{"mass", 0.47}, {"radius", 0.110}, {"inertia", 0.0036}};
    (*s)["initial_state"]["position"][2] = 0.08;
  });
  EXPECT_EQ(v.code, kExitBadInput);
  EXPECT_NE(v.err.find("initial_state.position[2]: the ball overlaps the floor by 30 mm, more "
                       "than 10 % of its radius (11 mm), got 0.08"),
            std::string::npos)
      << v.err;
  // 5 mm is a contact closing at t0: allowed.
  const Validated touching = ValidateEdited("floor_touching", [](json* s) {
    (*s)["model"]["ball"] = {{"mass", 0.47}, {"radius", 0.110}, {"inertia", 0.0036}};
    (*s)["initial_state"]["position"][2] = 0.105;
  });
  EXPECT_EQ(touching.code, kExitSuccess) << touching.err;
}

TEST(Plausibility, ABallStartedInsideTheFingerIsAnErrorNamingTheOverlap) {
  // 1-DoF, nominal pose: the contact surface is at z0 + A sin(phase) - dx =
  // 0.85 m at t = 0 (phase pi), so a centre at 0.85 - r + 0.03 is 30 mm in.
  const double r = 0.1194;
  const Validated v = ValidateEdited(
      "finger", [r](json* s) { (*s)["initial_state"]["position"][2] = 0.85 - r + 0.03; });
  EXPECT_EQ(v.code, kExitBadInput);
  EXPECT_NE(v.err.find("initial_state.position: the ball overlaps the finger by 30 mm at t = 0 "
                       "s, more than 10 % of its radius (11.94 mm)"),
            std::string::npos)
      << v.err;
  // At t = T/4 the hand is A lower: the same start is then 130 mm in.
  ModelParams p;
  p.hand.trajectory.sine = {0.85, 0.10, 0.45, M_PI};
  InitialState s;
  s.position = {0.0, 0.0, 0.85 - r + 0.03};
  s.time = 0.45 / 4;
  EXPECT_NEAR(InitialFingerOverlap(s, p), 0.13, testing::kRoundOff);
  // Beside the strip (a past the tip) there is no finger to overlap.
  p.finger.contact_position = 0.15;
  p.finger.length = 0.17;
  s.position.y() = 0.05;  // a = 0.15 + 0.05 > L
  EXPECT_EQ(InitialFingerOverlap(s, p), 0.0);
}

}  // namespace
}  // namespace dribble
