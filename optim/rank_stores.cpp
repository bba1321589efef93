#include "optim/rank_stores.h"

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace dribble {

std::unique_ptr<StudyStore> OpenStudyStore(const std::string& path, const StoreIdentity& identity) {
  return std::make_unique<StudyStore>(path, identity.study_hash, identity.study_json,
                                      identity.program_version);
}

std::string RankStorePath(const std::string& store_path, int rank) {
  return store_path + ".rank" + std::to_string(rank);
}

std::vector<std::string> RankStoresOf(const std::string& store_path) {
  const std::filesystem::path store(store_path);
  const std::filesystem::path dir = store.has_parent_path() ? store.parent_path() : ".";
  const std::string prefix = store.filename().string() + ".rank";
  std::vector<std::string> parts;
  std::error_code error;  // no folder yet: no journals
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rank = name.substr(prefix.size());
    if (rank.find_first_not_of("0123456789") != std::string::npos) continue;  // -wal, -shm
    parts.push_back((dir / name).string());
  }
  std::sort(parts.begin(), parts.end());
  return parts;
}

std::unique_ptr<StudyStore> OpenRankStore(const std::string& store_path, int rank,
                                          const StoreIdentity& identity,
                                          const std::vector<int>& runs, StudyStore* main) {
  auto own = OpenStudyStore(RankStorePath(store_path, rank), identity);
  std::unique_ptr<StudyStore> opened;
  if (main == nullptr) {
    opened = OpenStudyStore(store_path, identity);
    main = opened.get();
  }
  std::vector<EvaluationRecord> done;
  for (int run : runs) {
    for (EvaluationRecord& r : main->Evaluations(run)) done.push_back(std::move(r));
  }
  own->Import(done);
  return own;
}

void MergeRankStores(const std::string& store_path, const StoreIdentity& identity,
                     StudyStore* store) {
  const std::vector<std::string> parts = RankStoresOf(store_path);
  if (parts.empty()) return;
  std::vector<EvaluationRecord> records;
  for (const std::string& path : parts) {
    try {
      const auto part = OpenStudyStore(path, identity);
      for (EvaluationRecord& r : part->Evaluations()) records.push_back(std::move(r));
    } catch (const StoreMismatch& e) {
      throw StoreMismatch(std::string(e.what()) + " (a rank journal " + path +
                          " of another study: remove it, or give another --store)");
    }
  }
  store->Import(records);
  for (const std::string& path : parts) {
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
  }
}

}  // namespace dribble
