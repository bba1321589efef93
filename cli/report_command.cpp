#include "cli/report_command.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/multiplier_output.h"
#include "cli/output_writers.h"
#include "cli/plot_command.h"
#include "cli/report_document.h"
#include "cli/result_readers.h"
#include "cli/study.h"
#include "optim/metric_table.h"

namespace dribble {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A result file that cannot be read: bad input, the message names the path.
class BadResult : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Which study content a result belongs to, by its study_hash: the study
// file's own design (the baseline), the optimum (optimized_study.json), or
// unknown (a file without a hash, from an older dribble).
enum class Role { kBaseline, kOptimum, kUnknown };

struct Found {
  fs::path path;
  json content;
  Role role = Role::kUnknown;
};

// A result of another study content than the report's: left out.
struct LeftOut {
  fs::path path;
  std::string hash;
};

// What the result folder and its immediate subfolders hold.
struct Results {
  std::optional<Found> optimization;  // optimization_result.json (the first found)
  std::optional<Found> finger;        // finger.json of `dribble export`
  std::vector<Found> poincare;        // poincare --json outputs, any name
  std::vector<Found> simulations;     // summary.json of `dribble simulate --out`
  std::vector<Found> sweeps;          // sweep_summary.json
  std::vector<Found> paretos;         // pareto.json
  std::vector<fs::path> stores;       // store*.sqlite journals
  std::vector<LeftOut> left_out;      // results of another study content
  std::vector<fs::path> unhashed;     // results that carry no study_hash
  std::string baseline_hash, optimum_hash;
  bool empty() const {
    return !optimization && !finger && poincare.empty() && simulations.empty() && sweeps.empty() &&
           paretos.empty();
  }
};

// A result file of `kind`, with its shape checked: bad input names the file
// and the field.
json ReadResult(const fs::path& path, ResultKind kind) {
  json content;
  const std::string problem = ReadResultFile(path.string(), kind, &content);
  if (!problem.empty()) throw BadResult(problem);
  return content;
}

json ReadJson(const fs::path& path) {
  std::ifstream file(path);
  if (!file) throw BadResult(path.string() + ": cannot read");
  json content = json::parse(file, nullptr, false);
  if (content.is_discarded()) throw BadResult(path.string() + ": not JSON");
  return content;
}

// A poincare output of a closed-loop study: its map coordinates include the
// controller's states (cli/poincare_command.cpp names them "controller.*").
bool IsClosedLoopOrbit(const json& j) {
  if (!j.contains("coordinates") || !j["coordinates"].is_array()) return false;
  for (const json& c : j["coordinates"]) {
    if (c.is_string() && c.get<std::string>().rfind("controller.", 0) == 0) return true;
  }
  return false;
}

bool IsPoincare(const json& j) {
  return j.is_object() && j.contains("status") && j.contains("coordinates") &&
         j.contains("fixed_point");
}

std::vector<fs::path> SortedEntries(const fs::path& dir) {
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(dir)) entries.push_back(e.path());
  std::sort(entries.begin(), entries.end());
  return entries;
}

void Scan(const fs::path& dir, Results* r) {
  for (const fs::path& p : SortedEntries(dir)) {
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) continue;
    const std::string name = p.filename().string();
    if (name == "optimization_result.json") {
      if (!r->optimization) r->optimization = Found{p, ReadResult(p, ResultKind::kOptimization)};
    } else if (name == "finger.json") {
      if (!r->finger) r->finger = Found{p, ReadResult(p, ResultKind::kFinger)};
    } else if (name == "summary.json") {
      r->simulations.push_back({p, ReadResult(p, ResultKind::kSimulationSummary)});
    } else if (name == "sweep_summary.json") {
      r->sweeps.push_back({p, ReadResult(p, ResultKind::kSweepSummary)});
    } else if (name == "pareto.json") {
      r->paretos.push_back({p, ReadResult(p, ResultKind::kPareto)});
    } else if (p.extension() == ".sqlite") {
      r->stores.push_back(p);
    } else if (p.extension() == ".json" && name != "plots.json" && name != "optimized_study.json") {
      // Any other JSON may be a poincare --json output (its name is the
      // user's); one that does not parse is not ours and is left alone.
      std::ifstream file(p);
      const json content = json::parse(file, nullptr, false);
      if (!content.is_discarded() && IsPoincare(content)) {
        r->poincare.push_back({p, ReadResult(p, ResultKind::kPoincare)});
      }
    }
  }
}

std::string Num(const json& v, int digits = 4) {
  if (v.is_number()) return FormatShort(v.get<double>(), digits);
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_string()) return v.get<std::string>();
  return "n/a";
}

std::string Str(const json& object, const char* key, const std::string& fallback = "") {
  return object.is_object() && object.contains(key) && object[key].is_string()
             ? object[key].get<std::string>()
             : fallback;
}

// The study contents the report is about: the optimisation's study and its
// optimum, else the content of the first result that names one.
void ReferenceHashes(Results* r) {
  if (r->optimization) {
    const json& o = r->optimization->content;
    r->baseline_hash = Str(o, "study_hash");
    r->optimum_hash = Str(o.value("optimized_study", json::object()), "hash");
    return;
  }
  for (auto* list : {&r->poincare, &r->simulations, &r->sweeps, &r->paretos}) {
    for (const Found& f : *list) {
      if (r->baseline_hash.empty()) r->baseline_hash = Str(f.content, "study_hash");
    }
  }
  if (r->baseline_hash.empty() && r->finger)
    r->baseline_hash = Str(r->finger->content, "study_hash");
}

// Each result's role by its study_hash; results of another content are
// moved to left_out, so the report never mixes in an older study's numbers.
void Classify(Results* r) {
  ReferenceHashes(r);
  auto role_of = [r](Found* f) {
    const std::string hash = Str(f->content, "study_hash");
    if (hash.empty()) {
      r->unhashed.push_back(f->path);
      return true;
    }
    if (hash == r->optimum_hash) {
      f->role = Role::kOptimum;
      return true;
    }
    if (hash == r->baseline_hash) {
      f->role = Role::kBaseline;
      return true;
    }
    r->left_out.push_back({f->path, hash});
    return false;
  };
  for (auto* list : {&r->poincare, &r->simulations, &r->sweeps, &r->paretos}) {
    std::vector<Found> kept;
    for (Found& f : *list) {
      if (role_of(&f)) kept.push_back(std::move(f));
    }
    *list = std::move(kept);
  }
  if (r->finger && !role_of(&*r->finger)) r->finger.reset();
}

