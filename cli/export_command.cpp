#include "cli/export_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/output_directory.h"
#include "cli/output_writers.h"
#include "cli/part_writers.h"
#include "cli/result_readers.h"
#include "cli/simulator_writers.h"
#include "cli/study.h"
#include "cli/study_evaluation.h"
#include "model/physics/pseudo_rigid_body_chain.h"
#include "optim/design_evaluation.h"
#include "optim/design_space.h"
#include "optim/finger_part.h"
#include "optim/objective.h"
#include "optim/robustness.h"
#include "optim/stock_part.h"

namespace dribble {

namespace {

using nlohmann::json;

constexpr const char* kFormats[] = {"json", "csv", "svg", "dxf", "stl", "urdf", "mjcf"};
constexpr const char* kFormatList = "json, csv, svg, dxf, stl, urdf, mjcf";

std::vector<std::string> Split(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) parts.push_back(item);
  }
  return parts;
}

// --links: a whole number of links in [1, kMaxChainLinks], written as digits.
bool ParseLinks(const std::string& text, int* links, std::ostream& err) {
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  const bool digits =
      !text.empty() && text.size() <= 4 && std::all_of(text.begin(), text.end(), digit);
  *links = digits ? std::stoi(text) : 0;
  if (*links >= 1 && *links <= kMaxChainLinks) return true;
  err << "--links: must be a whole number of links from 1 to " << kMaxChainLinks << ", got '"
      << text << "'\n";
  return false;
}

// The options that need no study: formats, links, gauges, clamp length.
bool CheckOptions(const ExportCommandOptions& options, std::vector<std::string>* formats,
                  int* links, std::vector<double>* gauges, std::ostream& err) {
  if (!ParseLinks(options.links, links, err)) return false;
  *formats = Split(options.formats);
  if (formats->empty()) {
    err << "--format: expected a comma-separated list of " << kFormatList << ", got '"
        << options.formats << "'\n";
    return false;
  }
  for (const std::string& f : *formats) {
    if (std::find(std::begin(kFormats), std::end(kFormats), f) == std::end(kFormats)) {
      err << "--format: unknown format '" << f << "' (expected " << kFormatList << ")\n";
      return false;
    }
  }
  const std::string clamp = CheckPartDimension("clamp_length", options.clamp_length);
  if (!clamp.empty()) {
    err << "--clamp-length: " << clamp << "\n";
    return false;
  }
  if (options.gauges_mm.empty()) return true;
  const std::vector<std::string> items = Split(options.gauges_mm);
  if (items.empty()) {
    err << "--gauges: expected stock thicknesses in mm separated by commas, got '"
        << options.gauges_mm << "'\n";
    return false;
  }
  for (const std::string& g : items) {
    char* end = nullptr;
    const double mm = std::strtod(g.c_str(), &end);
    const std::string limit = CheckPartDimension("thickness", mm * 1e-3);
    if (end == g.c_str() || *end != '\0' || !limit.empty()) {
      err << "--gauges: expected positive thicknesses in mm, got '" << g << "'"
          << (limit.empty() || end == g.c_str() ? "" : " (" + limit + ")") << "\n";
      return false;
    }
    gauges->push_back(mm * 1e-3);
  }
  return true;
}

// The study of the result, found beside the result file, and the same content.
bool LoadResultStudy(const std::string& result_path, const json& result, std::ostream& err,
                     StudyParseResult* parsed) {
  const std::string written = result["study_path"].get<std::string>();
  const std::string path = ResolveBeside(result_path, written);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    err << result_path << ": study_path: no study file at '" << written
        << "' relative to the result's folder (" << path << ")\n";
    return false;
  }
  if (!LoadStudyOrReport(path, err, parsed)) return false;
  const std::string hash = result["study_hash"].get<std::string>();
  if (parsed->study.content_hash != hash) {
    err << result_path << ": study_hash: the study file changed since the optimisation (" << hash
        << " vs " << parsed->study.content_hash << ")\n";
    return false;
  }
  return true;
}

