#pragma once
/// Robustness of a design: its metrics under a spread of model parameters
/// (finger stiffness, ball, floor ...), sampled with a seeded generator, and
/// an aggregate that takes each metric at a quantile on its adverse side
/// (q = 1: the worst case) -- the paper's "robustness with respect to
/// varying finger stiffness". The aggregate can replace the nominal
/// evaluation in an optimisation.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "optim/design_evaluation.h"

namespace dribble {

struct ParameterSpread {
  std::string path;       ///< model parameter path
  double relative = 0.1;  ///< uniform in [1 - r, 1 + r] times the nominal value, 0 <= r < 1
};

/// Sensor noise over the samples (closed loop): each sample draws its own
/// noise seed and runs at these standard deviations, so the aggregate
/// says how the design fares over noise sequences ("survives 20 of 20
/// seeds at 0.1 N / 5 mN m").
struct SensorNoiseSpread {
  bool enabled = false;
  /// Standard deviations per force [N] and torque [N m] component, >= 0;
  /// absent: the model's own (a sweep of the noise level varies them).
  std::optional<double> force, torque;
};

struct RobustnessOptions {
  std::vector<ParameterSpread> spreads;
  SensorNoiseSpread sensor_noise;
  int samples = 16;  ///< >= 1
  unsigned seed = 1;
  double quantile = 1.0;  ///< on the adverse side, in [0.5, 1]; 1 = worst case
};

ValidationReport Validate(const RobustnessOptions& options, const ModelParams& base);

struct RobustnessReport {
  std::vector<DesignEvaluation> samples;
  DesignEvaluation aggregate;  ///< outcome "ok" unless too many samples failed
  int failed = 0;
};

/// Evaluates one sample's parameters (EvaluateDesign from the study's
/// start, or a closed-loop trial): called concurrently, so it must own its
/// solver memory.
using SampleEvaluator = std::function<DesignEvaluation(const ModelParams&)>;
/// EvaluateDesign from `start` with `settings`, as a sample evaluator.
SampleEvaluator OrbitSampleEvaluator(const StartingPoint& start,
                                     const EvaluationSettings& settings);

/// The perturbed copies of `design`, drawn in order from the seed: sample s
/// is the same wherever it is solved.
std::vector<ModelParams> RobustnessSamples(const ModelParams& design,
                                           const RobustnessOptions& options);

/// The report of solved samples (in sample order): the failures and the
/// aggregate, which depends on the samples' values alone. Each metric is
/// taken at the quantile on its adverse side (metric_table.h); a sample
/// that lost the ball counts as the worst value of every closed-loop
/// metric it lacks, so a lost seed is never dropped from a quantile; and
/// ball_lost_fraction is the mean of ball_lost over the samples.
RobustnessReport AggregateRobustness(std::vector<DesignEvaluation> samples,
                                     const RobustnessOptions& options);

/// The samples are drawn in order from the seed, then solved on up to
/// `threads` threads (each sample its own model and solver memory, its result
/// in its own slot), so the report is bit-identical for any thread count.
RobustnessReport EvaluateRobustness(const ModelParams& design, const SampleEvaluator& evaluate,
                                    const RobustnessOptions& options, int threads = 1);

}  // namespace dribble
