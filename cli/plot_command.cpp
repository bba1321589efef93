#include "cli/plot_command.h"

#include <unistd.h>

#include <filesystem>
#include <system_error>
#include <vector>

#include "cli/exit_codes.h"
#include "cli/output_directory.h"
#include "cli/python_runner.h"
#include "cli/store_command.h"

#ifndef DRIBBLE_PLOT_SCRIPT
#error "DRIBBLE_PLOT_SCRIPT (path of cli/plot/dribble_plot.py) must be defined by the build"
#endif

namespace dribble {

namespace {

namespace fs = std::filesystem;

// The script's exit codes (cli/plot/dribble_plot.py): 0, 1 and 2 mean what
// ours mean; 3 is its own, "matplotlib or numpy cannot be imported".
constexpr int kScriptMissingMatplotlib = 3;

constexpr const char* kInstallHint =
    "install Debian's package: apt-get install python3-matplotlib "
    "(or point DRIBBLE_PYTHON at a Python 3 that has matplotlib and numpy)";

}  // namespace

std::string DefaultPlotDir(const std::string& input) {
  std::error_code ec;
  const fs::path p(input);
  if (fs::is_directory(p, ec)) return (p / "plots").string();
  const fs::path parent = p.parent_path();
  return ((parent.empty() ? fs::path(".") : parent) / "plots").string();
}

std::string LocatePlotScript(const std::string& executable, const std::string& build_tree_script) {
  return LocateScript(executable, "dribble_plot.py", build_tree_script);
}

int RunPlot(const PlotOptions& options, std::ostream& out, std::ostream& err) {
  std::error_code ec;
  if (options.input.empty() || !fs::exists(options.input, ec)) {
    err << options.input << ": no such file or folder\n";
    return kExitBadInput;
  }
  // A study store: its optimisation history, by a script of its own.
  if (IsStoreInput(options.input)) return RunStorePlot(options, out, err);
  const std::string out_dir =
      options.out_dir.empty() ? DefaultPlotDir(options.input) : options.out_dir;
  if (!CheckOutputDirectory("--out", out_dir, err)) return kExitBadInput;
  const std::string executable = CurrentExecutable();
  const std::string script = LocatePlotScript(executable, DRIBBLE_PLOT_SCRIPT);
  if (script.empty()) {
    err << "dribble plot: the plotting script dribble_plot.py is missing (looked in "
        << fs::path(executable).parent_path().string() << "/../share/dribble/ and "
        << DRIBBLE_PLOT_SCRIPT << ")\n";
    return kExitComputationFailed;
  }
  const std::string python = PythonInterpreter();
  // Checked before the spawn so the message can say which interpreter and
  // what to install, rather than a bare errno.
  if (::access(python.c_str(), X_OK) != 0) {
    err << "dribble plot: no Python 3 interpreter at " << python << "; " << kInstallHint << "\n";
    return kExitComputationFailed;
  }
  // "--out=DIR" and "--" before the input: a path that begins with a dash
  // ("-h") reaches the script as a path, never as an option.
  const ProcessResult run =
      RunProcess({python, script, "--out=" + out_dir, "--", options.input}, out, err);
  if (!run.started) {
    const std::string why = std::error_code(run.spawn_error, std::generic_category()).message();
    err << "dribble plot: cannot run " << python << " (" << why << "); " << kInstallHint << "\n";
    return kExitComputationFailed;
  }
  if (!run.exited()) {
    err << "dribble plot: " << python << " " << script << " ended by signal " << run.signal << "\n";
    return kExitComputationFailed;
  }
  if (run.exit_code == kScriptMissingMatplotlib) {
    err << "dribble plot: " << python << " cannot import matplotlib; " << kInstallHint << "\n";
    return kExitComputationFailed;
  }
  if (run.exit_code == kExitSuccess || run.exit_code == kExitBadInput) return run.exit_code;
  return kExitComputationFailed;
}

}  // namespace dribble
