// The study store: exact round trips, NULL objectives, reopening, refusing
// another study's store, the (run, sequence) key, ordering, plain-SQL
// readability and durability across an interrupted process.
#include "optim/study_store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "optim/rank_stores.h"

namespace dribble {
namespace {

const char kHash[] = "sha256:1111aaaa";
const char kOtherHash[] = "sha256:2222bbbb";
const char kStudyJson[] = R"({"schema_version": 1, "name": "store_test"})";
const char kVersion[] = "0.1.0-test";

// A fresh store path under the temp directory (`tag` tells several of one
// test apart); removes the store (and its WAL and shared-memory files) when
// it goes out of scope.
class TempStore {
 public:
  explicit TempStore(const std::string& tag = "") {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = (std::filesystem::temp_directory_path() /
             ("dribble_store_" + std::string(info->name()) + tag + "_" + std::to_string(getpid()) +
              ".sqlite"))
                .string();
    Remove();
  }
  ~TempStore() { Remove(); }
  const std::string& path() const { return path_; }

 private:
  void Remove() const {
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
      std::error_code ignored;
      std::filesystem::remove(path_ + suffix, ignored);
    }
  }
  std::string path_;
};

EvaluationRecord Record(int run, long sequence) {
  EvaluationRecord r;
  r.run = run;
  r.sequence = sequence;
  r.design_names = {"youngs_modulus", "area_moment", "contact_position"};
  r.design = {2.1e11 + 0.1 * sequence, 4.271e-11, 0.1 + 0.2};
  r.outcome = "ok";
  r.message = "converged in 4 Newton steps";
  r.metrics = {{"contact_time_hand", 0.027561234567891234},
               {"peak_power", 150.70000000000002},
               {"spectral_radius", 1.0 / 3.0}};
  r.objective = -std::sqrt(2.0) * (run + 1) - sequence;
  r.wall_time_s = 0.123456789;
  r.backend = "LN_COBYLA";
  return r;
}

void ExpectSameRecord(const EvaluationRecord& a, const EvaluationRecord& b) {
  EXPECT_EQ(a.run, b.run);
  EXPECT_EQ(a.sequence, b.sequence);
  EXPECT_EQ(a.design_names, b.design_names);
  EXPECT_EQ(a.design, b.design);  // bit-identical doubles
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.message, b.message);
  EXPECT_EQ(a.metrics, b.metrics);
  if (std::isnan(a.objective)) {
    EXPECT_TRUE(std::isnan(b.objective));
  } else {
    EXPECT_EQ(a.objective, b.objective);
  }
  EXPECT_EQ(a.wall_time_s, b.wall_time_s);
  EXPECT_EQ(a.backend, b.backend);
}

// A plain SQLite connection, as a reader without this library would use.
class Sql {
 public:
  explicit Sql(const std::string& path) {
    EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  }
  ~Sql() { sqlite3_close(db_); }
  /// The first column of the first row as text ("NULL" for NULL); fails the test on an error.
  std::string Text(const std::string& sql) {
    sqlite3_stmt* stmt = nullptr;
    std::string out = "<error>";
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
      ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db_);
    } else if (sqlite3_step(stmt) == SQLITE_ROW) {
      const unsigned char* text = sqlite3_column_text(stmt, 0);
      out = text ? reinterpret_cast<const char*>(text) : "NULL";
    } else {
      ADD_FAILURE() << sql << ": no row";
    }
    sqlite3_finalize(stmt);
    return out;
  }
  double Double(const std::string& sql) {
    sqlite3_stmt* stmt = nullptr;
    double out = std::numeric_limits<double>::quiet_NaN();
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr) == SQLITE_OK &&
        sqlite3_step(stmt) == SQLITE_ROW) {
      out = sqlite3_column_double(stmt, 0);
    } else {
      ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db_);
    }
    sqlite3_finalize(stmt);
    return out;
  }

 private:
  sqlite3* db_ = nullptr;
};

TEST(StudyStore, AppendedRecordIsFoundWithExactDoubles) {
  TempStore file;
  StudyStore store(file.path(), kHash, kStudyJson, kVersion);
  EvaluationRecord r = Record(0, 0);
  r.design = {std::nextafter(1.0, 2.0), 4.9406564584124654e-324, -1.7976931348623157e308};
  r.metrics.emplace_back("tiny", 2.2250738585072014e-308);
  r.message = "quotes \" and \\ and a\nnewline";
  store.Append(r);
  EXPECT_EQ(store.Count(), 1);
  const std::optional<EvaluationRecord> found = store.Find(0, 0);
  ASSERT_TRUE(found.has_value());
  ExpectSameRecord(r, *found);
  EXPECT_EQ(found->program_version, kVersion);
  EXPECT_FALSE(found->created_utc.empty());
  EXPECT_FALSE(store.Find(0, 1).has_value());
  EXPECT_FALSE(store.Find(1, 0).has_value());

  // The JSON columns carry 17 significant digits, enough to round-trip.
  Sql sql(file.path());
  const std::string design_json = sql.Text("SELECT design_json FROM evaluations");
  EXPECT_NE(design_json.find("\"youngs_modulus\": 1.0000000000000002"), std::string::npos)
      << design_json;
  EXPECT_NE(sql.Text("SELECT metrics_json FROM evaluations").find("0.33333333333333331"),
            std::string::npos);
}