// The study's model with the result's material and design; false (reported)
// for a value that cannot be a part.
bool DesignedParams(const std::string& result_path, const json& result, const Study& study,
                    double clamp_length, ModelParams* params, std::ostream& err) {
  *params = study.model;
  // A material candidate other than the study's own comes from the
  // catalogue; the study's material keeps any values the study overrides.
  const std::string material = result["material"].get<std::string>();
  if (material != params->finger.material.name) {
    const Material* m = FindMaterial(material);
    if (m == nullptr) {
      err << result_path << ": material: must be a catalogue material (" << MaterialNames()
          << ") or the study's own, got '" << material << "'\n";
      return false;
    }
    params->finger.material = *m;
  }
  const auto& variables = study.optimize_settings.variables;
  std::vector<double> design;
  for (const DesignVariable& v : variables) {
    const json& d = result["design"];
    if (!d.contains(v.name) || !std::isfinite(d[v.name].get<double>())) {
      err << result_path << ": design." << v.name << ": must be a finite number (variable "
          << v.path << ")" << (d.contains(v.name) ? "" : ", got nothing") << "\n";
      return false;
    }
    design.push_back(d[v.name].get<double>());
  }
  // DesignSpace::Apply orders the variables as the optimiser did (the area
  // moment after the width).
  *params = DesignSpace(variables, *params).Apply(*params, design);
  ValidationReport report = CheckPartDimensions(params->finger, clamp_length);
  report.Merge(Validate(*params), "model");
  if (!report.ok()) {
    err << result_path << ": the design is not a part to make:\n";
    for (const auto& p : report.problems()) err << "  design: " << p.ToString() << "\n";
    return false;
  }
  return true;
}

// Where the width variable's bounds are, if the study varies the width.
void WidthBounds(const Study& study, StockSearchOptions* options) {
  for (const DesignVariable& v : study.optimize_settings.variables) {
    if (v.path == "model.finger.width" || v.path == "finger.width") {
      options->width_lower = v.lower;
      options->width_upper = v.upper;
    }
  }
}

// The optimiser's evaluation of a design: nominal, or the robust aggregate.
CandidateEvaluator MakeEvaluator(const Study& study) {
  return [&study](const ModelParams& p) {
    return EvaluateStudyDesign(study, study.optimize_settings.scoring, OptimizeRobustness(study),
                               p);
  };
}

std::vector<std::string> Violated(const std::vector<PartConstraint>& constraints) {
  std::vector<std::string> out;
  for (const PartConstraint& c : constraints) {
    if (!c.satisfied) {
      out.push_back(c.label + " (value " +
                    (std::isfinite(c.value) ? FormatShort(c.value, 6) : std::string("none")) + ")");
    }
  }
  return out;
}

// A part with its own orbit's metrics and the study's constraints there.
FingerPart PartOf(const ModelParams& params, const DesignEvaluation& e, const ObjectiveSpec& spec,
                  double clamp_length) {
  PeriodMetrics m;
  m.peak_hand_force = e.Metric("peak_hand_force");
  m.max_stress = e.Metric("max_stress");
  m.stress_safety_factor = e.Metric("stress_safety_factor");
  FingerPart part = MakeFingerPart(params.finger, m, clamp_length);
  part.constraints = StockConstraints(spec, e);
  return part;
}

json PartJson(const FingerPart& part, const DesignEvaluation& e, const ObjectiveSpec& spec) {
  json j = PartToJsonValue(part);
  const double objective = ObjectiveValue(spec, e);
  j["objective"] = std::isfinite(objective) ? json(objective) : json();
  const double rho = e.Metric("spectral_radius");
  j["spectral_radius"] = std::isfinite(rho) ? json(rho) : json();
  json metrics = json::object();
  for (const auto& [name, value] : e.metrics) metrics[name] = value;
  j["metrics"] = metrics;  // every metric of the part's own orbit
  return j;
}

