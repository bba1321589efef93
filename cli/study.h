#pragma once
/// Study files: the JSON document that defines one run or campaign of
/// `dribble` (docs/study_format.md, studies/study.schema.json).
///
/// The JSON layer checks types, required values, unknown keys and the rules
/// about the file itself (schema version, name, damping XOR restitution, the
/// trajectory CSV); the physical rules live in model/ (the Validate()
/// functions), whose reports are merged under the JSON prefix of each struct
/// ("model", "solver", ...). Every problem of a study is reported at once.
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "model/analysis/orbit_solver.h"
#include "model/analysis/parameter_sweep.h"
#include "model/analysis/periodic_orbit.h"
#include "model/analysis/return_map.h"
#include "model/core/enum_names.h"
#include "model/core/fnv1a.h"  // Fnv1aHex, the content hash
#include "model/core/validation.h"
#include "model/simulation/simulator.h"
#include "model/system/model_params.h"
#include "optim/design_space.h"
#include "optim/objective.h"
#include "optim/optimizer.h"
#include "optim/pareto_front.h"
#include "optim/robustness.h"

namespace dribble {

/// The study format version this build reads ("schema_version").
inline constexpr int kStudySchemaVersion = 1;

/// Impact speed [m/s] at which floor.restitution.coefficient holds when
/// "impact_speed" is not given: a drop from 1.80 m, the FIBA test
/// (FIBA Official Basketball Rules; docs/theory.md section 1), sqrt(2 * 9.81 * 1.8).
inline constexpr double kDefaultRestitutionImpactSpeed = 5.94;

/// An error-evolution perturbation of one map coordinate, in its SI unit
/// (m, m/s, rad/s): small enough that the error evolution measures the
/// linear contraction (study `poincare.perturbation`, `poincare --perturb`).
inline constexpr Range kPerturbationRange = {-1.0, 1.0, ""};

/// The most items a list of a study may hold (docs/study_format.md,
/// Limits): design variables, objective terms and constraints, material
/// candidates, robustness spreads, Pareto metrics. Longer lists are refused
/// unread, so that validation stays linear in the file's size.
inline constexpr std::size_t kMaxStudyListItems = 64;

/// The most periods any count of a study asks for (simulate.cycles, the
/// poincare section's iteration and period counts, `simulate --cycles`):
/// the model's own bound on a count (model/core/validation.h).
inline constexpr long kMaxStudyPeriods = kMaxPeriodCount;

/// The study's "poincare" section: return map, Newton shooting, error
/// evolution (docs/study_format.md).
struct PoincareSettings {
  ReturnMapOptions map;
  OrbitOptions orbit;
  int error_evolution_periods = 20;  ///< periods of the error-evolution run, >= 1
  /// Initial perturbation of the error evolution, by map coordinate name
  /// (e.g. {"ball_z": 1e-3}); empty: 1e-3 m on the ball's height.
  std::vector<std::pair<std::string, double>> perturbation;
};

/// How a design is scored (the "evaluation" object of the optimize and
/// sweep sections): by its periodic orbit (the default), or by a closed-loop
/// trial of `cycles` hand periods from the study's initial state (the
/// co-design of finger and controller; optim/design_evaluation.h).
enum class EvaluationKind { kOrbit, kClosedLoopTrial };
inline constexpr EnumName<EvaluationKind> kEvaluationKindNames[] = {
    {EvaluationKind::kOrbit, "orbit"}, {EvaluationKind::kClosedLoopTrial, "closed_loop_trial"}};
inline std::string ToString(EvaluationKind k) { return NameOf(kEvaluationKindNames, k); }
struct DesignScoring {
  EvaluationKind kind = EvaluationKind::kOrbit;
  int cycles = 20;  ///< closed-loop trial periods, >= 2
};

/// A section's optional "robustness" object: `robust` is true when given.
struct RobustnessSettings {
  bool robust = false;
  RobustnessOptions options;
};

/// The study's "sweep" section (docs/study_format.md); `present` is false
/// when the study has none.
struct SweepSettings {
  bool present = false;
  SweepOptions options;
  DesignScoring scoring;          ///< a closed-loop trial sweep scores each point by its metrics
  RobustnessSettings robustness;  ///< closed-loop trial sweeps only
};

/// The study's "optimize" section; `present` is false when the study has none.
struct OptimizeSettings {
  bool present = false;
  std::vector<DesignVariable> variables;
  ObjectiveSpec objective;
  OptimizerOptions optimizer;
  /// Material candidates (catalogue names): one optimisation each, compared.
  /// Empty: the study's finger material only.
  std::vector<std::string> materials;
  /// "pareto": {metrics: [{metric, goal, scale}], levels}; empty metrics = none.
  ParetoOptions pareto;
  /// "robustness": optimise the worst case (or a quantile) over a seeded
  /// spread of parameters instead of the nominal design; absent = nominal.
  bool robust = false;
  RobustnessOptions robustness;
  DesignScoring scoring;  ///< "evaluation"
};

/// A parsed, validated study. The raw sections are the JSON objects as
/// written ({} when absent), for the subcommands that read them.
struct Study {
  int schema_version = kStudySchemaVersion;
  std::string name;
  std::string notes;
  std::string source_path;   ///< file it was read from, "" for text
  std::string content_hash;  ///< FNV-1a 64 of the canonical JSON, 16 hex digits
  ModelParams model;
  /// The ball's start. Absent from the study (has_initial_state false), the
  /// ball starts on the set-point (the lateral coordinates at zero) and the
  /// commands that need an orbit find it from the physics
  /// (model/analysis/orbit_solver.h).
  InitialState initial_state;
  bool has_initial_state = false;
  SolverParams solver;
  SimulationOptions simulate;
  /// simulate.output_interval [s]: spacing of recorded samples; 0 = one
  /// sample per period / 200.
  double simulate_output_interval = 0.0;
  nlohmann::json poincare = nlohmann::json::object();
  PoincareSettings poincare_settings;  ///< "poincare", parsed
  SweepSettings sweep_settings;        ///< "sweep", parsed
  OptimizeSettings optimize_settings;  ///< "optimize", parsed
  nlohmann::json sweep = nlohmann::json::object();
  nlohmann::json optimize = nlohmann::json::object();
  nlohmann::json export_section = nlohmann::json::object();  ///< the "export" key
};

struct StudyParseResult {
  Study study;  ///< meaningful only when ok()
  ValidationReport report;
  bool ok() const { return report.ok(); }
};

/// The range of every number of a study that has one, by its JSON path
/// ("model.ball.mass", "solver.rtol", "simulate.cycles", ...): what
/// ParseStudy checks, and what docs/study_format.md and
/// studies/study.schema.json state. (Perturbations: kPerturbationRange.)
std::vector<NamedRange> StudyRanges();

/// Parses a study document. Relative paths in it (hand trajectory CSV) are
/// resolved against `base_dir` ("" = the working directory).
StudyParseResult ParseStudy(const nlohmann::json& root, const std::string& base_dir);

/// Parses study text; JSON syntax errors and duplicate keys are problems,
/// syntax errors under the path `source` ("" for text).
StudyParseResult ParseStudyText(const std::string& text, const std::string& base_dir,
                                const std::string& source = "");

/// Reads and parses the study file at `path`; relative paths in it are
/// resolved against the file's folder. A file that cannot be read or is not
/// JSON is a problem under the path `path`.
StudyParseResult LoadStudy(const std::string& path);

/// For commands: loads the study at `path`; on problems prints them to `err`
/// (one a line, prefixed by the count) and returns false.
bool LoadStudyOrReport(const std::string& path, std::ostream& err, StudyParseResult* parsed);

/// The orbit settings of a study: its solver, the poincare section's map
/// and Newton options.
OrbitSettings StudyOrbitSettings(const Study& study);
/// The study's start: its initial state, given or not.
inline StartingPoint StudyStart(const Study& study) {
  return {study.initial_state, study.has_initial_state};
}

}  // namespace dribble
