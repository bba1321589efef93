// Study files: the shipped studies, the documented defaults, and rejection
// of malformed or unphysical studies with the JSON path of each problem.
#include "cli/study.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli/json_reader.h"
#include "cli/trajectory_csv.h"
#include "model/physics/material.h"
#include "model/physics/normal_contact.h"
#include "tolerances.h"

namespace dribble {
namespace {

using nlohmann::json;

std::string SourceDir() {
  const char* env = std::getenv("DRIBBLE_SOURCE_DIR");
  if (env != nullptr && *env != '\0') return env;
#ifdef DRIBBLE_SOURCE_DIR_DEFAULT
  return DRIBBLE_SOURCE_DIR_DEFAULT;
#else
  return ".";
#endif
}

std::string StudiesDir() { return SourceDir() + "/studies"; }

json DefaultStudy() {
  std::ifstream in(StudiesDir() + "/default.json");
  return json::parse(in);
}

// The default study after `mutate` changed it, parsed from text like a file.
template <class Mutation>
StudyParseResult ParseMutated(Mutation mutate) {
  json root = DefaultStudy();
  mutate(root);
  return ParseStudyText(root.dump(2), StudiesDir());
}

StudyParseResult ParseWith(const std::string& pointer, const json& value) {
  return ParseMutated([&](json& root) { root[json::json_pointer(pointer)] = value; });
}

StudyParseResult ParseWithout(const std::string& pointer) {
  return ParseMutated([&](json& root) {
    const json::json_pointer p(pointer);
    root[p.parent_pointer()].erase(p.back());
  });
}

// Writes a file in the test's temporary folder and returns its path.
std::string WriteTempFile(const std::string& name, const std::string& content) {
  const std::string path = (std::filesystem::path(::testing::TempDir()) / name).string();
  std::ofstream(path) << content;
  return path;
}

StudyParseResult ParseWithCsv(const std::string& csv_path) {
  return ParseWith("/model/hand/trajectory", {{"type", "csv"}, {"file", csv_path}});
}

::testing::AssertionResult HasProblemAt(const StudyParseResult& result, const std::string& path) {
  for (const auto& problem : result.report.problems()) {
    if (problem.path == path) return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "no problem at \"" << path << "\"; problems:\n"
                                       << result.report.ToString();
}

std::string ProblemText(const StudyParseResult& result, const std::string& path) {
  for (const auto& problem : result.report.problems()) {
    if (problem.path == path) return problem.ToString();
  }
  return "";
}

// ---------------------------------------------------------------- accepted

TEST(StudyParser, EveryShippedStudyParsesWithoutProblems) {
  int studies = 0;
  for (const auto& entry : std::filesystem::directory_iterator(StudiesDir())) {
    const std::string file = entry.path().filename().string();
    if (entry.path().extension() != ".json" || file == "study.schema.json") continue;
    SCOPED_TRACE(file);
    const StudyParseResult result = LoadStudy(entry.path().string());
    EXPECT_TRUE(result.ok()) << result.report.ToString();
    EXPECT_FALSE(result.study.name.empty());
    EXPECT_FALSE(result.study.notes.empty());
    EXPECT_EQ(result.study.content_hash.size(), 16u);
    ++studies;
  }
  EXPECT_GE(studies, 5);
}

TEST(StudyParser, PaperStudiesDifferOnlyInDof) {
  for (int dof : {1, 3, 6}) {
    const StudyParseResult result =
        LoadStudy(StudiesDir() + "/paper_" + std::to_string(dof) + "dof.json");
    ASSERT_TRUE(result.ok()) << result.report.ToString();
    EXPECT_EQ(result.study.model.dof, dof);
    EXPECT_EQ(result.study.initial_state.position,
              Eigen::Vector3d(0.0, 0.0, testing::kPaperOrbitHeight_m));
    EXPECT_EQ(result.study.initial_state.velocity,
              Eigen::Vector3d(0.0, 0.0, testing::kPaperOrbitVelocity_mps));
    EXPECT_DOUBLE_EQ(result.study.model.hand.trajectory.sine.phase, M_PI);
    EXPECT_DOUBLE_EQ(result.study.model.finger.contact_position, 0.15);
  }
}

TEST(StudyParser, DefaultStudyHoldsTheReferenceParameterSet) {
  const StudyParseResult result = LoadStudy(StudiesDir() + "/default.json");
  ASSERT_TRUE(result.ok()) << result.report.ToString();
  const Study& s = result.study;
  EXPECT_EQ(s.model.dof, 1);
  EXPECT_DOUBLE_EQ(s.model.ball.mass, 0.600);
  EXPECT_DOUBLE_EQ(s.model.ball.radius, 0.1194);
  EXPECT_DOUBLE_EQ(s.model.ball.inertia, 5.5e-3);
  EXPECT_DOUBLE_EQ(s.model.floor.contact.stiffness, 4.1e4);
  EXPECT_DOUBLE_EQ(s.model.floor.contact.damping, 2.9e3);
  EXPECT_DOUBLE_EQ(s.model.floor.friction.v_s, 0.1);
  EXPECT_DOUBLE_EQ(s.model.finger.friction.sigma1, 0.2);
  EXPECT_DOUBLE_EQ(s.model.finger.friction.sigma2, 0.03);
  EXPECT_EQ(s.model.finger.material.name, "C75S");
  EXPECT_DOUBLE_EQ(s.model.finger.material.youngs_modulus, 210e9);
  EXPECT_DOUBLE_EQ(s.model.finger.thickness, 2.34e-3);
  EXPECT_DOUBLE_EQ(s.model.hand.trajectory.sine.center, 0.85);
  EXPECT_DOUBLE_EQ(s.model.hand.trajectory.sine.period, 0.45);
  EXPECT_EQ(s.simulate.periods, 20);
  EXPECT_EQ(s.solver.method, IntegrationMethod::kAuto);
  EXPECT_DOUBLE_EQ(s.solver.rtol, 1e-8);
  EXPECT_EQ(s.source_path, StudiesDir() + "/default.json");
}

TEST(StudyParser, MinimalStudyTakesTheDocumentedDefaults) {
  const StudyParseResult result =
      ParseStudyText(R"({"schema_version": 1, "name": "m", "model": {"dof": 3}})", "");
  ASSERT_TRUE(result.ok()) << result.report.ToString();
  const Study& s = result.study;
  const ModelParams m;
  EXPECT_EQ(s.model.dof, 3);
  EXPECT_EQ(s.notes, "");
  EXPECT_EQ(s.model.gravity, m.gravity);
  EXPECT_EQ(s.model.lost_radius, m.lost_radius);
  EXPECT_EQ(s.model.ball.mass, m.ball.mass);
  EXPECT_EQ(s.model.ball.inertia, m.ball.inertia);
  EXPECT_EQ(s.model.floor.contact.law, NormalContactLaw::kHuntCrossley);
  EXPECT_EQ(s.model.floor.contact.stiffness, m.floor.contact.stiffness);
  EXPECT_EQ(s.model.floor.contact.damping, m.floor.contact.damping);
  EXPECT_EQ(s.model.floor.contact.exponent, m.floor.contact.exponent);
  EXPECT_TRUE(s.model.floor.friction.enabled);
  EXPECT_EQ(s.model.floor.friction.mu_s, m.floor.friction.mu_s);
  EXPECT_EQ(s.model.finger.material.name, "C75S");
  EXPECT_EQ(s.model.finger.width, m.finger.width);
  EXPECT_EQ(s.model.finger.mount_dx, 0.0);
  EXPECT_EQ(s.model.finger.clamp_margin, m.finger.clamp_margin);
  EXPECT_FALSE(s.model.finger.slope_force);
  EXPECT_EQ(s.model.hand.model, HandModelType::kIdeal);
  EXPECT_EQ(s.model.hand.trajectory.type, TrajectoryType::kSine);
  EXPECT_EQ(s.model.hand.trajectory.sine.amplitude, m.hand.trajectory.sine.amplitude);
  EXPECT_EQ(s.model.hand.impedance.stiffness, m.hand.impedance.stiffness);
  EXPECT_EQ(s.initial_state.position, InitialState().position);
  EXPECT_EQ(s.initial_state.time, 0.0);
  EXPECT_EQ(s.solver.method, SolverParams().method);
  EXPECT_EQ(s.solver.atol_bristle, SolverParams().atol_bristle);
  EXPECT_EQ(s.solver.energy_error_control, SolverParams().energy_error_control);
  EXPECT_EQ(s.solver.sensitivity_error_control, SolverParams().sensitivity_error_control);
  EXPECT_EQ(s.solver.guard_watch_fraction, SolverParams().guard_watch_fraction);
  EXPECT_EQ(s.solver.max_steps_per_period, SolverParams().max_steps_per_period);
  EXPECT_EQ(s.simulate.periods, SimulationOptions().periods);
  EXPECT_EQ(s.simulate.max_periods_without_hand_contact,
            SimulationOptions().max_periods_without_hand_contact);
  EXPECT_EQ(s.simulate_output_interval, 0.0);
  for (const json* raw : {&s.poincare, &s.sweep, &s.optimize, &s.export_section}) {
    EXPECT_EQ(*raw, json::object());
  }
  EXPECT_FALSE(s.model.controller.enabled);
}

TEST(StudyParser, CsvStudyReadsTheExampleTrajectory) {
  const StudyParseResult result = LoadStudy(StudiesDir() + "/csv_trajectory_1dof.json");
  ASSERT_TRUE(result.ok()) << result.report.ToString();
  const CsvTrajectory& csv = result.study.model.hand.trajectory.csv;
  EXPECT_EQ(result.study.model.hand.trajectory.type, TrajectoryType::kCsv);
  ASSERT_EQ(csv.time.size(), 91u);
  EXPECT_DOUBLE_EQ(csv.time.back() - csv.time.front(), 0.45);
  EXPECT_EQ(csv.position.front(), csv.position.back());
  EXPECT_TRUE(csv.angles.empty());
  EXPECT_EQ(std::filesystem::path(csv.path).filename(), "hand_trajectory_example.csv");
}

// The Poincare section is where the initial state lies: its time mod T,
// with T the sine's period or the span of a measured trajectory (0.45 s).
TEST(StudyParser, ASectionTimeOffTheInitialStateIsRefusedForSineAndCsvHands) {
  for (const char* name : {"default.json", "csv_trajectory_1dof.json"}) {
    std::ifstream in(StudiesDir() + "/" + name);
    const json study = json::parse(in);
    const auto with_section_time = [&](double t) {
      json root = study;
      root["poincare"]["section_time"] = t;
      return ParseStudyText(root.dump(2), StudiesDir());
    };
    const StudyParseResult off = with_section_time(0.1);
    EXPECT_FALSE(off.ok()) << name;
    EXPECT_NE(off.report.ToString().find("poincare.section_time: must equal initial_state.time"),
              std::string::npos)
        << name << ": " << off.report.ToString();
    // One hand period later is the same section (initial_state.time = 0).
    EXPECT_TRUE(with_section_time(0.45).ok())
        << name << ": " << with_section_time(0.45).report.ToString();
  }
}

TEST(StudyParser, RestitutionGivesTheExactHuntCrossleyDamping) {
  const StudyParseResult result = ParseMutated([](json& root) {
    root["model"]["floor"].erase("damping");
    root["model"]["floor"]["restitution"] = {{"coefficient", 0.78}, {"impact_speed", 5.94}};
  });
  ASSERT_TRUE(result.ok()) << result.report.ToString();
  EXPECT_DOUBLE_EQ(result.study.model.floor.contact.damping,
                   HuntCrossleyDampingForRestitution(4.1e4, 0.78, 5.94));
  constexpr double kQuotedDamping = 0.02;  // 2 % of the 2-digit quote (not derived)
  // docs/theory.md section 8: D = 2.9e3 N s/m^2 is the value for e = 0.78 at 5.94 m/s.
  EXPECT_NEAR(result.study.model.floor.contact.damping, 2.9e3, kQuotedDamping * 2.9e3);
}

TEST(StudyParser, RestitutionImpactSpeedDefaultsToTheFibaDrop) {
  const StudyParseResult result = ParseMutated([](json& root) {
    root["model"]["floor"].erase("damping");
    root["model"]["floor"]["restitution"] = {{"coefficient", 0.8}};
  });
  ASSERT_TRUE(result.ok()) << result.report.ToString();
  EXPECT_DOUBLE_EQ(result.study.model.floor.contact.damping,
                   HuntCrossleyDampingForRestitution(4.1e4, 0.8, kDefaultRestitutionImpactSpeed));
}

TEST(StudyParser, MaterialObjectMayStartFromACatalogueEntry) {
  const StudyParseResult result =
      ParseWith("/model/finger/material", {{"name", "51CrV4"}, {"yield_strength", 800e6}});
  ASSERT_TRUE(result.ok()) << result.report.ToString();
  const Material& m = result.study.model.finger.material;
  EXPECT_EQ(m.name, "51CrV4");
  EXPECT_EQ(m.youngs_modulus, FindMaterial("51CrV4")->youngs_modulus);
  EXPECT_EQ(m.yield_strength, 800e6);
}

TEST(StudyParser, CustomMaterialTakesItsValues) {
  const StudyParseResult result =
      ParseWith("/model/finger/material", {{"name", "spring_bronze"},
                                           {"youngs_modulus", 110e9},
                                           {"density", 8800},
                                           {"yield_strength", 600e6},
                                           {"fatigue_strength", 200e6}});
  ASSERT_TRUE(result.ok()) << result.report.ToString();
  const Material& m = result.study.model.finger.material;
  EXPECT_EQ(m.name, "spring_bronze");
  EXPECT_EQ(m.density, 8800);
  EXPECT_EQ(m.fatigue_strength, 200e6);
}

TEST(StudyParser, ContentHashIgnoresLayoutButNotContent) {
  const json root = DefaultStudy();
  const std::string compact = ParseStudyText(root.dump(), StudiesDir()).study.content_hash;
  EXPECT_EQ(ParseStudyText(root.dump(4), StudiesDir()).study.content_hash, compact);
  EXPECT_EQ(ParseStudy(root, StudiesDir()).study.content_hash, compact);
  EXPECT_NE(ParseWith("/model/ball/mass", 0.61).study.content_hash, compact);
  EXPECT_EQ(Fnv1aHex(""), "cbf29ce484222325");  // FNV-1a 64 offset basis
  EXPECT_EQ(Fnv1aHex("a"), "af63dc4c8601ec8c");
}

TEST(StudyParser, RawSectionsAreKeptAsWritten) {
  const StudyParseResult result = ParseMutated([](json& root) {
    root["poincare"] = {{"tolerance", 1e-9}};
  });
  ASSERT_TRUE(result.ok()) << result.report.ToString();
  EXPECT_EQ(result.study.poincare.at("tolerance"), 1e-9);
}

TEST(StudyParser, ControllerKeysAreReadAndChecked) {
  const StudyParseResult ok = ParseMutated([](json& root) {
    root["model"]["dof"] = 3;
    root["model"]["controller"] = {
        {"enabled", true}, {"sample_time", 1e-3}, {"radial", {{"kp", 0.5}, {"kd", 0.1}}}};
  });
  ASSERT_TRUE(ok.ok()) << ok.report.ToString();
  EXPECT_TRUE(ok.study.model.controller.enabled);
  EXPECT_EQ(ok.study.model.controller.radial.kp, 0.5);
  EXPECT_EQ(ok.study.model.controller.radial.kd, 0.1);
  // A sample time that does not divide the 0.45 s period, and a typo.
  const StudyParseResult bad = ParseMutated([](json& root) {
    root["model"]["controller"] = {{"enabled", true}, {"sample_time", 7e-4}, {"radail", {}}};
  });
  ASSERT_FALSE(bad.ok());
  const std::string text = bad.report.ToString();
  EXPECT_NE(text.find("model.controller.sample_time: must divide hand.trajectory.period"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("model.controller.radail: unknown key"), std::string::npos) << text;
}

TEST(StudyParser, IntegersMayBeWrittenWithAnExponent) {
  const StudyParseResult result = ParseWith("/solver/max_steps_per_period", 2e5);
  ASSERT_TRUE(result.ok()) << result.report.ToString();
  EXPECT_EQ(result.study.solver.max_steps_per_period, 200000);
}

TEST(StudyParser, NotesMayBeOneString) {
  const StudyParseResult result = ParseWith("/notes", "one line");
  ASSERT_TRUE(result.ok()) << result.report.ToString();
  EXPECT_EQ(result.study.notes, "one line");
}

// ---------------------------------------------------------------- rejected

TEST(StudyParser, RejectsNegativeBallMass) {
  const StudyParseResult result = ParseWith("/model/ball/mass", -0.6);
  EXPECT_EQ(ProblemText(result, "model.ball.mass"),
            "model.ball.mass: must be in (0, 100] kg, got -0.6");
}

TEST(StudyParser, RejectsZeroFingerThickness) {
  EXPECT_TRUE(HasProblemAt(ParseWith("/model/finger/thickness", 0.0), "model.finger.thickness"));
}

TEST(StudyParser, RejectsContactPositionBeyondTheFingerLength) {
  EXPECT_TRUE(HasProblemAt(ParseWith("/model/finger/contact_position", 0.2),
                           "model.finger.contact_position"));
}

TEST(StudyParser, RejectsClampMarginBeyondTheContactPosition) {
  EXPECT_TRUE(
      HasProblemAt(ParseWith("/model/finger/clamp_margin", 0.15), "model.finger.clamp_margin"));
}

TEST(StudyParser, RejectsNonPositiveRtol) {
  EXPECT_TRUE(HasProblemAt(ParseWith("/solver/rtol", 0.0), "solver.rtol"));
  EXPECT_TRUE(HasProblemAt(ParseWith("/solver/rtol", -1e-8), "solver.rtol"));
}

TEST(StudyParser, RejectsUnknownTopLevelKey) {
  EXPECT_TRUE(HasProblemAt(ParseWith("/solvr", json::object()), "solvr"));
}

TEST(StudyParser, RejectsUnknownModelKeyNamingTheKnownOnes) {
  const StudyParseResult result = ParseWith("/model/fingr", json::object());
  EXPECT_EQ(ProblemText(result, "model.fingr"),
            "model.fingr: unknown key (expected one of: dof, gravity, lost_radius, ball, floor, "
            "finger, hand, controller)");
}

TEST(StudyParser, RejectsUnknownKeyInNestedFriction) {
  EXPECT_TRUE(HasProblemAt(ParseWith("/model/floor/friction/mu", 0.5), "model.floor.friction.mu"));
}

TEST(StudyParser, RejectsUnknownKeysInInitialStateAndTrajectory) {
  EXPECT_TRUE(
      HasProblemAt(ParseWith("/initial_state/pos", json::array({0, 0, 1})), "initial_state.pos"));
  EXPECT_TRUE(
      HasProblemAt(ParseWith("/model/hand/trajectory/perod", 0.5), "model.hand.trajectory.perod"));
}

TEST(StudyParser, RejectsSineKeysInACsvTrajectory) {
  const StudyParseResult result =
      ParseWith("/model/hand/trajectory",
                {{"type", "csv"}, {"file", "hand_trajectory_example.csv"}, {"amplitude", 0.1}});
  EXPECT_TRUE(HasProblemAt(result, "model.hand.trajectory.amplitude"));
  EXPECT_EQ(result.report.problems().size(), 1u) << result.report.ToString();
}

TEST(StudyParser, RejectsAStringWhereANumberIsExpected) {
  const StudyParseResult result = ParseWith("/model/ball/mass", "heavy");
  ASSERT_EQ(result.report.problems().size(), 1u) << result.report.ToString();
  EXPECT_EQ(result.report.problems()[0].ToString(),
            "model.ball.mass: must be a number, got string \"heavy\"");
}

TEST(StudyParser, RejectsAWrongTypeArrayElementByIndex) {
  const StudyParseResult result =
      ParseWith("/initial_state/position", json::array({0.0, 0.0, "high"}));
  EXPECT_EQ(ProblemText(result, "initial_state.position[2]"),
            "initial_state.position[2]: must be a number, got string \"high\"");
}

TEST(StudyParser, RejectsABooleanWhereAnObjectIsExpected) {
  const StudyParseResult result = ParseWith("/model/floor/friction", true);
  EXPECT_EQ(ProblemText(result, "model.floor.friction"),
            "model.floor.friction: must be an object, got boolean true");
}

TEST(StudyParser, RejectsAModelThatIsNotAnObject) {
  EXPECT_TRUE(HasProblemAt(ParseWith("/model", json::array()), "model"));
}

TEST(StudyParser, RejectsAMissingDof) {
  const StudyParseResult result = ParseWithout("/model/dof");
  EXPECT_EQ(ProblemText(result, "model.dof"), "model.dof: is required but missing");
}

TEST(StudyParser, RejectsMissingSchemaVersionAndName) {
  const StudyParseResult result = ParseMutated([](json& root) {
    root.erase("schema_version");
    root.erase("name");
  });
  EXPECT_TRUE(HasProblemAt(result, "schema_version"));
  EXPECT_TRUE(HasProblemAt(result, "name"));
}

TEST(StudyParser, RejectsAnEmptyName) { EXPECT_TRUE(HasProblemAt(ParseWith("/name", ""), "name")); }

TEST(StudyParser, RejectsAnUnsupportedSchemaVersion) {
  EXPECT_TRUE(HasProblemAt(ParseWith("/schema_version", 2), "schema_version"));
}

TEST(StudyParser, RejectsDof2) {
  const StudyParseResult result = ParseWith("/model/dof", 2);
  EXPECT_EQ(ProblemText(result, "model.dof"), "model.dof: must be 1, 3 or 6, got 2");
}

TEST(StudyParser, RejectsAFractionalInteger) {
  EXPECT_TRUE(HasProblemAt(ParseWith("/solver/max_events_per_period", 2.5),
                           "solver.max_events_per_period"));
}

TEST(StudyParser, RejectsMuSBelowMuC) {
  EXPECT_TRUE(
      HasProblemAt(ParseWith("/model/finger/friction/mu_s", 0.7), "model.finger.friction.mu_s"));
}

TEST(StudyParser, RejectsAnUnknownMaterialName) {
  const StudyParseResult result = ParseWith("/model/finger/material", "Unobtainium");
  EXPECT_TRUE(HasProblemAt(result, "model.finger.material"));
  EXPECT_NE(ProblemText(result, "model.finger.material").find(MaterialNames()), std::string::npos);
}

TEST(StudyParser, RejectsAnIncompleteCustomMaterialOnce) {
  const StudyParseResult result = ParseWith(
      "/model/finger/material", {{"name", "x"}, {"density", 7800}, {"yield_strength", 1e9}});
  EXPECT_EQ(ProblemText(result, "model.finger.material.youngs_modulus"),
            "model.finger.material.youngs_modulus: is required but missing");
  EXPECT_EQ(result.report.problems().size(), 1u) << result.report.ToString();
}

TEST(StudyParser, RejectsANegativeCustomDensity) {
  EXPECT_TRUE(
      HasProblemAt(ParseWith("/model/finger/material",
                             {{"youngs_modulus", 2e11}, {"density", -1}, {"yield_strength", 1e9}}),
                   "model.finger.material.density"));
}

TEST(StudyParser, RejectsRestitutionOutOfRange) {
  for (double e : {1.2, 0.0}) {
    const StudyParseResult result = ParseMutated([e](json& root) {
      root["model"]["floor"].erase("damping");
      root["model"]["floor"]["restitution"] = {{"coefficient", e}};
    });
    EXPECT_TRUE(HasProblemAt(result, "model.floor.restitution.coefficient"));
  }
}

TEST(StudyParser, RejectsDampingTogetherWithRestitution) {
  EXPECT_TRUE(HasProblemAt(ParseWith("/model/floor/restitution", {{"coefficient", 0.8}}),
                           "model.floor.restitution"));
}

TEST(StudyParser, RejectsRestitutionForKelvinVoigt) {
  const StudyParseResult result = ParseMutated([](json& root) {
    root["model"]["floor"].erase("damping");
    root["model"]["floor"]["law"] = "kelvin_voigt";
    root["model"]["floor"]["restitution"] = {{"coefficient", 0.8}};
  });
  EXPECT_TRUE(HasProblemAt(result, "model.floor.restitution"));
}

TEST(StudyParser, RejectsAHuntCrossleyExponentBelowOne) {
  EXPECT_TRUE(HasProblemAt(ParseWith("/model/floor/exponent", 0.5), "model.floor.exponent"));
}

TEST(StudyParser, RejectsUnknownEnumerationValues) {
  EXPECT_EQ(ProblemText(ParseWith("/model/floor/law", "hertz"), "model.floor.law"),
            "model.floor.law: must be one of hunt_crossley, kelvin_voigt, got string \"hertz\"");
  EXPECT_TRUE(HasProblemAt(ParseWith("/solver/method", "rk4"), "solver.method"));
  EXPECT_TRUE(HasProblemAt(ParseWith("/model/hand/model", "rigid"), "model.hand.model"));
}

TEST(StudyParser, RejectsMountWithThreeEntries) {
  EXPECT_TRUE(
      HasProblemAt(ParseWith("/model/finger/mount", json::array({0, 0, 0})), "model.finger.mount"));
}

TEST(StudyParser, RejectsANegativePeriod) {
  EXPECT_TRUE(HasProblemAt(ParseWith("/model/hand/trajectory/period", -0.45),
                           "model.hand.trajectory.period"));
}

TEST(StudyParser, RejectsANegativeImpedanceMass) {
  const StudyParseResult result = ParseMutated([](json& root) {
    root["model"]["hand"]["model"] = "impedance";
    root["model"]["hand"]["impedance"] = {{"mass", -2.0}};
  });
  EXPECT_TRUE(HasProblemAt(result, "model.hand.impedance.mass"));
}

TEST(StudyParser, RejectsZeroCyclesAndANegativeOutputInterval) {
  EXPECT_TRUE(HasProblemAt(ParseWith("/simulate/cycles", 0), "simulate.cycles"));
  EXPECT_TRUE(
      HasProblemAt(ParseWith("/simulate/output_interval", -0.01), "simulate.output_interval"));
}

TEST(StudyParser, RejectsSectionsThatAreNotObjects) {
  EXPECT_TRUE(HasProblemAt(ParseWith("/poincare", 0.0), "poincare"));
  EXPECT_TRUE(HasProblemAt(ParseWith("/export", "pdf"), "export"));
  EXPECT_TRUE(HasProblemAt(ParseWith("/model/controller", json::array()), "model.controller"));
}

TEST(StudyParser, ReadsThePoincareSectionAndRejectsAnUnknownOneByName) {
  const StudyParseResult apex = ParseWith("/poincare", {{"section", "apex"}});
  ASSERT_TRUE(apex.ok()) << apex.report.ToString();
  EXPECT_EQ(apex.study.poincare_settings.map.section, PoincareSection::kApex);
  EXPECT_EQ(ParseWith("/poincare", json::object()).study.poincare_settings.map.section,
            PoincareSection::kTime);
  const StudyParseResult bad = ParseWith("/poincare", {{"section", "peak"}});
  ASSERT_TRUE(HasProblemAt(bad, "poincare.section"));
  EXPECT_EQ(ProblemText(bad, "poincare.section"),
            "poincare.section: must be one of time, apex, touchdown, got string \"peak\"");
  EXPECT_TRUE(HasProblemAt(ParseWith("/poincare", {{"max_periods_to_section", 0}}),
                           "poincare.max_periods_to_section"));
}

TEST(StudyParser, RejectsAnEventSectionInClosedLoop) {
  const StudyParseResult result = ParseMutated([](json& root) {
    root["poincare"] = {{"section", "touchdown"}};
    root["model"]["dof"] = 3;
    root["model"]["controller"] = {{"enabled", true}};
  });
  ASSERT_TRUE(HasProblemAt(result, "poincare.section"));
  EXPECT_NE(ProblemText(result, "poincare.section").find("open loop"), std::string::npos);
}

TEST(StudyParser, RejectsNonIncreasingCsvTimes) {
  const std::string csv = WriteTempFile(
      "backwards.csv", "time,x,y,z\n0,0,0,0.85\n0.2,0,0,0.9\n0.1,0,0,0.8\n0.45,0,0,0.85\n");
  const StudyParseResult result = ParseWithCsv(csv);
  ASSERT_TRUE(HasProblemAt(result, "model.hand.trajectory.file"));
  EXPECT_EQ(ProblemText(result, "model.hand.trajectory.file"),
            "model.hand.trajectory.file: " + csv +
                ":4: time must increase strictly, got 0.1 after 0.2 (line 3)");
  EXPECT_EQ(result.report.problems().size(), 1u) << result.report.ToString();
}

TEST(StudyParser, RejectsAMissingCsvFile) {
  const StudyParseResult result = ParseWithCsv("no_such_trajectory.csv");
  EXPECT_TRUE(HasProblemAt(result, "model.hand.trajectory.file"));
  EXPECT_NE(ProblemText(result, "model.hand.trajectory.file").find("no_such_trajectory.csv"),
            std::string::npos);
  EXPECT_EQ(result.report.problems().size(), 1u) << result.report.ToString();
}

TEST(StudyParser, RejectsACsvThatDoesNotEndWhereItStarts) {
  const std::string csv =
      WriteTempFile("open.csv", "0,0,0,0.85\n0.1,0,0,0.9\n0.2,0,0,0.8\n0.45,0,0,0.86\n");
  const StudyParseResult result = ParseWithCsv(csv);
  EXPECT_NE(ProblemText(result, "model.hand.trajectory.file").find(csv), std::string::npos)
      << result.report.ToString();
}

TEST(StudyParser, RejectsACsvRowWithTheWrongColumnCount) {
  const std::string csv = WriteTempFile("short_row.csv", "0,0,0,0.85\n0.1,0,0\n");
  EXPECT_NE(ProblemText(ParseWithCsv(csv), "model.hand.trajectory.file").find(csv + ":2:"),
            std::string::npos);
}

TEST(StudyParser, RejectsADuplicateKey) {
  std::string text = DefaultStudy().dump(2);
  const std::string mass = "\"mass\": 0.6";
  text.replace(text.find(mass), mass.size(), mass + ", \"mass\": 0.7");
  const StudyParseResult result = ParseStudyText(text, StudiesDir());
  EXPECT_EQ(ProblemText(result, "model.ball.mass"),
            "model.ball.mass: duplicate key (each key may appear once per object)");
}

TEST(StudyParser, RejectsInvalidJsonWithItsPosition) {
  const StudyParseResult result = ParseStudyText("{\"schema_version\": 1,\n \"name\": }", "");
  ASSERT_TRUE(HasProblemAt(result, ""));
  const std::string text = ProblemText(result, "");
  EXPECT_NE(text.find("byte 32"), std::string::npos) << text;
  EXPECT_NE(text.find("line 2"), std::string::npos) << text;
}

TEST(StudyParser, LoadStudyReportsAMissingFileUnderItsName) {
  const std::string path = StudiesDir() + "/no_such_study.json";
  EXPECT_TRUE(HasProblemAt(LoadStudy(path), path));
}

TEST(StudyParser, ReportsEveryProblemOfAStudy) {
  const StudyParseResult result = ParseMutated([](json& root) {
    root["model"]["ball"]["mass"] = -1.0;
    root["model"]["finger"]["thickness"] = "thin";
    root["model"]["fingr"] = json::object();
    root["model"]["finger"]["friction"]["mu_s"] = 0.1;
    root["solver"]["rtol"] = 0.0;
    root["simulate"]["cycles"] = 0;
    root["initial_state"]["velocity"] = json::array({0, 0});
  });
  for (const char* path :
       {"model.ball.mass", "model.finger.thickness", "model.fingr", "model.finger.friction.mu_s",
        "solver.rtol", "simulate.cycles", "initial_state.velocity"}) {
    EXPECT_TRUE(HasProblemAt(result, path));
  }
  EXPECT_EQ(result.report.problems().size(), 7u) << result.report.ToString();
}

// ---------------------------------------------------------------- CSV reader

TEST(TrajectoryCsv, ReadsHeaderUnitsCommentsAndAngles) {
  std::istringstream in(
      "# measured\n"
      "Time [s], x, y, z, phi, beta, gamma\n"
      "\n"
      "0, 0, 0, 0.85, 0, 0.1, 0\r\n"
      "0.1, 0, 0, 0.9, 0, 0.2, 0\n");
  const TrajectoryCsvResult result = ParseTrajectoryCsv(in, "m.csv");
  ASSERT_TRUE(result.ok()) << result.errors.front();
  ASSERT_EQ(result.trajectory.time.size(), 2u);
  EXPECT_EQ(result.trajectory.angles.size(), 2u);
  EXPECT_DOUBLE_EQ(result.trajectory.position[1].z(), 0.9);
  EXPECT_DOUBLE_EQ(result.trajectory.angles[1].y(), 0.2);
  EXPECT_EQ(result.trajectory.path, "m.csv");
}

TEST(TrajectoryCsv, NamesFileLineAndColumnOfABadNumber) {
  std::istringstream in("time,x,y,z\n0,0,0,0.85\n0.1,0,abc,0.9\n");
  const TrajectoryCsvResult result = ParseTrajectoryCsv(in, "m.csv");
  ASSERT_EQ(result.errors.size(), 1u);
  EXPECT_EQ(result.errors[0], "m.csv:3: column 3 (y) must be a number, got \"abc\"");
}

TEST(TrajectoryCsv, RejectsAWrongHeader) {
  std::istringstream in("t,x,y,z\n0,0,0,0.85\n");
  const TrajectoryCsvResult result = ParseTrajectoryCsv(in, "m.csv");
  ASSERT_EQ(result.errors.size(), 1u);
  EXPECT_EQ(result.errors[0].rfind("m.csv:1: header must be", 0), 0u) << result.errors[0];
}

TEST(TrajectoryCsv, CapsTheNumberOfErrors) {
  std::string text;
  for (int i = 0; i < 100; ++i) text += "0,x,0,0\n";
  std::istringstream in(text);
  const TrajectoryCsvResult result = ParseTrajectoryCsv(in, "m.csv");
  EXPECT_LT(result.errors.size(), 20u);
  EXPECT_NE(result.errors.back().find("more errors not shown"), std::string::npos);
}

}  // namespace
}  // namespace dribble
