#include "cli/animate_command.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/python_runner.h"
#include "cli/study.h"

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

// A number as the script reads it back exactly.
std::string Exact(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// The script's options taken from the study the simulation ran: the
// finger's free length and width and, in closed loop, the set-point. ""
// when they were added, else the problem (bad input).
std::string StudyArguments(const Study& study, const std::string& study_path,
                           const fs::path& folder, std::vector<std::string>* args) {
  std::error_code ec;
  const fs::path summary = folder / "summary.json";
  if (fs::is_regular_file(summary, ec)) {
    std::ifstream in(summary);
    const nlohmann::json s = nlohmann::json::parse(in, nullptr, false);
    const std::string hash =
        s.is_object() && s.contains("study_hash") && s["study_hash"].is_string()
            ? s["study_hash"].get<std::string>()
            : "";
    if (!hash.empty() && hash != study.content_hash) {
      return "--study " + study_path + ": its content (hash " + study.content_hash +
             ") is not the one simulated in " + folder.string() + " (summary.json: " + hash + ")";
    }
  }
  const ModelParams& m = study.model;
  args->push_back("--finger-length=" + Exact(m.finger.length));
  args->push_back("--finger-width=" + Exact(m.finger.width));
  if (m.controller.enabled) {
    args->push_back("--setpoint=" + Exact(m.controller.setpoint[0]) + "," +
                    Exact(m.controller.setpoint[1]));
  }
  return "";
}

// Whether `program` is an executable file in a folder of PATH.
bool OnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::istringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0) return true;
  }
  return false;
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
  const std::string extension = fs::path(out_file).extension().string();
  if (extension != ".gif" && extension != ".mp4") {
    err << "--out " << out_file << ": must end in .gif or .mp4\n";
    return kExitBadInput;
  }
  std::vector<std::string> study_args;
  if (!options.study_path.empty()) {
    StudyParseResult parsed;
    if (!LoadStudyOrReport(options.study_path, err, &parsed)) return kExitBadInput;
    const std::string problem =
        StudyArguments(parsed.study, options.study_path, folder, &study_args);
    if (!problem.empty()) {
      err << problem << "\n";
      return kExitBadInput;
    }
  }
  // Checked here, before a minute of drawing: an MP4 needs ffmpeg, which
  // dribble does not depend on (a GIF needs only Pillow).
  if (extension == ".mp4" && !OnPath("ffmpeg")) {
    err << "dribble animate: --out " << out_file
        << ": an MP4 needs ffmpeg on PATH, and there is none (write a .gif, or install "
           "ffmpeg: apt-get install ffmpeg)\n";
    return kExitComputationFailed;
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
  std::vector<std::string> argv = {python, script, "--out=" + out_file,
                                   "--frames=" + std::to_string(options.frames)};
  argv.insert(argv.end(), study_args.begin(), study_args.end());
  argv.push_back("--");
  argv.push_back(csv.string());
  const ProcessResult run = RunProcess(argv, out, err);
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
