// Study stores (issue 16, "Stores"): one writer at a time, named to the
// second; a file that is not this study's store is refused without being
// changed; --store needs an existing folder; a rank journal of another
// study is bad input; and a row changed outside dribble fails its checksum
// instead of being replayed as if computed.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli/exit_codes.h"
#include "cli/optimize_command.h"
#include "cli/store_lock.h"
#include "cli/study.h"
#include "optim/study_store.h"
#include "tests/run_dribble.h"
#include "tests/test_support.h"

namespace dribble {
namespace {

namespace fs = std::filesystem;
using testing::ReadWholeFile;
using testing::RunDribble;

// The refusals come before any evaluation: well under the CPU seconds of
// the optimisation they prevent (generous for ASan).
constexpr double kRefusalSeconds = 3.0;

std::string DefaultHash() { return LoadStudy(testing::DefaultStudyPath()).study.content_hash; }

// Runs SQL on a file with a plain connection (what a user's sqlite3 does).
void RunSql(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* error = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error), SQLITE_OK)
      << (error ? error : "");
  sqlite3_free(error);
  sqlite3_close(db);
}

EvaluationRecord Record(int run, long sequence) {
  EvaluationRecord r;
  r.run = run;
  r.sequence = sequence;
  r.design_names = {"width", "thickness", "contact_position"};
  r.design = {0.04, 0.00234, 0.15};
  r.outcome = "ok";
  r.metrics = {{"peak_power", 150.7}, {"max_stress", 6.6e8}};
  r.objective = 1.25;
  r.wall_time_s = 0.01;
  r.backend = "LN_COBYLA";
  return r;
}

int Optimize(const std::string& store, std::string* err_text) {
  OptimizeCommandOptions options;
  options.study_path = testing::DefaultStudyPath();
  options.store_path = store;
  options.progress = false;
  std::ostringstream out, err;
  const int code = RunOptimize(options, out, err);
  *err_text = err.str();
  return code;
}

TEST(StoreSafety, ASecondWriterIsRefusedAtOnceNamingTheProcessThatHoldsTheStore) {
  // Two writers used to end in a raw UNIQUE constraint failure after
  // duplicating work, or an immediate "database is locked".
  const std::string store = testing::FreshTempDir("store_safety_two_writers") + "/store.sqlite";
  const StoreLock first(store, DescribeThisProcess("dribble optimize first.json"));
  const testing::DribbleRun second =
      RunDribble({"optimize", testing::DefaultStudyPath(), "--store", store});
  EXPECT_EQ(second.exit_code, kExitComputationFailed);
  EXPECT_NE(second.err.find("--store " + store + ": in use by another dribble (pid " +
                            std::to_string(getpid()) + " on host "),
            std::string::npos)
      << second.err;
  EXPECT_NE(second.err.find("dribble optimize first.json); one process writes a store at a "
                            "time"),
            std::string::npos)
      << second.err;
  EXPECT_LT(second.cpu_s, kRefusalSeconds);
  EXPECT_FALSE(fs::exists(store)) << "the refused writer must not have touched the store";
}

TEST(StoreSafety, TheLockGoesWithItsHolderSoTheNextRunTakesTheStore) {
  const std::string store = testing::FreshTempDir("store_safety_lock_release") + "/store.sqlite";
  { const StoreLock first(store, "first"); }
  EXPECT_NO_THROW(StoreLock(store, "second"));
  const StoreLock held(store, "held");
  EXPECT_THROW(StoreLock(store, "third"), StoreBusy);  // flock is per open file
}

TEST(StoreSafety, AForeignSqliteFileIsRefusedWithoutBeingChanged) {
  // It was refused only after being switched to WAL journal mode.
  const std::string dir = testing::FreshTempDir("store_safety_foreign");
  const std::string path = dir + "/other.sqlite";
  RunSql(path,
         "CREATE TABLE measurements (t REAL, v REAL); INSERT INTO measurements VALUES (1, 2);");
  const std::string before = ReadWholeFile(path);
  std::string err;
  EXPECT_EQ(Optimize(path, &err), kExitBadInput);
  EXPECT_NE(err.find("not a study store (an SQLite database without a study table)"),
            std::string::npos)
      << err;
  EXPECT_EQ(ReadWholeFile(path), before);
  EXPECT_FALSE(fs::exists(path + "-wal"));
  EXPECT_FALSE(fs::exists(path + "-shm"));
}