// What the ranks of an MPI run journalled apart goes into the one store:
// new records keep their origin, ones already stored are skipped.
TEST(StudyStore, ImportAddsNewRecordsKeepingTheirOriginAndSkipsStoredOnes) {
  TempStore part_file("_part"), main_file("_main");
  StudyStore part(part_file.path(), kHash, kStudyJson, "0.0.9-rank");
  part.Append(Record(1, 0));
  part.Append(Record(1, 1));
  StudyStore main(main_file.path(), kHash, kStudyJson, kVersion);
  main.Append(Record(0, 0));
  main.Append(Record(1, 0));
  const std::vector<EvaluationRecord> records = part.Evaluations();
  EXPECT_EQ(main.Import(records), 1);  // (1, 0) is already there
  EXPECT_EQ(main.Count(), 3);
  const std::optional<EvaluationRecord> imported = main.Find(1, 1);
  ASSERT_TRUE(imported.has_value());
  ExpectSameRecord(Record(1, 1), *imported);
  EXPECT_EQ(imported->program_version, "0.0.9-rank");
  EXPECT_EQ(imported->created_utc, records[1].created_utc);
  EXPECT_EQ(main.Find(1, 0)->program_version, kVersion);
  EXPECT_EQ(main.Import(records), 0);  // idempotent
  EXPECT_EQ(main.Count(), 3);
  // The wide view covers the imported values.
  Sql sql(main_file.path());
  EXPECT_EQ(sql.Text("SELECT COUNT(*) FROM evaluations_wide WHERE run = 1"), "2");
}

// A spread campaign: each rank's journal starts with what the store holds
// of its runs and ends merged into the store, the journals gone.
TEST(RankStores, EachRankJournalIsSeededWithItsRunsAndMergedBack) {
  TempStore main_file;
  const StoreIdentity identity{kHash, kStudyJson, kVersion};
  auto main = OpenStudyStore(main_file.path(), identity);
  main->Append(Record(0, 0));
  main->Append(Record(1, 0));
  {
    auto rank1 = OpenRankStore(main_file.path(), 1, identity, {1}, main.get());
    EXPECT_EQ(rank1->Count(), 1);  // run 1's record, not run 0's
    ASSERT_TRUE(rank1->Find(1, 0).has_value());
    rank1->Append(Record(1, 1));
    auto rank2 = OpenRankStore(main_file.path(), 2, identity, {2}, main.get());
    rank2->Append(Record(2, 0));
  }
  EXPECT_EQ(RankStoresOf(main_file.path()),
            (std::vector<std::string>{RankStorePath(main_file.path(), 1),
                                      RankStorePath(main_file.path(), 2)}));
  MergeRankStores(main_file.path(), identity, main.get());
  EXPECT_EQ(main->Count(), 4);
  ExpectSameRecord(Record(1, 1), *main->Find(1, 1));
  ExpectSameRecord(Record(2, 0), *main->Find(2, 0));
  EXPECT_TRUE(RankStoresOf(main_file.path()).empty());
  for (int rank : {1, 2}) {
    EXPECT_FALSE(std::filesystem::exists(RankStorePath(main_file.path(), rank) + "-wal"));
  }
}

TEST(RankStores, AJournalOfAnotherStudyIsRefusedByNameAndNothingIsMerged) {
  TempStore main_file;
  const StoreIdentity identity{kHash, kStudyJson, kVersion};
  auto main = OpenStudyStore(main_file.path(), identity);
  const std::string stray = RankStorePath(main_file.path(), 3);
  {
    StudyStore other(stray, kOtherHash, kStudyJson, kVersion);
    other.Append(Record(0, 7));
  }
  try {
    MergeRankStores(main_file.path(), identity, main.get());
    ADD_FAILURE() << "merged a journal of another study";
  } catch (const StoreMismatch& e) {
    EXPECT_NE(std::string(e.what()).find(stray), std::string::npos) << e.what();
  }
  EXPECT_EQ(main->Count(), 0);
  EXPECT_TRUE(std::filesystem::exists(stray));  // left for the user to look at
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(stray + suffix);
}

