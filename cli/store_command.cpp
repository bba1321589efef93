#include "cli/store_command.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <system_error>

#include <nlohmann/json.hpp>

#include "cli/atomic_file.h"
#include "cli/exit_codes.h"
#include "cli/output_directory.h"
#include "cli/python_runner.h"
#include "optim/evaluation_outcome.h"

#ifndef DRIBBLE_STORE_PLOT_SCRIPT
#error "DRIBBLE_STORE_PLOT_SCRIPT (path of cli/plot/dribble_store_plot.py) must be defined"
#endif

namespace dribble {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string Number(double value) {
  if (!std::isfinite(value)) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

// A short number for the text summary.
std::string Short(double value) {
  if (std::isnan(value)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

json NumberOrNull(double value) { return std::isfinite(value) ? json(value) : json(); }

// RFC 4180: quoted when it holds a comma, quote or line break.
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

// The study's optimize section inside the stored study JSON: the JSON itself
// when it is one (what dribble optimize records), or its "optimize" key when
// a whole study was recorded.
const json* OptimizeSection(const json& study) {
  if (!study.is_object()) return nullptr;
  const auto found = study.find("optimize");
  if (found != study.end() && found->is_object()) return &*found;
  if (study.contains("variables") || study.contains("objective") || study.contains("constraints")) {
    return &study;
  }
  return nullptr;
}

double NumberIn(const json& item, const char* key, double fallback) {
  const auto found = item.find(key);
  return found != item.end() && found->is_number() ? found->get<double>() : fallback;
}

DesignEvaluation AsEvaluation(const EvaluationRecord& r) {
  DesignEvaluation e;
  // An outcome no version wrote is judged as a failure.
  e.outcome = EvaluationOutcomeNamed(r.outcome).value_or(EvaluationOutcome::kInvalidParameters);
  e.message = r.message;
  e.metrics = r.metrics;
  return e;
}

bool Ok(const EvaluationRecord& r) { return r.outcome == "ok"; }

// A failure's reason: its message with every decimal number (one with a
// point or an exponent: "at most 90.81 % of the speed", "t = 0.31 s")
// written '#', so that the failures of one cause, which differ in their
// numbers only, are counted together. Integers ("k <= 4") are kept.
std::string Reason(const std::string& message) {
  std::string out;
  std::size_t i = 0;
  const auto digit = [&](std::size_t k) {
    return k < message.size() && message[k] >= '0' && message[k] <= '9';
  };
  while (i < message.size()) {
    const bool starts =
        digit(i) && (i == 0 || !(std::isalnum(static_cast<unsigned char>(message[i - 1])) ||
                                 message[i - 1] == '.'));
    if (!starts) {
      out += message[i++];
      continue;
    }
    std::size_t j = i;
    while (digit(j)) ++j;
    bool decimal = false;
    if (j < message.size() && message[j] == '.' && digit(j + 1)) {
      decimal = true;
      ++j;
      while (digit(j)) ++j;
    }
    if (j < message.size() && (message[j] == 'e' || message[j] == 'E')) {
      std::size_t k = j + 1;
      if (k < message.size() && (message[k] == '-' || message[k] == '+')) ++k;
      if (digit(k)) {
        decimal = true;
        j = k;
        while (digit(j)) ++j;
      }
    }
    out += decimal ? std::string("#") : message.substr(i, j - i);
    i = j;
  }
  return out;
}

// The feasible evaluation of lowest objective among `rows`, or null.
const JudgedEvaluation* Best(const std::vector<const JudgedEvaluation*>& rows) {
  const JudgedEvaluation* best = nullptr;
  for (const JudgedEvaluation* e : rows) {
    if (e->feasible && (best == nullptr || e->record.objective < best->record.objective)) best = e;
  }
  return best;
}

struct Counts {
  long total = 0, ok = 0, feasible = 0;
  std::map<std::string, long> by_outcome;
  /// (outcome, Reason(message)) of the failed evaluations -> count, and
  /// the first message of each.
  std::map<std::pair<std::string, std::string>, long> by_reason;
  std::map<std::pair<std::string, std::string>, std::string> example;
  void Add(const JudgedEvaluation& e) {
    ++total;
    ok += Ok(e.record) ? 1 : 0;
    feasible += e.feasible ? 1 : 0;
    ++by_outcome[e.record.outcome];
    if (!Ok(e.record)) {
      const std::pair<std::string, std::string> key{e.record.outcome, Reason(e.record.message)};
      if (by_reason[key]++ == 0) example[key] = e.record.message;
    }
  }
};

json NamedValuesJson(const std::vector<std::string>& names, const std::vector<double>& values) {
  json out = json::object();
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) out[names[i]] = values[i];
  return out;
}

json EvaluationJson(const StoreContents& c, const JudgedEvaluation& e) {
  json metrics = json::object();
  for (const auto& [name, value] : e.record.metrics) metrics[name] = value;
  json constraints = json::array();
  for (std::size_t i = 0; i < c.labels.size() && i < e.constraints.size(); ++i) {
    constraints.push_back(
        {{"constraint", c.labels[i].text}, {"g", NumberOrNull(e.constraints[i])}});
  }
  return {{"run", e.record.run},
          {"sequence", e.record.sequence},
          {"objective", NumberOrNull(e.record.objective)},
          {"design", NamedValuesJson(e.record.design_names, e.record.design)},
          {"metrics", metrics},
          {"constraints", constraints}};
}

// The reasons, most frequent first (then by outcome and reason).
std::vector<std::pair<std::pair<std::string, std::string>, long>> ByFrequency(
    const Counts& counts) {
  std::vector<std::pair<std::pair<std::string, std::string>, long>> sorted(counts.by_reason.begin(),
                                                                           counts.by_reason.end());
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  return sorted;
}

json CountsJson(const Counts& counts) {
  json reasons = json::array();
  for (const auto& [key, n] : ByFrequency(counts)) {
    reasons.push_back({{"outcome", key.first},
                       {"reason", key.second},
                       {"count", n},
                       {"example", counts.example.at(key)}});
  }
  return {{"evaluations", counts.total},
          {"ok", counts.ok},
          {"feasible", counts.feasible},
          {"by_outcome", counts.by_outcome},
          {"by_reason", reasons}};
}

constexpr const char* kBestMeans =
    "the feasible evaluation of lowest stored objective: outcome ok, finite objective and every "
    "constraint of the stored optimize section met (g <= 1e-6)";
constexpr const char* kBestMeansUnknown =
    "the stored study JSON has no optimize section: no constraint is judged, so feasible means "
    "outcome ok with a finite objective";

// Opens and reads a store for a command; false (with the message on `err`)
// when the path is bad input.
bool ReadForCommand(const std::string& path, StoreContents* contents, std::ostream& err) {
  std::error_code ec;
  if (path.empty() || !fs::exists(path, ec)) {
    err << path << ": no such file\n";
    return false;
  }
  if (!fs::is_regular_file(path, ec)) {
    err << path << ": not a study store (not a regular file)\n";
    return false;
  }
  try {
    *contents = ReadStoreContents(path);
  } catch (const std::exception& e) {
    err << e.what() << "\n";
    return false;
  }
  return true;
}

std::string LocateStorePlotScript() {
  return LocateScript(CurrentExecutable(), "dribble_store_plot.py", DRIBBLE_STORE_PLOT_SCRIPT);
}

}  // namespace

StoreContents ReadStoreContents(const std::string& path) {
  const std::unique_ptr<StudyStore> store = StudyStore::OpenReadOnly(path);
  StoreContents c;
  c.path = path;
  c.study_hash = store->study_hash();
  c.created_by_version = store->created_by_version();
  c.created_utc = store->created_utc();
  const json study = json::parse(store->study_json(), nullptr, /*allow_exceptions=*/false);
  if (study.is_object()) {
    const auto name = study.find("name");
    if (name != study.end() && name->is_string()) c.study_name = name->get<std::string>();
  }
  if (const json* optimize = OptimizeSection(study)) {
    c.constraints_known = true;
    const auto list = optimize->find("constraints");
    if (list != optimize->end() && list->is_array()) {
      for (const json& item : *list) {
        if (!item.is_object() || !item.contains("metric") || !item["metric"].is_string()) continue;
        MetricConstraint constraint;
        constraint.metric = item["metric"].get<std::string>();
        constraint.lower = NumberIn(item, "lower", constraint.lower);
        constraint.upper = NumberIn(item, "upper", constraint.upper);
        constraint.scale = NumberIn(item, "scale", constraint.scale);
        c.spec.constraints.push_back(constraint);
      }
    }
  }
  c.labels = ConstraintLabels(c.spec);
  for (EvaluationRecord& record : store->Evaluations()) {
    JudgedEvaluation e;
    e.constraints = ConstraintValues(c.spec, AsEvaluation(record));
    double worst = -std::numeric_limits<double>::infinity();
    for (const double g : e.constraints) worst = std::max(worst, g);
    e.feasible = Ok(record) && std::isfinite(record.objective) &&
                 (e.constraints.empty() || worst <= kStoreFeasibilityTolerance);
    e.record = std::move(record);
    c.evaluations.push_back(std::move(e));
  }
  return c;
}

std::string StoreCsv(const StoreContents& c) {
  // Value columns in order of first appearance over the whole store.
  std::vector<std::string> design_names, metric_names;
  std::set<std::string> seen_design, seen_metric;
  for (const JudgedEvaluation& e : c.evaluations) {
    for (const std::string& name : e.record.design_names) {
      if (seen_design.insert(name).second) design_names.push_back(name);
    }
    for (const auto& metric : e.record.metrics) {
      if (seen_metric.insert(metric.first).second) metric_names.push_back(metric.first);
    }
  }
  std::string out = "run,sequence,outcome,message,objective,feasible";
  for (const std::string& name : design_names) out += "," + CsvField("design." + name);
  for (const std::string& name : metric_names) out += "," + CsvField("metric." + name);
  for (const ConstraintLabel& label : c.labels) out += "," + CsvField("constraint." + label.text);
  out += "\n";
  for (const JudgedEvaluation& e : c.evaluations) {
    const EvaluationRecord& r = e.record;
    out += std::to_string(r.run) + "," + std::to_string(r.sequence) + "," + CsvField(r.outcome) +
           "," + CsvField(r.message) + "," + Number(r.objective) + "," + (e.feasible ? "1" : "0");
    for (const std::string& name : design_names) {
      const auto at = std::find(r.design_names.begin(), r.design_names.end(), name);
      out += ",";
      if (at != r.design_names.end()) out += Number(r.design[at - r.design_names.begin()]);
    }
    for (const std::string& name : metric_names) {
      out += ",";
      for (const auto& [metric, value] : r.metrics) {
        if (metric == name) out += Number(value);
      }
    }
    for (const double g : e.constraints) out += "," + Number(g);
    out += "\n";
  }
  return out;
}

namespace {

// The store's evaluations counted as a whole and run by run.
struct StoreSummary {
  Counts all;
  std::map<int, Counts> per_run;
  std::map<int, std::vector<const JudgedEvaluation*>> run_rows;
  const JudgedEvaluation* best = nullptr;  // over every run
  const char* best_means = nullptr;
};

StoreSummary Summarise(const StoreContents& c) {
  StoreSummary s;
  std::vector<const JudgedEvaluation*> rows;
  for (const JudgedEvaluation& e : c.evaluations) {
    s.all.Add(e);
    s.per_run[e.record.run].Add(e);
    s.run_rows[e.record.run].push_back(&e);
    rows.push_back(&e);
  }
  s.best = Best(rows);
  s.best_means = c.constraints_known ? kBestMeans : kBestMeansUnknown;
  return s;
}

json StoreShowJson(const StoreContents& c, const StoreSummary& s) {
  json runs = json::array();
  for (const auto& [run, counts] : s.per_run) {
    json entry = CountsJson(counts);
    entry["run"] = run;
    const JudgedEvaluation* run_best = Best(s.run_rows.at(run));
    entry["best"] = run_best ? EvaluationJson(c, *run_best) : json();
    runs.push_back(entry);
  }
  json doc = CountsJson(s.all);
  doc["store"] = c.path;
  doc["study"] = c.study_name.empty() ? c.study_hash : c.study_name;
  doc["study_name"] = c.study_name.empty() ? json() : json(c.study_name);
  doc["study_hash"] = c.study_hash;
  doc["created_by_version"] = c.created_by_version;
  doc["created_utc"] = c.created_utc;
  json constraints = json::array();
  for (const ConstraintLabel& label : c.labels) constraints.push_back(label.text);
  doc["constraints"] = constraints;
  doc["runs"] = runs;
  doc["best"] = s.best ? EvaluationJson(c, *s.best) : json();
  doc["best_means"] = s.best_means;
  return doc;
}

// The store's identity and its constraint list.
void PrintStoreHeader(const StoreContents& c, std::ostream& out) {
  out << "store        " << c.path << "\n";
  out << "study        " << (c.study_name.empty() ? c.study_hash : c.study_name) << "\n";
  out << "study hash   " << c.study_hash << "\n";
  out << "created      " << c.created_utc << " by " << c.created_by_version << "\n";
  out << "constraints  ";
  if (!c.constraints_known) {
    out << "unknown (the stored study JSON has no optimize section)\n";
  } else if (c.labels.empty()) {
    out << "none\n";
  } else {
    for (std::size_t i = 0; i < c.labels.size(); ++i) out << (i ? ", " : "") << c.labels[i].text;
    out << "\n";
  }
}

// Totals, outcomes, failure reasons and the runs.
void PrintStoreCounts(const StoreSummary& s, std::ostream& out) {
  const Counts& all = s.all;
  out << "evaluations  " << all.total << ": " << all.ok << " ok (" << all.feasible << " feasible), "
      << (all.total - all.ok) << " failed\n";
  out << "\nby outcome\n";
  for (const auto& [outcome, n] : all.by_outcome) out << "  " << outcome << "  " << n << "\n";
  out << "\nby failure reason\n";
  if (all.by_reason.empty()) out << "  (no failed evaluation)\n";
  for (const auto& [key, n] : ByFrequency(all)) {
    out << "  " << n << "  " << key.first << ": "
        << (key.second.empty() ? "(no message)" : key.second) << "\n";
  }
  out << "\nper run\n";
  for (const auto& [run, counts] : s.per_run) {
    out << "  run " << run << ": " << counts.total << " evaluations, " << counts.ok << " ok, "
        << counts.feasible << " feasible";
    if (const JudgedEvaluation* run_best = Best(s.run_rows.at(run))) {
      out << ", best objective " << Short(run_best->record.objective) << " at sequence "
          << run_best->record.sequence;
    }
    out << "\n";
  }
}

// The best feasible design: its design variables, metrics and constraint values.
void PrintBestDesign(const StoreContents& c, const StoreSummary& s, std::ostream& out) {
  out << "\nbest feasible design (" << s.best_means << ")\n";
  if (s.best == nullptr) {
    out << "  none\n";
    return;
  }
  const EvaluationRecord& r = s.best->record;
  out << "  run " << r.run << ", sequence " << r.sequence << ", objective " << Short(r.objective)
      << "\n";
  for (std::size_t i = 0; i < r.design.size(); ++i) {
    out << "  design." << r.design_names[i] << " = " << Short(r.design[i]) << "\n";
  }
  for (const auto& [name, value] : r.metrics)
    out << "  metric." << name << " = " << Short(value) << "\n";
  for (std::size_t i = 0; i < c.labels.size(); ++i) {
    out << "  constraint " << c.labels[i].text << ": g = " << Short(s.best->constraints[i]) << "\n";
  }
}

}  // namespace

int RunStoreShow(const StoreCommandOptions& options, std::ostream& out, std::ostream& err) {
  StoreContents c;
  if (!ReadForCommand(options.store_path, &c, err)) return kExitBadInput;
  const StoreSummary summary = Summarise(c);
  if (options.json) {
    out << StoreShowJson(c, summary).dump(2) << "\n";
    return kExitSuccess;
  }
  PrintStoreHeader(c, out);
  PrintStoreCounts(summary, out);
  PrintBestDesign(c, summary, out);
  return kExitSuccess;
}

int RunStoreExport(const StoreCommandOptions& options, std::ostream& out, std::ostream& err) {
  StoreContents c;
  if (!ReadForCommand(options.store_path, &c, err)) return kExitBadInput;
  const fs::path csv(options.csv_path);
  const fs::path folder = csv.parent_path().empty() ? fs::path(".") : csv.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    err << "--csv " << options.csv_path << ": no folder " << folder.string() << "\n";
    return kExitBadInput;
  }
  try {
    WriteFileAtomically(options.csv_path, StoreCsv(c));
  } catch (const std::exception& e) {
    err << e.what() << "\n";
    return kExitComputationFailed;
  }
  out << "wrote " << options.csv_path << " (" << c.evaluations.size() << " evaluations)\n";
  return kExitSuccess;
}

bool IsStoreInput(const std::string& input) {
  std::error_code ec;
  if (!fs::is_regular_file(input, ec)) return false;
  if (fs::path(input).extension() == ".sqlite") return true;
  std::ifstream file(input, std::ios::binary);
  char header[16] = {};
  file.read(header, sizeof header);
  return file.gcount() == 16 && std::string(header, 16) == std::string("SQLite format 3\0", 16);
}

int RunStorePlot(const PlotOptions& options, std::ostream& out, std::ostream& err) {
  StoreContents c;
  if (!ReadForCommand(options.input, &c, err)) return kExitBadInput;
  const std::string out_dir =
      options.out_dir.empty() ? DefaultPlotDir(options.input) : options.out_dir;
  if (!CheckOutputDirectory("--out", out_dir, err)) return kExitBadInput;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    err << "--out " << out_dir << ": cannot create: " << ec.message() << "\n";
    return kExitBadInput;
  }
  const std::string csv = (fs::path(out_dir) / "optimization_history.csv").string();
  try {
    WriteFileAtomically(csv, StoreCsv(c));
  } catch (const std::exception& e) {
    err << e.what() << "\n";
    return kExitComputationFailed;
  }
  const std::string script = LocateStorePlotScript();
  if (script.empty()) {
    err << "dribble plot: the plotting script dribble_store_plot.py is missing (looked in "
           "../share/dribble/ beside the executable and "
        << DRIBBLE_STORE_PLOT_SCRIPT << ")\n";
    return kExitComputationFailed;
  }
  const std::string python = PythonInterpreter();
  if (::access(python.c_str(), X_OK) != 0) {
    err << "dribble plot: no Python 3 interpreter at " << python
        << "; install Debian's python3-matplotlib\n";
    return kExitComputationFailed;
  }
  const ProcessResult run = RunProcess({python, script, "--out=" + out_dir, "--", csv}, out, err);
  if (!run.exited()) {
    err << "dribble plot: " << python << " " << script << " did not run to its end\n";
    return kExitComputationFailed;
  }
  if (run.exit_code == 3) {
    err << "dribble plot: " << python
        << " cannot import matplotlib; install Debian's python3-matplotlib\n";
    return kExitComputationFailed;
  }
  if (run.exit_code == kExitSuccess || run.exit_code == kExitBadInput) return run.exit_code;
  return kExitComputationFailed;
}

}  // namespace dribble
