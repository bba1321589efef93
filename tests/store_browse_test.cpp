// Issue 17 item 5: the study store, browsable. `dribble store show` and
// `store export` on a store with failed evaluations count what the rows
// hold; the best design is the feasible one of lowest objective (not the
// lower-objective row that violates a constraint); a store is read without
// being changed or locked; bad paths are bad input naming the path; and
// `dribble plot STORE.sqlite` draws the history with the points classified.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/store_command.h"
#include "cli/store_lock.h"
#include "optim/study_store.h"
#include "tests/run_dribble.h"
#include "tolerances.h"

namespace dribble {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using testing::ReadWholeFile;
using testing::RunDribble;

constexpr const char* kHash = "00c0ffee12345678";
// The optimize section, as dribble optimize records it in the store.
constexpr const char* kOptimizeJson = R"({
  "variables": [{"path": "model.finger.thickness", "lower": 1e-3, "upper": 3e-3}],
  "objective": [{"metric": "peak_power", "scale": 100}],
  "constraints": [{"metric": "max_stress", "upper": 7e8, "scale": 1e8}]
})";
const double kNaN = std::numeric_limits<double>::quiet_NaN();

EvaluationRecord Record(int run, long sequence, const std::string& outcome,
                        const std::string& message, double stress, double objective) {
  EvaluationRecord r;
  r.run = run;
  r.sequence = sequence;
  r.design_names = {"thickness", "width"};
  r.design = {1e-3 + 1e-4 * static_cast<double>(sequence), 0.04 + 0.001 * run};
  r.outcome = outcome;
  r.message = message;
  r.metrics = {{"finger_mass", 0.012}};
  if (outcome == "ok") {
    r.metrics.emplace_back("peak_power", 100.0 * objective);
    r.metrics.emplace_back("max_stress", stress);
  }
  r.objective = objective;
  r.wall_time_s = 0.5;
  r.backend = "LN_COBYLA";
  return r;
}

// Two runs: three ok evaluations (one violating max_stress with the lowest
// objective of all), three failed ones with two reasons, one message with a
// comma and quotes (the CSV must quote it).
const char* kNoOrbit = "Newton did not converge after 30 iterations";
// Two failures of one cause that differ in a number only: one reason.
const char* kWeakA = "the ball comes back with at most 90.8146 % of the speed";
const char* kWeakB = "the ball comes back with at most 91.2 % of the speed";
const char* kBallLost = "ball lost at t = 0.31 s, \"no contact\"";

std::string MakeStore(const std::string& name) {
  const std::string path = testing::FreshTempDir(name) + "/store.sqlite";
  StudyStore store(path, kHash, kOptimizeJson, "test");
  store.Append(Record(0, 0, "ok", "", 6.6e8, 1.25));
  store.Append(Record(0, 1, "ok", "", 8.0e8, 0.90));  // infeasible: stress above 7e8
  store.Append(Record(0, 2, "no_orbit", kNoOrbit, 0, kNaN));
  store.Append(Record(1, 0, "ball_lost", kBallLost, 0, kNaN));
  store.Append(Record(1, 1, "no_orbit", kNoOrbit, 0, kNaN));
  store.Append(Record(1, 2, "ok", "", 6.0e8, 1.10));  // the best feasible
  store.Append(Record(1, 3, "no_orbit", kWeakA, 0, kNaN));
  store.Append(Record(1, 4, "no_orbit", kWeakB, 0, kNaN));
  return path;
}

// (outcome, message) -> count, straight from the rows with sqlite3.
std::map<std::pair<std::string, std::string>, long> RowCounts(const std::string& path) {
  std::map<std::pair<std::string, std::string>, long> counts;
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* q = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db,
                               "SELECT outcome, message, COUNT(*) FROM evaluations "
                               "GROUP BY outcome, message",
                               -1, &q, nullptr),
            SQLITE_OK);
  while (sqlite3_step(q) == SQLITE_ROW) {
    counts[{reinterpret_cast<const char*>(sqlite3_column_text(q, 0)),
            reinterpret_cast<const char*>(sqlite3_column_text(q, 1))}] = sqlite3_column_int(q, 2);
  }
  sqlite3_finalize(q);
  sqlite3_close(db);
  return counts;
}

