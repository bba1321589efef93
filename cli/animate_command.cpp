#include "cli/animate_command.h"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "cli/exit_codes.h"
#include "cli/python_runner.h"

#ifndef DRIBBLE_ANIMATE_SCRIPT
#error "DRIBBLE_ANIMATE_SCRIPT (path of cli/plot/dribble_animate.py) must be defined by the build"
#endif

namespace dribble {

namespace {

namespace fs = std::filesystem;

// The script's exit code for "matplotlib or Pillow cannot be imported".
constexpr int kScriptMissingModule = 3;
constexpr const char* kInstallHint =
    "install Debian's packages: apt-get install python3-matplotlib python3-pil "
    "(or point DRIBBLE_PYTHON at a Python 3 that has them)";

std::string LocateAnimateScript() {
  return LocateScript(CurrentExecutable(), "dribble_animate.py", DRIBBLE_ANIMATE_SCRIPT);
}

}  // namespace

int RunAnimate(const AnimateOptions& options, std::ostream& out, std::ostream& err) {
  std::error_code ec;
  const fs::path input(options.input);
  const fs::path csv = fs::is_directory(input, ec) ? input / "trajectory.csv" : input;
  if (options.input.empty() || !fs::is_regular_file(csv, ec)) {
    err << csv.string() << ": no such file (dribble animate reads the trajectory.csv of "
        << "dribble simulate --out DIR)\n";
    return kExitBadInput;
  }
  const fs::path folder = csv.parent_path().empty() ? fs::path(".") : csv.parent_path();
  const std::string out_file =
      options.out_file.empty() ? (folder / "animation.gif").string() : options.out_file;
  const fs::path out_folder = fs::path(out_file).parent_path();
  if (!out_folder.empty() && !fs::is_directory(out_folder, ec)) {
    err << "--out " << out_file << ": no folder " << out_folder.string() << "\n";
    return kExitBadInput;
  }
  if (fs::path(out_file).extension() != ".gif") {
    err << "--out " << out_file << ": must end in .gif\n";
    return kExitBadInput;
  }
  const std::string script = LocateAnimateScript();
  if (script.empty()) {
    err << "dribble animate: the script dribble_animate.py is missing (looked in "
           "../share/dribble/ beside the executable and "
        << DRIBBLE_ANIMATE_SCRIPT << ")\n";
    return kExitComputationFailed;
  }
  const std::string python = PythonInterpreter();
  if (::access(python.c_str(), X_OK) != 0) {
    err << "dribble animate: no Python 3 interpreter at " << python << "; " << kInstallHint << "\n";
    return kExitComputationFailed;
  }
  const ProcessResult run =
      RunProcess({python, script, "--out=" + out_file, "--frames=" + std::to_string(options.frames),
                  "--", csv.string()},
                 out, err);
  if (!run.exited()) {
    err << "dribble animate: " << python << " " << script << " did not run to its end\n";
    return kExitComputationFailed;
  }
  if (run.exit_code == kScriptMissingModule) {
    err << "dribble animate: " << python << " cannot import matplotlib or PIL; " << kInstallHint
        << "\n";
    return kExitComputationFailed;
  }
  if (run.exit_code == kExitSuccess || run.exit_code == kExitBadInput) return run.exit_code;
  return kExitComputationFailed;
}

}  // namespace dribble
