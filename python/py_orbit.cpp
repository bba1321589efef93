// dribble.find_orbit and dribble.sweep: the orbit solve of `dribble
// poincare` and the sweep of `dribble sweep`, the same calls.
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/complex.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "cli/output_writers.h"
#include "cli/progress_reporter.h"
#include "model/analysis/parameter_sweep.h"
#include "python/bindings.h"
#include "python/py_study.h"

namespace dribble::python {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

py::array_t<double> Vector(const Eigen::VectorXd& v) {
  py::array_t<double> out(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) out.mutable_at(i) = v[i];
  return out;
}

py::array_t<double> Matrix(const Eigen::MatrixXd& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) out.mutable_at(r, c) = m(r, c);
  }
  return out;
}

py::array_t<std::complex<double>> Complex(const std::vector<std::complex<double>>& values) {
  py::array_t<std::complex<double>> out(static_cast<py::ssize_t>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) out.mutable_at(i) = values[i];
  return out;
}

// The orbit's metrics with the names of `poincare --json` (its top level).
py::dict OrbitMetrics(const PeriodMetrics& metrics, const StateLayout& layout) {
  nlohmann::json json = PeriodMetricsToJson(metrics, layout);
  json.erase("cycle");
  json.erase("state_start");
  return JsonToPython(json);
}

py::list Neutral(const FloquetAnalysis& floquet) {
  py::list out;
  for (const auto& n : floquet.neutral) {
    py::dict d;
    d["multiplier"] = n.multiplier;
    d["meaning"] = n.meaning;
    d["coordinates"] = n.dominant_coordinates;
    out.append(d);
  }
  return out;
}

py::object OrbitObject(const OrbitSolution& s, const DribbleModel& model) {
  const PeriodicOrbit& orbit = s.orbit;
  py::dict a;
  a["status"] = OutcomeName(orbit);
  a["ok"] = orbit.ok();
  a["message"] = orbit.message;
  a["source"] = ToString(s.source);
  a["given_start_failure"] = s.given_start_failure;
  a["coordinates"] = s.map ? s.map->coordinate_names() : std::vector<std::string>{};
  a["section"] = s.map ? ToString(s.map->section()) : std::string();
  a["section_time"] = s.on_orbit.time;
  a["newton_iterations"] = orbit.newton_iterations;
  a["residual"] = orbit.residual;
  a["fixed_point"] = Vector(orbit.fixed_point);
  a["monodromy"] = Matrix(orbit.ok() ? orbit.monodromy : Eigen::MatrixXd());
  a["multipliers"] =
      Complex(orbit.ok() ? orbit.floquet.multipliers : std::vector<std::complex<double>>{});
  a["spectral_radius"] = orbit.ok() ? orbit.floquet.spectral_radius : kNaN;
  a["stable"] = orbit.ok() && orbit.floquet.stable;
  a["neutral"] = Neutral(orbit.floquet);
  a["metrics"] = orbit.ok() ? OrbitMetrics(orbit.metrics, model.layout()) : py::dict();
  return py::module_::import("dribble").attr("OrbitResult")(**a);
}

py::object FindOrbit(const PyStudy& py_study, const std::string& jacobian) {
  const Study& study = py_study.Checked();
  OrbitRequest request;
  request.settings = StudyOrbitSettings(study);
  if (!jacobian.empty()) request.settings.map.method = MonodromyMethodFromString(jacobian);
  request.initial = study.has_initial_state ? &study.initial_state : nullptr;
  const DribbleModel model(study.model, study.initial_state.position);
  OrbitSolution solution;
  bool interrupted = false;
  {
    const py::gil_scoped_release release;
    // Ctrl-C ends the map's simulations within a step (the project's
    // handler, as in sweep), so the search stops instead of finishing.
    const InterruptScope interrupt_scope;
    request.settings.map.stop_requested = [] { return InterruptRequested(); };
    solution = SolveOrbit(model, request);
    interrupted = InterruptRequested();
  }
  if (interrupted) RaiseKeyboardInterrupt();
  return OrbitObject(solution, model);
}

