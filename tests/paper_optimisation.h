#pragma once
/// The default study's optimisation problem (studies/default.json's
/// optimize section) built in code, for the optimisation tests.
#include <cmath>
#include <limits>
#include <vector>

#include "optim/design_problem.h"
#include "test_support.h"

namespace dribble::testing {

// The default study's optimisation (3 variables, 4 metric constraints).
struct PaperOptimisation {
  ModelParams base = PaperModel(1);
  EvaluationSettings settings;
  std::vector<DesignVariable> variables = {
      {"width", "model.finger.width", 0.010, 0.060, false, std::nan("")},
      {"thickness", "model.finger.thickness", 1.0e-3, 3.0e-3, true, std::nan("")},
      {"contact_position", "model.finger.contact_position", 0.08, 0.165, false, std::nan("")}};
  ObjectiveSpec spec;
  PaperOptimisation() {
    spec.terms = {{"peak_power", 1.0, 100.0, false}, {"contact_time_hand", 1.0, 0.01, true}};
    auto bound = [](const char* metric, double lower, double upper, double scale) {
      MetricConstraint c;
      c.metric = metric;
      c.lower = lower;
      c.upper = upper;
      c.scale = scale;
      return c;
    };
    const double inf = std::numeric_limits<double>::infinity();
    spec.constraints = {
        bound("stress_safety_factor", 1.5, inf, 0.1), bound("deflection_ratio", -inf, 0.15, 0.01),
        bound("spectral_radius", -inf, 0.9, 0.05), bound("apex_height", 0.75, 0.95, 0.05)};
  }
  DesignProblem Problem(StudyStore* store = nullptr) const {
    return DesignProblem(base, PaperInitialState(), settings, DesignSpace(variables, base), spec,
                         {store});
  }
};

}  // namespace dribble::testing