json CandidatesJson(const StockChoice& choice, const ObjectiveSpec& spec) {
  json list = json::array();
  for (std::size_t i = 0; i < choice.candidates.size(); ++i) {
    const StockCandidate& c = choice.candidates[i];
    const std::vector<PartConstraint> constraints = StockConstraints(spec, c.evaluation);
    json violated = json::array();
    for (const std::string& v : Violated(constraints)) violated.push_back(v);
    const double rho = c.evaluation.Metric("spectral_radius");
    list.push_back({{"width", c.width},
                    {"thickness", c.thickness},
                    {"outcome", ToString(c.evaluation.outcome)},
                    {"message", c.evaluation.message},
                    {"objective", std::isfinite(c.objective) ? json(c.objective) : json()},
                    {"spectral_radius", std::isfinite(rho) ? json(rho) : json()},
                    {"feasible", c.feasible},
                    {"chosen", static_cast<int>(i) == choice.chosen},
                    {"constraints", PartConstraintsToJson(constraints)},
                    {"violated", violated}});
  }
  return list;
}

// One line per candidate: its dimensions, objective and what it breaks.
void PrintCandidates(const StockChoice& choice, const ObjectiveSpec& spec, std::ostream& out) {
  out << "  h [mm]   b [mm]   objective    verdict\n";
  for (std::size_t i = 0; i < choice.candidates.size(); ++i) {
    const StockCandidate& c = choice.candidates[i];
    char head[64];
    std::snprintf(head, sizeof head, "  %6.3f  %7.2f  ", c.thickness * 1e3, c.width * 1e3);
    out << head << (std::isfinite(c.objective) ? FormatShort(c.objective, 6) : "n/a") << "    ";
    if (!c.evaluation.ok()) {
      out << "no periodic orbit (" << ToString(c.evaluation.outcome) << ")";
    } else if (c.feasible) {
      out << "meets every constraint"
          << (static_cast<int>(i) == choice.chosen ? "  <- chosen" : "");
    } else {
      std::string list;
      for (const std::string& v : Violated(StockConstraints(spec, c.evaluation))) {
        list += (list.empty() ? "" : "; ") + v;
      }
      out << "VIOLATES " << list;
    }
    out << "\n";
  }
}

void PrintPart(const char* name, const FingerPart& p, const DesignEvaluation& e,
               std::ostream& out) {
  out << "  " << name << ": b = " << FormatShort(p.width * 1e3)
      << " mm, h = " << FormatShort(p.thickness * 1e3)
      << " mm, K = " << FormatShort(p.stiffness_at_contact)
      << " N/m, sigma_max = " << FormatShort(p.max_stress * 1e-6)
      << " MPa, SF = " << FormatShort(p.stress_safety_factor)
      << ", f1 = " << FormatShort(p.first_natural_frequency) << " Hz, spectral radius "
      << FormatShort(e.Metric("spectral_radius")) << "\n";
}

bool Wants(const std::vector<std::string>& formats, const char* format) {
  return std::find(formats.begin(), formats.end(), format) != formats.end();
}

// The simulator chain against the beam it stands for.
void PrintChain(const PseudoRigidBodyChain& chain, const FingerParams& finger, std::ostream& out) {
  const double f1 = FirstNaturalFrequency(finger);
  out << "  simulator chain: " << chain.joints.size()
      << " links, K at a = " << FormatShort(1.0 / ChainCompliance(chain, chain.contact_position))
      << " N/m (3EI/a^3 exactly), f1 = " << FormatShort(chain.first_frequency) << " Hz ("
      << FormatShort(100.0 * (chain.first_frequency / f1 - 1.0), 2) << " % from Euler-Bernoulli "
      << FormatShort(f1) << " Hz), contact damping " << FormatShort(chain.contact_damping)
      << " N s/m\n";
}

std::string FileText(const std::string& format, const FingerPart& part, const json& finger,
                     const std::string& title, const PseudoRigidBodyChain& chain) {
  if (format == "json") return finger.dump(2) + "\n";
  if (format == "urdf") return PartToUrdf(part, chain);
  if (format == "mjcf") return PartToMjcf(part, chain);
  if (format == "csv") return PartToCsv(part);
  if (format == "svg") return PartToSvg(part, title);
  if (format == "dxf") return PartToDxf(part);
  return PartToStl(part);
}

