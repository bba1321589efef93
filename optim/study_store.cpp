#include "optim/study_store.h"

#include <sqlite3.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <unordered_map>

#include "model/core/fnv1a.h"

namespace dribble {

namespace {

constexpr int kSchemaVersion = 2;        // PRAGMA user_version of a study store
constexpr int kChecksumlessVersion = 1;  // stores before the per-row checksum
constexpr int kBusyTimeoutMs = 60000;    // writers of a shared store wait this long

// The schema; the evaluations_wide view is rebuilt as value names appear.
constexpr const char* kSchema = R"sql(
CREATE TABLE study (
  hash            TEXT NOT NULL,
  study_json      TEXT NOT NULL,
  program_version TEXT NOT NULL,
  created_utc     TEXT NOT NULL
);
CREATE TABLE evaluations (
  id              INTEGER PRIMARY KEY,
  run             INTEGER NOT NULL,
  sequence        INTEGER NOT NULL,
  outcome         TEXT NOT NULL,
  message         TEXT NOT NULL,
  objective       REAL NULL,
  wall_time_s     REAL NOT NULL,
  backend         TEXT NOT NULL,
  program_version TEXT NOT NULL,
  created_utc     TEXT NOT NULL,
  design_json     TEXT NOT NULL,
  metrics_json    TEXT NOT NULL,
  checksum        TEXT,
  UNIQUE (run, sequence)
);
CREATE TABLE design_values (
  evaluation_id   INTEGER NOT NULL REFERENCES evaluations (id),
  name            TEXT NOT NULL,
  value           REAL NOT NULL,
  position        INTEGER NOT NULL,
  UNIQUE (evaluation_id, name)
);
CREATE TABLE metric_values (
  evaluation_id   INTEGER NOT NULL REFERENCES evaluations (id),
  name            TEXT NOT NULL,
  value           REAL NOT NULL,
  position        INTEGER NOT NULL,
  UNIQUE (evaluation_id, name)
);
)sql";

// The orbit values (EvaluationRecord::orbit), added to the schema-2 stores
// that predate them when they are opened: their rows simply have none.
constexpr const char* kOrbitValuesTable = R"sql(
CREATE TABLE IF NOT EXISTS orbit_values (
  evaluation_id   INTEGER NOT NULL REFERENCES evaluations (id),
  name            TEXT NOT NULL,
  value           REAL NOT NULL,
  position        INTEGER NOT NULL,
  UNIQUE (evaluation_id, name)
);
)sql";

constexpr const char* kNowUtc = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";

std::string StoreName(sqlite3* db) {
  const char* file = sqlite3_db_filename(db, "main");
  return std::string("study store ") + (file && *file ? file : "(in memory)");
}

[[noreturn]] void Fail(sqlite3* db, const std::string& what) {
  throw std::runtime_error(StoreName(db) + ": " + what + ": " + sqlite3_errmsg(db));
}

void Exec(sqlite3* db, const std::string& sql) {
  char* error = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error ? error : sqlite3_errmsg(db);
    sqlite3_free(error);
    throw std::runtime_error(StoreName(db) + ": " + message);
  }
}

// A prepared statement; throws on every SQLite error.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) {
      sqlite3_finalize(stmt_);
      Fail(db, "cannot prepare '" + sql + "'");
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  void Bind(int index, double value) { Check(sqlite3_bind_double(stmt_, index, value)); }
  void Bind(int index, long long value) { Check(sqlite3_bind_int64(stmt_, index, value)); }
  void Bind(int index, const std::string& value) {
    Check(sqlite3_bind_text(stmt_, index, value.data(), static_cast<int>(value.size()),
                            SQLITE_TRANSIENT));
  }
  /// NaN binds NULL.
  void BindNullable(int index, double value) {
    if (std::isnan(value)) {
      Check(sqlite3_bind_null(stmt_, index));
    } else {
      Bind(index, value);
    }
  }

  /// True while there is a row; false when done.
  bool Step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    Fail(db_, "statement failed");
  }
  /// Rewinds a statement that was stepped, for new bindings.
  void Reset() { sqlite3_reset(stmt_); }
  /// Runs a statement that returns no row, then resets it for new bindings.
  void Run() {
    Step();
    sqlite3_reset(stmt_);
  }

  long long Int(int column) const { return sqlite3_column_int64(stmt_, column); }
  double Double(int column) const { return sqlite3_column_double(stmt_, column); }
  double NullableDouble(int column) const {
    if (sqlite3_column_type(stmt_, column) == SQLITE_NULL) {
      return std::numeric_limits<double>::quiet_NaN();
    }
    return Double(column);
  }
  std::string Text(int column) const {
    const unsigned char* text = sqlite3_column_text(stmt_, column);
    if (text == nullptr) return {};
    return std::string(reinterpret_cast<const char*>(text),
                       static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)));
  }

 private:
  void Check(int rc) {
    if (rc != SQLITE_OK) Fail(db_, "cannot bind a parameter");
  }

  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

