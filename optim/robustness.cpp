#include "optim/robustness.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "model/system/parameter_path.h"
#include "optim/parallel_for.h"

namespace dribble {

ValidationReport Validate(const RobustnessOptions& o, const ModelParams& base) {
  ValidationReport report;
  if (o.samples < 1) report.Add("samples", "must be >= 1, got " + std::to_string(o.samples));
  if (!(o.quantile >= 0.5 && o.quantile <= 1.0)) {
    report.Add("quantile", "must be in [0.5, 1], got " + FormatNumber(o.quantile));
  }
  for (std::size_t i = 0; i < o.spreads.size(); ++i) {
    const std::string p = "spreads[" + std::to_string(i) + "]";
    ModelParams copy = base;
    if (FindParameter(&copy, o.spreads[i].path) == nullptr) {
      report.Add(p + ".path", "unknown parameter '" + o.spreads[i].path + "'");
    }
    if (!(o.spreads[i].relative >= 0.0 && o.spreads[i].relative < 1.0)) {
      report.Add(p + ".relative", "must be in [0, 1), got " + FormatNumber(o.spreads[i].relative));
    }
  }
  return report;
}

int AdverseDirection(const std::string& m) {
  if (m == "stress_safety_factor" || m == "fatigue_safety_factor" || m == "contact_time_hand" ||
      m == "first_natural_frequency") {
    return -1;
  }
  if (m == "apex_height" || m == "contact_time_floor" || m == "finger_mass" ||
      m == "stiffness_at_contact") {
    return 0;
  }
  return +1;  // spectral radius, power, energy, forces, deflection, stress, moment
}

std::vector<ModelParams> RobustnessSamples(const ModelParams& design,
                                           const RobustnessOptions& options) {
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const std::size_t count = static_cast<std::size_t>(std::max(0, options.samples));
  std::vector<ModelParams> perturbed(count, design);
  for (ModelParams& sample : perturbed) {
    for (const ParameterSpread& spread : options.spreads) {
      double* value = FindParameter(&sample, spread.path);
      *value *= 1.0 + spread.relative * unit(rng);
    }
  }
  return perturbed;
}

RobustnessReport EvaluateRobustness(const ModelParams& design, const StartingPoint& start,
                                    const EvaluationSettings& settings,
                                    const RobustnessOptions& options, int threads) {
  // Every sample's parameters first, so that sample s is the same whichever
  // thread solves it. EvaluateDesign builds its own model, return map and
  // CVODES memory, so the samples share nothing mutable; each writes only
  // its own slot.
  const std::vector<ModelParams> perturbed = RobustnessSamples(design, options);
  std::vector<DesignEvaluation> samples(perturbed.size());
  ParallelFor(static_cast<int>(perturbed.size()), threads, [&](int s) {
    const std::size_t slot = static_cast<std::size_t>(s);
    samples[slot] = EvaluateDesign(perturbed[slot], start, settings);
  });
  return AggregateRobustness(std::move(samples), options);
}

RobustnessReport AggregateRobustness(std::vector<DesignEvaluation> samples,
                                     const RobustnessOptions& options) {
  RobustnessReport report;
  report.samples = std::move(samples);
  for (const DesignEvaluation& e : report.samples) report.failed += !e.ok();
  // Too many failures for the quantile to be meaningful: the design fails.
  const int allowed = static_cast<int>(std::floor((1.0 - options.quantile) * options.samples));
  if (report.failed > allowed) {
    report.aggregate.outcome = EvaluationOutcome::kNotRobust;
    report.aggregate.message = std::to_string(report.failed) + " of " +
                               std::to_string(options.samples) +
                               " perturbed designs have no periodic orbit";
    return report;
  }
  for (const std::string& name : DesignMetricNames()) {
    std::vector<double> values;
    for (const DesignEvaluation& e : report.samples) {
      const double v = e.Metric(name);
      if (e.ok() && std::isfinite(v)) values.push_back(v);
    }
    if (values.empty()) continue;
    std::sort(values.begin(), values.end());
    const int direction = AdverseDirection(name);
    const double q = direction == 0 ? 0.5 : (direction > 0 ? options.quantile : 1.0 - options.quantile);
    const double position = q * (values.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(std::floor(position));
    const std::size_t hi = std::min(values.size() - 1, lo + 1);
    const double value = values[lo] + (values[hi] - values[lo]) * (position - lo);
    report.aggregate.metrics.emplace_back(name, value);
  }
  return report;
}

}  // namespace dribble
