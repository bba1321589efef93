// Finite physical values only (issue 16, "Values"): every number of a study
// lies in a physical range that the error message names with the path; the
// ranges are stated once per struct and the schema and docs state the same;
// the content hash does not depend on how a number is spelled.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/poincare_command.h"
#include "cli/study.h"
#include "model/system/model_params.h"
#include "model/system/parameter_path.h"
#include "tests/test_support.h"

namespace dribble {
namespace {

using nlohmann::json;

json DefaultStudy() {
  std::ifstream in(testing::SourceDir() + "/studies/default.json");
  return json::parse(in);
}

// The problems of the default study with `pointer` set to `value`.
std::string ProblemsWith(const std::string& pointer, const json& value) {
  json study = DefaultStudy();
  study[json::json_pointer(pointer)] = value;
  return ParseStudyText(study.dump(), testing::SourceDir() + "/studies").report.ToString();
}

constexpr double kHuge = 1e308;

TEST(ParameterRanges, HugeValuesTheProbeFoundAcceptedAreRefusedNamingPathAndRange) {
  struct Case {
    const char* pointer;
    const char* message;
  };
  const Case cases[] = {
      {"/model/gravity", "model.gravity: must be in [0.1, 100] m/s^2, got 1e+308"},
      {"/model/floor/stiffness", "model.floor.stiffness: must be in (0, 1e+12] N/m^n, got 1e+308"},
      {"/model/floor/damping",
       "model.floor.damping: must be in [0, 1e+12] N s/m^(n+1), got 1e+308"},
      {"/model/floor/friction/sigma0",
       "model.floor.friction.sigma0: must be in (0, 1e+09] 1/m, got 1e+308"},
      {"/model/finger/width", "model.finger.width: must be in (0, 1] m, got 1e+308"},
      {"/model/finger/length", "model.finger.length: must be in (0, 10] m, got 1e+308"},
      {"/model/finger/damping", "model.finger.damping: must be in [0, 1e+12] N s/m^2, got 1e+308"},
      {"/model/hand/trajectory/amplitude",
       "model.hand.trajectory.amplitude: must be in [0, 10] m, got 1e+308"},
      {"/model/hand/trajectory/period",
       "model.hand.trajectory.period: must be in (0, 100] s, got 1e+308"},
      {"/solver/atol", "solver.atol: must be in [1e-20, 0.01] m, got 1e+308"},
  };
  for (const Case& c : cases) {
    EXPECT_NE(ProblemsWith(c.pointer, kHuge).find(c.message), std::string::npos) << c.pointer;
  }
}

TEST(ParameterRanges, ZeroGravityAndAnUnreachableTolerancesAreRefused) {
  EXPECT_NE(
      ProblemsWith("/model/gravity", 0.0).find("model.gravity: must be in [0.1, 100] m/s^2, got 0"),
      std::string::npos);
  // rtol 1e-300 ran and failed with CV_TOO_MUCH_ACC (labelled ball_lost).
  EXPECT_NE(ProblemsWith("/solver/rtol", 1e-300)
                .find("solver.rtol: must be in [1e-13, 0.01), got 1e-300"),
            std::string::npos);
}

TEST(ParameterRanges, NonFiniteValuesAreRefusedByTheModelsValidate) {
  // JSON has no NaN or infinity, but the library's structs can hold them.
  ModelParams model;
  model.finger.length = std::numeric_limits<double>::quiet_NaN();
  model.ball.mass = std::numeric_limits<double>::infinity();
  model.controller.enabled = true;
  model.controller.sensor.load_center[1] = std::numeric_limits<double>::infinity();
  const std::string problems = Validate(model).ToString();
  EXPECT_NE(problems.find("finger.length: must be in (0, 10] m, got nan"), std::string::npos)
      << problems;
  EXPECT_NE(problems.find("ball.mass: must be in (0, 100] kg, got inf"), std::string::npos);
  EXPECT_NE(problems.find("controller.sensor.load_center[1]: must be in [-10, 10] m, got inf"),
            std::string::npos)
      << problems;
  SolverParams solver;
  solver.max_steps_per_period = 1L << 40;
  EXPECT_NE(Validate(solver).ToString().find("max_steps_per_period: must be in [100, 1000000000]"),
            std::string::npos);
}

TEST(ParameterRanges, TheDefaultStudyAndTheRangeEndsAreAccepted) {
  EXPECT_EQ(ProblemsWith("/model/finger/length", 10.0), "");
  EXPECT_EQ(ProblemsWith("/model/gravity", 0.1), "");
  EXPECT_EQ(ProblemsWith("/solver/rtol", 1e-13), "");
}

TEST(ParameterRanges, PoincarePerturbationsMustBeFiniteAndSmall) {
  for (const char* perturb : {"ball_z=1e308", "ball_z=nan", "ball_z=inf", "ball_z=2"}) {
    PoincareCommandOptions options;
    options.study_path = testing::SourceDir() + "/studies/default.json";
    options.perturb = {perturb};
    std::ostringstream out, err;
    EXPECT_EQ(RunPoincare(options, out, err), kExitBadInput) << perturb;
    EXPECT_NE(err.str().find(std::string("--perturb ") + perturb + ": must be in [-1, 1]"),
              std::string::npos)
        << err.str();
  }
  PoincareCommandOptions zero;
  zero.study_path = testing::SourceDir() + "/studies/default.json";
  zero.perturb = {"ball_z=0"};
  std::ostringstream out, err;
  EXPECT_EQ(RunPoincare(zero, out, err), kExitBadInput);
  EXPECT_NE(err.str().find("must move at least one coordinate, got all zero"), std::string::npos);
  EXPECT_NE(ProblemsWith("/poincare/perturbation", {{"ball_z", kHuge}})
                .find("poincare.perturbation.ball_z: must be in [-1, 1], got 1e+308"),
            std::string::npos);
}

TEST(ParameterRanges, TheContentHashDoesNotDependOnHowANumberIsSpelled) {
  // "cycles": 20.0, 2e1 and 20 gave three hashes, and so did max_step 0.0
  // and 0: an existing store was then refused.
  const auto hash_of = [](const std::string& cycles, const std::string& max_step) {
    json study = DefaultStudy();
    study["simulate"]["cycles"] = 20;
    study["solver"]["max_step"] = 0;
    std::string text = study.dump();
    text.replace(text.find("\"cycles\":20"), 11, "\"cycles\":" + cycles);
    text.replace(text.find("\"max_step\":0"), 12, "\"max_step\":" + max_step);
    const StudyParseResult parsed = ParseStudyText(text, testing::SourceDir() + "/studies");
    EXPECT_TRUE(parsed.ok()) << parsed.report.ToString();
    return parsed.study.content_hash;
  };
  const std::string reference = hash_of("20", "0");
  EXPECT_EQ(hash_of("20.0", "0"), reference);
  EXPECT_EQ(hash_of("2e1", "0.0"), reference);
  EXPECT_EQ(hash_of("20", "-0.0"), reference);
  EXPECT_EQ(hash_of("200e-1", "0e5"), reference);
  EXPECT_NE(hash_of("21", "0"), reference);  // a changed value changes it
}

// The schema's node for a study path ("model.finger.mount[1]").
const json* SchemaNode(const json& schema, const std::string& path) {
  const json* node = &schema;
  std::stringstream segments(path);
  std::string segment;
  while (std::getline(segments, segment, '.')) {
    const std::size_t bracket = segment.find('[');
    const std::string key = segment.substr(0, bracket);
    const json* next = nullptr;
    if (node->contains("properties") && (*node)["properties"].contains(key)) {
      next = &(*node)["properties"][key];
    }
    if (next == nullptr && node->contains("oneOf")) {
      for (const json& alternative : (*node)["oneOf"]) {
        if (next == nullptr && alternative.contains("properties") &&
            alternative["properties"].contains(key)) {
          next = &alternative["properties"][key];
        }
      }
    }
    if (next == nullptr) return nullptr;
    node = bracket == std::string::npos ? next : &(*next)["items"];
  }
  return node;
}

TEST(ParameterRanges, TheSchemaStatesEveryRangeTheStudyReaderChecks) {
  std::ifstream in(testing::SourceDir() + "/studies/study.schema.json");
  const json schema = json::parse(in);
  for (const NamedRange& row : StudyRanges()) {
    const json* node = SchemaNode(schema, row.name);
    ASSERT_NE(node, nullptr) << row.name << " is not in the schema";
    const char* lo_key = row.range.lo_open ? "exclusiveMinimum" : "minimum";
    const char* hi_key = row.range.hi_open ? "exclusiveMaximum" : "maximum";
    ASSERT_TRUE(node->contains(lo_key) && node->contains(hi_key)) << row.name << ": " << *node;
    EXPECT_EQ((*node)[lo_key].get<double>(), row.range.lo) << row.name;
    EXPECT_EQ((*node)[hi_key].get<double>(), row.range.hi) << row.name;
  }
}

TEST(ParameterRanges, TheStudyFormatsLimitsTableListsEveryRange) {
  std::ifstream in(testing::SourceDir() + "/docs/study_format.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  for (const NamedRange& row : StudyRanges()) {
    const std::string line = "| `" + row.name + "` | " + row.range.ToString() + " |";
    EXPECT_NE(doc.find(line), std::string::npos) << "docs/study_format.md lacks " << line;
  }
}

// The table that gives a number its range also makes it a parameter path:
// the path reaches the very field Validate checks under that name.
TEST(ParameterRanges, EveryRangedNumberIsAPathThatReachesTheFieldValidateChecks) {
  ModelParams base;  // every part switched on, so that every range is checked
  base.dof = 6;
  base.controller.enabled = true;
  base.hand.model = HandModelType::kImpedance;
  base.floor.friction.enabled = base.finger.friction.enabled = true;
  ASSERT_TRUE(Validate(base).ok()) << Validate(base).ToString();
  const std::vector<Field<ModelParams>> fields = ModelFields();
  ASSERT_GT(fields.size(), 60u);
  for (const Field<ModelParams>& f : fields) {
    ModelParams p = base;
    double* value = FindParameter(&p, "model." + f.name);
    ASSERT_NE(value, nullptr) << f.name << " is no parameter path";
    EXPECT_EQ(value, f.get(&p)) << f.name;
    *value = 2.0 * f.range.hi + 1.0;  // above the range's upper end
    const ValidationReport report = Validate(p);
    bool named = false;
    for (const ValidationProblem& problem : report.problems()) named |= problem.path == f.name;
    EXPECT_TRUE(named) << f.name << " = " << *value << " passed: " << report.ToString();
  }
}

}  // namespace
}  // namespace dribble
