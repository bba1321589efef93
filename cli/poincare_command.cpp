#include "cli/poincare_command.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/model_warnings.h"
#include "cli/multiplier_output.h"
#include "cli/output_writers.h"
#include "cli/progress_reporter.h"
#include "cli/study.h"
#include "model/analysis/error_evolution.h"
#include "model/analysis/floquet.h"
#include "model/analysis/periodic_orbit.h"

namespace dribble {

namespace {

// Perturbation vector from "name=value" pairs; problems name the option.
bool BuildPerturbation(const std::vector<std::pair<std::string, double>>& pairs,
                       const std::vector<std::string>& names, Eigen::VectorXd* delta,
                       std::string* problem) {
  *delta = Eigen::VectorXd::Zero(names.size());
  for (const auto& [name, value] : pairs) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      *problem = "unknown map coordinate '" + name + "' (expected one of: " + list + ")";
      return false;
    }
    (*delta)[it - names.begin()] = value;
  }
  return true;
}

// ComputeErrorEvolution measures the envelope's contraction between the
// middle and the end of the run, from 12 periods on
// (model/analysis/error_evolution.h); below that it reports 0.
constexpr int kMinErrorEvolutionPeriods = 12;

// Whether the error evolution measured a contraction, and the line saying so.
bool ErrorEvolutionMeasured(const ErrorEvolution& e, int periods) {
  return e.status.ok() && periods >= kMinErrorEvolutionPeriods &&
         static_cast<int>(e.errors.size()) == periods + 1 && std::isfinite(e.observed_ratio) &&
         e.observed_ratio > 0.0;
}

void PrintErrorEvolution(const ErrorEvolution& e, int periods, double spectral_radius,
                         std::ostream& out) {
  if (!e.status.ok()) {
    out << "error evolution FAILED after " << (e.errors.empty() ? 0 : e.errors.size() - 1) << " of "
        << periods << " periods: " << ToString(e.status.outcome) << " (" << e.status.message
        << "); no contraction measured\n";
  } else if (!ErrorEvolutionMeasured(e, periods)) {
    out << "error evolution over " << periods << " periods: too short to measure a contraction "
        << "(needs >= " << kMinErrorEvolutionPeriods << "; spectral radius predicts "
        << FormatNumber(spectral_radius) << ")\n";
  } else {
    out << "error evolution over " << periods << " periods: observed contraction "
        << FormatNumber(e.observed_ratio) << " per period (spectral radius predicts "
        << FormatNumber(spectral_radius) << ")\n";
  }
}

// Progress of the finite-difference monodromies on stderr, one stage per
// monodromy ("fd monodromy 2 (periods): 58/114 (...)"): the
// closed loop's monodromy is always by differences, 2 x 57 periods in
// 3-DoF and 2 x 70 in 6-DoF, and Newton may need more than one.
class MonodromyProgress {
 public:
  // Only the process's own stderr can be a terminal (a test's stream is not).
  explicit MonodromyProgress(std::ostream& err)
      : err_(err), terminal_(&err == &std::cerr && StderrIsTerminal()) {}
  void Column(int done, int total) {
    if (done == 1 || !reporter_) {
      ++count_;
      reporter_ = std::make_unique<ProgressReporter>(
          err_, "fd monodromy " + std::to_string(count_) + " (periods)", 2L * total, terminal_);
    }
    reporter_->Update(2L * done);
    if (done == total) Close(true);
  }
  // Ends a monodromy's line; one that failed midway ends as not done.
  void Close(bool completed = false) {
    if (reporter_) reporter_->Finish("", completed);
    reporter_.reset();
  }

 private:
  std::ostream& err_;
  bool terminal_;
  std::unique_ptr<ProgressReporter> reporter_;
  int count_ = 0;
};

// The command line's --jacobian, --cycles and --perturb over the study's
// poincare section; false (and the reason on `err`) for bad input.
bool ApplyOptions(const PoincareCommandOptions& options, PoincareSettings* settings,
                  std::vector<std::pair<std::string, double>>* perturbation, std::ostream& err) {
  if (!options.jacobian.empty()) {
    try {
      settings->map.method = MonodromyMethodFromString(options.jacobian);
    } catch (const std::invalid_argument& e) {
      err << "--jacobian: " << e.what() << "\n";
      return false;
    }
  }
  if (options.cycles < 0) {
    err << "--cycles: must be >= 1, got " << options.cycles << "\n";
    return false;
  }
  if (options.cycles > 0) settings->error_evolution_periods = options.cycles;
  *perturbation = settings->perturbation;
  if (!options.perturb.empty()) {
    perturbation->clear();
    for (const std::string& text : options.perturb) {
      const auto eq = text.find('=');
      char* end = nullptr;
      const double value = eq == std::string::npos ? 0.0 : std::strtod(text.c_str() + eq + 1, &end);
      if (eq == std::string::npos || end == text.c_str() + eq + 1 || *end != '\0') {
        err << "--perturb: expected NAME=VALUE, got '" << text << "'\n";
        return false;
      }
      if (!kPerturbationRange.Contains(value)) {
        err << "--perturb " << text << ": must be in " << kPerturbationRange.ToString()
            << " (a small perturbation, in the coordinate's SI unit), got " << FormatNumber(value)
            << "\n";
        return false;
      }
      perturbation->emplace_back(text.substr(0, eq), value);
    }
  }
  if (perturbation->empty()) {
    // The touch-down section fixes ball_z (d_H = 0): perturb the velocity.
    if (settings->map.section == PoincareSection::kTouchdown) {
      perturbation->emplace_back("ball_vz", 1e-2);
    } else {
      perturbation->emplace_back("ball_z", 1e-3);
    }
  }
  return true;
}

