// dribble report: the pages on a result folder, what they say, and that every
// file they link exists; the dribble executable's plot and report commands.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/export_command.h"
#include "cli/optimize_command.h"
#include "cli/output_writers.h"
#include "cli/python_runner.h"
#include "cli/report_command.h"
#include "cli/report_document.h"
#include "result_fixtures.h"

namespace dribble {
namespace {

using testing::FreshDir;
using testing::ReadFile;
using testing::StudyFile;
namespace fs = std::filesystem;

// Link targets and image sources of a Markdown page: ](target).
std::vector<std::string> References(const std::string& text, const std::regex& pattern) {
  std::vector<std::string> refs;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), pattern);
       it != std::sregex_iterator(); ++it) {
    refs.push_back((*it)[1].str());
  }
  return refs;
}

const std::regex kMarkdownLink(R"(\]\(([^)\s]+)\))");
// The values of the attribute `name="..."` in an HTML page, by a plain
// scan: an inlined image is a data: URI of a few hundred kilobytes, and
// std::regex (libstdc++) recurses per character and overflows the stack.
std::vector<std::string> Attributes(const std::string& text, const std::string& name) {
  std::vector<std::string> values;
  const std::string open = name + "=\"";
  for (std::size_t at = text.find(open); at != std::string::npos; at = text.find(open, at)) {
    at += open.size();
    const std::size_t end = text.find('"', at);
    if (end == std::string::npos) break;
    values.push_back(text.substr(at, end - at));
    at = end;
  }
  return values;
}

void ExpectEveryHtmlReferenceExists(const std::string& page, std::size_t at_least) {
  const std::string text = ReadFile(page);
  auto refs = Attributes(text, " href");
  for (const std::string& src : Attributes(text, " src")) refs.push_back(src);
  EXPECT_GE(refs.size(), at_least) << page;
  for (const std::string& ref : refs) {
    // An inlined image (issue 17: report.html stands alone) is no file.
    if (ref.rfind("data:image/", 0) == 0) continue;
    EXPECT_TRUE(fs::exists(fs::path(page).parent_path() / ref))
        << page << " links to " << ref << ", which does not exist";
  }
}

void ExpectEveryReferenceExists(const std::string& page, const std::regex& pattern,
                                std::size_t at_least) {
  const std::string text = ReadFile(page);
  const auto refs = References(text, pattern);
  EXPECT_GE(refs.size(), at_least) << page;
  for (const std::string& ref : refs) {
    EXPECT_TRUE(fs::exists(fs::path(page).parent_path() / ref))
        << page << " links to " << ref << ", which does not exist";
  }
}

int Report(const std::string& dir, const std::string& out_file, std::string* err_text) {
  ReportOptions options;
  options.result_dir = dir;
  options.out_file = out_file;
  std::ostringstream out, err;
  const int code = RunReport(options, out, err);
  *err_text = err.str();
  return code;
}