// Rows of `outcome` whose message is LIKE `pattern`, straight from sqlite3.
long RowsLike(const std::string& path, const std::string& outcome, const std::string& pattern) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* q = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db,
                               "SELECT COUNT(*) FROM evaluations WHERE outcome = ?1 AND "
                               "message LIKE ?2",
                               -1, &q, nullptr),
            SQLITE_OK);
  sqlite3_bind_text(q, 1, outcome.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(q, 2, pattern.c_str(), -1, SQLITE_TRANSIENT);
  long n = sqlite3_step(q) == SQLITE_ROW ? sqlite3_column_int(q, 0) : -1;
  sqlite3_finalize(q);
  sqlite3_close(db);
  return n;
}

// A minimal RFC 4180 reader: rows of fields.
std::vector<std::vector<std::string>> ParseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1);
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      rows.back().push_back(field);
      field.clear();
    } else if (c == '\n') {
      rows.back().push_back(field);
      field.clear();
      rows.emplace_back();
    } else {
      field += c;
    }
  }
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

TEST(StoreBrowse, ShowJsonCountsMatchTheRowsAndTheBestIsFeasible) {
  const std::string store = MakeStore("store_browse_show_json");
  const testing::DribbleRun run = RunDribble({"store", "show", store, "--json"});
  ASSERT_EQ(run.exit_code, kExitSuccess) << run.err;
  const json doc = json::parse(run.out);
  EXPECT_EQ(doc["study_hash"], kHash);
  EXPECT_EQ(doc["study"], kHash);  // the optimize section carries no name
  EXPECT_EQ(doc["evaluations"], 8);
  EXPECT_EQ(doc["ok"], 3);
  EXPECT_EQ(doc["feasible"], 2);
  EXPECT_EQ(doc["by_outcome"]["ok"], 3);
  EXPECT_EQ(doc["by_outcome"]["no_orbit"], 4);
  EXPECT_EQ(doc["by_outcome"]["ball_lost"], 1);
  // Every failure reason, with the count the rows give: a reason is the
  // message with its decimal numbers as '#', counted here with LIKE.
  ASSERT_EQ(doc["by_reason"].size(), 3u) << doc["by_reason"].dump(1);
  long listed = 0;
  for (const json& reason : doc["by_reason"]) {
    std::string pattern = reason["reason"];
    for (char& c : pattern) c = c == '#' ? '%' : c;
    EXPECT_EQ(reason["count"].get<long>(),
              RowsLike(store, reason["outcome"].get<std::string>(), pattern))
        << reason.dump();
    listed += reason["count"].get<long>();
  }
  EXPECT_EQ(listed, RowsLike(store, "no_orbit", "%") + RowsLike(store, "ball_lost", "%"));
  bool weak_seen = false;
  for (const json& reason : doc["by_reason"]) {
    if (reason["reason"] != "the ball comes back with at most # % of the speed") continue;
    weak_seen = true;
    EXPECT_EQ(reason["count"], 2);
    EXPECT_EQ(reason["example"], kWeakA);
  }
  EXPECT_TRUE(weak_seen) << doc["by_reason"].dump(1);
  // Per run.
  ASSERT_EQ(doc["runs"].size(), 2u);
  EXPECT_EQ(doc["runs"][0]["run"], 0);
  EXPECT_EQ(doc["runs"][0]["evaluations"], 3);
  EXPECT_EQ(doc["runs"][0]["feasible"], 1);
  EXPECT_EQ(doc["runs"][0]["best"]["sequence"], 0);
  EXPECT_EQ(doc["runs"][1]["by_outcome"]["ball_lost"], 1);
  EXPECT_EQ(doc["runs"][1]["by_outcome"]["no_orbit"], 3);
  EXPECT_EQ(doc["runs"][1]["evaluations"], 5);
  // The best feasible design: run 1, sequence 2 at 1.10, not run 0's 0.90
  // that breaks the stress bound.
  ASSERT_TRUE(doc["best"].is_object()) << run.out;
  EXPECT_EQ(doc["best"]["run"], 1);
  EXPECT_EQ(doc["best"]["sequence"], 2);
  EXPECT_DOUBLE_EQ(doc["best"]["objective"].get<double>(), 1.10);
  EXPECT_DOUBLE_EQ(doc["best"]["design"]["width"].get<double>(), 0.041);
  ASSERT_EQ(doc["best"]["constraints"].size(), 1u);
  EXPECT_NEAR(doc["best"]["constraints"][0]["g"].get<double>(), (6.0e8 - 7e8) / 1e8,
              testing::kRoundOff);
}