// The error-evolution perturbation as a map vector; false (and why on
// `err`) when it names no coordinate of the map or moves none.
bool PerturbationVector(const std::vector<std::pair<std::string, double>>& perturbation,
                        const ReturnMap& map, Eigen::VectorXd* delta, std::ostream& err) {
  std::string problem;
  if (!BuildPerturbation(perturbation, map.coordinate_names(), delta, &problem)) {
    err << "poincare.perturbation / --perturb: " << problem << "\n";
    return false;
  }
  if (delta->isZero(0.0)) {
    err << "poincare.perturbation / --perturb: must move at least one coordinate, got all zero\n";
    return false;
  }
  return true;
}

// The converged orbit's monodromy, multipliers, neutral directions and
// metrics (with the names of docs/model.md section 7, at the top level).
void AddStabilityJson(const PeriodicOrbit& orbit, const DribbleModel& model,
                      nlohmann::json* result) {
  nlohmann::json monodromy = nlohmann::json::array();
  for (int r = 0; r < orbit.monodromy.rows(); ++r) {
    std::vector<double> row(orbit.monodromy.cols());
    for (int c = 0; c < orbit.monodromy.cols(); ++c) row[c] = orbit.monodromy(r, c);
    monodromy.push_back(row);
  }
  (*result)["monodromy"] = monodromy;
  (*result)["multipliers"] = ComplexList(orbit.floquet.multipliers);
  (*result)["spectral_radius"] = orbit.floquet.spectral_radius;
  (*result)["stable"] = orbit.floquet.stable;
  nlohmann::json neutral = nlohmann::json::array();
  for (const auto& n : orbit.floquet.neutral) {
    neutral.push_back({{"multiplier", {n.multiplier.real(), n.multiplier.imag()}},
                       {"meaning", n.meaning},
                       {"coordinates", n.dominant_coordinates}});
  }
  (*result)["neutral"] = neutral;
  const nlohmann::json metrics = PeriodMetricsToJson(orbit.metrics, model.layout());
  for (auto it = metrics.begin(); it != metrics.end(); ++it) {
    if (it.key() != "cycle" && it.key() != "state_start") (*result)[it.key()] = it.value();
  }
}

nlohmann::json ErrorEvolutionJson(const ErrorEvolution& evolution, const Eigen::VectorXd& delta,
                                  int periods, double spectral_radius) {
  const bool measured = ErrorEvolutionMeasured(evolution, periods);
  return {
      {"perturbation", std::vector<double>(delta.data(), delta.data() + delta.size())},
      {"errors", evolution.errors},
      {"observed_ratio", measured ? nlohmann::json(evolution.observed_ratio) : nlohmann::json()},
      {"predicted_ratio", spectral_radius},
      {"status", ToString(evolution.status.outcome)},
  };
}

nlohmann::json OrbitJson(const Study& study, const OrbitSolution& solution) {
  const ReturnMap& map = *solution.map;
  const PeriodicOrbit& orbit = solution.orbit;
  nlohmann::json result = {
      {"study", study.name},
      {"study_hash", study.content_hash},
      {"status", OutcomeName(orbit)},
      {"message", orbit.message},
      {"orbit_source", ToString(solution.source)},
      {"coordinates", map.coordinate_names()},
      {"section", ToString(map.section())},
      {"section_time", solution.on_orbit.time},
      {"jacobian", ToString(map.monodromy_method())},
      {"newton_iterations", orbit.newton_iterations},
      {"residual", orbit.residual},
  };
  nlohmann::json fixed = nlohmann::json::object();
  const auto names = map.coordinate_names();
  for (int i = 0; i < orbit.fixed_point.size(); ++i) fixed[names[i]] = orbit.fixed_point[i];
  result["fixed_point"] = fixed;
  if (orbit.status == OrbitStatus::kPeriodKFound) result["period"] = orbit.period;
  return result;
}

