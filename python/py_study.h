#pragma once
/// dribble.Study: a study document (its JSON) and what ParseStudy made of it.
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/study.h"

namespace dribble::python {

class PyStudy {
 public:
  /// The study file at `path`, read as `dribble` reads it (LoadStudy).
  /// Raises StudyError when the file cannot be read or is not JSON; a
  /// study with other problems is kept, and validate() raises.
  static PyStudy Load(const std::string& path);
  /// A study document; relative paths in it (a trajectory CSV) resolve
  /// against `base_dir` ("" = the working directory).
  static PyStudy FromJson(nlohmann::json root, const std::string& base_dir);

  /// This study with `edits` applied: {path: value}, a model parameter path
  /// ("model.finger.thickness", "finger.mount[0]") or any other dotted path
  /// of the document ("solver.rtol", "model.finger.material").
  PyStudy WithValues(const nlohmann::json& edits) const;

  /// The parsed study; raises StudyError when the study has problems.
  const Study& Checked() const;
  const StudyParseResult& parsed() const { return *parsed_; }
  const nlohmann::json& root() const { return root_; }
  const std::string& base_dir() const { return base_dir_; }
  /// The file this study is exactly the content of, "" when none (from a
  /// dict, or edited by with_values).
  const std::string& file() const { return file_; }
  /// The file it was read from, or derived from by with_values ("" for none).
  const std::string& origin() const { return origin_; }

 private:
  PyStudy(nlohmann::json root, std::string base_dir, std::string file, std::string origin,
          StudyParseResult parsed);

  nlohmann::json root_;
  std::string base_dir_;
  std::string file_;
  std::string origin_;
  // Shared: Study copies are cheap, and a parsed study never changes.
  std::shared_ptr<const StudyParseResult> parsed_;
};

/// The study document as a file `dribble` can read from anywhere: relative
/// paths of the study (hand.trajectory.file) made absolute against its
/// base folder. Written to `path`; throws std::runtime_error if it cannot be.
void WriteStudyFile(const PyStudy& study, const std::string& path);

}  // namespace dribble::python