TEST(StoreBrowse, ShowTextNamesTheStudyReasonsAndBestDesign) {
  const std::string store = MakeStore("store_browse_show_text");
  const testing::DribbleRun run = RunDribble({"store", "show", store});
  ASSERT_EQ(run.exit_code, kExitSuccess) << run.err;
  EXPECT_NE(run.out.find(std::string("study hash   ") + kHash), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("evaluations  8: 3 ok (2 feasible), 5 failed"), std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find(std::string("2  no_orbit: ") + kNoOrbit), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("1  ball_lost: ball lost at t = # s, \"no contact\"\n"), std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("2  no_orbit: the ball comes back with at most # % of the speed\n"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("run 1, sequence 2, objective 1.1\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("max_stress <= "), std::string::npos) << run.out;
}

TEST(StoreBrowse, ExportWritesOneRowPerEvaluationWithConstraintsAndReasons) {
  const std::string store = MakeStore("store_browse_export");
  const std::string csv = fs::path(store).parent_path().string() + "/evaluations.csv";
  const testing::DribbleRun run = RunDribble({"store", "export", store, "--csv", csv});
  ASSERT_EQ(run.exit_code, kExitSuccess) << run.err;
  const auto rows = ParseCsv(ReadWholeFile(csv));
  ASSERT_EQ(rows.size(), 9u);  // header + 8 evaluations
  const std::vector<std::string>& header = rows[0];
  const auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    ADD_FAILURE() << "no column " << name;
    return std::size_t{0};
  };
  const std::size_t outcome = column("outcome"), message = column("message");
  const std::size_t feasible = column("feasible"), objective = column("objective");
  const std::size_t stress = column("metric.max_stress"), width = column("design.width");
  std::size_t constraint = 0;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i].rfind("constraint.max_stress <= ", 0) == 0) constraint = i;
  }
  ASSERT_NE(constraint, 0u) << "no constraint column";
  std::map<std::pair<std::string, std::string>, long> counts;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    ASSERT_EQ(rows[r].size(), header.size()) << "row " << r;
    ++counts[{rows[r][outcome], rows[r][message]}];
  }
  EXPECT_EQ(counts, RowCounts(store));  // the ball_lost message survives its comma and quotes
  // run 0, sequence 1: ok but infeasible, g = (8e8 - 7e8) / 1e8 = 1.
  EXPECT_EQ(rows[2][0], "0");
  EXPECT_EQ(rows[2][1], "1");
  EXPECT_EQ(rows[2][feasible], "0");
  EXPECT_DOUBLE_EQ(std::stod(rows[2][constraint]), 1.0);
  EXPECT_DOUBLE_EQ(std::stod(rows[2][stress]), 8.0e8);
  EXPECT_EQ(rows[1][feasible], "1");
  EXPECT_EQ(rows[3][objective], "");  // failed: no objective
  EXPECT_EQ(rows[3][stress], "");     // nor orbit metrics
  EXPECT_DOUBLE_EQ(std::stod(rows[6][width]), 0.041);
}