TEST(StoreSafety, AStoreInAMissingFolderIsBadInputAndTheFolderIsNotCreated) {
  // The docs say the folder must exist; the code created it.
  const std::string dir = testing::FreshTempDir("store_safety_missing_folder");
  std::string err;
  EXPECT_EQ(Optimize(dir + "/nowhere/store.sqlite", &err), kExitBadInput);
  EXPECT_NE(err.find("the folder " + dir + "/nowhere does not exist"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir + "/nowhere"));
}

TEST(StoreSafety, ARankJournalOfAnotherStudyIsBadInputNamingTheFile) {
  // It gave exit 1.
  const std::string dir = testing::FreshTempDir("store_safety_foreign_rank");
  const std::string store = dir + "/store.sqlite";
  { const StudyStore other(store + ".rank1", "0123456789abcdef", "{}", "test"); }
  std::string err;
  EXPECT_EQ(Optimize(store, &err), kExitBadInput);
  EXPECT_NE(err.find("a rank journal " + store + ".rank1 of another study"), std::string::npos)
      << err;
  EXPECT_TRUE(fs::exists(store + ".rank1")) << "the journal is left for the user";
}

TEST(StoreSafety, AHandEditedMetricFailsItsChecksumAndIsNeverReplayed) {
  const std::string store = testing::FreshTempDir("store_safety_checksum") + "/store.sqlite";
  {
    StudyStore journal(store, DefaultHash(), "{}", "test");
    journal.Append(Record(0, 0));
    ASSERT_TRUE(journal.Find(0, 0).has_value());
  }
  RunSql(store, "UPDATE metric_values SET value = 1.0 WHERE name = 'peak_power'");
  {
    const StudyStore journal(store, DefaultHash(), "{}", "test");
    EXPECT_THROW(journal.Find(0, 0), StoreCorrupt);
    try {
      journal.Evaluations();
      ADD_FAILURE() << "Evaluations() must refuse the edited row too";
    } catch (const StoreCorrupt& e) {
      EXPECT_NE(std::string(e.what()).find("evaluation (run 0, sequence 0) does not match its "
                                           "checksum: the row was changed outside dribble"),
                std::string::npos)
          << e.what();
    }
  }
  // The command reports it as a store error (exit 1), replaying nothing.
  const testing::DribbleRun run =
      RunDribble({"optimize", testing::DefaultStudyPath(), "--store", store});
  EXPECT_EQ(run.exit_code, kExitComputationFailed);
  EXPECT_NE(run.err.find("does not match its checksum"), std::string::npos) << run.err;
}

TEST(StoreSafety, EditingTheJsonCopyOrTheChecksumIsDetectedToo) {
  const std::string store =
      testing::FreshTempDir("store_safety_checksum_columns") + "/store.sqlite";
  { StudyStore(store, DefaultHash(), "{}", "test").Append(Record(0, 0)); }
  for (const char* edit :
       {"UPDATE evaluations SET metrics_json = '{}'", "UPDATE evaluations SET checksum = NULL",
        "UPDATE evaluations SET objective = 0"}) {
    const std::string copy = store + ".edited";
    fs::copy_file(store, copy, fs::copy_options::overwrite_existing);
    RunSql(copy, edit);
    const StudyStore journal(copy, DefaultHash(), "{}", "test");
    EXPECT_THROW(journal.Find(0, 0), StoreCorrupt) << edit;
  }
}

TEST(StoreSafety, AVersionOneStoreGetsItsChecksumsAndReplaysAsBefore) {
  const std::string store = testing::FreshTempDir("store_safety_version_one") + "/store.sqlite";
  { StudyStore(store, DefaultHash(), "{}", "test").Append(Record(0, 0)); }
  // What dribble wrote before the checksum: no column, user_version 1.
  RunSql(store,
         "DROP VIEW evaluations_wide; ALTER TABLE evaluations DROP COLUMN checksum; "
         "PRAGMA user_version = 1;");
  const StudyStore journal(store, DefaultHash(), "{}", "test");
  const auto found = journal.Find(0, 0);
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->metrics, Record(0, 0).metrics);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(store.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* q = nullptr;
  sqlite3_prepare_v2(db, "PRAGMA user_version", -1, &q, nullptr);
  ASSERT_EQ(sqlite3_step(q), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(q, 0), 2);
  sqlite3_finalize(q);
  sqlite3_close(db);
}

}  // namespace
}  // namespace dribble
