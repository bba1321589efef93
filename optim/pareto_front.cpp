#include "optim/pareto_front.h"

#include <algorithm>
#include <cmath>

#include "optim/metric_table.h"

namespace dribble {

ValidationReport Validate(const ParetoOptions& o) {
  ValidationReport report;
  if (o.metrics.size() < 2 || o.metrics.size() > 3) {
    report.Add("optimize.pareto.metrics",
               "needs 2 or 3 metrics, got " + std::to_string(o.metrics.size()));
  }
  if (o.levels < 2)
    report.Add("optimize.pareto.levels", "must be >= 2, got " + std::to_string(o.levels));
  for (std::size_t i = 0; i < o.metrics.size(); ++i) {
    if (FindMetric(o.metrics[i].metric) == nullptr) {
      report.Add("optimize.pareto.metrics[" + std::to_string(i) + "].metric",
                 "unknown metric '" + o.metrics[i].metric + "'");
    }
    report.RequirePositive("optimize.pareto.metrics[" + std::to_string(i) + "].scale",
                           o.metrics[i].scale);
  }
  return report;
}

namespace {

// Value in "smaller is better" form.
double Oriented(const ParetoMetric& m, double v) { return m.maximize ? -v : v; }

bool Dominates(const ParetoPoint& a, const ParetoPoint& b, const std::vector<ParetoMetric>& m) {
  bool strictly = false;
  for (std::size_t i = 0; i < m.size(); ++i) {
    const double va = Oriented(m[i], a.values[i]), vb = Oriented(m[i], b.values[i]);
    if (va > vb) return false;
    if (va < vb) strictly = true;
  }
  return strictly;
}

}  // namespace

int ParetoRuns(const ParetoOptions& options) {
  int grid = 1;
  for (std::size_t i = 1; i < options.metrics.size(); ++i) grid *= std::max(1, options.levels - 1);
  return static_cast<int>(options.metrics.size()) + grid;
}

ParetoFront ComputeParetoFront(const ProblemFactory& make_problem, const ObjectiveSpec& base,
                               const ParetoOptions& options, const OptimizerOptions& optimizer,
                               double solver_rtol, int threads) {
  const ValidationReport report = Validate(options);
  if (!report.ok()) throw InvalidParameters(report);
  ParetoFront front;
  const auto& metrics = options.metrics;
  const std::size_t k = metrics.size();
  int run = 0;
  auto solve = [&](const ObjectiveSpec& spec) {
    DesignProblem problem = make_problem(spec, run++);
    front.names = problem.space().names();
    const OptimizationResult r =
        Optimize(problem, optimizer, solver_rtol, threads, ParetoRuns(options));
    front.evaluations += r.evaluations;
    if (r.feasible) {
      ParetoPoint p;
      p.design = r.design;
      p.evaluation = r.evaluation;
      for (const auto& m : metrics) p.values.push_back(r.evaluation.Metric(m.metric));
      front.points.push_back(p);
    }
    return r;
  };
  auto single = [&](const ParetoMetric& m) {
    ObjectiveSpec spec = base;
    spec.terms = {{m.metric, 1.0, m.scale, m.maximize}};
    return spec;
  };
  // Anchors: each metric's own optimum bounds the range of the others.
  std::vector<double> best(k, NAN), worst(k, NAN);
  for (std::size_t i = 0; i < k; ++i) {
    const OptimizationResult r = solve(single(metrics[i]));
    if (!r.feasible) continue;
    best[i] = r.evaluation.Metric(metrics[i].metric);
    if (i == 0) {
      // The bounded metrics' values at the first metric's optimum are their
      // worst on the front.
      for (std::size_t j = 1; j < k; ++j) worst[j] = r.evaluation.Metric(metrics[j].metric);
    }
  }
  // Epsilon levels strictly between the anchors, on a grid for 3 metrics.
  std::vector<std::vector<double>> grids(k);
  for (std::size_t i = 1; i < k; ++i) {
    if (!std::isfinite(best[i]) || !std::isfinite(worst[i])) continue;
    for (int l = 1; l < options.levels; ++l) {
      grids[i].push_back(worst[i] + (best[i] - worst[i]) * l / options.levels);
    }
  }
  auto with_bounds = [&](const std::vector<double>& eps) {
    ObjectiveSpec spec = single(metrics[0]);
    for (std::size_t i = 1; i < k; ++i) {
      MetricConstraint c;
      c.metric = metrics[i].metric;
      c.scale = metrics[i].scale;
      (metrics[i].maximize ? c.lower : c.upper) = eps[i];
      spec.constraints.push_back(c);
    }
    return spec;
  };
  if (k == 2) {
    for (double e : grids[1]) solve(with_bounds({0.0, e}));
  } else {
    for (double e1 : grids[1]) {
      for (double e2 : grids[2]) solve(with_bounds({0.0, e1, e2}));
    }
  }
  for (auto& p : front.points) {
    for (const auto& q : front.points) {
      if (&p != &q && Dominates(q, p, metrics)) {
        p.dominated = true;
        break;
      }
    }
  }
  return front;
}

}  // namespace dribble