std::string RoleName(Role role) {
  switch (role) {
    case Role::kBaseline:
      return "baseline: the study's own design";
    case Role::kOptimum:
      return "the optimum";
    case Role::kUnknown:
      break;
  }
  return "";
}

// Display unit of a metric (the JSON files hold SI): milliseconds, MPa and
// millimetres read better in a table than 0.0275 s or 6.6e+08 Pa. A design
// metric's comes from the metric table; the rest are a period record's own
// quantities (simulate's periods), which no objective uses.
DisplayUnit MetricUnit(const std::string& metric) {
  if (const MetricInfo* info = FindMetric(metric)) return info->display;
  static const std::vector<std::pair<std::string, DisplayUnit>> record_units = {
      {"min_power", {"W", 1.0}},           {"floor_damping_loss", {"J", 1.0}},
      {"finger_damping_loss", {"J", 1.0}}, {"friction_work", {"J", 1.0}},
      {"hand_contacts", {"1", 1.0}},       {"floor_contacts", {"1", 1.0}},
  };
  for (const auto& [name, unit] : record_units) {
    if (name == metric) return unit;
  }
  return {"SI", 1.0};
}

// "0.15", not "0.15 1", for a ratio.
std::string WithUnit(double value, const std::string& unit) {
  const std::string number = FormatShort(value, 4);
  return unit.empty() || unit == "1" ? number : number + " " + unit;
}

std::string Quantity(const std::string& metric, const json& value) {
  const DisplayUnit u = MetricUnit(metric);
  if (!value.is_number()) return Num(value);
  return WithUnit(value.get<double>() * u.factor, u.name);
}

// "at lower bound" / "at upper bound" when variable i of the study's design
// space sits within the optimiser's resolution of a bound: 10 xtol_rel in
// the scaled coordinates the optimiser works in (it stops once a step is
// below xtol_rel of them), else "".
std::string BoundNote(const Study& study, std::size_t i, double value) {
  const auto& variables = study.optimize_settings.variables;
  const DesignSpace space(variables, study.model);
  std::vector<double> design = space.Initial();
  design[i] = value;
  const double u = space.ToScaled(design)[i];
  const double tolerance = 10.0 * study.optimize_settings.optimizer.xtol_rel;
  if (u <= tolerance) return "at lower bound";
  if (u >= 1.0 - tolerance) return "at upper bound";
  return "";
}

// "neutral: <meaning>" when re + i im is one of a poincare output's neutral
// multipliers (its `neutral` list), else "".
std::string NeutralNote(const json& neutral, double re, double im) {
  for (const json& n : neutral) {
    const json& nm = n["multiplier"];
    if (std::abs(nm[0].get<double>() - re) < 1e-9 && std::abs(nm[1].get<double>() - im) < 1e-9) {
      return "neutral: " + Str(n, "meaning");
    }
  }
  return "";
}

// The metrics of an orbit compared side by side, in this order.
constexpr const char* kComparedMetrics[] = {
    "spectral_radius",  "contact_time_hand", "contact_time_floor", "peak_hand_force",
    "peak_floor_force", "peak_power",        "energy_per_cycle",   "apex_height",
    "peak_deflection",  "deflection_ratio",  "max_stress",         "stress_safety_factor"};

class ReportBuilder {
 public:
  ReportBuilder(const fs::path& root, const fs::path& report_dir, const Results& results)
      : root_(root), report_dir_(report_dir), r_(results) {}

  std::string StudyName() const {
    if (r_.optimization) return Str(r_.optimization->content, "study", "unnamed study");
    for (const auto* list : {&r_.simulations, &r_.poincare, &r_.sweeps, &r_.paretos}) {
      if (!list->empty()) return Str(list->front().content, "study", "unnamed study");
    }
    if (r_.finger) return Str(r_.finger->content, "study", "unnamed study");
    return "unnamed study";
  }

  ReportDocument Build() {
    doc_.Heading(1, "dribble report: " + StudyName());
    doc_.Paragraph({Text("Result folder "), Code(root_.string()),
                    Text(". Every number below is read from the result files listed at the end; "
                         "units are SI unless stated.")});
    AddStudy();
    AddOptimization();
    AddComparison();
    AddExport();
    for (const Found& f : r_.poincare) AddStability(f);
    for (const Found& f : r_.simulations) AddSimulation(f);
    for (const Found& f : r_.sweeps) AddSweep(f);
    for (const Found& f : r_.paretos) AddPareto(f);
    AddLeftOut();
    AddFigures();
    AddFiles();
    return doc_;
  }

 private:
  // Links are relative to the page, wherever --out puts it.
  std::string Rel(const fs::path& p) const {
    return fs::absolute(p).lexically_normal().lexically_relative(report_dir_).generic_string();
  }

  Inline FileLink(const fs::path& p) const { return Link(Rel(p), Rel(p)); }

  void Listed(const fs::path& p, const std::string& what) { files_.push_back({p, what}); }

