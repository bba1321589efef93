#pragma once
/// The journals of a campaign spread over processes: each rank writes its
/// own store `FILE.rank<k>` beside the one store `FILE` (SQLite has one
/// writer at a time), seeded with what `FILE` holds of its runs, and the
/// journals are merged into `FILE` when the campaign ends, or by the next
/// run when a killed job left them behind.
#include <memory>
#include <string>
#include <vector>

#include "optim/study_store.h"

namespace dribble {

/// What a store is of: the StudyStore constructor's identity arguments.
struct StoreIdentity {
  std::string study_hash;
  std::string study_json;  ///< the settings recorded with a new store
  std::string program_version;
};

/// Opens (or creates) the store at `path` for `identity` (StudyStore's
/// constructor, with its exceptions).
std::unique_ptr<StudyStore> OpenStudyStore(const std::string& path, const StoreIdentity& identity);

/// `FILE.rank<rank>`.
std::string RankStorePath(const std::string& store_path, int rank);

/// The rank journals `FILE.rank<k>` beside the store `FILE`, whatever k,
/// sorted; none when the folder does not exist.
std::vector<std::string> RankStoresOf(const std::string& store_path);

/// Rank `rank`'s own journal, seeded with what the one store already holds
/// of `runs`, so that a resumed spread campaign replays them as a single
/// process does. `main`: rank 0's open store; nullptr opens it here.
std::unique_ptr<StudyStore> OpenRankStore(const std::string& store_path, int rank,
                                          const StoreIdentity& identity,
                                          const std::vector<int>& runs, StudyStore* main);

/// Every rank journal of the store into `store`, in one transaction (run
/// and sequence kept); then the journals (and their -wal, -shm files) go.
/// A journal of another study is a StoreMismatch naming it, and nothing is
/// merged or removed.
void MergeRankStores(const std::string& store_path, const StoreIdentity& identity,
                     StudyStore* store);

}  // namespace dribble
