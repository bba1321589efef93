#pragma once
/// `dribble export RESULT --format json,csv,svg,dxf,stl,urdf,mjcf [--out DIR] [--gauges MM,...]
/// [--links N]`:
/// the optimised finger as a part, at the designed and at the stock-gauge
/// thickness, with the metrics re-evaluated at the rounded design; urdf and
/// mjcf are its pseudo-rigid-body chain for simulators (docs/simulator_export.md).
#include <ostream>
#include <string>

namespace dribble {

struct ExportCommandOptions {
  std::string result_path;  ///< optimization_result.json of `dribble optimize --out`
  std::string formats = "json,csv,svg,dxf,stl";
  std::string out_dir;         ///< "" = the result file's folder
  std::string gauges_mm;       ///< "" = the default stock list
  double clamp_length = 0.03;  ///< [m] strip held in the clamp (drawing, solid)
  std::string links = "10";    ///< moving links of the urdf/mjcf chain, 1..kMaxChainLinks
};

int RunExport(const ExportCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dribble
