#pragma once
/// How a study scores one design, whatever asks (optimize, export's stock
/// check, a closed-loop sweep): by its periodic orbit or by a closed-loop
/// trial (the section's "evaluation"), nominal or as the robust aggregate
/// over the section's "robustness" samples.
#include "cli/study.h"
#include "optim/design_evaluation.h"
#include "optim/robustness.h"

namespace dribble {

/// One design (or one robustness sample) as `scoring` says, from the study's
/// start, solver and poincare settings.
SampleEvaluator StudySampleEvaluator(const Study& study, const DesignScoring& scoring);

/// The nominal evaluation (continuing from `neighbour`'s orbit where the
/// scoring is the orbit), or the robust aggregate over `robustness` on
/// `threads` threads.
DesignEvaluation EvaluateStudyDesign(const Study& study, const DesignScoring& scoring,
                                     const RobustnessSettings& robustness,
                                     const ModelParams& design,
                                     const SectionState* neighbour = nullptr, int threads = 1);

/// The optimize section's robustness as settings.
inline RobustnessSettings OptimizeRobustness(const Study& study) {
  return {study.optimize_settings.robust, study.optimize_settings.robustness};
}

}  // namespace dribble
