// dribble.optimize and dribble.export: `dribble optimize` and `dribble
// export` themselves (RunOptimize, RunExport), their JSON as Python objects.
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include <pybind11/stl.h>

#include "cli/exit_codes.h"
#include "cli/export_command.h"
#include "cli/optimize_command.h"
#include "cli/progress_reporter.h"
#include "python/bindings.h"
#include "python/py_study.h"

namespace dribble::python {

namespace {

namespace fs = std::filesystem;

// A folder of its own under the temporary folder, removed with the object:
// where a study without a file of its own is written for RunOptimize.
class ScratchFolder {
 public:
  ScratchFolder() {
    std::string pattern = (fs::temp_directory_path() / "dribble_python_XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("cannot create a folder in " + fs::temp_directory_path().string());
    }
    path_ = pattern;
  }
  ~ScratchFolder() {
    std::error_code ignored;  // a folder left behind is harmless
    fs::remove_all(path_, ignored);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The study file RunOptimize reads: the study's own file when it is exactly
// its content, else the document written beside the results (so that
// `dribble export` finds it from optimization_result.json), or into
// `scratch` without an output folder.
std::string StudyFileFor(const PyStudy& study, const std::string& out,
                         std::unique_ptr<ScratchFolder>* scratch) {
  if (!study.file().empty()) return study.file();
  std::string folder = out;
  if (folder.empty()) {
    *scratch = std::make_unique<ScratchFolder>();
    folder = (*scratch)->path();
  }
  fs::create_directories(folder);
  const std::string path = (fs::path(folder) / "study.json").string();
  WriteStudyFile(study, path);
  return path;
}

// The Python progress callback, called from the optimiser's threads with
// the GIL taken. An exception it raises stops the optimisation the way
// Ctrl-C does, and is raised again when RunOptimize returns.
class ProgressCallback {
 public:
  // Made and destroyed with the GIL held (Optimize holds it then).
  explicit ProgressCallback(py::object callable) : callable_(std::move(callable)) {}
  ProgressCallback(const ProgressCallback&) = delete;
  ProgressCallback& operator=(const ProgressCallback&) = delete;

  void operator()(long evaluations, double best) {
    const py::gil_scoped_acquire acquire;
    if (error_) return;
    try {
      callable_(evaluations, best);
    } catch (py::error_already_set& e) {
      error_ = std::make_unique<py::error_already_set>(std::move(e));
      RequestInterrupt(SIGINT);
    }
  }
  // Raises the callback's exception, if it raised one. Needs the GIL.
  void RaiseIfFailed() {
    if (!error_) return;
    const std::unique_ptr<py::error_already_set> error = std::move(error_);
    error->restore();
    throw py::error_already_set();
  }

 private:
  py::object callable_;
  std::unique_ptr<py::error_already_set> error_;
};

struct CommandRun {
  int code = 0;
  std::string out, err;
};

py::object OptimizeObject(const CommandRun& run, const std::string& result_path) {
  const nlohmann::json result = nlohmann::json::parse(run.out);
  py::dict a;
  for (const char* key :
       {"design", "metrics", "constraints", "feasible", "objective", "termination", "message",
        "evaluations", "replayed", "failed_evaluations", "material", "study_hash", "backend"}) {
    a[key] = JsonToPython(result.value(key, nlohmann::json()));
  }
  a["result"] = JsonToPython(result);
  a["result_path"] =
      result_path.empty() ? py::object(py::none()) : py::object(py::str(result_path));
  a["log"] = run.err;
  return py::module_::import("dribble").attr("OptimizeResult")(**a);
}

// A command's exit code as Python: bad input is StudyError, Ctrl-C
// KeyboardInterrupt, anything else without a result RuntimeError.
void RaiseForCode(const CommandRun& run, const std::string& what) {
  if (run.code == kExitBadInput) RaiseStudyError(what + ": " + run.err, ValidationReport());
  if (run.code == kExitInterrupted || run.code == 143) RaiseKeyboardInterrupt();
  throw std::runtime_error(what + " failed (exit " + std::to_string(run.code) + "): " + run.err);
}

py::object Optimize(const PyStudy& study, const std::string& store, const py::object& progress,
                    const std::string& out, int threads) {
  study.Checked();
  std::unique_ptr<ScratchFolder> scratch;
  OptimizeCommandOptions options;
  options.study_path = StudyFileFor(study, out, &scratch);
  options.store_path = store;
  options.out_dir = out;
  options.json = true;
  options.progress = false;  // the caller's callback, not lines on stderr
  options.threads = threads;
  std::optional<ProgressCallback> callback;
  if (!progress.is_none()) {
    callback.emplace(progress);
    options.on_progress = [&callback](long evaluations, double best) {
      (*callback)(evaluations, best);
    };
  }
  CommandRun run;
  {
    const py::gil_scoped_release release;
    std::ostringstream out_text, err_text;
    run.code = RunOptimize(options, out_text, err_text);  // Ctrl-C: its InterruptScope
    run.out = out_text.str();
    run.err = err_text.str();
  }
  if (callback) callback->RaiseIfFailed();
  // 0 feasible, 1 infeasible (with a result) or a store error (without).
  if (run.code > kExitComputationFailed || run.out.empty()) RaiseForCode(run, "optimize");
  const std::string result_path =
      out.empty() ? "" : (fs::path(out) / "optimization_result.json").string();
  return OptimizeObject(run, result_path);
}

// The export's finger.json with the files written; the result file is a
// path or an OptimizeResult written with out=.
py::object Export(const py::object& result, const std::string& formats, const std::string& out,
                  const std::string& gauges, double clamp_length) {
  ExportCommandOptions options;
  if (py::hasattr(result, "result_path")) {
    if (result.attr("result_path").is_none()) {
      throw py::value_error("export: the OptimizeResult has no result file (optimize(out=...))");
    }
    options.result_path = result.attr("result_path").cast<std::string>();
  } else {
    options.result_path = PathArgument(result);
  }
  options.formats = formats;
  options.out_dir = out;
  options.gauges_mm = gauges;
  options.clamp_length = clamp_length;
  CommandRun run;
  {
    const py::gil_scoped_release release;
    std::ostringstream out_text, err_text;
    run.code = RunExport(options, out_text, err_text);
    run.out = out_text.str();
    run.err = err_text.str();
  }
  const fs::path folder = out.empty() ? fs::path(options.result_path).parent_path() : fs::path(out);
  const fs::path finger = folder / "finger.json";
  if (run.code == kExitBadInput || !fs::exists(finger)) RaiseForCode(run, "export");
  std::ifstream file(finger);
  py::dict d = JsonToPython(nlohmann::json::parse(file));
  py::list files;
  std::istringstream lines(run.out);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("wrote ", 0) == 0) files.append(line.substr(6));
  }
  d["files"] = files;
  d["report"] = run.out;
  return std::move(d);
}

}  // namespace

void RegisterOptimize(py::module_& m) {
  py::exec(R"(
import types as _types
class OptimizeResult(_types.SimpleNamespace):
    """dribble.optimize's result: `dribble optimize --json`.

    design (dict variable -> value, SI), metrics (dict), constraints (list of
    dicts constraint, metric, value, bound, active, satisfied), feasible,
    objective (None without a successful evaluation), termination, message,
    evaluations, replayed, failed_evaluations, material, study_hash, backend,
    result (the whole optimization_result document), result_path (the file
    written with out=, else None), log (what the command wrote on stderr).
    """
)",
           m.attr("__dict__"));
  m.def(
      "optimize",
      [](const PyStudy& study, const py::object& store, const py::object& progress,
         const py::object& out, int threads) {
        return Optimize(study, PathArgument(store), progress, PathArgument(out), threads);
      },
      py::arg("study"), py::arg("store") = py::none(), py::arg("progress") = py::none(),
      py::arg("out") = py::none(), py::arg("threads") = 1,
      "Optimises the study's optimize section as `dribble optimize` does. store: the "
      "SQLite journal (--store); progress: callable(evaluations: int, best: float), best "
      "NaN before a successful evaluation; out: folder for optimization_result.json and "
      "optimized_study.json (--out). Ctrl-C stops it (KeyboardInterrupt).");
  m.def(
      "export",
      [](const py::object& result, const std::string& formats, const py::object& out,
         const std::optional<std::string>& gauges, double clamp_length) {
        return Export(result, formats, PathArgument(out), gauges.value_or(""), clamp_length);
      },
      py::arg("result"), py::arg("formats") = "json,csv,svg,dxf,stl", py::arg("out") = py::none(),
      py::arg("gauges") = py::none(), py::arg("clamp_length") = 0.03,
      "The optimum as a stock part, as `dribble export` makes it, from an "
      "optimization_result.json path or an OptimizeResult written with out=. Returns "
      "finger.json as a dict, with 'files' (written) and 'report' (the text output).");
}

}  // namespace dribble::python
