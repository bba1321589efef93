// dribble export: the stock part is chosen among nearby gauges and grid
// widths, each with its own orbit, and meets every constraint of the study;
// bad input is exit 2 naming the value and the limit; no stock part is exit 1
// naming what each candidate breaks.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/export_command.h"
#include "cli/optimize_command.h"
#include "model/physics/material.h"
#include "result_fixtures.h"
#include "tolerances.h"

namespace dribble {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CommandRun;
using testing::FreshDir;
using testing::ReadFile;
using testing::ReadJsonFile;
using testing::StudyFile;

// `optimize STUDY --out DIR` (the study copied into DIR first when `edit` changes it).
std::string Optimize(const std::string& dir, const std::function<void(json*)>& edit = {}) {
  const std::string study =
      edit ? testing::EditedStudy(dir, "default.json", edit) : StudyFile("default.json");
  OptimizeCommandOptions options;
  options.study_path = study;
  options.out_dir = dir + "/out";
  options.progress = false;
  std::ostringstream out, err;
  EXPECT_EQ(RunOptimize(options, out, err), kExitSuccess) << err.str();
  return options.out_dir + "/optimization_result.json";
}

CommandRun Export(const std::string& result, const std::string& gauges = "",
                  double clamp_length = 0.03) {
  ExportCommandOptions options;
  options.result_path = result;
  options.gauges_mm = gauges;
  options.clamp_length = clamp_length;
  return testing::RunCommand(
      [&options](std::ostream& out, std::ostream& err) { return RunExport(options, out, err); });
}

bool OnWidthGrid(double width) {
  const double k = width / 0.5e-3;  // the export's 0.5 mm grid
  return std::abs(k - std::round(k)) < 1e-6;
}

std::vector<std::string> FingerFiles(const std::string& dir) {
  std::vector<std::string> files;
  for (const char* ext : {"json", "csv", "svg", "dxf", "stl"}) {
    if (fs::exists(dir + "/finger." + ext)) files.push_back(std::string("finger.") + ext);
  }
  return files;
}

TEST(Export, TheChosenPartMeetsEveryConstraintAtItsOwnOrbitOnAStockGauge) {
  const std::string dir = FreshDir("export_default");
  const std::string result = Optimize(dir);
  const CommandRun run = Export(result);
  ASSERT_EQ(run.code, kExitSuccess) << run.err;
  const json finger = ReadJsonFile(dir + "/out/finger.json");
  ASSERT_EQ(finger["status"], "ok");
  const json& chosen = finger["chosen"];
  // A spring-steel gauge of the catalogue, a width on the grid.
  const std::vector<double>& gauges = FindStockGauges("C75S")->thicknesses;
  EXPECT_NE(std::find(gauges.begin(), gauges.end(), chosen["thickness"].get<double>()),
            gauges.end());
  EXPECT_TRUE(OnWidthGrid(chosen["width"].get<double>())) << chosen["width"];
  ASSERT_EQ(chosen["constraints"].size(), 5u);
  for (const json& c : chosen["constraints"]) EXPECT_TRUE(c["satisfied"].get<bool>()) << c;
  // The deflection ratio of the chosen part from the closed-form cantilever:
  // with a rigid ball d = F / K at the peak, so d/a = F / (K a), K = 3EI/a^3.
  const double a = chosen["contact_position"], force = chosen["peak_force"];
  const double e = chosen["youngs_modulus"], b = chosen["width"], h = chosen["thickness"];
  // Recomputed from the JSON's round-trip numbers: round-off alone would meet
  // testing::kRelativeRoundOff; 1e-9 relative is kept (not derived).
  constexpr double kRecomputed = 1e-9;
  const double k = 3.0 * e * (b * h * h * h / 12.0) / (a * a * a);
  EXPECT_NEAR(chosen["stiffness_at_contact"].get<double>(), k, kRecomputed * k);
  double ratio = NAN;
  for (const json& c : chosen["constraints"]) {
    if (c["metric"] == "deflection_ratio") ratio = c["value"];
  }
  // Force and deflection are the same sample of the orbit: equal to rounding.
  EXPECT_NEAR(ratio, force / (k * a), kRecomputed * ratio);
  // The designed part is the optimum, evaluated again: the same orbit. The
  // optimiser continued from a neighbour's orbit, export starts from the
  // study's initial state: two Newton solutions within the orbit tolerance
  // (1e-10) of the fixed point, whose multipliers agree to the monodromy's
  // accuracy at the study's rtol 1e-8 (docs/model.md: ~1e-7 at most).
  const json optimum = ReadJsonFile(result);
  EXPECT_NEAR(finger["designed"]["spectral_radius"].get<double>(),
              optimum["metrics"]["spectral_radius"].get<double>(), 10.0 * testing::kStudyRtol);
  // The drawing lists the constraints, none in red.
  const std::string svg = ReadFile(dir + "/out/finger.svg");
  EXPECT_NE(svg.find("deflection_ratio &lt;= 0.15"), std::string::npos);
  EXPECT_EQ(svg.find("constraint-violated"), std::string::npos);
}

TEST(Export, WhenTheNearestGaugeBreaksTheDeflectionLimitAnotherGaugeIsChosen) {
  // Widths up to 50 mm: at 2.0 mm no width in range restores the stiffness
  // of the 2.23 mm optimum (58 mm would), so that gauge breaks d/a <= 0.15.
  const std::string dir = FreshDir("export_other_gauge");
  const std::string result =
      Optimize(dir, [](json* s) { (*s)["optimize"]["variables"][0]["upper"] = 0.05; });
  const CommandRun run = Export(result, "2.0,3.0");
  ASSERT_EQ(run.code, kExitSuccess) << run.err;
  const json finger = ReadJsonFile(dir + "/out/finger.json");
  const double designed = finger["designed"]["thickness"];
  ASSERT_LT(std::abs(designed - 2.0e-3), std::abs(designed - 3.0e-3));  // 2.0 is the nearest
  int violations_at_nearest = 0;
  for (const json& c : finger["candidates"]) {
    if (c["thickness"].get<double>() != 2.0e-3) continue;
    EXPECT_FALSE(c["feasible"].get<bool>()) << c;
    for (const json& v : c["violated"]) {
      violations_at_nearest += v.get<std::string>().find("deflection_ratio <= 0.15") == 0;
    }
  }
  EXPECT_GE(violations_at_nearest, 2);
  EXPECT_DOUBLE_EQ(finger["chosen"]["thickness"].get<double>(), 3.0e-3);
  EXPECT_NE(run.out.find("VIOLATES"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("deflection_ratio <= 0.15 (value"), std::string::npos) << run.out;
}

TEST(Export, WithNoStockPartMeetingTheConstraintsItExitsOneNamingThem) {
  const std::string dir = FreshDir("export_none");
  const std::string result = Optimize(dir);
  const CommandRun run = Export(result, "1.8");  // too soft at any width up to 60 mm
  EXPECT_EQ(run.code, kExitComputationFailed);
  EXPECT_NE(run.err.find("no stock part meets every constraint"), std::string::npos) << run.err;
  // One line per candidate, each naming the broken constraint.
  std::istringstream lines(run.err);
  int named = 0;
  for (std::string line; std::getline(lines, line);) {
    named += line.find(" mm: ") != std::string::npos &&
             line.find("deflection_ratio <= 0.15 (value ") != std::string::npos;
  }
  EXPECT_EQ(named, 2) << run.err;  // the two widths nearest the design's at 1.8 mm
  // A record of why, and no part to make.
  EXPECT_EQ(FingerFiles(dir + "/out"), std::vector<std::string>{"finger.json"});
  const json finger = ReadJsonFile(dir + "/out/finger.json");
  EXPECT_EQ(finger["status"], "no_stock_part");
  EXPECT_TRUE(finger["chosen"].is_null());
}

CommandRun ExportSimulators(const std::string& result, const std::string& links) {
  ExportCommandOptions options;
  options.result_path = result;
  options.formats = "urdf,mjcf";
  options.links = links;
  return testing::RunCommand(
      [&options](std::ostream& out, std::ostream& err) { return RunExport(options, out, err); });
}

TEST(Export, UrdfAndMjcfHoldTheChainOfLinksAndABadLinkCountIsBadInput) {
  const std::string dir = FreshDir("export_simulators");
  const std::string result = Optimize(dir);
  for (const char* links : {"0", "-1", "abc", "1.5", "201", "", "99999999999"}) {
    const CommandRun run = ExportSimulators(result, links);
    EXPECT_EQ(run.code, kExitBadInput) << links;
    const std::string message = "--links: must be a whole number of links from 1 to 200, got '";
    EXPECT_NE(run.err.find(message + links + "'"), std::string::npos) << run.err;
  }
  EXPECT_FALSE(fs::exists(dir + "/out/finger.urdf"));
  const CommandRun run = ExportSimulators(result, "4");
  ASSERT_EQ(run.code, kExitSuccess) << run.err;
  EXPECT_NE(run.out.find("simulator chain: 4 links"), std::string::npos) << run.out;
  const std::string urdf = ReadFile(dir + "/out/finger.urdf");
  const std::string mjcf = ReadFile(dir + "/out/finger.mjcf");
  EXPECT_NE(urdf.find("<joint name=\"joint_4\" type=\"revolute\">"), std::string::npos);
  EXPECT_EQ(urdf.find("joint_5"), std::string::npos);
  EXPECT_NE(mjcf.find("<site name=\"contact\""), std::string::npos);
  EXPECT_NE(mjcf.find("<joint name=\"joint_4\" type=\"hinge\""), std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/out/finger.svg"));  // only the formats asked for
}

TEST(Export, DimensionsBeyondTheirPhysicalLimitsAreBadInputAndWriteNothing) {
  const std::string dir = FreshDir("export_limits");
  const std::string result = Optimize(dir);
  for (double clamp : {1e308, 1e4, static_cast<double>(NAN), -0.01}) {
    const CommandRun run = Export(result, "", clamp);
    EXPECT_EQ(run.code, kExitBadInput) << clamp;
    EXPECT_NE(run.err.find("--clamp-length: clamp_length: must be >= 0 and <= 1 m"),
              std::string::npos)
        << run.err;
  }
  EXPECT_TRUE(FingerFiles(dir + "/out").empty());
  for (const char* gauges : {",,", "abc", "0", "-1", "2,x", "500"}) {
    const CommandRun run = Export(result, gauges);
    EXPECT_EQ(run.code, kExitBadInput) << gauges;
    EXPECT_NE(run.err.find("--gauges: expected"), std::string::npos) << run.err;
  }
  EXPECT_TRUE(FingerFiles(dir + "/out").empty());
  // At the clamp-length limit the files stay small: the DXF's hatching has
  // one line per 3 mm of (clamp length + width), about 340 lines here.
  ASSERT_EQ(Export(result, "", 1.0).code, kExitSuccess);
  EXPECT_LT(fs::file_size(dir + "/out/finger.dxf"), 200'000u);
}

TEST(Export, WronglyTypedResultFieldsAreBadInputNamingTheField) {
  const std::string dir = FreshDir("export_types");
  const std::string result = Optimize(dir);
  const json good = ReadJsonFile(result);
  const std::pair<std::string, std::function<void(json*)>> cases[] = {
      {"design.width: must be a number, got string \"wide\"",
       [](json* r) { (*r)["design"]["width"] = "wide"; }},
      {"study_hash: must be a string", [](json* r) { (*r)["study_hash"] = 7; }},
      {"design: is required but missing", [](json* r) { r->erase("design"); }},
      {"the file: must be an object, got array", [](json* r) { *r = json::array(); }},
      {"material: must be a catalogue material", [](json* r) { (*r)["material"] = "cheese"; }},
  };
  for (const auto& [expected, edit] : cases) {
    json bad = good;
    edit(&bad);
    std::ofstream(result) << bad.dump();
    const CommandRun run = Export(result);
    EXPECT_EQ(run.code, kExitBadInput) << expected;
    EXPECT_NE(run.err.find(result + ": " + expected), std::string::npos) << run.err;
  }
}

TEST(Export, TheStudyIsFoundRelativeToTheResultFileNotTheWorkingFolder) {
  const std::string dir = FreshDir("export_relative");
  const std::string result = Optimize(dir, [](json*) {});  // the study copied into dir
  const json written = ReadJsonFile(result);
  EXPECT_EQ(written["study_path"], "../study.json");
  ASSERT_FALSE(fs::exists("../study.json"));  // not from here
  EXPECT_EQ(Export(result).code, kExitSuccess);
  json moved = written;
  moved["study_path"] = "elsewhere/study.json";
  std::ofstream(result) << moved.dump();
  const CommandRun run = Export(result);
  EXPECT_EQ(run.code, kExitBadInput);
  EXPECT_NE(run.err.find("study_path: no study file at 'elsewhere/study.json' relative to the "
                         "result's folder"),
            std::string::npos)
      << run.err;
}

TEST(Export, AMaterialWithoutACatalogueGaugeListNeedsGauges) {
  const std::string dir = FreshDir("export_no_gauges");
  const std::string result = Optimize(dir);
  json r = ReadJsonFile(result);
  r["material"] = "CFRP_UD";  // a candidate the catalogue has no cited list for
  std::ofstream(result) << r.dump();
  const CommandRun run = Export(result);
  EXPECT_EQ(run.code, kExitBadInput);
  EXPECT_NE(run.err.find("material 'CFRP_UD' has no stock-gauge list in the catalogue; give its "
                         "thicknesses with --gauges"),
            std::string::npos)
      << run.err;
}

}  // namespace
}  // namespace dribble
