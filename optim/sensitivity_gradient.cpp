#include "optim/sensitivity_gradient.h"

#include <cmath>
#include <memory>
#include <stdexcept>

#include "model/analysis/floquet.h"
#include "model/analysis/periodic_orbit.h"
#include "model/system/parameter_family.h"

namespace dribble {

namespace {

// One period of `params` from y (map coordinates on the section of
// `section`, whose state supplies the other entries) with its monodromy and
// metrics, described as EvaluateDesign describes an orbit.
DesignEvaluation EvaluatePeriodFrom(const ModelParams& params, const Eigen::VectorXd& y,
                                    const StartingPoint& start, const SectionState& section,
                                    const EvaluationSettings& settings) {
  DesignEvaluation out;
  out.metrics = FingerMetrics(params.finger);
  const DribbleModel model(params, start.state.position);
  ReturnMapOptions map_options = settings.map;
  map_options.section_time = section.time;
  ReturnMap map(model, settings.solver, map_options, section.state);
  const MapEvaluation eval = map.Evaluate(y, MapOutputs::MonodromyAndMetrics());
  if (!eval.ok()) {
    out.outcome = OutcomeOf(eval.status.outcome);
    out.message = eval.status.message;
    return out;
  }
  PeriodicOrbit orbit;
  orbit.status = OrbitStatus::kConverged;
  orbit.fixed_point = y;
  orbit.monodromy = eval.monodromy;
  orbit.metrics = eval.metrics;
  orbit.floquet =
      AnalyseMonodromy(eval.monodromy, map.coordinate_names(), settings.orbit.neutral_tolerance);
  AppendOrbitMetrics(params.finger, orbit, &out.metrics);
  out.on_orbit = {section.time, map.Expand(y)};
  return out;
}

}  // namespace

TangentEvaluations EvaluateAlongOrbitTangent(const DesignParamsAt& params_at,
                                             const DesignEvaluation& centre, int variables,
                                             const std::vector<double>& step_plus,
                                             const std::vector<double>& step_minus,
                                             const StartingPoint& start,
                                             const EvaluationSettings& settings) {
  TangentEvaluations out;
  if (!centre.ok()) {
    out.message = "the design's own evaluation failed: " + centre.message;
    return out;
  }
  const ModelParams params = params_at(0, 0.0);
  std::vector<ModelParams> plus, minus;
  std::vector<double> half_span(variables, kParameterDirectionHalfSpan);
  for (int j = 0; j < variables; ++j) {
    plus.push_back(params_at(j, kParameterDirectionHalfSpan));
    minus.push_back(params_at(j, -kParameterDirectionHalfSpan));
  }
  try {
    const DribbleModel model(params, start.state.position);
    const ParameterFamily family(model, plus, minus, half_span);
    // The centre's orbit, or (replayed from a store without it) solved again.
    SectionState section = centre.on_orbit;
    if (section.state.empty()) {
      const OrbitSolution again = SolveDesignOrbit(model, start, settings);
      if (!again.ok()) {
        out.message = "the orbit could not be solved again: " + again.orbit.message;
        return out;
      }
      section = again.on_orbit;
    }
    ReturnMapOptions map_options = settings.map;
    map_options.section_time = section.time;
    map_options.method = MonodromyMethod::kSensitivity;
    ReturnMap map(model, settings.solver, map_options, section.state);
    const Eigen::VectorXd y = map.StartPoint();
    const MapEvaluation eval = map.EvaluateWithParameters(y, family);
    if (!eval.ok()) {
      out.message = "parameter sensitivities: " + eval.status.message;
      return out;
    }
    const Eigen::MatrixXd tangent =
        OrbitParameterTangent(map, eval.monodromy, eval.parameter_jacobian, settings.orbit);
    for (int j = 0; j < variables; ++j) {
      for (int side : {+1, -1}) {
        const double step = side > 0 ? step_plus[j] : step_minus[j];
        DesignEvaluation e = step == 0.0 ? centre
                                         : EvaluatePeriodFrom(params_at(j, side * step),
                                                              y + side * step * tangent.col(j),
                                                              start, section, settings);
        if (!e.ok()) {
          out.message = "variable " + std::to_string(j) + ", step " + std::to_string(side * step) +
                        ": " + e.message;
          return out;
        }
        (side > 0 ? out.plus : out.minus).push_back(std::move(e));
      }
    }
  } catch (const InvalidParameters& e) {
    out.message = e.what();
    return out;
  } catch (const IntegratorError& e) {
    out.message = e.what();
    return out;
  }
  out.ok = true;
  return out;
}

}  // namespace dribble