// What export works from: the checked options, the result, its study and
// the designed finger's parameters, and the stock gauges to choose from.
struct ExportInputs {
  std::vector<std::string> formats;
  std::vector<double> gauges;  // --gauges [m]; empty: the catalogue's
  int links = 0;
  json result;
  StudyParseResult parsed;
  ModelParams params;                  // the designed finger
  const StockGauges* stock = nullptr;  // the material's catalogue list, if any
  std::string product() const { return gauges.empty() ? stock->product : "--gauges"; }
};

// Reads and checks everything export needs; false (the reason on `err`) on bad input.
bool LoadExportInputs(const ExportCommandOptions& options, ExportInputs* in, std::ostream& err) {
  if (!options.out_dir.empty() && !CheckOutputDirectory("--out", options.out_dir, err)) {
    return false;
  }
  if (!CheckOptions(options, &in->formats, &in->links, &in->gauges, err)) return false;
  const std::string problem =
      ReadResultFile(options.result_path, ResultKind::kOptimization, &in->result);
  if (!problem.empty()) {
    err << problem << " (write it with `dribble optimize --out`)\n";
    return false;
  }
  if (!LoadResultStudy(options.result_path, in->result, err, &in->parsed)) return false;
  if (!DesignedParams(options.result_path, in->result, in->parsed.study, options.clamp_length,
                      &in->params, err)) {
    return false;
  }
  const std::string& material = in->params.finger.material.name;
  in->stock = FindStockGauges(material);
  if (in->gauges.empty() && in->stock == nullptr) {
    err << "export: material '" << material
        << "' has no stock-gauge list in the catalogue; give its thicknesses with --gauges\n";
    return false;
  }
  return true;
}

// finger.json without its chosen part: the design, the candidates and where
// the gauges came from.
json FingerRecord(const ExportInputs& in, const StockSearchOptions& search,
                  const StockChoice& choice, const FingerPart& designed_part,
                  const DesignEvaluation& designed) {
  const Study& study = in.parsed.study;
  const ObjectiveSpec& spec = study.optimize_settings.objective;
  const bool given = !in.gauges.empty();
  return {
      {"study", study.name},
      {"study_hash", study.content_hash},
      {"status", choice.ok() ? "ok" : "no_stock_part"},
      {"designed", PartJson(designed_part, designed, spec)},
      {"chosen", json()},
      {"candidates", CandidatesJson(choice, spec)},
      {"gauges",
       {{"product", in.product()},
        {"source", given ? std::string("given on the command line") : in.stock->source},
        {"thicknesses_m", search.gauges}}},
      {"width_grid_m", search.width_grid},
      {"feasibility_tolerance", search.feasibility_tolerance},
  };
}

void PrintDesignAndCandidates(const ExportInputs& in, const StockSearchOptions& search,
                              const StockChoice& choice, std::ostream& out) {
  const FingerParams& f = in.params.finger;
  out << "finger for '" << in.parsed.study.name << "': " << f.material.name << " ("
      << (in.gauges.empty() ? in.stock->product : "gauges from --gauges") << "), designed "
      << FormatShort(f.width * 1e3) << " x " << FormatShort(f.thickness * 1e3)
      << " mm at a = " << FormatShort(f.contact_position * 1e3) << " mm\n"
      << "stock candidates (nearby gauges, widths on a " << FormatShort(search.width_grid * 1e3)
      << " mm grid), each with its own periodic orbit:\n";
  PrintCandidates(choice, in.parsed.study.optimize_settings.objective, out);
}