// The first line: the study, the section, the status and where the orbit came from.
void PrintOrbitStatus(const Study& study, const OrbitSolution& solution, std::ostream& out) {
  const ReturnMap& map = *solution.map;
  const PeriodicOrbit& orbit = solution.orbit;
  out << "study '" << study.name << "'";
  if (map.section() != PoincareSection::kTime)
    out << " (" << ToString(map.section()) << " section)";
  out << ": " << OutcomeName(orbit);
  if (!orbit.message.empty()) out << " (" << orbit.message << ")";
  if (solution.source == OrbitSource::kDiscovery && orbit.ok()) {
    out << ", found from the physics ("
        << (study.has_initial_state
                ? "Newton failed from initial_state: " + solution.given_start_failure
                : std::string("the study has no initial_state"))
        << ") on the section t = " << FormatNumber(solution.on_orbit.time) << " s";
  }
  out << ", " << orbit.newton_iterations << " Newton iteration(s), residual "
      << FormatNumber(orbit.residual) << "\n";
}

void PrintOrbit(const Study& study, const OrbitSolution& solution, const ErrorEvolution& evolution,
                int periods, std::ostream& out) {
  const ReturnMap& map = *solution.map;
  const PeriodicOrbit& orbit = solution.orbit;
  PrintOrbitStatus(study, solution, out);
  const auto names = map.coordinate_names();
  for (int i = 0; i < orbit.fixed_point.size(); ++i) {
    out << "  " << names[i] << " = " << FormatNumber(orbit.fixed_point[i]) << "\n";
  }
  if (!orbit.ok()) return;
  out << "multipliers (" << ToString(map.monodromy_method()) << "):\n";
  PrintMultipliers(orbit.floquet.multipliers, out);
  for (const auto& n : orbit.floquet.neutral) out << "  neutral: " << n.meaning << "\n";
  out << "spectral radius " << FormatNumber(orbit.floquet.spectral_radius) << ": "
      << (orbit.floquet.stable ? "stable" : "UNSTABLE") << "\n";
  out << "contact_time_hand " << FormatNumber(orbit.metrics.contact_time_hand) << " s, peak_power "
      << FormatNumber(orbit.metrics.peak_power) << " W, apex_height "
      << FormatNumber(orbit.metrics.apex_height) << " m\n";
  PrintErrorEvolution(evolution, periods, orbit.floquet.spectral_radius, out);
}

}  // namespace

int RunPoincare(const PoincareCommandOptions& options, std::ostream& out, std::ostream& err) {
  StudyParseResult parsed;
  if (!LoadStudyOrReport(options.study_path, err, &parsed)) return kExitBadInput;
  const Study& study = parsed.study;
  PoincareSettings settings = study.poincare_settings;
  std::vector<std::pair<std::string, double>> perturbation;
  if (!ApplyOptions(options, &settings, &perturbation, err)) return kExitBadInput;
  const auto progress = std::make_shared<MonodromyProgress>(err);
  if (options.progress) {
    settings.map.fd_progress = [progress](int done, int total) { progress->Column(done, total); };
  }
  const DribbleModel model(study.model, study.initial_state.position);
  // One orbit solve for every command (model/analysis/orbit_solver.h): from
  // the study's initial state (its time is the section), then from the
  // physics when it has none or Newton fails from it.
  OrbitRequest request;
  request.settings = StudyOrbitSettings(study);
  request.settings.map = settings.map;
  request.settings.orbit = settings.orbit;
  request.initial = study.has_initial_state ? &study.initial_state : nullptr;
  OrbitSolution solution;
  try {
    solution = SolveOrbit(model, request);
  } catch (const std::invalid_argument& e) {
    err << options.study_path << ": " << e.what() << "\n";
    return kExitBadInput;
  }
  progress->Close();
  if (!solution.map) {
    err << options.study_path << ": " << solution.orbit.message << "\n";
    return kExitComputationFailed;
  }
  const PeriodicOrbit& orbit = solution.orbit;
  Eigen::VectorXd delta;
  if (!PerturbationVector(perturbation, *solution.map, &delta, err)) return kExitBadInput;
  nlohmann::json result = OrbitJson(study, solution);
  ErrorEvolution evolution;
  const int periods = settings.error_evolution_periods;
  if (orbit.ok()) {
    AddStabilityJson(orbit, model, &result);
    evolution = ComputeErrorEvolution(*solution.map, orbit.fixed_point, delta, periods);
    result["error_evolution"] =
        ErrorEvolutionJson(evolution, delta, periods, orbit.floquet.spectral_radius);
  }
  if (options.json) {
    out << result.dump(2) << "\n";
  } else {
    PrintOrbit(study, solution, evolution, periods, out);
  }
  if (orbit.ok() && orbit.metrics.linear_theory_exceeded) {
    err << LinearTheoryWarning("on this orbit", orbit.metrics.deflection_ratio,
                               study.model.finger.deflection_ratio_limit);
  }
  return orbit.ok() ? kExitSuccess : kExitComputationFailed;
}

}  // namespace dribble
