#pragma once
/// `dribble plot RESULT_OR_DIR [--out DIR]`: PNG and SVG figures of the
/// results of simulate, poincare --json, sweep, optimize [--pareto] and
/// export (docs/plots.md), drawn by the Python/matplotlib script shipped as
/// cli/plot/dribble_plot.py, run without a shell.
#include <ostream>
#include <string>

namespace dribble {

struct PlotOptions {
  std::string input;    ///< a result file or folder
  std::string out_dir;  ///< "" = DefaultPlotDir(input)
};

/// Runs the command; returns the process exit code: 0 written, 1 the
/// script, Python or matplotlib is missing or a figure failed, 2 bad input
/// (no such path, nothing to plot, a malformed result file).
int RunPlot(const PlotOptions& options, std::ostream& out, std::ostream& err);

/// <folder>/plots for a folder, <the file's folder>/plots for a file.
std::string DefaultPlotDir(const std::string& input);

/// The plotting script: `<executable's folder>/../share/dribble/dribble_plot.py`
/// when it exists (an installed dribble uses its own copy), else
/// `build_tree_script` (the source tree's, fixed at build time) when it
/// exists, else "".
std::string LocatePlotScript(const std::string& executable, const std::string& build_tree_script);

}  // namespace dribble
