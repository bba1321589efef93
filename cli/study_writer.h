#pragma once
/// Writing a variant of a study: its source file's JSON with edits (a
/// design, a name) and an initial state on a periodic orbit, its relative
/// paths ($schema, hand.trajectory.file) rebased for the new folder, parsed
/// back before it counts as written. Used by `optimize --out`
/// (optimized_study.json) and `orbit --write`.
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/study.h"

namespace dribble {

struct WrittenStudy {
  bool ok = false;
  std::string message;  ///< why not, when !ok
  std::string path;
  std::string hash;  ///< the written study's content hash (as `validate` prints it)
};

/// Writes `path` from `study`'s source file with `edit` applied to its JSON
/// (nullable), initial_state set to `initial`, the name `name` and `note`
/// appended to its notes.
WrittenStudy WriteStudyVariant(const Study& study, const InitialState& initial,
                               const std::string& name, const std::string& note,
                               const std::string& path,
                               const std::function<void(nlohmann::json*)>& edit = nullptr);

}  // namespace dribble