TEST(StoreBrowse, ReadingNeitherChangesNorLocksTheStore) {
  const std::string store = MakeStore("store_browse_read_only");
  const std::string before = ReadWholeFile(store);
  const StoreLock writer(store, "a running dribble optimize");  // held: show still reads
  const testing::DribbleRun run = RunDribble({"store", "show", store});
  EXPECT_EQ(run.exit_code, kExitSuccess) << run.err;
  EXPECT_EQ(ReadWholeFile(store), before);
  // The read-only handle refuses to write.
  const auto handle = StudyStore::OpenReadOnly(store);
  EXPECT_TRUE(handle->read_only());
  EXPECT_EQ(handle->study_hash(), kHash);
  EXPECT_EQ(handle->Count(), 8);
  EXPECT_THROW(handle->Append(Record(2, 0, "ok", "", 1e8, 1.0)), std::runtime_error);
  EXPECT_EQ(handle->Count(), 8);
}

TEST(StoreBrowse, BadPathsAreBadInputNamingThePath) {
  const std::string dir = testing::FreshTempDir("store_browse_bad");
  const std::string missing = dir + "/missing.sqlite";
  testing::DribbleRun run = RunDribble({"store", "show", missing});
  EXPECT_EQ(run.exit_code, kExitBadInput);
  EXPECT_NE(run.err.find(missing + ": no such file"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(missing)) << "reading must not create the store";

  const std::string text = dir + "/notes.txt";
  { std::ofstream(text) << "not a database at all, just some text that is long enough\n"; }
  run = RunDribble({"store", "export", text, "--csv", dir + "/out.csv"});
  EXPECT_EQ(run.exit_code, kExitBadInput);
  EXPECT_NE(run.err.find(text), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir + "/out.csv"));

  const std::string other = dir + "/other.sqlite";
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(other.c_str(), &db), SQLITE_OK);
    sqlite3_exec(db, "CREATE TABLE t (x REAL)", nullptr, nullptr, nullptr);
    sqlite3_close(db);
  }
  run = RunDribble({"store", "show", other, "--json"});
  EXPECT_EQ(run.exit_code, kExitBadInput);
  EXPECT_NE(run.err.find(other), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("not a study store"), std::string::npos) << run.err;

  run = RunDribble({"store", "show"});
  EXPECT_EQ(run.exit_code, kExitBadInput);  // the argument is required
}

TEST(StoreBrowse, PlotOfAStoreDrawsTheHistoryWithPointsClassified) {
  const std::string store = MakeStore("store_browse_plot");
  const std::string out = fs::path(store).parent_path().string() + "/plots";
  const testing::DribbleRun run = RunDribble({"plot", store, "--out", out});
  if (run.exit_code == kExitComputationFailed &&
      run.err.find("cannot import matplotlib") != std::string::npos) {
    GTEST_SKIP() << run.err;
  }
  ASSERT_EQ(run.exit_code, kExitSuccess) << run.err;
  EXPECT_GT(fs::file_size(out + "/optimization_history.png"), 1000u);
  EXPECT_GT(fs::file_size(out + "/optimization_history.svg"), 1000u);
  const json summary = json::parse(ReadWholeFile(out + "/optimization_history.json"));
  EXPECT_EQ(summary["evaluations"], 8);
  EXPECT_EQ(summary["feasible"], 2);
  EXPECT_EQ(summary["infeasible"], 1);
  EXPECT_EQ(summary["failed"], 5);
  EXPECT_EQ(summary["best"]["run"], 1);
  EXPECT_EQ(summary["best"]["sequence"], 2);
  EXPECT_EQ(summary["best"]["index"], 5);
}

}  // namespace
}  // namespace dribble
