#include "cli/export_command.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/output_directory.h"
#include "cli/output_writers.h"
#include "cli/part_writers.h"
#include "cli/study.h"
#include "optim/design_evaluation.h"
#include "optim/design_space.h"
#include "optim/finger_part.h"
#include "optim/objective.h"

namespace dribble {

namespace {

std::vector<std::string> Split(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) parts.push_back(item);
  }
  return parts;
}

}  // namespace

int RunExport(const ExportCommandOptions& options, std::ostream& out, std::ostream& err) {
  if (!options.out_dir.empty() && !CheckOutputDirectory("--out", options.out_dir, err)) {
    return kExitBadInput;
  }
  std::ifstream file(options.result_path);
  if (!file) {
    err << options.result_path << ": cannot read the optimisation result\n";
    return kExitBadInput;
  }
  nlohmann::json result;
  try {
    result = nlohmann::json::parse(file);
  } catch (const nlohmann::json::parse_error& e) {
    err << options.result_path << ": not JSON: " << e.what() << "\n";
    return kExitBadInput;
  }
  for (const char* key : {"study_path", "study_hash", "design", "material"}) {
    if (!result.contains(key)) {
      err << options.result_path << ": " << key << ": is required (write the file with "
          << "`dribble optimize --out`)\n";
      return kExitBadInput;
    }
  }
  for (const std::string& f : Split(options.formats)) {
    if (f != "json" && f != "csv" && f != "svg" && f != "dxf" && f != "stl") {
      err << "--format: unknown format '" << f << "' (expected json, csv, svg, dxf, stl)\n";
      return kExitBadInput;
    }
  }
  std::vector<double> gauges = DefaultStockGauges();
  if (!options.gauges_mm.empty()) {
    gauges.clear();
    for (const std::string& g : Split(options.gauges_mm)) {
      char* end = nullptr;
      const double mm = std::strtod(g.c_str(), &end);
      if (end == g.c_str() || *end != '\0' || !(mm > 0.0)) {
        err << "--gauges: expected positive thicknesses in mm, got '" << g << "'\n";
        return kExitBadInput;
      }
      gauges.push_back(mm * 1e-3);
    }
  }
  StudyParseResult parsed;
  if (!LoadStudyOrReport(result["study_path"].get<std::string>(), err, &parsed)) {
    return kExitBadInput;
  }
  const Study& study = parsed.study;
  if (study.content_hash != result["study_hash"].get<std::string>()) {
    err << options.result_path << ": study_hash: the study file changed since the optimisation ("
        << result["study_hash"].get<std::string>() << " vs " << study.content_hash << ")\n";
    return kExitBadInput;
  }
  ModelParams params = study.model;
  // A material candidate other than the study's own comes from the catalogue;
  // the study's material keeps any values the study overrides.
  const std::string material = result["material"].get<std::string>();
  if (material != params.finger.material.name) {
    if (const Material* m = FindMaterial(material)) params.finger.material = *m;
  }
  const auto& variables = study.optimize_settings.variables;
  std::vector<double> design;
  for (const DesignVariable& v : variables) {
    if (!result["design"].contains(v.name)) {
      err << options.result_path << ": design." << v.name << ": is missing\n";
      return kExitBadInput;
    }
    design.push_back(result["design"][v.name].get<double>());
  }
  // DesignSpace::Apply orders the variables as the optimiser did (the area
  // moment after the width).
  params = DesignSpace(variables, params).Apply(params, design);
  EvaluationSettings settings;
  settings.solver = study.solver;
  settings.map = study.poincare_settings.map;
  settings.orbit = study.poincare_settings.orbit;

  // The designed part and the part at the nearest stock gauge, each with the
  // metrics of its own periodic orbit.
  struct Variant {
    const char* name;
    ModelParams params;
    PeriodicOrbit orbit;
    FingerPart part;
  };
  std::vector<Variant> variants = {{"designed", params, {}, {}}, {"rounded", params, {}, {}}};
  variants[1].params.finger.thickness = RoundToGauge(params.finger.thickness, gauges);
  for (Variant& v : variants) {
    const DribbleModel model(v.params, study.initial_state.position);
    v.orbit = SolveDesignOrbit(model, study.initial_state, settings);
    if (!v.orbit.ok()) {
      err << "export: the " << v.name << " finger (thickness "
          << FormatNumber(v.params.finger.thickness) << " m) has no periodic orbit: "
          << v.orbit.message << "\n";
      return kExitComputationFailed;
    }
    v.part = MakeFingerPart(v.params.finger, v.orbit.metrics, options.clamp_length);
  }
  const std::string dir = options.out_dir.empty()
                              ? std::filesystem::path(options.result_path).parent_path().string()
                              : options.out_dir;
  const std::string base = (dir.empty() ? std::string(".") : dir) + "/finger";
  const FingerPart& part = variants[1].part;  // the one to make
  const std::string title = study.name + ": " + part.material + " strip, " +
                            FormatShort(part.thickness * 1e3) + " mm stock gauge";
  std::vector<std::string> written;
  for (const std::string& f : Split(options.formats)) {
    std::string text;
    if (f == "json") {
      nlohmann::json j = {{"study", study.name},
                          {"designed", PartToJsonValue(variants[0].part)},
                          {"rounded", PartToJsonValue(variants[1].part)},
                          {"spectral_radius_designed", variants[0].orbit.floquet.spectral_radius},
                          {"spectral_radius_rounded", variants[1].orbit.floquet.spectral_radius},
                          {"gauges_m", gauges}};
      text = j.dump(2) + "\n";
    } else if (f == "csv") {
      text = PartToCsv(part);
    } else if (f == "svg") {
      text = PartToSvg(part, title);
    } else if (f == "dxf") {
      text = PartToDxf(part);
    } else {
      text = PartToStl(part);
    }
    WriteTextFile(base + "." + f, text);
    written.push_back(base + "." + f);
  }
  out << "finger for '" << study.name << "': " << part.material << ", b = "
      << FormatShort(part.width * 1e3) << " mm, h = " << FormatShort(variants[0].part.thickness * 1e3)
      << " mm designed -> " << FormatShort(part.thickness * 1e3) << " mm stock, a = "
      << FormatShort(part.contact_position * 1e3) << " mm\n";
  for (const Variant& v : variants) {
    out << "  " << v.name << ": K = " << FormatShort(v.part.stiffness_at_contact)
        << " N/m, sigma_max = " << FormatShort(v.part.max_stress * 1e-6) << " MPa, SF = "
        << FormatShort(v.part.stress_safety_factor) << ", f1 = "
        << FormatShort(v.part.first_natural_frequency) << " Hz, spectral radius "
        << FormatShort(v.orbit.floquet.spectral_radius) << "\n";
  }
  for (const auto& w : written) out << "wrote " << w << "\n";
  // The stock gauge moves the design: say which of the study's constraints
  // the part to make no longer meets.
  const DesignEvaluation rounded =
      EvaluateDesign(variants[1].params, study.initial_state, settings);
  const auto labels = ConstraintLabels(study.optimize_settings.objective);
  const auto g = ConstraintValues(study.optimize_settings.objective, rounded);
  for (std::size_t j = 0; j < labels.size() && j < g.size(); ++j) {
    if (g[j] > 1e-6) {
      err << "warning: the stock-gauge part violates " << labels[j].text << " (value "
          << FormatShort(rounded.Metric(labels[j].metric), 6)
          << "); choose another gauge with --gauges\n";
    }
  }
  if (result.contains("feasible") && !result["feasible"].get<bool>()) {
    err << "warning: the optimisation result is infeasible (" << result.value("message", "")
        << ")\n";
  }
  return kExitSuccess;
}

}  // namespace dribble
