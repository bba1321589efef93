#include "tests/fuzz/results_fuzz_target.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/export_command.h"
#include "cli/report_command.h"
#include "tests/fuzz/fuzz_oracle.h"

namespace dribble::fuzz {

namespace {

namespace fs = std::filesystem;

const char* FileNameFor(unsigned char kind) {
  switch (kind) {
    case 0:
      return "optimization_result.json";
    case 1:
      return "summary.json";
    case 2:
      return "finger.json";
    case 3:
      return "sweep_summary.json";
    case 4:
      return "pareto.json";
    default:
      return "poincare.json";
  }
}

// A fresh folder of this process for one input.
fs::path FreshFolder() {
  const fs::path dir =
      fs::temp_directory_path() / ("dribble_results_fuzz_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "plots");
  return dir;
}

}  // namespace

ResultFuzzResult RunResultFuzzInput(const std::string& bytes, const std::string& source_dir) {
  ResultFuzzResult result;
  if (bytes.empty()) return result;
  const ScopedWorkingFolder in_source(source_dir);
  const unsigned char kind = static_cast<unsigned char>(bytes[0]);
  const fs::path dir = FreshFolder();
  const fs::path file = dir / FileNameFor(kind);
  std::ofstream(file, std::ios::binary) << bytes.substr(1);
  std::ostringstream out, err;
  ReportOptions report;
  report.result_dir = dir.string();
  result.report_code = RunUnderOracle([&] { return RunReport(report, out, err); });
  if (kind == 0) {
    // The seeds' study_path, relative to the result's folder (where
    // optimize --out writes the result): the study comes along.
    fs::copy_file(fs::path(source_dir) / "tests/fuzz/seeds/data/optimize_quick.json",
                  dir / "optimize_quick.json", fs::copy_options::overwrite_existing);
    ExportCommandOptions options;
    options.result_path = file.string();
    options.formats = "json";
    result.export_code = RunUnderOracle([&] { return RunExport(options, out, err); });
  }
  CheckMessages(err.str());
  return result;
}

}  // namespace dribble::fuzz