// No candidate meets the constraints: finger.json records why, no drawing.
int ReportNoStockPart(const StockChoice& choice, const ObjectiveSpec& spec, const json& finger,
                      const std::string& base, std::ostream& err) {
  WriteTextFile(base + ".json", finger.dump(2) + "\n");
  err << "export: no stock part meets every constraint of the study:\n";
  for (const StockCandidate& c : choice.candidates) {
    std::string list;
    for (const std::string& v : Violated(StockConstraints(spec, c.evaluation))) {
      list += (list.empty() ? "" : "; ") + v;
    }
    err << "  " << FormatShort(c.width * 1e3) << " x " << FormatShort(c.thickness * 1e3)
        << " mm: " << (c.evaluation.ok() ? list : "no periodic orbit: " + c.evaluation.message)
        << "\n";
  }
  err << "wrote " << base << ".json (the candidates; no drawing)\n";
  return kExitComputationFailed;
}

// The chosen stock part in every requested format.
void WriteChosenPart(const ExportInputs& in, const StockCandidate& chosen, const FingerPart& part,
                     const json& finger, const std::string& base, std::ostream& out) {
  for (const PartConstraint& c : part.constraints) {
    out << "    ok  " << c.label << "   (value " << FormatShort(c.value, 6) << ")\n";
  }
  const std::string title = in.parsed.study.name + ": " + part.material + " " +
                            FormatShort(part.width * 1e3) + " x " +
                            FormatShort(part.thickness * 1e3) + " mm stock part";
  const PseudoRigidBodyChain chain =
      MakePseudoRigidBodyChain(chosen.params.finger, in.links, part.deflection_at_peak_force);
  if (Wants(in.formats, "urdf") || Wants(in.formats, "mjcf")) {
    PrintChain(chain, chosen.params.finger, out);
  }
  for (const std::string& f : in.formats) {
    WriteTextFile(base + "." + f, FileText(f, part, finger, title, chain));
    out << "wrote " << base << "." << f << "\n";
  }
}

// The files' common path without extension: <out or the result's folder>/finger.
std::string OutputBase(const ExportCommandOptions& options) {
  const std::string dir = options.out_dir.empty()
                              ? std::filesystem::path(options.result_path).parent_path().string()
                              : options.out_dir;
  return (dir.empty() ? std::string(".") : dir) + "/finger";
}

}  // namespace

int RunExport(const ExportCommandOptions& options, std::ostream& out, std::ostream& err) {
  ExportInputs in;
  if (!LoadExportInputs(options, &in, err)) return kExitBadInput;
  const Study& study = in.parsed.study;
  StockSearchOptions search;
  search.gauges = in.gauges.empty() ? in.stock->thicknesses : in.gauges;
  WidthBounds(study, &search);
  const ObjectiveSpec& spec = study.optimize_settings.objective;
  const CandidateEvaluator evaluate = MakeEvaluator(study);
  const DesignEvaluation designed = evaluate(in.params);
  if (!designed.ok()) {
    err << "export: the designed finger (" << FormatShort(in.params.finger.width * 1e3) << " x "
        << FormatShort(in.params.finger.thickness * 1e3)
        << " mm) has no periodic orbit: " << designed.message << "\n";
    return kExitComputationFailed;
  }
  const StockChoice choice = ChooseStockPart(in.params, spec, search, evaluate);
  const FingerPart designed_part = PartOf(in.params, designed, spec, options.clamp_length);
  json finger = FingerRecord(in, search, choice, designed_part, designed);
  PrintDesignAndCandidates(in, search, choice, out);
  const std::string base = OutputBase(options);
  if (!choice.ok()) return ReportNoStockPart(choice, spec, finger, base, err);
  const StockCandidate& chosen = choice.candidates[static_cast<std::size_t>(choice.chosen)];
  const FingerPart part = PartOf(chosen.params, chosen.evaluation, spec, options.clamp_length);
  finger["chosen"] = PartJson(part, chosen.evaluation, spec);
  PrintPart("designed", designed_part, designed, out);
  PrintPart("chosen", part, chosen.evaluation, out);
  WriteChosenPart(in, chosen, part, finger, base, out);
  if (!in.result.value("feasible", true)) {
    err << "warning: the optimisation result is infeasible (" << in.result.value("message", "")
        << "); the stock part meets every constraint\n";
  }
  return kExitSuccess;
}

}  // namespace dribble
