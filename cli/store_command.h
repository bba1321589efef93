#pragma once
/// `dribble store show STORE [--json]` and `dribble store export STORE --csv
/// FILE`: the study store (optim/study_store.h) read without sqlite3, and
/// `dribble plot STORE.sqlite`, its optimisation history (docs/study_store.md,
/// Browsing a store). The store is opened read-only (StudyStore::OpenReadOnly):
/// never changed, no writer lock, so a running `dribble optimize` may be
/// watched.
///
/// Feasibility is not stored: it is recomputed, as the optimiser judged it,
/// from the store's own study JSON (the study's "optimize" section) with
/// optim/objective.h: an evaluation is feasible when its outcome is "ok", its
/// stored objective is finite and every constraint value g is <= 1e-6 (the
/// optimiser's tolerance). The best feasible design is the feasible
/// evaluation of lowest stored objective (the first of equals in run,
/// sequence order). The epsilon constraints that `optimize --pareto` adds to
/// its runs are not in the study and are not judged.
#include <ostream>
#include <string>
#include <vector>

#include "cli/plot_command.h"
#include "optim/objective.h"
#include "optim/study_store.h"

namespace dribble {

struct StoreCommandOptions {
  std::string store_path;
  bool json = false;     ///< show: JSON on stdout
  std::string csv_path;  ///< export: the CSV file to write
};

/// Feasibility tolerance of the optimiser's DesignProblem (optim/design_problem.h).
inline constexpr double kStoreFeasibilityTolerance = 1e-6;

/// One stored evaluation, judged against the stored study's constraints.
struct JudgedEvaluation {
  EvaluationRecord record;
  std::vector<double> constraints;  ///< ConstraintValues, one per ConstraintLabels entry
  bool feasible = false;
};

/// The store read and judged: what show, export and plot print.
struct StoreContents {
  std::string path, study_hash, study_name;  ///< study_name "" when the study JSON has none
  std::string created_by_version, created_utc;
  bool constraints_known = false;  ///< the study JSON had an optimize section to read
  ObjectiveSpec spec;              ///< its constraints (terms unused: the objective is stored)
  std::vector<ConstraintLabel> labels;
  std::vector<JudgedEvaluation> evaluations;  ///< by run, sequence
};

/// Reads the store at `path` read-only. Throws as StudyStore::OpenReadOnly,
/// and StoreCorrupt for a row that fails its checksum.
StoreContents ReadStoreContents(const std::string& path);

/// The export CSV (one row per evaluation; docs/study_store.md).
std::string StoreCsv(const StoreContents& contents);

int RunStoreShow(const StoreCommandOptions& options, std::ostream& out, std::ostream& err);
int RunStoreExport(const StoreCommandOptions& options, std::ostream& out, std::ostream& err);

/// True when `input` names a study store: a regular file whose name ends in
/// ".sqlite", or any file that starts with the SQLite header.
bool IsStoreInput(const std::string& input);

/// `dribble plot STORE`: writes <out>/optimization_history.csv (the export)
/// and has cli/plot/dribble_store_plot.py draw optimization_history.png and
/// .svg from it. Exit codes as RunPlot's.
int RunStorePlot(const PlotOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dribble
