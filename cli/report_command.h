#pragma once
/// `dribble report RESULT_DIR [--out FILE]`: one Markdown page and one HTML
/// page on a result folder (docs/plots.md): the study, the optimal design
/// with its metrics and constraints, the stability verdict with the
/// multipliers, the simulation, sweep and Pareto results found, the figures
/// of `dribble plot` (run first when plots/ is absent) and the exported part.
#include <ostream>
#include <string>

namespace dribble {

struct ReportOptions {
  std::string result_dir;  ///< folder searched, with its immediate subfolders
  /// "" = <result_dir>/report.md. The HTML page is written beside it, with
  /// the extension .html; links in both are relative to that folder.
  std::string out_file;
};

/// Returns the process exit code: 0 written, 1 the figures could not be
/// made (see RunPlot) or a page could not be written, 2 bad input (not a
/// folder, no result in it, a malformed result file).
int RunReport(const ReportOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dribble