TEST(StudyStore, NanObjectiveIsStoredAsNullAndReadBackAsNan) {
  TempStore file;
  StudyStore store(file.path(), kHash, kStudyJson, kVersion);
  EvaluationRecord r = Record(0, 0);
  r.outcome = "no_orbit";
  r.message = "Newton did not converge";
  r.metrics.clear();
  r.objective = std::numeric_limits<double>::quiet_NaN();
  store.Append(r);
  const std::optional<EvaluationRecord> found = store.Find(0, 0);
  ASSERT_TRUE(found.has_value());
  EXPECT_TRUE(std::isnan(found->objective));
  EXPECT_TRUE(found->metrics.empty());
  EXPECT_EQ(found->outcome, "no_orbit");
  Sql sql(file.path());
  EXPECT_EQ(sql.Text("SELECT objective IS NULL FROM evaluations"), "1");
  EXPECT_EQ(sql.Text("SELECT typeof(objective) FROM evaluations"), "null");
}

TEST(StudyStore, ReopeningPreservesRecords) {
  TempStore file;
  {
    StudyStore store(file.path(), kHash, kStudyJson, kVersion);
    for (long s = 0; s < 5; ++s) store.Append(Record(0, s));
  }
  StudyStore reopened(file.path(), kHash, kStudyJson, "0.2.0");
  EXPECT_EQ(reopened.Count(), 5);
  EXPECT_EQ(reopened.created_by_version(), kVersion);
  for (long s = 0; s < 5; ++s) {
    const std::optional<EvaluationRecord> found = reopened.Find(0, s);
    ASSERT_TRUE(found.has_value()) << s;
    ExpectSameRecord(Record(0, s), *found);
  }
  reopened.Append(Record(0, 5));  // the resumed run continues, recorded with its own version
  EXPECT_EQ(reopened.Find(0, 5)->program_version, "0.2.0");
  EXPECT_EQ(reopened.Find(0, 4)->program_version, kVersion);
}

TEST(StudyStore, StoreOfAnotherStudyIsRefusedNamingBothHashes) {
  TempStore file;
  {
    StudyStore store(file.path(), kHash, kStudyJson, kVersion);
    store.Append(Record(0, 0));
  }
  try {
    StudyStore other(file.path(), kOtherHash, kStudyJson, kVersion);
    FAIL() << "expected StoreMismatch";
  } catch (const StoreMismatch& e) {
    EXPECT_NE(std::string(e.what()).find(kHash), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(kOtherHash), std::string::npos) << e.what();
  }
  StudyStore same(file.path(), kHash, kStudyJson, kVersion);  // untouched by the refusal
  EXPECT_EQ(same.Count(), 1);
}

TEST(StudyStore, FileThatIsNotAStoreIsRefused) {
  TempStore file;
  {
    std::ofstream garbage(file.path());
    garbage << "this is not an SQLite database, just some text that is long enough\n";
  }
  EXPECT_THROW(StudyStore(file.path(), kHash, kStudyJson, kVersion), std::runtime_error);
}