// A sweep axis whose values are `values`: a grid (evenly spaced, or evenly
// spaced in the logarithm; 1e-9 relative, as numpy's linspace/geomspace and
// SweepAxis::Value round differently by a few ulps), so that the summary
// states it as `dribble sweep` would; any other list as given (the sweep
// checks it is strictly monotone).
SweepAxis AxisOf(const std::string& path, const std::vector<double>& values) {
  if (values.empty()) throw py::value_error(path + ": values must not be empty");
  const int steps = static_cast<int>(values.size());
  for (bool log_scale : {false, true}) {
    const SweepAxis axis{path, values.front(), values.back(), steps, log_scale, {}};
    bool matches = true;
    for (int i = 0; i < steps && matches; ++i) {
      const double v = axis.Value(i);
      matches = std::abs(v - values[i]) <= 1e-9 * std::max(std::abs(v), std::abs(values[i]));
    }
    if (matches) return axis;
  }
  // Any other list is swept as given (strictly monotone: Validate says so).
  return {path, values.front(), values.back(), steps, false, values};
}

// The CSV's status column: what failed a simulation, else the orbit status.
std::string PointStatus(const SweepPoint& p) {
  return p.status == OrbitStatus::kSimulationFailed ? ToString(p.failure) : ToString(p.status);
}

py::dict PointDict(const SweepPoint& p, bool two_axes) {
  py::dict d;
  d["value"] = p.first;
  if (two_axes) d["second_value"] = p.second;
  d["status"] = PointStatus(p);
  d["ok"] = p.ok();
  d["newton_iterations"] = p.newton_iterations;
  d["spectral_radius"] = p.ok() ? p.spectral_radius : kNaN;
  d["stable"] = p.stable;
  d["multipliers"] = Complex(p.multipliers);
  d["source"] = ToString(p.source);
  d["branch_changed"] = p.branch_changed;
  d["fixed_point"] = Vector(p.ok() ? p.fixed_point : Eigen::VectorXd());
  d["section_time"] = p.ok() ? p.on_orbit.time : kNaN;
  d["message"] = p.message;
  return d;
}

py::object SweepObject(const SweepResult& r, const SweepOptions& o) {
  const bool two = o.second.has_value();
  const py::ssize_t n1 = o.first.steps, n2 = two ? o.second->steps : 1;
  std::vector<py::ssize_t> shape =
      two ? std::vector<py::ssize_t>{n2, n1} : std::vector<py::ssize_t>{n1};
  py::array_t<double> radius(shape);
  py::array_t<bool> stable(shape);
  py::list status, points;
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const SweepPoint& p = r.points[i];
    radius.mutable_data()[i] = p.ok() ? p.spectral_radius : kNaN;
    stable.mutable_data()[i] = p.stable;
    status.append(PointStatus(p));
    points.append(PointDict(p, two));
  }
  std::vector<double> first(o.first.steps), second;
  for (int i = 0; i < o.first.steps; ++i) first[i] = o.first.Value(i);
  for (int i = 0; two && i < o.second->steps; ++i) second.push_back(o.second->Value(i));
  py::list bifurcations, intervals;
  for (const Bifurcation& b : r.bifurcations) {
    py::dict d;
    d["kind"] = b.kind;
    d["value"] = b.first;
    if (two) d["second_value"] = b.second;
    d["multiplier"] = b.multiplier;
    d["stable_below"] = b.stable_below;
    bifurcations.append(d);
  }
  for (const StableInterval& s : r.stable_intervals) {
    py::dict d;
    d["from"] = s.from;
    d["to"] = s.to;
    if (two) d["second_value"] = s.second;
    intervals.append(d);
  }
  py::dict a;
  a["param"] = o.first.path;
  a["values"] = py::array_t<double>(static_cast<py::ssize_t>(first.size()), first.data());
  a["second_param"] = two ? py::object(py::str(o.second->path)) : py::none();
  a["second_values"] =
      two ? py::object(py::array_t<double>(static_cast<py::ssize_t>(second.size()), second.data()))
          : py::none();
  a["spectral_radius"] = radius;
  a["stable"] = stable;
  a["status"] =
      two ? py::object(py::module_::import("numpy").attr("array")(status).attr("reshape")(n2, n1))
          : py::object(status);
  a["points"] = points;
  a["bifurcations"] = bifurcations;
  a["stable_intervals"] = intervals;
  a["coordinates"] = r.coordinates;
  return py::module_::import("dribble").attr("SweepResult")(**a);
}

