#pragma once
/// The study store: an SQLite database holding every evaluation of a design
/// optimisation, one transaction per evaluation, so that an interrupted run
/// resumes without repeating work. A store belongs to one study (its content
/// hash); the program version is recorded with the study and with every
/// evaluation. The tables are documented in docs/study_store.md and need
/// nothing but `sqlite3` or pandas to read.
///
/// Evaluations are keyed by (run, sequence): an optimisation run (material
/// candidate, multistart start ...) and the 0-based index of the evaluation
/// within it. A rerun of the same study asks Find(run, sequence) before each
/// evaluation and replays the stored one if there is one.
///
/// A StudyStore is one SQLite connection whose calls a mutex serialises, so
/// the threads of one process share it. Several processes may share a store
/// file; writers wait for each other (busy timeout).
#include <array>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

struct sqlite3;

namespace dribble {

/// One evaluation of a design, as stored.
struct EvaluationRecord {
  int run = 0;        ///< optimisation run (material candidate, multistart start ...)
  long sequence = 0;  ///< 0-based index of the evaluation within its run
  std::vector<std::string> design_names;
  std::vector<double> design;  ///< physical units
  std::string outcome;         ///< "ok", "no_orbit", "ball_lost", "not_converged", ...
  std::string message;
  std::vector<std::pair<std::string, double>> metrics;  ///< name -> value (finite values only)
  /// The orbit's state on its section, which later evaluations continue
  /// from: "section_time" [s], then the plant state "x0", "x1", ... (empty
  /// when the evaluation failed, and in rows of older stores).
  std::vector<std::pair<std::string, double>> orbit;
  double objective = 0.0;  ///< NaN allowed for failed evaluations (stored as NULL)
  double wall_time_s = 0.0;
  std::string backend;  ///< e.g. "LN_COBYLA"
  /// Set by the store on Append (ignored there), filled by Find and Evaluations:
  /// the version of the program that wrote the evaluation, and when (UTC, ISO 8601).
  std::string program_version;
  std::string created_utc;
};

/// The file is not this study's store: it was written by another study
/// (different content hash), or it is another SQLite database.
class StoreMismatch : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A stored evaluation does not match its checksum: the row was changed
/// outside dribble (a hand edit, a damaged file). Never replayed.
class StoreCorrupt : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class StudyStore {
 public:
  /// Opens `path` (created if missing). A new store records the study hash,
  /// the study JSON and the program version; an existing one must carry the
  /// same study hash, else StoreMismatch naming both hashes; another SQLite
  /// database is a StoreMismatch too. Throws std::runtime_error with the
  /// SQLite message on I/O errors, and for a newer schema.
  /// A file that is refused is left exactly as it was: it is identified by
  /// reading alone, before the store switches it to WAL. A version-1 store
  /// (before checksums) gets the checksum of each row as it stands.
  StudyStore(const std::string& path, const std::string& study_hash, const std::string& study_json,
             const std::string& program_version);
  /// Opens an existing store to read it, whatever its study: the hash is the
  /// store's own (study_hash()), and study_json() is what the store recorded.
  /// Read-only (SQLITE_OPEN_READONLY): the file is never changed, not even
  /// switched to WAL or migrated, and no writer lock is taken, so it may be
  /// read while `dribble optimize` writes it. Throws StoreMismatch for a file
  /// that is not a study store (another SQLite database, an empty one),
  /// std::runtime_error naming the path when it cannot be opened or read
  /// (missing, not SQLite, a newer schema). Append and Import then throw.
  static std::unique_ptr<StudyStore> OpenReadOnly(const std::string& path);

  ~StudyStore();  // closes
  StudyStore(const StudyStore&) = delete;
  StudyStore& operator=(const StudyStore&) = delete;

  /// The stored evaluation (run, sequence), if any. Doubles are bit-identical
  /// to the appended ones; a NULL objective reads back as NaN. Throws
  /// StoreCorrupt when the row does not match its checksum (Evaluations too).
  std::optional<EvaluationRecord> Find(int run, long sequence) const;