  // The data files beside a summary are listed when the run wrote them.
  void ListedIfExists(const fs::path& p, const std::string& what) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) Listed(p, what);
  }

  void AddStudy() {
    doc_.Heading(2, "Study");
    std::vector<std::vector<Line>> rows = {{{Text("name")}, {Code(StudyName())}}};
    const std::string hash = r_.baseline_hash;
    std::string path;
    if (r_.optimization) {
      // Written relative to the result file's folder.
      path = ResolveBeside(r_.optimization->path.string(),
                           Str(r_.optimization->content, "study_path"));
    }
    if (!hash.empty()) rows.push_back({{Text("content hash")}, {Code(hash)}});
    if (!path.empty()) rows.push_back({{Text("file")}, {Code(path)}});
    if (!r_.optimum_hash.empty()) {
      const json os = r_.optimization->content.value("optimized_study", json::object());
      rows.push_back({{Text("the optimum's study")},
                      {Code(Str(os, "path")), Text(", hash "), Code(r_.optimum_hash)}});
    }
    std::error_code ec;
    if (!path.empty() && fs::is_regular_file(path, ec)) {
      const StudyParseResult parsed = LoadStudy(path);
      if (parsed.ok()) {
        study_ = parsed.study;
        AddStudyParameters(parsed.study, &rows);
        if (!hash.empty() && parsed.study.content_hash != hash) {
          note_ =
              "The study file has changed since these results were computed (its hash is "
              "now " +
              parsed.study.content_hash + "): the parameters above are today's.";
        }
      } else {
        note_ = "The study file no longer parses; its parameters are not shown.";
      }
    } else if (!path.empty()) {
      note_ = "The study file is not at that path any more; its parameters are not shown.";
    } else {
      note_ = "No optimization_result.json names the study file; only its name is known.";
    }
    doc_.Table({"", "value"}, rows);
    if (!note_.empty()) doc_.Paragraph({Text(note_)});
  }

  static void AddStudyParameters(const Study& s, std::vector<std::vector<Line>>* rows) {
    const ModelParams& m = s.model;
    auto row = [rows](const std::string& what, const std::string& value) {
      rows->push_back({{Text(what)}, {Text(value)}});
    };
    row("model", std::to_string(m.dof) + " DoF, g = " + FormatShort(m.gravity) + " m/s²");
    row("ball",
        "m = " + FormatShort(m.ball.mass) + " kg, r = " + FormatShort(m.ball.radius) + " m");
    row("floor", "K = " + FormatShort(m.floor.contact.stiffness) +
                     " N/m, D = " + FormatShort(m.floor.contact.damping) +
                     " (Hunt–Crossley exponent " + FormatShort(m.floor.contact.exponent) + ")");
    const Material& mat = m.finger.material;
    row("finger material", mat.name + ": E = " + FormatShort(mat.youngs_modulus * 1e-9) +
                               " GPa, yield " + FormatShort(mat.yield_strength * 1e-6) + " MPa");
    row("finger (study's design)", "b = " + FormatShort(m.finger.width * 1e3) +
                                       " mm, h = " + FormatShort(m.finger.thickness * 1e3) +
                                       " mm, L = " + FormatShort(m.finger.length * 1e3) +
                                       " mm, a = " + FormatShort(m.finger.contact_position * 1e3) +
                                       " mm");
    const TrajectoryParams& t = m.hand.trajectory;
    if (t.type == TrajectoryType::kSine) {
      row("hand (" + ToString(m.hand.model) + ")",
          "z = " + FormatShort(t.sine.center) + " + " + FormatShort(t.sine.amplitude) +
              " sin(2πt/" + FormatShort(t.sine.period) + " + " + FormatShort(t.sine.phase) + ") m");
    } else {
      row("hand (" + ToString(m.hand.model) + ")", "measured trajectory " + t.csv.path);
    }
  }

  void AddOptimization() {
    if (!r_.optimization) return;
    const json& o = r_.optimization->content;
    Listed(r_.optimization->path, "optimisation result (dribble optimize --out)");
    doc_.Heading(2, "Optimal design");
    doc_.Paragraph({Text("Material "), Code(Str(o, "material", "?")), Text(", back-end "),
                    Code(Str(o, "backend", "?")), Text(", termination "),
                    Code(Str(o, "termination", "?") + " (" + Str(o, "message") + ")"),
                    Text(", " + Num(o.value("evaluations", json())) + " evaluations (" +
                         Num(o.value("replayed", json())) + " replayed, " +
                         Num(o.value("failed_evaluations", json())) + " failed). Feasible: "),
                    o.value("feasible", false) ? Strong("yes") : Alert("NO"),
                    Text("; objective " + Num(o.value("objective", json()), 6) + ".")});
    const json failures = o.value("failures", json::object());
    std::string reasons;
    const json by_reason = failures.value("by_reason", json::object());
    for (const auto& [reason, count] : by_reason.items()) {
      reasons += (reasons.empty() ? "" : ", ") + reason + " " + Num(count);
    }
    if (!reasons.empty()) {
      Line line = {Text("Failed evaluations by reason: " + reasons + ". ")};
      if (failures.value("near_optimum", 0.0) > 0.0) {
        line.push_back(Alert(Num(failures["near_optimum"]) + " of them within " +
                             Num(failures.value("near_radius_scaled", json())) +
                             " (scaled) of the optimum"));
        line.push_back(Text(": it may sit on the edge of the designs that dribble."));
      }
      doc_.Paragraph(line);
    }
    std::vector<std::vector<Line>> design;
    const json design_values = o.value("design", json::object());  // items() refers to it
    for (const auto& [name, value] : design_values.items()) {
      design.push_back({{Code(name)}, {Text(Num(value, 6))}, {Text("")}, {Text("")}});
      if (!study_) continue;
      // The study's bounds show which variables the optimum pushed to a limit.
      const auto& variables = study_->optimize_settings.variables;
      for (std::size_t i = 0; i < variables.size(); ++i) {
        const DesignVariable& v = variables[i];
        if (v.name != name) continue;
        design.back()[1] = {Code(v.path), Text(" = " + Num(value, 6))};
        design.back()[2] = {Text(Num(v.lower, 6) + " .. " + Num(v.upper, 6))};
        const std::string note = BoundNote(*study_, i, value.get<double>());
        if (!note.empty()) design.back()[3] = {Strong(note)};
      }
    }
    doc_.Table({"design variable", "value [SI]", "bounds", "note"}, design);
    std::vector<std::vector<Line>> constraints;
    for (const json& c : o.value("constraints", json::array())) {
      const bool satisfied = c.value("satisfied", true), active = c.value("active", false);
      constraints.push_back({{Code(Str(c, "constraint"))},
                             {Text(Num(c.value("value", json()), 6))},
                             {Text(Num(c.value("bound", json()), 6))},
                             {!satisfied ? Alert("VIOLATED")
                              : active   ? Strong("ACTIVE")
                                         : Text("ok")}});
    }
    doc_.Table({"constraint", "value", "bound", "status"}, constraints);
    std::vector<std::vector<Line>> metrics;
    if (o.contains("metrics") && o["metrics"].is_object()) {
      for (const auto& [name, value] : o["metrics"].items()) {
        metrics.push_back({{Code(name)}, {Text(Quantity(name, value))}});
      }
    }
    doc_.Table({"metric at the optimum", "value"}, metrics);
    std::vector<std::vector<Line>> candidates;
    for (const json& c : o.value("candidates", json::array())) {
      candidates.push_back({{Code(Str(c, "material"))},
                            {Text(Num(c.value("objective", json()), 6))},
                            {Text(Num(c.value("feasible", json())))},
                            {Text(Str(c, "termination"))}});
    }
    doc_.Table({"material candidate", "objective", "feasible", "termination"}, candidates);
    if (!Str(o, "note").empty()) doc_.Paragraph({Text("Note: " + Str(o, "note"))});
  }

  const Found* OrbitOf(Role role) const {
    for (const Found& f : r_.poincare) {
      if (f.role == role && f.content.contains("multipliers")) return &f;
    }
    return nullptr;
  }

  // The study's design, the optimum and the stock part side by side.
  void AddComparison() {
    const Found* baseline = OrbitOf(Role::kBaseline);
    const Found* optimum = OrbitOf(Role::kOptimum);
    if (baseline == nullptr && optimum == nullptr) return;
    doc_.Heading(2, "Optimum and baseline");
    doc_.Paragraph(
        {Text("The periodic orbit of each finger (dribble poincare --json): the "
              "baseline is the design written in the study file, the optimum is "
              "optimized_study.json; the stock part is the one export chose, with its "
              "own orbit.")});
    const json chosen = r_.finger ? r_.finger->content.value("chosen", json()) : json();
    std::vector<std::vector<Line>> rows;
    if (r_.optimization && study_) {
      const json design = r_.optimization->content.value("design", json::object());
      for (const DesignVariable& v : study_->optimize_settings.variables) {
        const std::string key = v.path.substr(v.path.rfind('.') + 1);
        const json stock = chosen.is_object() && chosen.contains(key) ? chosen[key] : json();
        rows.push_back({{Code(v.name)},
                        {Text(Num(GetDesignParameter(study_->model, v.path), 6))},
                        {Text(Num(design.value(v.name, json()), 6))},
                        {Text(Num(stock, 6))}});
      }
    }
    auto metric = [](const Found* f, const char* name) {
      return f == nullptr ? std::string("n/a") : Quantity(name, f->content.value(name, json()));
    };
    for (const char* name : kComparedMetrics) {
      rows.push_back({{Code(name)},
                      {Text(metric(baseline, name))},
                      {Text(metric(optimum, name))},
                      {Text(StockMetric(chosen, name))}});
    }
    doc_.Table({"", "baseline (study's design)", "optimum", "stock part"}, rows);
  }

  // A metric of the stock part's own orbit (finger.json's metrics).
  static std::string StockMetric(const json& chosen, const std::string& name) {
    if (!chosen.is_object()) return "n/a";
    const json metrics = chosen.value("metrics", json::object());
    return Quantity(name, metrics.value(name, json()));
  }

  void AddLeftOut() {
    if (r_.left_out.empty() && r_.unhashed.empty()) return;
    doc_.Heading(2, "Results left out");
    std::vector<Line> items;
    for (const LeftOut& l : r_.left_out) {
      items.push_back({Code(Rel(l.path)), Text(": computed for another study content (hash "),
                       Code(l.hash), Text("), not shown")});
    }
    for (const fs::path& p : r_.unhashed) {
      items.push_back({Code(Rel(p)), Text(": shown above, but it carries no study hash (written "
                                          "by an older dribble): it may be of another study")});
    }
    doc_.Bullets(items);
  }

  void AddExport() {
    if (!r_.finger) return;
    const json& f = r_.finger->content;
    const json designed = f.value("designed", json::object());
    const json chosen = f.value("chosen", json());
    Listed(r_.finger->path, "the designed finger, the stock candidates and the part (export)");
    doc_.Heading(2, "Exported part");
    const json gauges = f.value("gauges", json::object());
    doc_.Paragraph({Text("Gauges: " + Str(gauges, "product", "?") + " (" +
                         Str(gauges, "source", "?") + "); widths on a " +
                         Num(f.value("width_grid_m", json()).is_number()
                                 ? json(f["width_grid_m"].get<double>() * 1e3)
                                 : json()) +
                         " mm grid. Each candidate's periodic orbit is solved again at its stock "
                         "dimensions and checked against every constraint of the study.")});
    if (!chosen.is_object()) {
      doc_.Paragraph({Alert("No stock part meets every constraint of the study"),
                      Text(": nothing to make (export exited 1). The candidates:")});
      AddCandidates(f);
      return;
    }
    AddPartTable(designed, chosen);
    AddPartConstraints(designed, chosen);
    AddCandidates(f);
    AddPartFiles();
  }

  void AddPartTable(const json& designed, const json& chosen) {
    struct Field {
      const char* key;
      const char* label;
      const char* unit;
      double factor;
    };
    const Field fields[] = {
        {"material", "material", "", 1.0},
        {"width", "width b", "mm", 1e3},
        {"thickness", "thickness h", "mm", 1e3},
        {"free_length", "free length L", "mm", 1e3},
        {"contact_position", "contact position a", "mm", 1e3},
        {"stiffness_at_contact", "stiffness at the contact K", "N/m", 1.0},
        {"peak_force", "peak force", "N", 1.0},
        {"max_stress", "max. clamp stress", "MPa", 1e-6},
        {"stress_safety_factor", "stress safety factor", "1", 1.0},
        {"first_natural_frequency", "first natural frequency", "Hz", 1.0},
        {"mass", "mass", "g", 1e3},
        {"spectral_radius", "spectral radius of its orbit", "1", 1.0},
        {"objective", "objective", "1", 1.0},
    };
    auto cell = [](const json& part, const Field& field) {
      if (!part.contains(field.key)) return std::string("n/a");
      const json& v = part[field.key];
      if (!v.is_number()) return Num(v);
      return WithUnit(v.get<double>() * field.factor, field.unit);
    };
    std::vector<std::vector<Line>> rows;
    for (const Field& field : fields) {
      rows.push_back(
          {{Text(field.label)}, {Text(cell(designed, field))}, {Text(cell(chosen, field))}});
    }
    doc_.Table({"", "designed", "stock part (the part to make)"}, rows);
  }

  // Distance to the bound relative to it, positive on the allowed side (as
  // the plot's margins, cli/plot/dribble_plot.py constraint_margin).
  static double Margin(const json& c) {
    const double value = c.value("value", 0.0), bound = c.value("bound", 0.0);
    const double scale = bound != 0.0 ? std::abs(bound) : 1.0;
    return Str(c, "constraint").find(">=") != std::string::npos ? (value - bound) / scale
                                                                : (bound - value) / scale;
  }

  // The study's constraints at the designed finger and at the stock part.
  void AddPartConstraints(const json& designed, const json& chosen) {
    const json d = designed.value("constraints", json::array());
    const json c = chosen.value("constraints", json::array());
    doc_.Heading(3, "Stock part: constraint check");
    int met = 0, numbered = 0;
    std::string tightest;
    double tightest_margin = 0.0;
    for (const json& e : c) {
      if (e.value("satisfied", false)) ++met;
      if (!e.value("value", json()).is_number() || !e.value("bound", json()).is_number()) continue;
      const double m = Margin(e);
      if (numbered++ == 0 || m < tightest_margin) {
        tightest_margin = m;
        tightest = Str(e, "constraint");
      }
    }
    Line verdict = {met == static_cast<int>(c.size())
                        ? Strong("The stock part meets all " + std::to_string(c.size()) +
                                 " constraints of the study")
                        : Alert("The stock part violates " + std::to_string(c.size() - met) +
                                " of " + std::to_string(c.size()) + " constraints"),
                    Text(", each evaluated on its own periodic orbit at the stock dimensions.")};
    if (numbered > 0) {
      verdict.push_back(Text(" Tightest: "));
      verdict.push_back(Code(tightest));
      verdict.push_back(Text(", margin " + FormatShort(tightest_margin, 3) +
                             " of the bound (figure finger_constraint_margins)."));
    }
    doc_.Paragraph(verdict);
    auto status = [](const json& entry) {
      return entry.value("satisfied", false) ? Line{Text("ok")} : Line{Alert("VIOLATED")};
    };
    std::vector<std::vector<Line>> rows;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const json de = i < d.size() ? d[i] : json::object();
      auto margin = [](const json& e) {
        return e.value("value", json()).is_number() && e.value("bound", json()).is_number()
                   ? FormatShort(Margin(e), 3)
                   : std::string("n/a");
      };
      rows.push_back({{Code(Str(c[i], "constraint"))},
                      {Text(Num(de.value("value", json()), 6))},
                      status(de),
                      {Text(Num(c[i].value("value", json()), 6))},
                      status(c[i]),
                      {Text(margin(de))},
                      {Text(margin(c[i]))}});
    }
    doc_.Table(
        {"constraint", "designed", "", "stock part", "", "margin designed", "margin stock part"},
        rows);
  }

  void AddCandidates(const json& f) {
    std::vector<std::vector<Line>> rows;
    for (const json& c : f.value("candidates", json::array())) {
      Line verdict;
      if (Str(c, "outcome") != "ok") {
        verdict = {Alert("no periodic orbit"), Text(" (" + Str(c, "outcome") + ")")};
      } else if (c.value("feasible", false)) {
        verdict = {c.value("chosen", false) ? Strong("meets every constraint: chosen")
                                            : Text("meets every constraint")};
      } else {
        std::string list;
        for (const json& v : c.value("violated", json::array())) {
          list += (list.empty() ? "" : "; ") + v.get<std::string>();
        }
        verdict = {Alert("violates " + list)};
      }
      rows.push_back({{Text(Num(json(c["thickness"].get<double>() * 1e3), 4))},
                      {Text(Num(json(c["width"].get<double>() * 1e3), 4))},
                      {Text(Num(c.value("objective", json()), 6))},
                      verdict});
    }
    doc_.Table({"stock h [mm]", "b [mm]", "objective", "verdict"}, rows);
  }

  void AddPartFiles() {
    const fs::path dir = r_.finger->path.parent_path();
    const std::pair<const char*, const char*> formats[] = {
        {"finger.csv", "the part as key/value rows"},
        {"finger.svg", "dimensioned drawing with the constraints"},
        {"finger.dxf", "R12 top view in mm, for cutting"},
        {"finger.stl", "solid, for CAD or printing a gauge"},
    };
    std::vector<Line> items = {{FileLink(r_.finger->path), Text(": the parts with units")}};
    for (const auto& [name, what] : formats) {
      std::error_code ec;
      if (!fs::is_regular_file(dir / name, ec)) continue;
      items.push_back({FileLink(dir / name), Text(": " + std::string(what))});
      Listed(dir / name, what);
    }
    doc_.Bullets(items);
    std::error_code ec;
    if (fs::is_regular_file(dir / "finger.svg", ec)) {
      doc_.Figure(Rel(dir / "finger.svg"), {Text("The part to make (finger.svg).")},
                  DataUri((dir / "finger.svg").string()));
    }
  }

  void AddStability(const Found& f) {
    const json& p = f.content;
    Listed(f.path, "periodic orbit and multipliers (dribble poincare --json)");
    doc_.Heading(2, "Stability: " + f.path.filename().string() +
                        (f.role == Role::kUnknown ? "" : " (" + RoleName(f.role) + ")"));
    const bool has = p.contains("multipliers");
    Line verdict = {Text("Study "), Code(Str(p, "study", "?")), Text(": "),
                    Code(Str(p, "status", "?")),
                    Text(" after " + Num(p.value("newton_iterations", json())) +
                         " Newton iteration(s), residual " + Num(p.value("residual", json()), 3) +
                         ", monodromy by " + Str(p, "jacobian", "?") + ".")};
    if (has) {
      verdict.push_back(Text(" Verdict: "));
      verdict.push_back(Strong(p.value("stable", false) ? "stable" : "UNSTABLE"));
      verdict.push_back(
          Text(", spectral radius " + Num(p.value("spectral_radius", json()), 6) + "."));
    } else if (!Str(p, "message").empty()) {
      verdict.push_back(Text(" " + Str(p, "message")));
    }
    doc_.Paragraph(verdict);
    if (!has) return;
    std::vector<std::vector<Line>> rows;
    const json neutral = p.value("neutral", json::array());
    int k = 0;
    for (const json& m : p["multipliers"]) {
      const double re = m[0].get<double>(), im = m[1].get<double>();
      rows.push_back({{Text(std::to_string(k++))},
                      {Text(FormatShort(re, 6))},
                      {Text(FormatShort(im, 6))},
                      {Text(FormatShort(std::hypot(re, im), 6))},
                      {Text(NeutralNote(neutral, re, im))}});
    }
    doc_.Table({"multiplier", "Re", "Im", "|μ|", "note"}, rows);
    const json ev = p.value("error_evolution", json::object());
    if (!ev.empty()) doc_.Paragraph(ErrorEvolutionLine(ev));
  }

  // The error evolution's periods are its errors after the first; a run that
  // failed early has fewer (none: it failed in the first period).
  static Line ErrorEvolutionLine(const json& ev) {
    const std::size_t errors = ev.value("errors", json::array()).size();
    const std::string status = Str(ev, "status", "?");
    if (status != "completed" || errors < 2) {
      return {Alert("Error evolution failed"),
              Text(" (status " + status + ") after " + std::to_string(errors > 0 ? errors - 1 : 0) +
                   " period(s): no contraction is measured.")};
    }
    return {Text("Error evolution over " + std::to_string(errors - 1) +
                 " periods: the observed envelope contracts by " +
                 Num(ev.value("observed_ratio", json()), 4) +
                 " per period, the spectral radius predicts " +
                 Num(ev.value("predicted_ratio", json()), 4) + ".")};
  }

  void AddSimulation(const Found& f) {
    const json& s = f.content;
    const fs::path dir = f.path.parent_path();
    Listed(f.path, "simulation summary with per-cycle metrics (dribble simulate --out)");
    for (const char* name : {"trajectory.csv", "events.csv", "controller.csv"}) {
      ListedIfExists(dir / name, "simulation time series");
    }
    doc_.Heading(2, "Simulation (" + Rel(dir) + "/)" +
                        (f.role == Role::kUnknown ? "" : ": " + RoleName(f.role)));
    const json cycles = s.value("cycles", json::array());
    doc_.Paragraph({Text("Outcome "), Code(Str(s, "outcome", "?")),
                    Text(", " + Num(s.value("periods_completed", json())) +
                         " period(s) of T = " + Num(s.value("period", json())) + " s." +
                         (Str(s, "message").empty() ? "" : " " + Str(s, "message")))});
    if (cycles.empty()) return;
    const json& last = cycles.back();
    std::vector<std::vector<Line>> rows;
    for (const char* name :
         {"contact_time_hand", "contact_time_floor", "peak_hand_force", "peak_floor_force",
          "peak_power", "energy_per_cycle", "apex_height", "peak_deflection", "deflection_ratio",
          "max_stress", "stress_safety_factor"}) {
      if (last.contains(name)) rows.push_back({{Code(name)}, {Text(Quantity(name, last[name]))}});
    }
    doc_.Table({"metric, cycle " + Num(last.value("cycle", json())), "value"}, rows);
    AddAnimation(dir);
    AddClosedLoop(s);
  }

  // The animation `dribble animate` wrote into the simulation's folder: the
  // GIF inlined (report.html stays one file), an MP4 linked.
  void AddAnimation(const fs::path& dir) {
    std::error_code ec;
    const fs::path gif = dir / "animation.gif";
    const fs::path mp4 = dir / "animation.mp4";
    if (fs::is_regular_file(gif, ec)) {
      Listed(gif, "animation of the simulation (dribble animate)");
      std::string views = "side view";
      std::ifstream in(dir / "animation.frames.json");
      const json meta = json::parse(in, nullptr, false);
      if (meta.is_object() && meta.contains("views") && meta["views"].is_array() &&
          meta["views"].size() == 2) {
        views = "side view along the finger and top view";
      }
      std::string frames;
      if (meta.is_object() && meta.contains("frames") && meta["frames"].is_number()) {
        frames = ", " + Num(meta["frames"]) + " frames";
      }
      doc_.Figure(
          Rel(gif),
          {Text("Animation of the simulation (" + views + frames + "), "), Link("GIF", Rel(gif))},
          DataUri(gif.string()));
    }
    if (fs::is_regular_file(mp4, ec)) {
      Listed(mp4, "animation of the simulation (dribble animate, MP4)");
      doc_.Paragraph({Text("Animation as MP4: "), FileLink(mp4)});
    }
  }

  // A closed-loop run's summary (simulate of a study with a controller):
  // per cycle the lateral error at its start, the observer's error and the
  // peak normal forces, true, measured and filtered.
  void AddClosedLoop(const json& s) {
    const json loop = s.value("closed_loop", json::object());
    const json cycles = loop.is_object() ? loop.value("cycles", json::array()) : json::array();
    if (!cycles.is_array() || cycles.empty()) return;
    doc_.Heading(3, "Closed loop");
    auto mm = [](const json& c, const char* key) {
      const json v = c.value(key, json());
      return v.is_number() ? FormatShort(v.get<double>() * 1e3, 4) : std::string("n/a");
    };
    auto newton = [](const json& c, const char* key) {
      const json v = c.value(key, json());
      return v.is_number() ? FormatShort(v.get<double>(), 4) : std::string("n/a");
    };
    std::vector<std::vector<Line>> rows;
    for (const json& c : cycles) {
      rows.push_back({{Text(Num(c.value("cycle", json())))},
                      {Text(mm(c, "lateral_error_start"))},
                      {Text(mm(c, "max_estimate_error"))},
                      {Text(mm(c, "estimate_error_end"))},
                      {Text(newton(c, "peak_normal_force"))},
                      {Text(newton(c, "peak_measured_normal_force"))},
                      {Text(newton(c, "peak_filtered_normal_force"))}});
    }
    const json first = cycles.front().value("lateral_error_start", json());
    const json last = cycles.back().value("lateral_error_start", json());
    Line line = {Text("Sample time " + Num(loop.value("sample_time", json())) + " s, " +
                      Num(loop.value("samples", json())) + " controller samples.")};
    if (first.is_number() && last.is_number() && first.get<double>() > 0 && cycles.size() > 1) {
      const double ratio =
          std::pow(last.get<double>() / first.get<double>(), 1.0 / (cycles.size() - 1));
      line.push_back(Text(" The lateral error goes from " +
                          FormatShort(first.get<double>() * 1e3, 4) + " mm to " +
                          FormatShort(last.get<double>() * 1e3, 4) + " mm, a factor " +
                          FormatShort(ratio, 3) + " per cycle."));
    }
    doc_.Paragraph(line);
    doc_.Table({"cycle", "lateral error at start [mm]", "observer error, max [mm]",
                "observer error at end [mm]", "peak normal force [N]", "peak measured [N]",
                "peak filtered [N]"},
               rows);
    for (const Found& p : r_.poincare) {
      if (Str(p.content, "study_hash") == Str(s, "study_hash") && IsClosedLoopOrbit(p.content)) {
        AddClosedLoopMultipliers(p);
      }
    }
  }

  // The closed loop's periodic orbit (a poincare output of the same study
  // content): its verdict and the multipliers that are not zero, largest
  // first; the zero ones (a controller state the map restarts) are counted.
  void AddClosedLoopMultipliers(const Found& f) {
    const json& p = f.content;
    doc_.Heading(3, "Closed-loop multipliers (" + Rel(f.path) + ")");
    if (!p.contains("multipliers") || !p["multipliers"].is_array()) {
      doc_.Paragraph({Text("Status "), Code(Str(p, "status", "?")),
                      Text(": no periodic orbit, so no multipliers. " + Str(p, "message"))});
      return;
    }
    std::vector<std::pair<double, std::pair<double, double>>> shown;
    std::size_t zero = 0;
    for (const json& m : p["multipliers"]) {
      const double re = m[0].get<double>(), im = m[1].get<double>();
      const double modulus = std::hypot(re, im);
      if (modulus < kZeroMultiplier) {
        ++zero;
      } else {
        shown.push_back({modulus, {re, im}});
      }
    }
    std::stable_sort(shown.begin(), shown.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    const json neutral = p.value("neutral", json::array());
    std::vector<std::vector<Line>> rows;
    for (const auto& [modulus, z] : shown) {
      rows.push_back({{Text(FormatShort(z.first, 6))},
                      {Text(FormatShort(z.second, 6))},
                      {Text(FormatShort(modulus, 6))},
                      {Text(NeutralNote(neutral, z.first, z.second))}});
    }
    doc_.Paragraph({Text("The closed loop's orbit (" + std::to_string(p["coordinates"].size()) +
                         " map coordinates: ball, hand servo, set-points and controller "
                         "states; Jacobian " +
                         Str(p, "jacobian", "?") + "): "),
                    Strong(p.value("stable", false) ? "stable" : "UNSTABLE"),
                    Text(", spectral radius " + Num(p.value("spectral_radius", json()), 6) +
                         " (neutral multipliers left out). " + std::to_string(shown.size()) +
                         " multiplier(s) with |μ| ≥ " + FormatShort(kZeroMultiplier) + ", " +
                         std::to_string(zero) + " below it (states the map restarts).")});
    doc_.Table({"Re μ", "Im μ", "|μ|", "note"}, rows);
  }

  void AddSweep(const Found& f) {
    const json& s = f.content;
    Listed(f.path, "sweep summary (dribble sweep --out)");
    ListedIfExists(f.path.parent_path() / "sweep.csv", "one row per sweep point");
    doc_.Heading(2, "Parameter sweep: " + Str(s, "param", "?"));
    auto axis = [](const json& a) {
      return Str(a, "param", "?") + " from " + Num(a.value("from", json())) + " to " +
             Num(a.value("to", json())) + " in " + Num(a.value("steps", json())) + " steps";
    };
    std::string axes = axis(s);
    if (s.contains("second")) axes += ", by " + axis(s["second"]);
    doc_.Paragraph({Text(axes + ": " + Num(s.value("converged", json())) + " of " +
                         Num(s.value("points", json())) + " points have a period-1 orbit.")});
    std::vector<Line> intervals;
    for (const json& i : s.value("stable_intervals", json::array())) {
      std::string text =
          "stable for " + Num(i.value("from", json())) + " .. " + Num(i.value("to", json()));
      if (i.contains("second")) text += " at " + Num(i["second"]);
      intervals.push_back({Text(text)});
    }
    if (intervals.empty()) intervals.push_back({Text("no stable interval")});
    doc_.Bullets(intervals);
    std::vector<std::vector<Line>> rows;
    for (const json& b : s.value("bifurcations", json::array())) {
      const json m = b.value("multiplier", json::array({0.0, 0.0}));
      rows.push_back(
          {{Code(Str(b, "kind"))},
           {Text(Num(b.value("value", json()), 6))},
           {Text(Num(m[0], 6) + (m[1].get<double>() < 0 ? " " : " +") + Num(m[1], 6) + "i")},
           {Text(b.value("stable_below", false) ? "below" : "above")}});
    }
    doc_.Table({"bifurcation", "at", "critical multiplier", "stable side"}, rows);
  }

  void AddPareto(const Found& f) {
    const json& p = f.content;
    Listed(f.path, "non-dominated designs (dribble optimize --pareto)");
    ListedIfExists(f.path.parent_path() / "pareto.csv",
                   "every feasible design of the front's runs");
    const json points = p.value("pareto", json::array());
    doc_.Heading(2, "Pareto front");
    doc_.Paragraph({Text(std::to_string(points.size()) + " non-dominated design(s) from " +
                         Num(p.value("evaluations", json())) + " evaluations.")});
    if (points.empty()) return;
    // value() returns a copy: keep it named, items() only refers to it.
    const json first_design = points[0].value("design", json::object());
    const json first_metrics = points[0].value("metrics", json::object());
    std::vector<std::string> header;
    for (const auto& item : first_design.items()) header.push_back(item.key() + " [SI]");
    for (const auto& item : first_metrics.items()) {
      header.push_back(item.key() + " [" + MetricUnit(item.key()).name + "]");
    }
    std::vector<std::vector<Line>> rows;
    for (const json& pt : points) {
      const json design = pt.value("design", json::object());
      const json metrics = pt.value("metrics", json::object());
      std::vector<Line> row;
      for (const auto& item : design.items()) row.push_back({Text(Num(item.value(), 5))});
      for (const auto& item : metrics.items()) {
        const json& v = item.value();
        row.push_back(
            {Text(v.is_number() ? FormatShort(v.get<double>() * MetricUnit(item.key()).factor, 5)
                                : Num(v))});
      }
      if (row.size() == header.size()) rows.push_back(row);
    }
    doc_.Table(header, rows);
  }

  void AddFigures() {
    const fs::path plots = root_ / "plots";
    std::error_code ec;
    if (!fs::is_directory(plots, ec)) return;
    doc_.Heading(2, "Figures");
    doc_.Paragraph({Text("Drawn by "), Code("dribble plot"), Text(" into "), FileLink(plots),
                    Text("; each figure is also there as SVG.")});
    int shown = 0;
    const fs::path index = plots / "plots.json";
    if (fs::is_regular_file(index, ec)) {
      const json listed = ReadJson(index);
      const json figures =
          listed.is_object() && listed.contains("figures") && listed["figures"].is_array()
              ? listed["figures"]
              : json::array();
      for (const json& fig : figures) {
        const fs::path png = plots / Str(fig, "png");
        const fs::path svg = plots / Str(fig, "svg");
        if (Str(fig, "png").empty() || !fs::is_regular_file(png, ec)) continue;
        Line caption = {Text(Str(fig, "title") + " (from "), Code(Str(fig, "source")), Text(")")};
        if (!Str(fig, "svg").empty() && fs::is_regular_file(svg, ec)) {
          caption.push_back(Text(", "));
          caption.push_back(Link("SVG", Rel(svg)));
        }
        // Inlined: report.html is one file that can be mailed (the
        // Markdown page links the PNG).
        doc_.Figure(Rel(png), caption, DataUri(png.string()));
        ++shown;
      }
    }
    if (shown > 0) return;
    // plots/ without its index (e.g. figures copied by hand): show what is there.
    for (const fs::path& p : SortedEntries(plots)) {
      if (p.extension() == ".png") {
        doc_.Figure(Rel(p), {Text(p.stem().string())}, DataUri(p.string()));
      }
    }
  }

  void AddFiles() {
    for (const fs::path& s : r_.stores) Listed(s, "evaluation journal (SQLite, --store)");
    doc_.Heading(2, "Files");
    std::vector<Line> items;
    for (const auto& [path, what] : files_) items.push_back({FileLink(path), Text(": " + what)});
    doc_.Bullets(items);
  }

  fs::path root_, report_dir_;
  const Results& r_;
  ReportDocument doc_;
  std::string note_;
  std::optional<Study> study_;  // the study file, when it is still there and parses
  std::vector<std::pair<fs::path, std::string>> files_;
};

}  // namespace