// The sweep definition: the arguments, or the study's sweep section.
SweepOptions SweepOptionsOf(const Study& study, const std::optional<std::string>& param,
                            const std::vector<double>& values, const py::object& second,
                            int threads, bool bifurcations) {
  SweepOptions options = study.sweep_settings.options;
  if (param) {
    options.first = AxisOf(*param, values);
    options.second.reset();
    if (!second.is_none()) {
      const auto pair = second.cast<std::pair<std::string, std::vector<double>>>();
      options.second = AxisOf(pair.first, pair.second);
    }
  } else if (!study.sweep_settings.present) {
    throw py::value_error("sweep: the study has no sweep section; give param and values");
  }
  if (threads > 0) options.threads = threads;
  options.locate_bifurcations = bifurcations;
  return options;
}

py::object Sweep(const PyStudy& py_study, const std::optional<std::string>& param,
                 const std::vector<double>& values, const py::object& second, int threads,
                 bool bifurcations) {
  const Study& study = py_study.Checked();
  SweepOptions options = SweepOptionsOf(study, param, values, second, threads, bifurcations);
  const ValidationReport report = Validate(options, study.model);
  if (!report.ok()) RaiseStudyError("sweep: " + report.ToString(), report);
  // The problem `dribble sweep` solves (cli/sweep_command.cpp, SweepProblemOf).
  SweepProblem problem;
  problem.base = study.model;
  problem.start = StudyStart(study);
  problem.orbit = StudyOrbitSettings(study);
  SweepResult result;
  {
    const py::gil_scoped_release release;
    // Ctrl-C stops between points, as in `dribble sweep` (the project's
    // handler, which works on any thread; Python's own is restored after).
    const InterruptScope interrupt_scope;
    options.stop_requested = [] { return InterruptRequested(); };
    result = RunSweep(problem, options);
  }
  if (result.interrupted) RaiseKeyboardInterrupt();
  return SweepObject(result, options);
}

}  // namespace

void RegisterOrbit(py::module_& m) {
  py::exec(R"(
import types as _types
class OrbitResult(_types.SimpleNamespace):
    """dribble.find_orbit's result: the period-1 orbit of `dribble poincare`.

    status ('converged', 'not_converged', 'no_orbit', 'ball_lost', ...), ok,
    message, source ('initial_state' or 'discovery'), coordinates (map
    coordinate names), fixed_point (ndarray, SI units of the coordinates),
    monodromy (n x n), multipliers (complex ndarray, largest modulus first),
    spectral_radius (NaN without an orbit), stable, neutral (list of dicts),
    metrics (dict, the names of `poincare --json`), section, section_time [s],
    newton_iterations, residual.
    """

class SweepResult(_types.SimpleNamespace):
    """dribble.sweep's result: the points of `dribble sweep`.

    values (first axis), second_values (or None); spectral_radius and stable
    as arrays of shape (len(values),), or (len(second_values), len(values))
    for two axes (row = second parameter, as sweep.csv's order); NaN where a
    point has no orbit; status (list, or array of the same shape); points
    (one dict per point, row-major), bifurcations, stable_intervals,
    coordinates.
    """
)",
           m.attr("__dict__"));
  m.def("find_orbit", &FindOrbit, py::arg("study"), py::arg("jacobian") = "",
        "The period-1 orbit and its Floquet multipliers, as `dribble poincare` finds them "
        "(jacobian: '' = the study's poincare.jacobian, 'sensitivity' or 'fd').");
  m.def(
      "sweep", &Sweep, py::arg("study"), py::arg("param") = py::none(),
      py::arg("values") = std::vector<double>{}, py::arg("second") = py::none(),
      py::arg("threads") = 0, py::arg("bifurcations") = true,
      "The periodic orbit at every value of `param` (any strictly monotone list, "
      "continuing along it), and with second=(param2, values2) over a 2-D grid; without param the "
      "study's sweep section. Ctrl-C stops between points (KeyboardInterrupt).");
}

}  // namespace dribble::python