// BEGIN [IMMEDIATE] ... COMMIT; rolls back unless committed.
class Transaction {
 public:
  Transaction(sqlite3* db, bool write) : db_(db) { Exec(db, write ? "BEGIN IMMEDIATE" : "BEGIN"); }
  ~Transaction() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void Commit() {
    Exec(db_, "COMMIT");
    done_ = true;
  }

 private:
  sqlite3* db_;
  bool done_ = false;
};

std::string FormatDouble(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::string JsonString(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char escape[8];
          std::snprintf(escape, sizeof escape, "\\u%04x", static_cast<unsigned>(c));
          out += escape;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

using NamedValues = std::vector<std::pair<std::string, double>>;

// {"name": value, ...} in the given order, values with 17 significant digits.
std::string JsonObject(const NamedValues& values) {
  std::string out = "{";
  for (const auto& [name, value] : values) {
    if (out.size() > 1) out += ", ";
    out += JsonString(name) + ": " + FormatDouble(value);
  }
  return out + "}";
}

NamedValues DesignValues(const EvaluationRecord& record) {
  NamedValues values;
  for (std::size_t i = 0; i < record.design.size(); ++i) {
    values.emplace_back(record.design_names[i], record.design[i]);
  }
  return values;
}

// The row's checksum: FNV-1a 64 of every stored field of the evaluation,
// its values by their 17-digit text (which reads back bit for bit).
std::string RowChecksum(const EvaluationRecord& r) {
  std::string text =
      std::to_string(r.run) + "\n" + std::to_string(r.sequence) + "\n" + r.outcome + "\n" +
      r.message + "\n" + (std::isnan(r.objective) ? "null" : FormatDouble(r.objective)) + "\n" +
      FormatDouble(r.wall_time_s) + "\n" + r.backend + "\n" + r.program_version + "\n" +
      r.created_utc + "\n" + JsonObject(DesignValues(r)) + "\n" + JsonObject(r.metrics);
  // Rows without orbit values keep the checksum they were written with.
  if (!r.orbit.empty()) text += "\n" + JsonObject(r.orbit);
  return Fnv1aHex(text);
}

std::string Where(const EvaluationRecord& record) {
  return "run " + std::to_string(record.run) + ", sequence " + std::to_string(record.sequence);
}

void CheckValues(const EvaluationRecord& record, const NamedValues& values, const char* kind) {
  std::set<std::string> seen;
  for (const auto& [name, value] : values) {
    const std::string what = std::string(kind) + " '" + name + "' (" + Where(record) + ")";
    if (name.empty()) throw std::invalid_argument(std::string("empty ") + kind + " name");
    if (!seen.insert(name).second) throw std::invalid_argument("repeated " + what);
    if (!std::isfinite(value)) {
      throw std::invalid_argument(what + ": must be finite, got " + FormatDouble(value));
    }
  }
}

void CheckRecord(const EvaluationRecord& record) {
  if (record.run < 0 || record.sequence < 0) {
    throw std::invalid_argument("evaluation (" + Where(record) +
                                "): run and sequence must be >= 0");
  }
  if (record.design_names.size() != record.design.size()) {
    throw std::invalid_argument(
        "evaluation (" + Where(record) + "): " + std::to_string(record.design_names.size()) +
        " design names for " + std::to_string(record.design.size()) + " values");
  }
  CheckValues(record, DesignValues(record), "design variable");
  CheckValues(record, record.metrics, "metric");
  CheckValues(record, record.orbit, "orbit value");
  if (!std::isfinite(record.wall_time_s)) {
    throw std::invalid_argument("evaluation (" + Where(record) +
                                "): wall_time_s must be finite, got " +
                                FormatDouble(record.wall_time_s));
  }
}

struct ValueTable {
  const char* table;
  const char* prefix;  // of the view's column names
};
constexpr ValueTable kValueTables[] = {
    {"design_values", "design."}, {"metric_values", "metric."}, {"orbit_values", "orbit."}};

// The record's values that table `t` holds.
NamedValues* ValuesIn(const ValueTable& t, NamedValues* design, EvaluationRecord* record) {
  if (&t == &kValueTables[0]) return design;
  return &t == &kValueTables[1] ? &record->metrics : &record->orbit;
}

// All value column names of the view, from the whole store, in order of first appearance.
std::vector<std::string> WideColumns(sqlite3* db) {
  std::vector<std::string> columns;
  for (const ValueTable& t : kValueTables) {
    Statement names(
        db, std::string("SELECT name FROM ") + t.table + " GROUP BY name ORDER BY MIN(rowid)");
    while (names.Step()) columns.push_back(t.prefix + names.Text(0));
  }
  return columns;
}

std::string Quoted(const char* format, const std::string& text) {
  char* quoted = sqlite3_mprintf(format, text.c_str());
  if (quoted == nullptr) throw std::bad_alloc();
  std::string out = quoted;
  sqlite3_free(quoted);
  return out;
}

// evaluations_wide: one row per evaluation, one column per design variable and metric.
void RebuildWideView(sqlite3* db, const std::vector<std::string>& columns) {
  std::string sql =
      "DROP VIEW IF EXISTS evaluations_wide;\n"
      "CREATE VIEW evaluations_wide AS SELECT e.id, e.run, e.sequence, e.outcome, e.message, "
      "e.objective, e.wall_time_s, e.backend, e.program_version, e.created_utc, e.checksum";
  for (const std::string& column : columns) {
    const ValueTable* found = &kValueTables[0];
    for (const ValueTable& t : kValueTables) {
      if (column.rfind(t.prefix, 0) == 0) found = &t;
    }
    const ValueTable& t = *found;
    const std::string name = column.substr(std::char_traits<char>::length(t.prefix));
    sql += std::string(",\n  (SELECT v.value FROM ") + t.table +
           " v WHERE v.evaluation_id = e.id AND v.name = " + Quoted("%Q", name) + ") AS \"" +
           Quoted("%w", column) + "\"";
  }
  Exec(db, sql + "\nFROM evaluations e;");
}

// The first column of the first row of a query that returns one.
long long Scalar(sqlite3* db, const std::string& sql) {
  Statement q(db, sql);
  if (!q.Step()) Fail(db, "no result from '" + sql + "'");
  return q.Int(0);
}

}  // namespace

void StudyStore::DbCloser::operator()(sqlite3* db) const { sqlite3_close_v2(db); }

// Opens path_ with `flags` into db_, with extended result codes and the
// writers' busy timeout; throws std::runtime_error naming the file if not.
void StudyStore::Open(int flags) {
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(path_.c_str(), &raw, flags, nullptr);
  db_.reset(raw);  // sqlite3_open_v2 returns a handle even on failure
  if (rc != SQLITE_OK) {
    throw std::runtime_error("study store " + path_ +
                             ": cannot open: " + (raw ? sqlite3_errmsg(raw) : sqlite3_errstr(rc)));
  }
  sqlite3_extended_result_codes(db_.get(), 1);
  sqlite3_busy_timeout(db_.get(), kBusyTimeoutMs);
}

StudyStore::StudyStore(const std::string& path, const std::string& study_hash,
                       const std::string& study_json, const std::string& program_version)
    : path_(path), study_hash_(study_hash), program_version_(program_version) {
  Open(SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  sqlite3* db = db_.get();
  {
    // Identified before anything is changed: a file that is not this
    // study's store is refused as it was (not even switched to WAL).
    Transaction look(db, /*write=*/false);
    Identify();
    look.Commit();
  }
  Exec(db, "PRAGMA foreign_keys = ON; PRAGMA journal_mode = WAL; PRAGMA synchronous = FULL;");

  Transaction transaction(db, /*write=*/true);
  const int version = Identify();  // again: another process may have created it meanwhile
  if (version == 0) {
    Exec(db, kSchema);
    Exec(db, kOrbitValuesTable);
    Exec(db, "PRAGMA user_version = " + std::to_string(kSchemaVersion));
    RebuildWideView(db, {});
    Statement insert(db, std::string("INSERT INTO study (hash, study_json, program_version, "
                                     "created_utc) VALUES (?1, ?2, ?3, ") +
                             kNowUtc + ")");
    insert.Bind(1, study_hash);
    insert.Bind(2, study_json);
    insert.Bind(3, program_version);
    insert.Run();
    created_by_version_ = program_version;
  } else {
    if (version == kChecksumlessVersion) AddChecksums();
    Exec(db, kOrbitValuesTable);
    for (std::string& column : WideColumns(db)) wide_columns_.insert(std::move(column));
  }
  transaction.Commit();
}

StudyStore::StudyStore(const std::string& path, ReadOnlyTag) : path_(path), read_only_(true) {
  Open(SQLITE_OPEN_READONLY);
  sqlite3* db = db_.get();
  Transaction look(db, /*write=*/false);
  const int version = Identify();
  if (version == 0) {
    throw StoreMismatch(StoreName(db) + ": not a study store (an empty database)");
  }
  verify_rows_ = version != kChecksumlessVersion;
  has_orbit_values_ = Scalar(db,
                             "SELECT COUNT(*) FROM sqlite_master WHERE type = 'table' AND "
                             "name = 'orbit_values'") != 0;
  Statement study(db, "SELECT study_json, created_utc FROM study");
  study.Step();
  study_json_ = study.Text(0);
  created_utc_ = study.Text(1);
  look.Commit();
}

std::unique_ptr<StudyStore> StudyStore::OpenReadOnly(const std::string& path) {
  return std::unique_ptr<StudyStore>(new StudyStore(path, ReadOnlyTag{}));
}

int StudyStore::Identify() {
  sqlite3* db = db_.get();
  if (Scalar(db, "SELECT COUNT(*) FROM sqlite_master WHERE type = 'table' AND name = 'study'") ==
      0) {
    if (Scalar(db, "SELECT COUNT(*) FROM sqlite_master") != 0) {
      throw StoreMismatch(StoreName(db) +
                          ": not a study store (an SQLite database without a study table)");
    }
    return 0;
  }
  const long long version = Scalar(db, "PRAGMA user_version");
  if (version != kSchemaVersion && version != kChecksumlessVersion) {
    throw std::runtime_error(StoreName(db) + ": schema version " + std::to_string(version) +
                             ", this program reads versions " +
                             std::to_string(kChecksumlessVersion) + " and " +
                             std::to_string(kSchemaVersion));
  }
  if (Scalar(db, "SELECT COUNT(*) FROM study") != 1) {
    throw std::runtime_error(StoreName(db) + ": the study table must hold exactly one row");
  }
  Statement study(db, "SELECT hash, program_version FROM study");
  study.Step();
  const std::string stored_hash = study.Text(0);
  created_by_version_ = study.Text(1);
  if (read_only_) study_hash_ = stored_hash;  // any study's store is read
  if (stored_hash != study_hash_) {
    throw StoreMismatch(StoreName(db) + " was written by study " + stored_hash +
                        ", not by this study " + study_hash_);
  }
  return static_cast<int>(version);
}

// Version 1 stores had no checksum: each row gets the checksum of what it
// holds now, inside the caller's transaction.
void StudyStore::AddChecksums() {
  sqlite3* db = db_.get();
  Exec(db, "ALTER TABLE evaluations ADD COLUMN checksum TEXT");
  Statement update(db, "UPDATE evaluations SET checksum = ?1 WHERE run = ?2 AND sequence = ?3");
  for (const EvaluationRecord& r : Read(true, 0, true, 0, /*verify=*/false)) {
    update.Bind(1, RowChecksum(r));
    update.Bind(2, static_cast<long long>(r.run));
    update.Bind(3, static_cast<long long>(r.sequence));
    update.Run();
  }
  Exec(db, "PRAGMA user_version = " + std::to_string(kSchemaVersion));
  RebuildWideView(db, WideColumns(db));
}

StudyStore::~StudyStore() = default;

void StudyStore::Append(const EvaluationRecord& record) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (read_only_) {
    throw std::runtime_error("study store " + path_ + ": opened read-only, cannot append");
  }
  CheckRecord(record);
  sqlite3* db = db_.get();
  try {
    Transaction transaction(db, /*write=*/true);
    const bool new_column = Insert(record, /*keep_origin=*/false);
    std::vector<std::string> columns;
    if (new_column) {
      columns = WideColumns(db);  // includes names other processes have added
      RebuildWideView(db, columns);
    }
    transaction.Commit();
    for (std::string& column : columns) wide_columns_.insert(std::move(column));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("cannot append evaluation (" + Where(record) + ") to " + e.what());
  }
}

long StudyStore::Import(const std::vector<EvaluationRecord>& records) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (read_only_) {
    throw std::runtime_error("study store " + path_ + ": opened read-only, cannot import");
  }
  for (const EvaluationRecord& record : records) CheckRecord(record);
  sqlite3* db = db_.get();
  long imported = 0;
  try {
    Transaction transaction(db, /*write=*/true);
    Statement exists(db, "SELECT COUNT(*) FROM evaluations WHERE run = ?1 AND sequence = ?2");
    bool new_column = false;
    for (const EvaluationRecord& record : records) {
      exists.Bind(1, static_cast<long long>(record.run));
      exists.Bind(2, static_cast<long long>(record.sequence));
      exists.Step();
      const bool stored = exists.Int(0) != 0;
      exists.Reset();
      if (stored) continue;
      new_column = Insert(record, /*keep_origin=*/true) || new_column;
      ++imported;
    }
    std::vector<std::string> columns;
    if (new_column) {
      columns = WideColumns(db);
      RebuildWideView(db, columns);
    }
    transaction.Commit();
    for (std::string& column : columns) wide_columns_.insert(std::move(column));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("cannot import " + std::to_string(records.size()) +
                             " evaluations into " + e.what());
  }
  return imported;
}

