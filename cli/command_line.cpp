#include "cli/command_line.h"

#include <string>

#include <CLI/CLI.hpp>

#include "cli/animate_command.h"
#include "cli/exit_codes.h"
#include "cli/export_command.h"
#include "cli/optimize_command.h"
#include "cli/orbit_command.h"
#include "cli/plot_command.h"
#include "cli/poincare_command.h"
#include "cli/report_command.h"
#include "cli/simulate_command.h"
#include "cli/store_command.h"
#include "cli/sweep_command.h"
#include "cli/validate_command.h"
#include "cli/version.h"

namespace dribble {

namespace {

// Every subcommand's options, filled by the parser.
struct CommandOptions {
  SimulateOptions simulate;
  std::string validate_path;
  bool validate_json = false;
  PoincareCommandOptions poincare;
  OrbitCommandOptions orbit;
  SweepCommandOptions sweep;
  OptimizeCommandOptions optimize;
  ExportCommandOptions export_options;
  PlotOptions plot;
  ReportOptions report;
  StoreCommandOptions store;
  AnimateOptions animate;
};

// The subcommands, in the order of `dribble --help`.
struct Subcommands {
  CLI::App *sim, *val, *poi, *orb, *swp, *opt, *exp, *plt, *rep;
  CLI::App *sto, *sto_show, *sto_export, *ani;
};

// simulate, validate, poincare: one study, one analysis.
void AddAnalysisCommands(CLI::App& app, CommandOptions* o, Subcommands* c) {
  SimulateOptions& simulate = o->simulate;
  std::string& validate_path = o->validate_path;
  bool& validate_json = o->validate_json;
  PoincareCommandOptions& poincare = o->poincare;
  CLI::App* sim = c->sim =
      app.add_subcommand("simulate", "simulate a study open loop; per-cycle metrics");
  sim->add_option("study", simulate.study_path, "study JSON file")->required();
  sim->add_option("--cycles", simulate.cycles, "number of hand periods (default: the study's)");
  sim->add_option("--out", simulate.out_dir, "write trajectory.csv, events.csv, summary.json here");
  sim->add_flag("--json", simulate.json, "print the summary as JSON on stdout");

  CLI::App* val = c->val = app.add_subcommand("validate", "check a study and print every problem");
  val->add_option("study", validate_path, "study JSON file")->required();
  val->add_flag("--json", validate_json, "print the problems as JSON");

  CLI::App* poi = c->poi = app.add_subcommand(
      "poincare", "periodic orbit, Floquet multipliers and error evolution of a study");
  poi->add_option("study", poincare.study_path, "study JSON file")->required();
  poi->add_flag("--json", poincare.json, "print the result as JSON on stdout");
  poi->add_option("--perturb", poincare.perturb,
                  "error-evolution perturbation NAME=VALUE of a map coordinate "
                  "(repeatable)");
  poi->add_option("--jacobian", poincare.jacobian, "monodromy by 'sensitivity' or 'fd'")
      ->check(CLI::IsMember({"sensitivity", "fd"}));
  poi->add_option("--cycles", poincare.cycles, "periods of the error evolution");

  OrbitCommandOptions& orbit = o->orbit;
  CLI::App* orb = c->orb = app.add_subcommand(
      "orbit", "find the period-1 dribbles of a study's physics, without an initial state");
  orb->add_option("study", orbit.study_path, "study JSON file")->required();
  orb->add_option("--write", orbit.write_path,
                  "write the study with initial_state on the chosen orbit to this file");
  orb->add_flag("--json", orbit.json, "print the orbits as JSON on stdout");
  orb->add_flag("--scan", orbit.scan,
                "scan the impact phase too (slower; finds orbits the approximation misses)");
}

// sweep and optimize: many orbits, spread over threads and ranks.
void AddSearchCommands(CLI::App& app, CommandOptions* o, Subcommands* c) {
  SweepCommandOptions& sweep = o->sweep;
  OptimizeCommandOptions& optimize = o->optimize;
  CLI::App* swp = c->swp =
      app.add_subcommand("sweep", "periodic orbit and multipliers over a parameter range");
  swp->add_option("study", sweep.study_path, "study JSON file")->required();
  CLI::Option* param =
      swp->add_option("--param", sweep.param, "parameter path, e.g. model.finger.youngs_modulus");
  CLI::Option* from = swp->add_option("--from", sweep.from, "first value");
  CLI::Option* to = swp->add_option("--to", sweep.to, "last value");
  CLI::Option* steps = swp->add_option("--steps", sweep.steps, "number of values (default 11)")
                           ->check(CLI::PositiveNumber);
  CLI::Option* log = swp->add_flag("--log", sweep.log_scale, "logarithmic spacing");
  // An axis option without --param would be silently dropped for the study's axis.
  param->needs(from)->needs(to);
  for (CLI::Option* axis_option : {from, to, steps, log}) axis_option->needs(param);
  swp->add_option("--threads", sweep.threads, "worker threads (each with its own solver)");
  swp->add_option("--out", sweep.out_dir, "write sweep.csv and sweep_summary.json here");
  swp->add_flag("--json", sweep.json, "print the summary as JSON on stdout");

  CLI::App* opt = c->opt = app.add_subcommand("optimize", "optimise the finger design of a study");
  opt->add_option("study", optimize.study_path, "study JSON file")->required();
  opt->add_option("--store", optimize.store_path,
                  "SQLite journal: every evaluation is stored; a rerun resumes "
                  "without repeating");
  opt->add_option("--out", optimize.out_dir, "write optimization_result.json here");
  opt->add_flag("--json", optimize.json, "print the result as JSON on stdout");
  opt->add_option("--threads", optimize.threads,
                  "worker threads: material candidates and multistart starts "
                  "in parallel, "
                  "else robustness samples (each its own solver)")
      ->check(CLI::PositiveNumber);
  opt->add_flag("--pareto", optimize.pareto,
                "compute the optimize.pareto front (epsilon-constraint sweeps)");
}

// export, plot, report: from result files to parts, figures and pages.
void AddOutputCommands(CLI::App& app, CommandOptions* o, Subcommands* c) {
  ExportCommandOptions& export_options = o->export_options;
  PlotOptions& plot = o->plot;
  ReportOptions& report = o->report;
  CLI::App* exp = c->exp = app.add_subcommand(
      "export", "the optimised finger as a part: JSON, CSV, SVG, DXF, STL, URDF, MJCF");
  exp->add_option("result", export_options.result_path, "optimization_result.json")->required();
  exp->add_option("--format", export_options.formats,
                  "comma-separated: json,csv,svg,dxf,stl,urdf,mjcf");
  exp->add_option("--links", export_options.links,
                  "links of the urdf/mjcf pseudo-rigid-body chain (1..200, default 10)");
  exp->add_option("--out", export_options.out_dir, "output folder (default: the result's)");
  exp->add_option("--gauges", export_options.gauges_mm,
                  "stock thicknesses in mm, e.g. 0.5,1.0,1.5");
  exp->add_option("--clamp-length", export_options.clamp_length, "strip held in the clamp [m]")
      ->check(CLI::NonNegativeNumber);

  CLI::App* plt = c->plt = app.add_subcommand("plot",
                                              "PNG and SVG figures of result files "
                                              "(matplotlib, Debian python3-matplotlib)");
  plt->add_option("result", plot.input,
                  "a result file, or a folder (searched with its immediate subfolders)")
      ->required();
  plt->add_option("--out", plot.out_dir, "output folder (default: <folder>/plots)");

  CLI::App* rep = c->rep = app.add_subcommand("report",
                                              "Markdown and HTML report of a result "
                                              "folder (runs plot when plots/ is absent)");
  rep->add_option("result_dir", report.result_dir, "result folder, e.g. results/default")
      ->required();
  rep->add_option("--out", report.out_file,
                  "Markdown file (default: <result_dir>/report.md); the HTML "
                  "page goes beside it");
}

// store show, store export: a study store read without sqlite3.
void AddStoreCommands(CLI::App& app, CommandOptions* o, Subcommands* c) {
  StoreCommandOptions& store = o->store;
  CLI::App* sto = c->sto = app.add_subcommand(
      "store", "browse a study store (optimize --store): summary and CSV export");
  sto->require_subcommand(1);
  CLI::App* show = c->sto_show = sto->add_subcommand(
      "show", "the study, its evaluations by outcome and failure reason, and the best design");
  show->add_option("store", store.store_path, "study store (.sqlite)")->required();
  show->add_flag("--json", store.json, "print the summary as JSON on stdout");
  CLI::App* exp = c->sto_export =
      sto->add_subcommand("export", "one CSV row per evaluation: design, metrics, constraints");
  exp->add_option("store", store.store_path, "study store (.sqlite)")->required();
  exp->add_option("--csv", store.csv_path, "CSV file to write")->required();

  AnimateOptions& animate = o->animate;
  CLI::App* ani = c->ani = app.add_subcommand(
      "animate", "GIF or MP4 of a simulation: ball, hand and bending finger (matplotlib, Pillow)");
  ani->add_option("result_dir", animate.input,
                  "folder of dribble simulate --out (or its trajectory.csv)")
      ->required();
  ani->add_option(
      "--out", animate.out_file,
      "FILE.gif, or FILE.mp4 with ffmpeg on PATH (default: <result_dir>/animation.gif)");
  ani->add_option("--study", animate.study_path,
                  "the study simulated: finger length and width, closed-loop set-point");
  ani->add_option("--frames", animate.frames, "number of frames (default 90)")
      ->check(CLI::Range(50, 2000));
}

// Runs the parsed subcommand. sweep and optimize spread their work over the
// ranks; every other command runs on rank 0 alone (the others would write
// the same files).
int Dispatch(const Subcommands& c, CommandOptions& o, const ProcessGroup& group,
             const CommandStreams& s) {
  if (*c.swp) {
    o.sweep.group = &group;
    return RunSweepCommand(o.sweep, s.out, s.err);
  }
  if (*c.opt) {
    o.optimize.group = &group;
    return RunOptimize(o.optimize, s.out, s.err);
  }
  if (!group.root()) return kExitSuccess;
  if (*c.sim) return RunSimulate(o.simulate, s.out, s.err);
  if (*c.val) return RunValidate(o.validate_path, o.validate_json, s.out, s.err);
  if (*c.poi) return RunPoincare(o.poincare, s.out, s.err);
  if (*c.orb) return RunOrbit(o.orbit, s.out, s.err);
  if (*c.exp) return RunExport(o.export_options, s.out, s.err);
  if (*c.plt) return RunPlot(o.plot, s.out, s.err);
  if (*c.rep) return RunReport(o.report, s.out, s.err);
  if (*c.sto_show) return RunStoreShow(o.store, s.out, s.err);
  if (*c.sto_export) return RunStoreExport(o.store, s.out, s.err);
  if (*c.ani) return RunAnimate(o.animate, s.out, s.err);
  return kExitBadInput;
}

}  // namespace

int RunCommandLine(int argc, const char* const* argv, const ProcessGroup& group,
                   const CommandStreams& streams) {
  CLI::App app{
      "dribble: design the elastic finger of a robot that dribbles a "
      "basketball blind"};
  app.require_subcommand(1);
  app.set_version_flag("--version", ProgramVersion());
  CommandOptions options;
  Subcommands commands{};
  AddAnalysisCommands(app, &options, &commands);
  AddSearchCommands(app, &options, &commands);
  AddOutputCommands(app, &options, &commands);
  AddStoreCommands(app, &options, &commands);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e, streams.out, streams.parse_err);
    return code == 0 ? kExitSuccess : kExitBadInput;
  }
  return Dispatch(commands, options, group, streams);
}

}  // namespace dribble