TEST(StudyStore, RepeatedRunAndSequenceIsAnErrorThatLeavesTheStoreUnchanged) {
  TempStore file;
  StudyStore store(file.path(), kHash, kStudyJson, kVersion);
  store.Append(Record(2, 7));
  EvaluationRecord again = Record(2, 7);
  again.objective = 42.0;
  try {
    store.Append(again);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("run 2, sequence 7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("UNIQUE"), std::string::npos) << e.what();
  }
  EXPECT_EQ(store.Count(), 1);
  ExpectSameRecord(Record(2, 7), *store.Find(2, 7));
  Sql sql(file.path());
  EXPECT_EQ(sql.Text("SELECT COUNT(*) FROM metric_values"), "3");
  store.Append(Record(2, 8));  // still usable
  EXPECT_EQ(store.Count(), 2);
}

TEST(StudyStore, InvalidRecordsAreRejectedBeforeTouchingTheStore) {
  TempStore file;
  StudyStore store(file.path(), kHash, kStudyJson, kVersion);
  EvaluationRecord infinite_metric = Record(0, 0);
  infinite_metric.metrics.emplace_back("stress_safety_factor",
                                       std::numeric_limits<double>::infinity());
  EXPECT_THROW(store.Append(infinite_metric), std::invalid_argument);
  EvaluationRecord short_names = Record(0, 0);
  short_names.design_names.pop_back();
  EXPECT_THROW(store.Append(short_names), std::invalid_argument);
  EvaluationRecord repeated = Record(0, 0);
  repeated.metrics.push_back(repeated.metrics.front());
  EXPECT_THROW(store.Append(repeated), std::invalid_argument);
  EXPECT_THROW(store.Append(Record(-1, 0)), std::invalid_argument);
  EXPECT_EQ(store.Count(), 0);
}

TEST(StudyStore, EvaluationsAreOrderedByRunThenSequence) {
  TempStore file;
  StudyStore store(file.path(), kHash, kStudyJson, kVersion);
  for (const auto& [run, sequence] :
       std::vector<std::pair<int, long>>{{1, 2}, {0, 1}, {1, 0}, {0, 0}, {2, 0}, {1, 1}}) {
    store.Append(Record(run, sequence));
  }
  const std::vector<EvaluationRecord> all = store.Evaluations();
  ASSERT_EQ(all.size(), 6u);
  const std::vector<std::pair<int, long>> expected = {{0, 0}, {0, 1}, {1, 0},
                                                      {1, 1}, {1, 2}, {2, 0}};
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].run, expected[i].first) << i;
    EXPECT_EQ(all[i].sequence, expected[i].second) << i;
    ExpectSameRecord(Record(expected[i].first, expected[i].second), all[i]);
  }
  const std::vector<EvaluationRecord> run1 = store.Evaluations(1);
  ASSERT_EQ(run1.size(), 3u);
  for (long s = 0; s < 3; ++s) {
    EXPECT_EQ(run1[s].run, 1);
    EXPECT_EQ(run1[s].sequence, s);
  }
  EXPECT_TRUE(store.Evaluations(5).empty());
}

TEST(StudyStore, LongTablesAndWideViewAreReadableWithPlainSql) {
  TempStore file;
  StudyStore store(file.path(), kHash, kStudyJson, kVersion);
  store.Append(Record(0, 0));
  store.Append(Record(0, 1));
  EvaluationRecord extra = Record(1, 0);
  extra.metrics.emplace_back("apex_height", 0.8271);
  store.Append(extra);

  Sql sql(file.path());
  EXPECT_EQ(sql.Double("SELECT m.value FROM metric_values m JOIN evaluations e "
                       "ON e.id = m.evaluation_id WHERE e.run = 0 AND e.sequence = 1 "
                       "AND m.name = 'peak_power'"),
            150.70000000000002);
  EXPECT_EQ(sql.Double("SELECT d.value FROM design_values d JOIN evaluations e "
                       "ON e.id = d.evaluation_id WHERE e.run = 0 AND e.sequence = 1 "
                       "AND d.name = 'youngs_modulus'"),
            2.1e11 + 0.1);
  EXPECT_EQ(sql.Text("SELECT hash || ' ' || program_version FROM study"),
            std::string(kHash) + " " + kVersion);
  EXPECT_EQ(sql.Text("SELECT study_json FROM study"), kStudyJson);
  // The wide view: one column per design variable and metric, NULL where absent.
  EXPECT_EQ(sql.Double("SELECT \"metric.apex_height\" FROM evaluations_wide WHERE run = 1"),
            0.8271);
  EXPECT_EQ(sql.Text("SELECT \"metric.apex_height\" FROM evaluations_wide WHERE run = 0 "
                     "AND sequence = 0"),
            "NULL");
  EXPECT_EQ(sql.Double("SELECT \"design.contact_position\" FROM evaluations_wide "
                       "WHERE run = 0 AND sequence = 1"),
            0.1 + 0.2);
  EXPECT_EQ(sql.Text("SELECT COUNT(*) FROM evaluations_wide"), "3");
  EXPECT_EQ(sql.Text("PRAGMA journal_mode"), "wal");
}

TEST(StudyStore, RecordsAppendedBeforeAnInterruptionArePresentOnReopen) {
  TempStore file;
  // A child process appends three evaluations and dies without closing the
  // store or running any destructor.
  EXPECT_EXIT(
      {
        StudyStore store(file.path(), kHash, kStudyJson, kVersion);
        for (long s = 0; s < 3; ++s) store.Append(Record(0, s));
        std::_Exit(7);
      },
      ::testing::ExitedWithCode(7), "");
  StudyStore reopened(file.path(), kHash, kStudyJson, kVersion);
  ASSERT_EQ(reopened.Count(), 3);
  for (long s = 0; s < 3; ++s) ExpectSameRecord(Record(0, s), *reopened.Find(0, s));
  reopened.Append(Record(0, 3));  // the resumed run continues where it stopped
  EXPECT_EQ(reopened.Evaluations(0).back().sequence, 3);
}

}  // namespace
}  // namespace dribble