bool StudyStore::Insert(const EvaluationRecord& record, bool keep_origin) {
  sqlite3* db = db_.get();
  const NamedValues design = DesignValues(record);
  // An imported record keeps who wrote it and when; a new one is this
  // program's, now. The checksum covers both.
  EvaluationRecord stored = record;
  if (!keep_origin || stored.program_version.empty()) stored.program_version = program_version_;
  if (!keep_origin || stored.created_utc.empty()) {
    Statement now(db, std::string("SELECT ") + kNowUtc);
    now.Step();
    stored.created_utc = now.Text(0);
  }
  Statement insert(db,
                   "INSERT INTO evaluations (run, sequence, outcome, message, objective, "
                   "wall_time_s, backend, program_version, created_utc, design_json, "
                   "metrics_json, checksum) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, "
                   "?11, ?12)");
  insert.Bind(1, static_cast<long long>(record.run));
  insert.Bind(2, static_cast<long long>(record.sequence));
  insert.Bind(3, record.outcome);
  insert.Bind(4, record.message);
  insert.BindNullable(5, record.objective);
  insert.Bind(6, record.wall_time_s);
  insert.Bind(7, record.backend);
  insert.Bind(8, stored.program_version);
  insert.Bind(9, stored.created_utc);
  insert.Bind(10, JsonObject(design));
  insert.Bind(11, JsonObject(record.metrics));
  insert.Bind(12, RowChecksum(stored));
  insert.Run();
  const long long id = sqlite3_last_insert_rowid(db);

  bool new_column = false;
  NamedValues design_values = design;
  for (const ValueTable& t : kValueTables) {
    const NamedValues& values = *ValuesIn(t, &design_values, &stored);
    Statement value(db, std::string("INSERT INTO ") + t.table +
                            " (evaluation_id, name, value, position) VALUES (?1, ?2, ?3, ?4)");
    for (std::size_t i = 0; i < values.size(); ++i) {
      value.Bind(1, id);
      value.Bind(2, values[i].first);
      value.Bind(3, values[i].second);
      value.Bind(4, static_cast<long long>(i));
      value.Run();
      new_column = new_column || wide_columns_.count(t.prefix + values[i].first) == 0;
    }
  }
  return new_column;
}

