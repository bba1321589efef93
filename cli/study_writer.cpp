#include "cli/study_writer.h"

#include <filesystem>
#include <fstream>

#include "cli/output_writers.h"
#include "cli/result_readers.h"

namespace dribble {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json Vector3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

// A relative path of the study (its folder) as a path relative to `out_dir`.
void RebasePath(json* value, const fs::path& study_dir, const std::string& out_dir) {
  if (value == nullptr || !value->is_string()) return;
  const fs::path written(value->get<std::string>());
  if (written.is_absolute()) return;
  *value = RelativeTo((study_dir / written).string(), out_dir);
}

json* Find(json* root, const std::vector<std::string>& keys) {
  json* node = root;
  for (const std::string& k : keys) {
    if (!node->is_object() || !node->contains(k)) return nullptr;
    node = &(*node)[k];
  }
  return node;
}

}  // namespace

WrittenStudy WriteStudyVariant(const Study& study, const InitialState& initial,
                               const std::string& name, const std::string& note,
                               const std::string& path, const std::function<void(json*)>& edit) {
  WrittenStudy out;
  out.path = path;
  std::ifstream file(study.source_path, std::ios::binary);
  json root = json::parse(file, nullptr, false);
  if (!root.is_object()) {
    out.message = study.source_path + ": cannot be read again";
    return out;
  }
  if (edit) edit(&root);
  root["initial_state"]["position"] = Vector3(initial.position);
  root["initial_state"]["velocity"] = Vector3(initial.velocity);
  root["initial_state"]["angular_velocity"] = Vector3(initial.angular_velocity);
  root["initial_state"]["time"] = initial.time;
  root["name"] = name;
  json& notes = root["notes"];
  if (!notes.is_array()) notes = notes.is_string() ? json::array({notes}) : json::array();
  notes.push_back(note);
  const std::string out_dir = fs::path(path).parent_path().string();
  const fs::path study_dir = fs::path(study.source_path).parent_path();
  RebasePath(Find(&root, {"$schema"}), study_dir, out_dir);
  RebasePath(Find(&root, {"model", "hand", "trajectory", "file"}), study_dir, out_dir);
  const std::string text = root.dump(2) + "\n";
  const StudyParseResult parsed = ParseStudyText(text, out_dir, path);
  if (!parsed.ok()) {
    out.message = "the written study does not validate: " + parsed.report.ToString();
    return out;
  }
  WriteTextFile(path, text);
  out.hash = parsed.study.content_hash;
  out.ok = true;
  return out;
}

}  // namespace dribble
