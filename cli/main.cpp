/// dribble: design the elastic finger of a blind ball-dribbling robot.
#include <csignal>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "cli/exit_codes.h"
#include "cli/export_command.h"
#include "cli/mpi_session.h"
#include "cli/optimize_command.h"
#include "cli/plot_command.h"
#include "cli/poincare_command.h"
#include "cli/report_command.h"
#include "cli/simulate_command.h"
#include "cli/sweep_command.h"
#include "cli/validate_command.h"
#include "model/core/validation.h"

int main(int argc, char** argv) {
  using namespace dribble;
  // A file-size limit (ulimit -f) must fail a write with EFBIG, which the
  // atomic writers report while the old file stays intact, instead of
  // killing the process in the middle of it.
  std::signal(SIGXFSZ, SIG_IGN);
  // Under mpirun every rank runs main(); without a launcher this is a group
  // of one that never touches MPI.
  std::unique_ptr<MpiSession> session;
  try {
    session = std::make_unique<MpiSession>(&argc, &argv);
  } catch (const std::exception& e) {
    std::cerr << "dribble: " << e.what() << "\n";
    return kExitBadInput;
  }
  // Rank 0 speaks for the group; the others keep their stdout (and the
  // parser's messages) to themselves. A stream without a buffer drops output.
  std::ostream silent(nullptr);
  std::ostream& out = session->root() ? std::cout : silent;
  std::ostream& parse_err = session->root() ? std::cerr : silent;
  CLI::App app{"dribble: design the elastic finger of a robot that dribbles a basketball blind"};
  app.require_subcommand(1);

  SimulateOptions simulate;
  CLI::App* sim = app.add_subcommand("simulate", "simulate a study open loop; per-cycle metrics");
  sim->add_option("study", simulate.study_path, "study JSON file")->required();
  sim->add_option("--cycles", simulate.cycles, "number of hand periods (default: the study's)");
  sim->add_option("--out", simulate.out_dir, "write trajectory.csv, events.csv, summary.json here");
  sim->add_flag("--json", simulate.json, "print the summary as JSON on stdout");

  std::string validate_path;
  bool validate_json = false;
  CLI::App* val = app.add_subcommand("validate", "check a study and print every problem");
  val->add_option("study", validate_path, "study JSON file")->required();
  val->add_flag("--json", validate_json, "print the problems as JSON");

  PoincareCommandOptions poincare;
  CLI::App* poi = app.add_subcommand(
      "poincare", "periodic orbit, Floquet multipliers and error evolution of a study");
  poi->add_option("study", poincare.study_path, "study JSON file")->required();
  poi->add_flag("--json", poincare.json, "print the result as JSON on stdout");
  poi->add_option("--perturb", poincare.perturb,
                  "error-evolution perturbation NAME=VALUE of a map coordinate (repeatable)");
  poi->add_option("--jacobian", poincare.jacobian, "monodromy by 'sensitivity' or 'fd'")
      ->check(CLI::IsMember({"sensitivity", "fd"}));
  poi->add_option("--cycles", poincare.cycles, "periods of the error evolution");

  SweepCommandOptions sweep;
  CLI::App* swp = app.add_subcommand("sweep", "periodic orbit and multipliers over a parameter range");
  swp->add_option("study", sweep.study_path, "study JSON file")->required();
  CLI::Option* param =
      swp->add_option("--param", sweep.param, "parameter path, e.g. model.finger.youngs_modulus");
  CLI::Option* from = swp->add_option("--from", sweep.from, "first value");
  CLI::Option* to = swp->add_option("--to", sweep.to, "last value");
  swp->add_option("--steps", sweep.steps, "number of values (default 11)")
      ->check(CLI::PositiveNumber);
  param->needs(from)->needs(to);
  from->needs(param);
  to->needs(param);
  swp->add_flag("--log", sweep.log_scale, "logarithmic spacing");
  swp->add_option("--threads", sweep.threads, "worker threads (each with its own solver)");
  swp->add_option("--out", sweep.out_dir, "write sweep.csv and sweep_summary.json here");
  swp->add_flag("--json", sweep.json, "print the summary as JSON on stdout");

  OptimizeCommandOptions optimize;
  CLI::App* opt = app.add_subcommand("optimize", "optimise the finger design of a study");
  opt->add_option("study", optimize.study_path, "study JSON file")->required();
  opt->add_option("--store", optimize.store_path,
                  "SQLite journal: every evaluation is stored; a rerun resumes without repeating");
  opt->add_option("--out", optimize.out_dir, "write optimization_result.json here");
  opt->add_flag("--json", optimize.json, "print the result as JSON on stdout");
  opt->add_option("--threads", optimize.threads,
                  "worker threads: material candidates and multistart starts in parallel, "
                  "else robustness samples (each its own solver)")
      ->check(CLI::PositiveNumber);
  opt->add_flag("--pareto", optimize.pareto,
                "compute the optimize.pareto front (epsilon-constraint sweeps)");

  ExportCommandOptions export_options;
  CLI::App* exp = app.add_subcommand("export", "the optimised finger as a part: JSON, CSV, SVG, DXF, STL");
  exp->add_option("result", export_options.result_path, "optimization_result.json")->required();
  exp->add_option("--format", export_options.formats, "comma-separated: json,csv,svg,dxf,stl");
  exp->add_option("--out", export_options.out_dir, "output folder (default: the result's)");
  exp->add_option("--gauges", export_options.gauges_mm, "stock thicknesses in mm, e.g. 0.5,1.0,1.5");
  exp->add_option("--clamp-length", export_options.clamp_length, "strip held in the clamp [m]")
      ->check(CLI::NonNegativeNumber);

  PlotOptions plot;
  CLI::App* plt = app.add_subcommand(
      "plot", "PNG and SVG figures of result files (matplotlib, Debian python3-matplotlib)");
  plt->add_option("result", plot.input,
                  "a result file, or a folder (searched with its immediate subfolders)")
      ->required();
  plt->add_option("--out", plot.out_dir, "output folder (default: <folder>/plots)");

  ReportOptions report;
  CLI::App* rep = app.add_subcommand(
      "report", "Markdown and HTML report of a result folder (runs plot when plots/ is absent)");
  rep->add_option("result_dir", report.result_dir, "result folder, e.g. results/default")
      ->required();
  rep->add_option("--out", report.out_file,
                  "Markdown file (default: <result_dir>/report.md); the HTML page goes beside it");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e, out, parse_err);
    return code == 0 ? kExitSuccess : kExitBadInput;
  }
  // An exception on one rank would leave the others waiting in a collective:
  // it ends them all (MPI_Abort; nothing happens in a group of one).
  auto fail = [&](int code) {
    session->Abort(code);
    return code;
  };
  try {
    // sweep and optimize spread their work over the ranks; every other
    // command runs on rank 0 alone (the others would write the same files).
    if (*swp) {
      sweep.group = session.get();
      return RunSweepCommand(sweep, out, std::cerr);
    }
    if (*opt) {
      optimize.group = session.get();
      return RunOptimize(optimize, out, std::cerr);
    }
    if (!session->root()) return kExitSuccess;
    if (*sim) return RunSimulate(simulate, out, std::cerr);
    if (*val) return RunValidate(validate_path, validate_json, out, std::cerr);
    if (*poi) return RunPoincare(poincare, out, std::cerr);
    if (*exp) return RunExport(export_options, out, std::cerr);
    if (*plt) return RunPlot(plot, out, std::cerr);
    if (*rep) return RunReport(report, out, std::cerr);
  } catch (const InvalidParameters& e) {
    std::cerr << e.what();
    return fail(kExitBadInput);
  } catch (const std::exception& e) {
    std::cerr << "dribble: " << e.what() << "\n";
    return fail(kExitComputationFailed);
  }
  return kExitBadInput;
}