TEST(Report, OnTheMainJobsResultsLinksOnlyFilesThatExist) {
  const std::string dir = FreshDir("report_main_job");
  testing::MainJobResults(StudyFile("default.json"), dir, /*pareto=*/true);
  std::string err;
  ASSERT_EQ(Report(dir, "", &err), kExitSuccess) << err;
  // No plots/ before: the report drew the figures first.
  ASSERT_TRUE(fs::is_regular_file(dir + "/plots/plots.json"));
  const std::string md = dir + "/report.md", html = dir + "/report.html";
  // 8+ figures, 5 part files, the result files: dozens of links.
  ExpectEveryReferenceExists(md, kMarkdownLink, 20);
  ExpectEveryHtmlReferenceExists(html, 20);

  nlohmann::json optimum, orbit;
  std::ifstream(dir + "/optimization_result.json") >> optimum;
  std::ifstream(dir + "/poincare_baseline.json") >> orbit;
  const std::string hash = "`" + optimum["study_hash"].get<std::string>() + "`";
  const auto& m0 = orbit["multipliers"][0];
  const std::string multiplier_row =
      "| 0 | " + FormatShort(m0[0].get<double>(), 6) + " | " + FormatShort(m0[1].get<double>(), 6);
  const std::string text = ReadFile(md);
  const std::vector<std::string> expected_parts = {
      "# dribble report: default\\_1dof",
      "## Study",
      hash,
      "C75S",
      "## Optimal design",
      "**ACTIVE**",
      "`deflection_ratio <= 0.15`",
      "## Exported part",
      "[finger.stl](finger.stl)",
      "[finger.dxf](finger.dxf)",
      "## Optimum and baseline",
      "| baseline (study's design) | optimum | stock part |",
      "## Stability: poincare\\_baseline.json (baseline: the study's own design)",
      "## Stability: poincare\\_optimum.json (the optimum)",
      "Verdict: **stable**",
      multiplier_row,
      "## Simulation (simulation\\_optimum/): the optimum",
      "## Simulation (simulation\\_baseline/): baseline",
      "## Pareto front",
      "## Figures",
      "](plots/finger_views.png)",
      "](plots/simulation_optimum_trajectory_positions.png)",
      "## Files"};
  for (const std::string& expected : expected_parts) {
    EXPECT_NE(text.find(expected), std::string::npos) << "missing: " << expected;
  }
  const std::string page = ReadFile(html);
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  // Every image is inlined, the Pareto front's PNG byte for byte.
  const auto images = Attributes(page, "<img src");
  EXPECT_GE(images.size(), 8u);
  for (const std::string& src : images) {
    EXPECT_EQ(src.rfind("data:image/", 0), 0u)
        << "report.html points at a file: " << src.substr(0, 80);
  }
  EXPECT_NE(page.find("<img src=\"" + DataUri(dir + "/plots/pareto_front.png") + "\""),
            std::string::npos);
  EXPECT_EQ(page.find("<img src=\"plots/"), std::string::npos);
  EXPECT_NE(page.find("</html>"), std::string::npos);
}

TEST(Report, WrittenElsewhereLinksRelativeToThePage) {
  const std::string dir = FreshDir("report_elsewhere");
  testing::PoincareJson(StudyFile("paper_1dof.json"), 5, dir + "/orbit.json");
  testing::Simulate(StudyFile("paper_1dof.json"), 2, dir + "/run");
  const std::string out = FreshDir("report_elsewhere_out") + "/pages/summary.md";
  std::string err;
  ASSERT_EQ(Report(dir, out, &err), kExitSuccess) << err;
  const std::string html = fs::path(out).replace_extension(".html").string();
  ASSERT_TRUE(fs::is_regular_file(html));
  ExpectEveryReferenceExists(out, kMarkdownLink, 5);
  ExpectEveryHtmlReferenceExists(html, 5);
  const std::string plots_from_page = "../../" + fs::path(dir).filename().string() + "/plots/";
  EXPECT_NE(ReadFile(out).find(plots_from_page), std::string::npos);
  // Without an optimisation the study is known by name only, and said so.
  EXPECT_NE(ReadFile(out).find("`paper_1dof`"), std::string::npos);
}

TEST(Report, UsesTheFiguresAlreadyInPlots) {
  // plots/ is there (without an index): no plotting, its PNGs are shown.
  const std::string dir = FreshDir("report_existing_plots");
  testing::PoincareJson(StudyFile("default.json"), 2, dir + "/orbit.json");
  fs::create_directories(dir + "/plots");
  std::ofstream(dir + "/plots/hand_drawn.png") << "\x89PNG\r\n\x1a\n";
  std::string err;
  ASSERT_EQ(Report(dir, "", &err), kExitSuccess) << err;
  EXPECT_FALSE(fs::exists(dir + "/plots/plots.json"));
  EXPECT_NE(ReadFile(dir + "/report.md").find("](plots/hand_drawn.png)"), std::string::npos);
}

