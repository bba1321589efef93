#include "cli/validate_command.h"

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/json_reader.h"
#include "cli/study.h"
#include "model/system/dribble_model.h"

namespace dribble {

int RunValidate(const std::string& study_path, bool json, std::ostream& out, std::ostream& err) {
  const StudyParseResult parsed = LoadStudy(study_path);
  if (json) {
    nlohmann::json problems = nlohmann::json::array();
    for (const auto& p : parsed.report.problems()) {
      problems.push_back({{"path", p.path}, {"message", p.message}});
    }
    // The path as valid UTF-8 (dump() throws on other bytes): "caf\xE9.json".
    out << nlohmann::json{{"study", ValidUtf8(study_path)}, {"valid", parsed.ok()},
                          {"problems", problems}}
               .dump(2)
        << "\n";
  } else if (parsed.ok()) {
    const Study& s = parsed.study;
    out << study_path << ": valid study '" << s.name << "' (dof " << s.model.dof << ", hash "
        << s.content_hash << ")\n";
  } else {
    err << study_path << ": " << parsed.report.problems().size() << " problem(s)\n"
        << parsed.report.ToString();
  }
  return parsed.ok() ? kExitSuccess : kExitBadInput;
}

}  // namespace dribble
