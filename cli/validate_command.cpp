#include "cli/validate_command.h"

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/json_reader.h"
#include "cli/study.h"
#include "model/system/dribble_model.h"
#include "model/system/plausibility.h"

namespace dribble {

int RunValidate(const std::string& study_path, bool json, std::ostream& out, std::ostream& err) {
  const StudyParseResult parsed = LoadStudy(study_path);
  // Only a valid study is checked for values that look like a unit slip.
  const std::vector<PlausibilityWarning> warnings =
      parsed.ok() ? CheckPlausibility(parsed.study.model, parsed.study.initial_state)
                  : std::vector<PlausibilityWarning>{};
  for (const PlausibilityWarning& w : warnings) {
    err << "warning: " << w.path << ": " << w.message << "\n";
  }
  if (json) {
    nlohmann::json problems = nlohmann::json::array();
    for (const auto& p : parsed.report.problems()) {
      problems.push_back({{"path", p.path}, {"message", p.message}});
    }
    // The path as valid UTF-8 (dump() throws on other bytes): "caf\xE9.json".
    nlohmann::json listed = nlohmann::json::array();
    for (const PlausibilityWarning& w : warnings) {
      listed.push_back({{"rule", w.rule}, {"path", w.path}, {"message", w.message}});
    }
    out << nlohmann::json{{"study", ValidUtf8(study_path)},
                          {"valid", parsed.ok()},
                          {"problems", problems},
                          {"warnings", listed}}
               .dump(2)
        << "\n";
  } else if (parsed.ok()) {
    const Study& s = parsed.study;
    out << study_path << ": valid study '" << s.name << "' (dof " << s.model.dof << ", hash "
        << s.content_hash << ")"
        << (warnings.empty() ? "" : ", " + std::to_string(warnings.size()) + " warning(s)") << "\n";
  } else {
    err << study_path << ": " << parsed.report.problems().size() << " problem(s)\n"
        << parsed.report.ToString();
  }
  return parsed.ok() ? kExitSuccess : kExitBadInput;
}

}  // namespace dribble