TEST(Report, RejectsWhatIsNotAResultFolderWithExitCodeTwo) {
  std::string err;
  EXPECT_EQ(Report("/nonexistent/results", "", &err), kExitBadInput);
  EXPECT_NE(err.find("/nonexistent/results: not a folder"), std::string::npos) << err;
  const std::string empty = FreshDir("report_empty");
  EXPECT_EQ(Report(empty, "", &err), kExitBadInput);
  EXPECT_NE(err.find(empty + ": no dribble result found"), std::string::npos) << err;
  const std::string bad = FreshDir("report_bad");
  std::ofstream(bad + "/optimization_result.json") << "{\"study\": ";
  EXPECT_EQ(Report(bad, "", &err), kExitBadInput);
  EXPECT_NE(err.find(bad + "/optimization_result.json: not JSON"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(bad + "/report.md"));
}

// optimize default.json into `dir` and the optimum's poincare --json beside
// it; an empty plots/ so that the report draws no figures (fast).
void OptimumFolder(const std::string& dir) {
  OptimizeCommandOptions optimize;
  optimize.study_path = StudyFile("default.json");
  optimize.out_dir = dir;
  optimize.progress = false;
  std::ostringstream out, err;
  ASSERT_EQ(RunOptimize(optimize, out, err), kExitSuccess) << err.str();
  testing::PoincareJson(dir + "/optimized_study.json", 2, dir + "/poincare_optimum.json");
  fs::create_directories(dir + "/plots");
}

using testing::ReadJsonFile;

void WriteJsonFile(const std::string& path, const nlohmann::json& j) {
  std::ofstream(path) << j.dump(2);
}

TEST(Report, AWronglyTypedOptimizationResultIsBadInputNamingTheField) {
  const std::string dir = FreshDir("report_typed");
  OptimumFolder(dir);
  nlohmann::json r = ReadJsonFile(dir + "/optimization_result.json");
  r["feasible"] = "yes";
  WriteJsonFile(dir + "/optimization_result.json", r);
  std::string err;
  EXPECT_EQ(Report(dir, "", &err), kExitBadInput);
  EXPECT_NE(err.find(dir + "/optimization_result.json: feasible: must be a boolean, got string "
                           "\"yes\""),
            std::string::npos)
      << err;
  EXPECT_FALSE(fs::exists(dir + "/report.md"));
}

TEST(Report, AMalformedSimulationSummaryIsBadInputNamingTheFileAndField) {
  const std::string dir = FreshDir("report_summary");
  fs::create_directories(dir + "/run");
  std::string err;
  WriteJsonFile(dir + "/run/summary.json", nlohmann::json::array({1, 2}));
  EXPECT_EQ(Report(dir, "", &err), kExitBadInput);
  EXPECT_NE(err.find(dir + "/run/summary.json: the file: must be an object, got array [1,2]"),
            std::string::npos)
      << err;
  WriteJsonFile(dir + "/run/summary.json", {{"study", "s"}, {"cycles", {{{"cycle", "zero"}}}}});
  EXPECT_EQ(Report(dir, "", &err), kExitBadInput);
  EXPECT_NE(err.find("summary.json: cycles[0].cycle: must be"), std::string::npos) << err;
}

TEST(Report, ResultsOfAnotherStudyContentAreLeftOutAndListed) {
  const std::string dir = FreshDir("report_other_study");
  OptimumFolder(dir);
  // An orbit of another study (an older version, or another file) in the folder.
  testing::PoincareJson(StudyFile("paper_3dof.json"), 2, dir + "/poincare_old.json");
  std::string err;
  ASSERT_EQ(Report(dir, "", &err), kExitSuccess) << err;
  const std::string md = ReadFile(dir + "/report.md");
  const std::string other = ReadJsonFile(dir + "/poincare_old.json")["study_hash"];
  EXPECT_EQ(md.find("## Stability: poincare\\_old.json"), std::string::npos);
  EXPECT_NE(md.find("## Results left out"), std::string::npos);
  EXPECT_NE(md.find("`poincare_old.json`: computed for another study content (hash `" + other),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("## Stability: poincare\\_optimum.json (the optimum)"), std::string::npos);
}

TEST(Report, AFailedErrorEvolutionIsSaidSoNotAWrappedCount) {
  const std::string dir = FreshDir("report_error_evolution");
  OptimumFolder(dir);
  nlohmann::json orbit = ReadJsonFile(dir + "/poincare_optimum.json");
  orbit["error_evolution"]["errors"] = nlohmann::json::array();
  orbit["error_evolution"]["observed_ratio"] = nullptr;
  orbit["error_evolution"]["status"] = "ball_lost";
  WriteJsonFile(dir + "/poincare_optimum.json", orbit);
  std::string err;
  ASSERT_EQ(Report(dir, "", &err), kExitSuccess) << err;
  const std::string md = ReadFile(dir + "/report.md");
  EXPECT_EQ(md.find("18446744073709551615"), std::string::npos);
  EXPECT_NE(md.find("**Error evolution failed** (status ball\\_lost) after 0 period(s)"),
            std::string::npos)
      << md;
  EXPECT_NE(ReadFile(dir + "/report.html").find("<strong class=\"alert\">Error evolution failed"),
            std::string::npos);
}

TEST(Report, AVariableWithinTheOptimisersResolutionOfItsBoundIsMarkedAtTheBound) {
  const std::string dir = FreshDir("report_at_bound");
  OptimumFolder(dir);
  // xtol_rel 1e-4 on the scaled design: 1e-6 m below the 0.165 m bound of
  // a variable 0.085 m wide is 1.2e-5 scaled, within 10 xtol_rel; 1e-9
  // (the old test) would not have marked it.
  nlohmann::json r = ReadJsonFile(dir + "/optimization_result.json");
  r["design"]["contact_position"] = 0.165 - 1e-6;
  r["design"]["width"] = 0.01 + 0.05 * 0.01;  // 1 % of its range above the lower bound: not at it
  WriteJsonFile(dir + "/optimization_result.json", r);
  std::string err;
  ASSERT_EQ(Report(dir, "", &err), kExitSuccess) << err;
  const std::string md = ReadFile(dir + "/report.md");
  EXPECT_NE(md.find("= 0.164999 | 0.08 .. 0.165 | **at upper bound** |"), std::string::npos) << md;
  EXPECT_EQ(md.find("**at lower bound**"), std::string::npos) << md;
}

TEST(Report, AnExportWithoutAStockPartIsShownInRedWithoutPartFiles) {
  const std::string dir = FreshDir("report_no_stock_part");
  OptimumFolder(dir);
  ExportCommandOptions options;
  options.result_path = dir + "/optimization_result.json";
  options.gauges_mm = "1.8";  // too soft at every width in range
  std::ostringstream out, err_stream;
  ASSERT_EQ(RunExport(options, out, err_stream), kExitComputationFailed) << err_stream.str();
  std::string err;
  ASSERT_EQ(Report(dir, "", &err), kExitSuccess) << err;
  const std::string md = ReadFile(dir + "/report.md");
  EXPECT_NE(md.find("**No stock part meets every constraint of the study**"), std::string::npos)
      << md;
  EXPECT_NE(md.find("**violates "), std::string::npos) << md;
  EXPECT_NE(md.find("deflection\\_ratio \\<= 0.15 (value "), std::string::npos) << md;
  EXPECT_EQ(md.find("finger.svg"), std::string::npos);
  EXPECT_NE(ReadFile(dir + "/report.html").find("<strong class=\"alert\">violates"),
            std::string::npos);
}

TEST(Report, TheDribbleExecutableRunsPlotAndReport) {
  // Through the real command line: subcommand wiring, options, exit codes.
  const std::string dir = FreshDir("report_executable");
  testing::Simulate(StudyFile("default.json"), 2, dir + "/simulation");
  std::ostringstream out, err;
  ProcessResult r = RunProcess({DRIBBLE_EXECUTABLE, "plot", dir, "--out", dir + "/figs"}, out, err);
  ASSERT_TRUE(r.exited());
  EXPECT_EQ(r.exit_code, kExitSuccess) << err.str();
  EXPECT_NE(out.str().find("wrote " + dir + "/figs/simulation_trajectory_forces.svg"),
            std::string::npos)
      << out.str();
  r = RunProcess({DRIBBLE_EXECUTABLE, "report", dir}, out, err);
  EXPECT_EQ(r.exit_code, kExitSuccess) << err.str();
  EXPECT_TRUE(fs::is_regular_file(dir + "/report.html"));
  EXPECT_TRUE(fs::is_regular_file(dir + "/plots/simulation_trajectory_forces.png"));
  r = RunProcess({DRIBBLE_EXECUTABLE, "report", dir + "/missing"}, out, err);
  EXPECT_EQ(r.exit_code, kExitBadInput);
  r = RunProcess({DRIBBLE_EXECUTABLE, "plot"}, out, err);  // RESULT_OR_DIR is required
  EXPECT_EQ(r.exit_code, kExitBadInput);
}

}  // namespace
}  // namespace dribble
