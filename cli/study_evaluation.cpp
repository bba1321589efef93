#include "cli/study_evaluation.h"

namespace dribble {

SampleEvaluator StudySampleEvaluator(const Study& study, const DesignScoring& scoring) {
  if (scoring.kind == EvaluationKind::kClosedLoopTrial) {
    ClosedLoopTrialSettings trial{study.solver, study.simulate};
    trial.simulate.periods = scoring.cycles;
    const InitialState start = study.initial_state;
    return
        [trial, start](const ModelParams& p) { return EvaluateClosedLoopDesign(p, start, trial); };
  }
  return OrbitSampleEvaluator(StudyStart(study), StudyOrbitSettings(study));
}

DesignEvaluation EvaluateStudyDesign(const Study& study, const DesignScoring& scoring,
                                     const RobustnessSettings& robustness,
                                     const ModelParams& design, const SectionState* neighbour,
                                     int threads) {
  if (robustness.robust) {
    return EvaluateRobustness(design, StudySampleEvaluator(study, scoring), robustness.options,
                              threads)
        .aggregate;
  }
  if (scoring.kind == EvaluationKind::kOrbit) {
    return EvaluateDesign(design, StudyStart(study), StudyOrbitSettings(study), neighbour);
  }
  return StudySampleEvaluator(study, scoring)(design);
}

}  // namespace dribble
