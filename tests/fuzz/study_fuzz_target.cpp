#include "tests/fuzz/study_fuzz_target.h"

#include <nlohmann/json.hpp>

#include "cli/study.h"
#include "model/simulation/simulator.h"
#include "model/system/dribble_model.h"
#include "optim/design_space.h"

namespace dribble::fuzz {

StudyFuzzResult RunStudyFuzzInput(const std::string& text, const std::string& base_dir) {
  const StudyParseResult parsed = ParseStudyText(text, base_dir, "fuzz.json");
  StudyFuzzResult result;
  result.accepted = parsed.ok();
  result.problems = parsed.report.problems().size();
  // `dribble validate --json` prints every problem as JSON, and dump()
  // throws on a message that is not valid UTF-8.
  nlohmann::json problems = nlohmann::json::array();
  for (const auto& p : parsed.report.problems()) {
    problems.push_back({{"path", p.path}, {"message", p.message}});
  }
  problems.dump();
  if (!parsed.ok()) return result;

  // What `simulate`, `poincare` and `sweep` build first from an accepted
  // study; each throws InvalidParameters for what the validator should have
  // reported instead.
  const Study& study = parsed.study;
  const DribbleModel model(study.model);
  MakeHybridState(model, study.initial_state);
  // What `optimize` and `export` build first.
  if (study.optimize_settings.present) {
    const DesignSpace space(study.optimize_settings.variables, study.model);
    space.Apply(study.model, space.Initial());
  }
  return result;
}

}  // namespace dribble::fuzz
