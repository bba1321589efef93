// dribble.simulate: the simulation `dribble simulate` runs, as arrays.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "cli/orbit_command.h"
#include "cli/output_writers.h"
#include "cli/progress_reporter.h"
#include "cli/simulate_command.h"
#include "model/simulation/period_metrics.h"
#include "model/simulation/simulator.h"
#include "model/simulation/trajectory_recorder.h"
#include "python/bindings.h"
#include "python/py_study.h"

namespace dribble::python {

namespace {

// Everything a run gives, computed without the GIL.
struct SimulationRun {
  std::vector<TrajectorySample> samples;
  std::vector<EventRecord> events;
  nlohmann::json metrics = nlohmann::json::array();
  SimulationStatus status;
  int periods_completed = 0;
  double period = 0.0;
  long steps = 0;
  std::string start_note;
  bool started = false;
};

SimulationRun Run(const Study& study, std::optional<int> cycles,
                  std::function<bool()> stop_requested) {
  SimulationRun run;
  const DribbleModel model(study.model, study.initial_state.position);
  SimulationOptions options = study.simulate;
  if (cycles) options.periods = *cycles;
  TrajectoryRecorder trajectory(model, OutputInterval(study, model));
  RunWiring wiring;
  wiring.observer = &trajectory;
  wiring.stop_requested = std::move(stop_requested);
  HybridState start;
  run.period = model.period();
  run.started = SimulationStart(study, model, &start, &run.start_note);
  if (!run.started) return run;
  // The run of `dribble simulate` (cli/simulate_command.h).
  const ClosedLoopTrial simulated = SimulateStudy(model, study.solver, options, start, wiring);
  const SimulationResult& result = simulated.result;
  for (const PeriodMetrics& m : simulated.plant) {
    run.metrics.push_back(PeriodMetricsToJson(m, model.layout()));
  }
  run.samples = trajectory.samples();
  run.events = trajectory.events();
  run.status = result.status;
  run.periods_completed = result.periods_completed;
  run.steps = result.stats.steps;
  return run;
}

// One column of the samples: rows x width doubles from `get`.
template <class Get>
py::array_t<double> Column(const std::vector<TrajectorySample>& samples, int width, Get get) {
  const auto rows = static_cast<py::ssize_t>(samples.size());
  py::array_t<double> out =
      width == 1 ? py::array_t<double>(rows) : py::array_t<double>({rows, py::ssize_t{width}});
  double* data = out.mutable_data();
  for (std::size_t i = 0; i < samples.size(); ++i) get(samples[i], data + i * width);
  return out;
}

template <class V>
void Put3(const V& v, double* out) {
  for (int k = 0; k < 3; ++k) out[k] = v[k];
}

py::list Events(const std::vector<EventRecord>& events) {
  py::list out;
  for (const EventRecord& e : events) {
    py::dict d;
    d["time"] = e.t;
    d["guard"] = ToString(e.guard);
    d["direction"] = e.direction;
    d["action"] = ToString(e.action);
    d["contact"] = e.at_finger ? "finger" : "floor";
    d["mode_before"] = ToString(e.mode_before);
    d["mode_after"] = ToString(e.mode_after);
    out.append(d);
  }
  return out;
}

// The arrays of a run as attributes of a SimpleNamespace-like result.
py::object ResultObject(const SimulationRun& run) {
  const auto& s = run.samples;
  py::dict a;
  a["t"] = Column(s, 1, [](const TrajectorySample& x, double* o) { *o = x.t; });
  a["ball_position"] = Column(s, 3, [](const auto& x, double* o) { Put3(x.state.position, o); });
  a["ball_velocity"] = Column(s, 3, [](const auto& x, double* o) { Put3(x.state.velocity, o); });
  a["ball_angular_velocity"] =
      Column(s, 3, [](const auto& x, double* o) { Put3(x.state.angular_velocity, o); });
  a["hand_position"] =
      Column(s, 3, [](const auto& x, double* o) { Put3(x.state.hand.position, o); });
  a["hand_velocity"] =
      Column(s, 3, [](const auto& x, double* o) { Put3(x.state.hand.velocity, o); });
  a["finger_force"] =
      Column(s, 3, [](const auto& x, double* o) { Put3(x.contact.finger_force, o); });
  a["finger_normal_force"] =
      Column(s, 1, [](const auto& x, double* o) { *o = x.contact.finger_normal_force; });
  // The floor's force on the ball: friction in x, y and the normal force in z.
  a["floor_force"] = Column(s, 3, [](const auto& x, double* o) {
    o[0] = x.contact.floor_tangential_force.x();
    o[1] = x.contact.floor_tangential_force.y();
    o[2] = x.contact.floor_normal_force;
  });
  a["floor_normal_force"] =
      Column(s, 1, [](const auto& x, double* o) { *o = x.contact.floor_normal_force; });
  a["hand_power"] = Column(s, 1, [](const auto& x, double* o) { *o = x.contact.hand_power; });
  a["deflection"] = Column(s, 1, [](const auto& x, double* o) { *o = x.contact.deflection; });
  a["clamp_stress"] = Column(s, 1, [](const auto& x, double* o) { *o = x.clamp_stress; });
  py::list modes, at_event;
  for (const TrajectorySample& x : s) {
    modes.append(ToString(x.mode));
    at_event.append(x.at_event);
  }
  a["mode"] = modes;
  a["at_event"] = at_event;
  a["events"] = Events(run.events);
  a["metrics"] = JsonToPython(run.metrics);
  a["outcome"] = ToString(run.status.outcome);
  a["message"] = run.status.message;
  a["ok"] = run.status.ok();
  a["periods_completed"] = run.periods_completed;
  a["period"] = run.period;
  a["steps"] = run.steps;
  a["start_note"] = run.start_note;
  return py::module_::import("dribble").attr("SimulationResult")(**a);
}

py::object Simulate(const PyStudy& py_study, std::optional<int> cycles) {
  const Study& study = py_study.Checked();
  if (cycles && !(*cycles >= 1 && *cycles <= kMaxStudyPeriods)) {
    ValidationReport report;
    report.Add("cycles", "must be in [1, " + std::to_string(kMaxStudyPeriods) + "], got " +
                             std::to_string(*cycles));
    RaiseStudyError("cycles: " + report.problems()[0].message, report);
  }
  SimulationRun run;
  bool interrupted = false;
  {
    const py::gil_scoped_release release;
    // Ctrl-C ends the run within one integrator step (the project's
    // handler, as in sweep; Python's own is restored after). A signal
    // after the run's last step still counts.
    const InterruptScope interrupt_scope;
    run = Run(study, cycles, [] { return InterruptRequested(); });
    interrupted = InterruptRequested();
  }
  if (interrupted || run.status.outcome == SimulationOutcome::kInterrupted) {
    RaiseKeyboardInterrupt();
  }
  if (!run.started) throw std::runtime_error(run.start_note);
  return ResultObject(run);
}

}  // namespace

void RegisterSimulate(py::module_& m) {
  // Results are plain attribute bags (types.SimpleNamespace) with a name.
  py::exec(R"(
import types as _types
class SimulationResult(_types.SimpleNamespace):
    """dribble.simulate's result; SI units (docs/python.md).

    N samples at the study's output interval plus one at every event:
    t [s] (N,), ball_position [m], ball_velocity [m/s],
    ball_angular_velocity [rad/s], hand_position [m], hand_velocity [m/s],
    finger_force [N] (N, 3) world frame, finger_normal_force [N] (N,),
    floor_force [N] (N, 3): floor friction x, y and the normal force z,
    floor_normal_force [N] (N,), hand_power [W], deflection [m],
    clamp_stress [Pa] (N,), mode and at_event (lists of N);
    events (list of dicts time, guard, direction, action, contact,
    mode_before, mode_after), metrics (one dict per cycle, the names of
    `dribble simulate --json`), outcome (str), message, ok, periods_completed,
    period [s], steps, start_note.
    """
)",
           m.attr("__dict__"));
  m.def("simulate", &Simulate, py::arg("study"), py::arg("cycles") = py::none(),
        "Simulates `cycles` hand periods (default: the study's simulate.cycles), as "
        "`dribble simulate` does; returns a SimulationResult.");
}

}  // namespace dribble::python