int RunReport(const ReportOptions& options, std::ostream& out, std::ostream& err) {
  std::error_code ec;
  const fs::path root(options.result_dir);
  if (options.result_dir.empty() || !fs::is_directory(root, ec)) {
    err << options.result_dir << ": not a folder (give the folder of the results)\n";
    return kExitBadInput;
  }
  fs::path md = options.out_file.empty() ? root / "report.md" : fs::path(options.out_file);
  if (md.extension() == ".html") md.replace_extension(".md");
  fs::path html = md;
  html.replace_extension(".html");
  Results results;
  try {
    Scan(root, &results);
    for (const fs::path& sub : SortedEntries(root)) {
      if (fs::is_directory(sub, ec) && sub.filename() != "plots") Scan(sub, &results);
    }
    Classify(&results);
  } catch (const BadResult& e) {
    err << e.what() << "\n";
    return kExitBadInput;
  }
  if (results.empty()) {
    err << options.result_dir << ": no dribble result found (expected optimization_result.json, "
        << "finger.json, a poincare --json output, summary.json, sweep_summary.json or "
        << "pareto.json, there or one folder down)\n";
    return kExitBadInput;
  }
  if (!fs::exists(root / "plots", ec)) {
    // The figures are part of the report: draw them first, in-process.
    PlotOptions plot;
    plot.input = root.string();
    plot.out_dir = (root / "plots").string();
    const int code = RunPlot(plot, out, err);
    if (code == kExitBadInput) {
      // Results without anything to draw (e.g. only an orbit that did not
      // converge) still make a report, just without figures.
      err << "dribble report: no figures for " << root.string() << "\n";
    } else if (code != kExitSuccess) {
      err << "dribble report: the figures could not be drawn, no report written\n";
      return code;
    }
  }
  const fs::path report_dir = fs::absolute(md).lexically_normal().parent_path();
  ReportDocument doc;
  try {
    ReportBuilder builder(root, report_dir, results);
    doc = builder.Build();
    const std::string title = "dribble report: " + builder.StudyName();
    WriteTextFile(md.string(), doc.ToMarkdown());
    WriteTextFile(html.string(), doc.ToHtml(title));
  } catch (const BadResult& e) {
    err << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << "dribble report: " << e.what() << "\n";
    return kExitComputationFailed;
  }
  // Only existing files are linked; a dangling link here is a bug of ours.
  for (const std::string& ref : doc.References()) {
    if (!fs::exists(report_dir / ref, ec)) {
      err << "dribble report: " << md.string() << " links to " << ref << ", which is missing\n";
      return kExitComputationFailed;
    }
  }
  out << "wrote " << md.string() << "\n"
      << "wrote " << html.string() << "\n";
  return kExitSuccess;
}

}  // namespace dribble