  /// Appends one evaluation in its own transaction (durable when it returns).
  /// Throws std::invalid_argument, before touching the store, when run or
  /// sequence is negative, design_names and design differ in size, a design
  /// or metric name is empty or repeated, or a design value, metric value or
  /// wall_time_s is not finite. Throws std::runtime_error naming (run,
  /// sequence) and with the SQLite message when the store refuses it, e.g. an
  /// evaluation with the same (run, sequence) is already stored; the store is
  /// then unchanged.
  void Append(const EvaluationRecord& record);

  /// Copies evaluations of another store of the same study into this one, in
  /// one transaction: the records that rank k of an MPI run wrote to its own
  /// file, merged into the one store. A record whose (run, sequence) is
  /// already stored is skipped (a deterministic study gives it the same
  /// value); the others keep their program version and creation time.
  /// Returns how many were added. Throws as Append does; the store is then
  /// unchanged.
  long Import(const std::vector<EvaluationRecord>& records);

  /// All evaluations of `run` (all runs when run < 0), ordered by run, sequence.
  std::vector<EvaluationRecord> Evaluations(int run = -1) const;

  /// Number of stored evaluations (all runs).
  long Count() const;

  const std::string& path() const { return path_; }
  const std::string& study_hash() const { return study_hash_; }
  /// The version of this program (recorded with every Append).
  const std::string& program_version() const { return program_version_; }
  /// The version of the program that created the store.
  const std::string& created_by_version() const { return created_by_version_; }
  /// The study JSON the store recorded when it was created (dribble optimize
  /// records the study's "optimize" section); filled by OpenReadOnly only.
  const std::string& study_json() const { return study_json_; }
  /// When the store was created (UTC, ISO 8601); filled by OpenReadOnly only.
  const std::string& created_utc() const { return created_utc_; }
  bool read_only() const { return read_only_; }

 private:
  struct ReadOnlyTag {};
  StudyStore(const std::string& path, ReadOnlyTag);

  struct DbCloser {
    void operator()(sqlite3* db) const;
  };

  std::vector<EvaluationRecord> Read(bool all_runs, int run, bool all_sequences, long sequence,
                                     bool verify) const;
  /// Throws StoreCorrupt unless `r` (read from the value tables) matches the
  /// row's stored design_json, metrics_json and checksum.
  void VerifyRow(const EvaluationRecord& r, const std::array<std::string, 3>& stored) const;
  /// Opens path_ into db_ with sqlite3 `flags`; throws naming the file if not.
  void Open(int flags);
  /// Checks what the open file is, in the caller's transaction: 0 an empty
  /// database (a new store), else its schema version; throws for anything
  /// but this study's store.
  int Identify();
  /// Version 1 -> 2: a checksum for every row.
  void AddChecksums();
  /// Inserts one checked record inside the caller's transaction; with
  /// keep_origin its program version and creation time are kept. Returns
  /// whether it brought a value name the wide view lacks.
  bool Insert(const EvaluationRecord& record, bool keep_origin);

  std::unique_ptr<sqlite3, DbCloser> db_;
  std::string path_;
  std::string study_hash_;
  std::string program_version_;
  std::string created_by_version_;
  std::string study_json_;
  std::string created_utc_;
  bool read_only_ = false;
  /// False for a version-1 store opened read-only (no checksum column).
  bool verify_rows_ = true;
  /// False for an older store opened read-only (no orbit_values table).
  bool has_orbit_values_ = true;
  /// Value columns of the evaluations_wide view ("design.NAME", "metric.NAME")
  /// known to this connection; a new name rebuilds the view.
  std::set<std::string> wide_columns_;
  /// One connection shared by the threads of one process: calls are serialised.
  mutable std::mutex mutex_;
};

}  // namespace dribble