std::vector<EvaluationRecord> StudyStore::Read(bool all_runs, int run, bool all_sequences,
                                               long sequence, bool verify) const {
  sqlite3* db = db_.get();
  const std::string filter =
      " WHERE (?1 OR e.run = ?2) AND (?3 OR e.sequence = ?4) ORDER BY e.run, e.sequence";
  auto bind_filter = [&](Statement* q) {
    q->Bind(1, static_cast<long long>(all_runs));
    q->Bind(2, static_cast<long long>(run));
    q->Bind(3, static_cast<long long>(all_sequences));
    q->Bind(4, static_cast<long long>(sequence));
  };
  // One snapshot for the three queries (the caller's, inside a transaction).
  std::optional<Transaction> snapshot;
  if (sqlite3_get_autocommit(db) != 0) snapshot.emplace(db, /*write=*/false);
  std::vector<EvaluationRecord> records;
  std::unordered_map<long long, std::size_t> index;  // evaluation id -> records[]
  std::vector<std::array<std::string, 3>> stored;    // design_json, metrics_json, checksum
  Statement evaluations(db, std::string("SELECT e.id, e.run, e.sequence, e.outcome, e.message, "
                                        "e.objective, e.wall_time_s, e.backend, e.program_version, "
                                        "e.created_utc, e.design_json, e.metrics_json, ") +
                                (verify ? "e.checksum" : "''") + " FROM evaluations e" + filter);
  bind_filter(&evaluations);
  while (evaluations.Step()) {
    EvaluationRecord r;
    r.run = static_cast<int>(evaluations.Int(1));
    r.sequence = static_cast<long>(evaluations.Int(2));
    r.outcome = evaluations.Text(3);
    r.message = evaluations.Text(4);
    r.objective = evaluations.NullableDouble(5);
    r.wall_time_s = evaluations.Double(6);
    r.backend = evaluations.Text(7);
    r.program_version = evaluations.Text(8);
    r.created_utc = evaluations.Text(9);
    index[evaluations.Int(0)] = records.size();
    records.push_back(std::move(r));
    stored.push_back({evaluations.Text(10), evaluations.Text(11), evaluations.Text(12)});
  }
  for (const ValueTable& t : kValueTables) {
    if (!has_orbit_values_ && &t == &kValueTables[2]) continue;  // an older store
    Statement values(db, std::string("SELECT v.evaluation_id, v.name, v.value FROM ") + t.table +
                             " v JOIN evaluations e ON e.id = v.evaluation_id" + filter +
                             ", v.position");
    bind_filter(&values);
    const bool design = &t == &kValueTables[0];
    while (values.Step()) {
      EvaluationRecord& r = records[index.at(values.Int(0))];
      if (design) {
        r.design_names.push_back(values.Text(1));
        r.design.push_back(values.Double(2));
      } else {
        ValuesIn(t, nullptr, &r)->emplace_back(values.Text(1), values.Double(2));
      }
    }
  }
  if (snapshot) snapshot->Commit();
  for (std::size_t i = 0; verify && i < records.size(); ++i) VerifyRow(records[i], stored[i]);
  return records;
}

void StudyStore::VerifyRow(const EvaluationRecord& r,
                           const std::array<std::string, 3>& stored) const {
  if (JsonObject(DesignValues(r)) == stored[0] && JsonObject(r.metrics) == stored[1] &&
      RowChecksum(r) == stored[2]) {
    return;
  }
  throw StoreCorrupt(StoreName(db_.get()) + ": evaluation (" + Where(r) +
                     ") does not match its checksum: the row was changed outside dribble "
                     "(restore the store from a copy, or start a new store)");
}

std::optional<EvaluationRecord> StudyStore::Find(int run, long sequence) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<EvaluationRecord> found = Read(false, run, false, sequence, verify_rows_);
  if (found.empty()) return std::nullopt;
  return std::move(found.front());
}

std::vector<EvaluationRecord> StudyStore::Evaluations(int run) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return Read(run < 0, run, true, 0, verify_rows_);
}

long StudyStore::Count() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  Statement count(db_.get(), "SELECT COUNT(*) FROM evaluations");
  count.Step();
  return static_cast<long>(count.Int(0));
}

}  // namespace dribble
