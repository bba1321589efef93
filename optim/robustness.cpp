#include "optim/robustness.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "model/system/parameter_path.h"
#include "optim/metric_table.h"
#include "optim/parallel_for.h"

namespace dribble {

ValidationReport Validate(const RobustnessOptions& o, const ModelParams& base) {
  ValidationReport report;
  if (o.samples < 1) report.Add("samples", "must be >= 1, got " + std::to_string(o.samples));
  if (!(o.quantile >= 0.5 && o.quantile <= 1.0)) {
    report.Add("quantile", "must be in [0.5, 1], got " + FormatNumber(o.quantile));
  }
  if (o.sensor_noise.enabled) {
    if (!base.controller.enabled) {
      report.Add("sensor_noise", "needs the closed loop (model.controller.enabled true)");
    }
    if (o.sensor_noise.force) {
      report.RequireInRange("sensor_noise.force", *o.sensor_noise.force, {0.0, 1e3, "N"});
    }
    if (o.sensor_noise.torque) {
      report.RequireInRange("sensor_noise.torque", *o.sensor_noise.torque, {0.0, 1e2, "N m"});
    }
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

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool LostTheBall(const DesignEvaluation& e) { return e.Metric("ball_lost") == 1.0; }

// The samples' values of `metric` (a closed-loop metric a trial lacks as the
// worst), at the quantile on its adverse side; NaN when no sample has one.
double AdverseQuantile(const std::vector<DesignEvaluation>& samples, const MetricInfo& metric,
                       double quantile) {
  const int direction = static_cast<int>(metric.adverse);
  std::vector<double> values;
  for (const DesignEvaluation& e : samples) {
    if (!e.ok()) continue;
    const double v = e.Metric(metric.name);
    if (std::isfinite(v)) {
      values.push_back(v);
    } else if (metric.source == MetricSource::kClosedLoop && direction != 0) {
      // A trial without it never got there (a lost ball has no steady
      // state, a run that ends above 1 mm no cycles_to_1mm): the worst.
      values.push_back(direction * kInf);
    }
  }
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double q = direction == 0 ? 0.5 : (direction > 0 ? quantile : 1.0 - quantile);
  const double position = q * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(position));
  const std::size_t hi = std::min(values.size() - 1, lo + 1);
  if (position == static_cast<double>(lo)) return values[lo];
  // Between an infinite and a finite value: the adverse one.
  if (!std::isfinite(values[lo]) || !std::isfinite(values[hi])) {
    return direction > 0 ? values[hi] : values[lo];
  }
  return values[lo] + (values[hi] - values[lo]) * (position - static_cast<double>(lo));
}

// The share of the samples that did not keep the ball: lost, or failed (a
// trial that fails has not shown it keeps the ball); NaN when no sample is
// a closed-loop trial.
double LostFraction(const std::vector<DesignEvaluation>& samples) {
  int trials = 0, failed = 0, lost = 0;
  for (const DesignEvaluation& e : samples) {
    if (!e.ok()) {
      ++failed;
      continue;
    }
    if (!std::isfinite(e.Metric("ball_lost"))) continue;
    ++trials;
    lost += LostTheBall(e);
  }
  if (trials == 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(lost + failed) / static_cast<double>(trials + failed);
}

}  // namespace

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
    // After the spreads, so that a study without noise draws as before.
    if (options.sensor_noise.enabled) {
      WristSensorParams& sensor = sample.controller.sensor;
      sensor.seed = rng();
      sensor.force_noise = options.sensor_noise.force.value_or(sensor.force_noise);
      sensor.torque_noise = options.sensor_noise.torque.value_or(sensor.torque_noise);
    }
  }
  return perturbed;
}

SampleEvaluator OrbitSampleEvaluator(const StartingPoint& start,
                                     const EvaluationSettings& settings) {
  return [start, settings](const ModelParams& p) { return EvaluateDesign(p, start, settings); };
}

RobustnessReport EvaluateRobustness(const ModelParams& design, const SampleEvaluator& evaluate,
                                    const RobustnessOptions& options, int threads) {
  // Every sample's parameters first, so that sample s is the same whichever
  // thread solves it. The evaluator builds its own model, return map and
  // integrator memory, so the samples share nothing mutable; each writes
  // only its own slot.
  const std::vector<ModelParams> perturbed = RobustnessSamples(design, options);
  std::vector<DesignEvaluation> samples(perturbed.size());
  ParallelFor(static_cast<int>(perturbed.size()), threads, [&](int s) {
    const std::size_t slot = static_cast<std::size_t>(s);
    samples[slot] = evaluate(perturbed[slot]);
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
                               " perturbed designs failed (no periodic orbit, or a failed trial)";
    return report;
  }
  for (const MetricInfo& metric : MetricTable()) {
    const double value = AdverseQuantile(report.samples, metric, options.quantile);
    if (std::isfinite(value)) report.aggregate.metrics.emplace_back(metric.name, value);
  }
  const double lost = LostFraction(report.samples);
  if (std::isfinite(lost)) report.aggregate.metrics.emplace_back("ball_lost_fraction", lost);
  return report;
}

}  // namespace dribble
