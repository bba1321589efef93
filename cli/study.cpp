#include "cli/study.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "cli/controller_reader.h"
#include "cli/input_file.h"
#include "cli/json_reader.h"
#include "cli/trajectory_csv.h"
#include "model/physics/material.h"
#include "model/physics/normal_contact.h"

namespace dribble {

namespace {

using nlohmann::json;

// A dribble needs gravity to bring the ball back down (the model accepts 0
// for contact experiments); 100 m/s^2 is ten times the Earth's.
constexpr Range kStudyGravity = {0.1, 100.0, "m/s^2"};

// Ranges of the run settings: a run of a million periods or a day of wall
// time is more than any study asks for.
constexpr Range kImpactSpeed = Positive(100.0, "m/s");
constexpr Range kOutputInterval = NonNegative(1e3, "s");

constexpr Range kWallTime = Positive(86400.0, "s");  // a day
constexpr Range kPeriodCount = {1.0, static_cast<double>(kMaxStudyPeriods), ""};

// The form the content hash is taken of: object keys sorted (nlohmann keeps
// them so), and every number in one spelling whatever the study wrote: an
// integral value within +-2^53 as an integer (20 for 20, 20.0 and 2e1; 0
// for -0.0), any other as the shortest text of its double.
json CanonicalJson(const json& value) {
  constexpr double kMaxExactInteger = 9007199254740992.0;  // 2^53
  if (value.is_object()) {
    json out = json::object();
    for (const auto& item : value.items()) out[item.key()] = CanonicalJson(item.value());
    return out;
  }
  if (value.is_array()) {
    json out = json::array();
    for (const json& element : value) out.push_back(CanonicalJson(element));
    return out;
  }
  if (value.is_number_float()) {
    const double number = value.get<double>();
    if (number == std::floor(number) && std::abs(number) <= kMaxExactInteger) {
      return json(static_cast<std::int64_t>(number));
    }
  }
  return value;
}

void ReadLuGre(JsonObjectReader r, LuGreParams* f) {
  r.Read("enabled", &f->enabled);
  r.ReadFields(LuGreFields(), "", f);
  r.ReportUnknownKeys();
}

// "restitution": { "coefficient", "impact_speed" } instead of "damping"
// (Hunt-Crossley only): D = chi(e) K / v_in, docs/theory.md section 2.
void ReadRestitution(JsonObjectReader& floor, NormalContactParams* contact) {
  const bool has_damping = floor.Has("damping");
  JsonObjectReader r = floor.Object("restitution");
  if (!r.present()) return;
  double e = 0.0, impact_speed = kDefaultRestitutionImpactSpeed;
  bool ok = r.ReadRequired("coefficient", &e);
  if (ok && !(e > 0.0 && e <= 1.0)) {
    r.Problem("coefficient", "must be in (0, 1], got " + FormatNumber(e));
    ok = false;
  }
  if (r.Read("impact_speed", &impact_speed) && !kImpactSpeed.Contains(impact_speed)) {
    r.report()->RequireInRange(r.PathOf("impact_speed"), impact_speed, kImpactSpeed);
    ok = false;
  }
  r.ReportUnknownKeys();
  if (has_damping) {
    floor.Problem("restitution", "cannot be given together with damping (give one of them)");
  } else if (contact->law != NormalContactLaw::kHuntCrossley) {
    floor.Problem("restitution", "is only for law hunt_crossley, got " + ToString(contact->law));
  } else if (ok && contact->stiffness > 0.0) {
    contact->damping = HuntCrossleyDampingForRestitution(contact->stiffness, e, impact_speed);
  }
}

void ReadFloor(JsonObjectReader r, FloorParams* floor) {
  NormalContactParams& c = floor->contact;
  r.ReadEnum("law", kNormalContactLawNames, &c.law);
  r.ReadFields(NormalContactFields(), "", &c);  // stiffness, damping
  ReadRestitution(r, &c);
  r.Read("exponent", &c.exponent);
  ReadLuGre(r.Object("friction"), &floor->friction);
  r.ReportUnknownKeys();
}

// A catalogue name, or an object whose "name" may pick a catalogue entry to
// start from; any other name needs E, density and yield strength.
void ReadMaterial(JsonObjectReader& finger, Material* material) {
  const json* value = finger.Get("material");
  if (value == nullptr) return;
  const std::string path = finger.PathOf("material");
  if (value->is_string()) {
    const Material* entry = FindMaterial(value->get<std::string>());
    if (entry == nullptr) {
      finger.Problem("material", "must be a catalogue material (" + MaterialNames() +
                                     ") or an object, got " + DescribeJson(*value));
    } else {
      *material = *entry;
    }
    return;
  }
  if (!value->is_object()) {
    finger.Problem("material",
                   "must be a catalogue name or an object, got " + DescribeJson(*value));
    return;
  }
  JsonObjectReader r(value, path, finger.report());
  Material m{"custom", 0.0, 0.0, 0.0, 0.0, "study file"};
  r.Read("name", &m.name);
  const Material* base = FindMaterial(m.name);
  bool complete = true;
  if (base != nullptr) {
    m = *base;
    m.source += "; values given in the study override it";
    r.Read("youngs_modulus", &m.youngs_modulus);
    r.Read("density", &m.density);
    r.Read("yield_strength", &m.yield_strength);
  } else {
    complete = r.ReadRequired("youngs_modulus", &m.youngs_modulus) && complete;
    complete = r.ReadRequired("density", &m.density) && complete;
    complete = r.ReadRequired("yield_strength", &m.yield_strength) && complete;
  }
  r.Read("fatigue_strength", &m.fatigue_strength);
  r.ReportUnknownKeys();
  // An incomplete material keeps the default, so the model's "> 0" rules do
  // not repeat the "required" problems.
  if (complete) *material = m;
}

void ReadFinger(JsonObjectReader r, FingerParams* f) {
  ReadMaterial(r, &f->material);
  r.ReadFields(FingerFields(), "", f);
  // Checked by their own rules (against the length, the peak force), not a range.
  r.Read("contact_position", &f->contact_position);
  r.Read("slope_force", &f->slope_force);
  double mount[2];
  if (r.ReadNumbers("mount", 2, mount)) {
    f->mount_dx = mount[0];
    f->mount_dz = mount[1];
  }
  ReadLuGre(r.Object("friction"), &f->friction);
  r.ReportUnknownKeys();
}

std::string ResolvePath(const std::string& base_dir, const std::string& file) {
  const std::filesystem::path path(file);
  if (path.is_absolute() || base_dir.empty()) return path.lexically_normal().string();
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

// Returns false when the CSV could not be used (its problems are reported);
// the model's checks of the samples then have nothing to add.
bool ReadTrajectory(JsonObjectReader r, const std::string& base_dir, HandParams* hand) {
  TrajectoryParams* t = &hand->trajectory;
  const bool has_type = r.Has("type");
  if (!r.ReadEnum("type", kTrajectoryTypeNames, &t->type) && has_type) {
    return true;  // without a valid type, no key can be called unknown
  }
  bool csv_usable = true;
  if (t->type == TrajectoryType::kSine) {
    r.ReadFields(HandFields(), "trajectory.", hand);
  } else {
    std::string file;
    csv_usable = r.ReadRequired("file", &file);
    if (csv_usable) {
      TrajectoryCsvResult csv = ReadTrajectoryCsv(ResolvePath(base_dir, file));
      for (const auto& error : csv.errors) r.Problem("file", error);
      csv_usable = csv.ok();
      t->csv = std::move(csv.trajectory);
    }
  }
  r.ReportUnknownKeys();
  return csv_usable;
}

bool ReadHand(JsonObjectReader r, const std::string& base_dir, HandParams* hand) {
  r.ReadEnum("model", kHandModelTypeNames, &hand->model);
  const bool csv_usable = ReadTrajectory(r.Object("trajectory"), base_dir, hand);
  JsonObjectReader impedance = r.Object("impedance");
  impedance.ReadFields(HandFields(), "impedance.", hand);
  impedance.Read("acceleration_feedforward", &hand->impedance.acceleration_feedforward);
  impedance.ReportUnknownKeys();
  JsonObjectReader servo = r.Object("servo");
  servo.ReadFields(HandFields(), "servo.", hand);
  servo.ReportUnknownKeys();
  r.ReportUnknownKeys();
  return csv_usable;
}

void ReadModel(JsonObjectReader r, const std::string& base_dir, Study* study) {
  ModelParams& m = study->model;
  r.ReadRequired("dof", &m.dof);
  r.ReadFields(ModelFields(), "", &m);  // gravity, lost_radius
  JsonObjectReader ball = r.Object("ball");
  ball.ReadFields(BallFields(), "", &m.ball);
  ball.ReportUnknownKeys();
  ReadFloor(r.Object("floor"), &m.floor);
  ReadFinger(r.Object("finger"), &m.finger);
  const bool csv_usable = ReadHand(r.Object("hand"), base_dir, &m.hand);
  ReadController(r.Object("controller"), &m.controller);
  r.ReportUnknownKeys();

  // The physical rules live in model/, but for gravity, whose range a study
  // narrows. Problems of the trajectory samples get the CSV's name; after a
  // CSV error they would only repeat it.
  const std::string kCsvField = "hand.trajectory.file";
  r.report()->RequireInRange(r.PathOf("gravity"), m.gravity, kStudyGravity);
  const ValidationReport model_report = Validate(m);
  for (const auto& problem : model_report.problems()) {
    if (problem.path == "gravity") continue;
    if (problem.path != kCsvField) {
      r.Problem(problem.path, problem.message);
    } else if (csv_usable) {
      r.Problem(problem.path, m.hand.trajectory.csv.path + ": " + problem.message);
    }
  }
}

void ReadInitialState(JsonObjectReader r, InitialState* s) {
  r.ReadNumbers("position", 3, s->position.data());
  r.ReadNumbers("velocity", 3, s->velocity.data());
  r.ReadNumbers("angular_velocity", 3, s->angular_velocity.data());
  r.Read("time", &s->time);
  r.ReportUnknownKeys();
}

void ReadSolver(JsonObjectReader r, SolverParams* s) {
  r.ReadEnum("method", kIntegrationMethodNames, &s->method);
  r.Read("rtol", &s->rtol);
  r.Read("atol", &s->atol);
  r.Read("atol_bristle", &s->atol_bristle);
  r.Read("max_step", &s->max_step);
  r.Read("max_steps_per_period", &s->max_steps_per_period);
  r.Read("max_events_per_period", &s->max_events_per_period);
  r.Read("energy_error_control", &s->energy_error_control);
  r.Read("energy_rtol", &s->energy_rtol);
  r.Read("energy_atol", &s->energy_atol);
  r.Read("sensitivity_error_control", &s->sensitivity_error_control);
  r.Read("sensitivity_rtol", &s->sensitivity_rtol);
  r.Read("sensitivity_atol", &s->sensitivity_atol);
  r.Read("guard_watch_fraction", &s->guard_watch_fraction);
  r.ReportUnknownKeys();
  r.report()->Merge(Validate(*s), r.path());
}

void ReadSimulate(JsonObjectReader r, Study* study) {
  SimulationOptions& o = study->simulate;
  r.Read("cycles", &o.periods);
  r.Read("max_wall_time_s", &o.max_wall_time_s);
  r.Read("max_periods_without_hand_contact", &o.max_periods_without_hand_contact);
  r.Read("energy_quadratures", &o.energy_quadratures);
  if (r.Read("output_interval", &study->simulate_output_interval)) {
    r.report()->RequireInRange(r.PathOf("output_interval"), study->simulate_output_interval,
                               kOutputInterval);
  }
  r.ReportUnknownKeys();
  r.report()->Merge(Validate(o), r.path());
  if (o.periods >= 1) r.report()->RequireCount(r.PathOf("cycles"), o.periods, kPeriodCount);
  if (o.max_wall_time_s > 0.0) {
    r.report()->RequireInRange(r.PathOf("max_wall_time_s"), o.max_wall_time_s, kWallTime);
  }
}

void ReadPoincare(JsonObjectReader r, PoincareSettings* p) {
  r.Read("section_time", &p->map.section_time);
  r.ReadEnum("section", kPoincareSectionNames, &p->map.section);
  r.Read("max_periods_to_section", &p->map.max_periods_to_section);
  r.ReadEnum("jacobian", kMonodromyMethodNames, &p->map.method);
  r.Read("fd_relative_step", &p->map.fd_relative_step);
  r.Read("max_iterations", &p->orbit.max_iterations);
  r.Read("tolerance", &p->orbit.tolerance);
  r.Read("transient_periods", &p->orbit.transient_periods);
  r.Read("neutral_tolerance", &p->orbit.neutral_tolerance);
  // The map's and Newton's own rules (their Validate), at this section's paths.
  r.report()->Merge(Validate(p->map), r.path());
  r.report()->Merge(Validate(p->orbit), r.path());
  if (r.Read("error_evolution_periods", &p->error_evolution_periods)) {
    r.report()->RequireCount(r.PathOf("error_evolution_periods"), p->error_evolution_periods,
                             kPeriodCount);
  }
  if (const json* perturbation = r.Get("perturbation")) {
    if (!perturbation->is_object()) {
      r.Problem("perturbation",
                "must be an object {coordinate: value}, got " + DescribeJson(*perturbation));
    } else {
      for (const auto& [name, value] : perturbation->items()) {
        const std::string path = r.PathOf("perturbation." + name);
        if (!value.is_number()) {
          r.report()->Add(path, "must be a number, got " + DescribeJson(value));
        } else if (!kPerturbationRange.Contains(value.get<double>())) {
          r.report()->RequireInRange(path, value.get<double>(), kPerturbationRange);
        } else {
          p->perturbation.emplace_back(name, value.get<double>());
        }
      }
    }
  }
  r.ReportUnknownKeys();
}

// A list of a study that is longer than kMaxStudyListItems: reported, and
// then not read.
bool TooLong(JsonObjectReader& r, const std::string& key, const json& list) {
  if (!list.is_array() || list.size() <= kMaxStudyListItems) return false;
  r.Problem(key, "has " + std::to_string(list.size()) + " items, more than the limit of " +
                     std::to_string(kMaxStudyListItems));
  return true;
}

// A section's "robustness" object (optimize, sweep).
void ReadRobustness(JsonObjectReader robust, const ModelParams& model, RobustnessSettings* out) {
  if (!robust.present()) return;
  out->robust = true;
  RobustnessOptions& o = out->options;
  const json* list = robust.Get("spreads");
  if (list != nullptr && !list->is_array()) {
    robust.Problem("spreads", "must be an array of {path, relative}, got " + DescribeJson(*list));
  } else if (list != nullptr && !TooLong(robust, "spreads", *list)) {
    for (std::size_t i = 0; i < list->size(); ++i) {
      JsonObjectReader item(&(*list)[i], robust.PathOf("spreads") + "[" + std::to_string(i) + "]",
                            robust.report());
      ParameterSpread spread;
      item.ReadRequired("path", &spread.path);
      item.Read("relative", &spread.relative);
      item.ReportUnknownKeys();
      o.spreads.push_back(spread);
    }
  }
  JsonObjectReader noise = robust.Object("sensor_noise");
  if (noise.present()) {
    o.sensor_noise.enabled = true;
    double level = 0.0;
    if (noise.Read("force", &level)) o.sensor_noise.force = level;
    if (noise.Read("torque", &level)) o.sensor_noise.torque = level;
    noise.ReportUnknownKeys();
  }
  robust.Read("samples", &o.samples);
  int robust_seed = static_cast<int>(o.seed);
  if (robust.Read("seed", &robust_seed)) o.seed = static_cast<unsigned>(robust_seed);
  robust.Read("quantile", &o.quantile);
  robust.ReportUnknownKeys();
  robust.report()->Merge(Validate(o, model), robust.path());
}

// A section's "evaluation" object: how each design is scored.
void ReadScoring(JsonObjectReader r, const ModelParams& model, DesignScoring* scoring) {
  if (!r.present()) return;
  r.ReadEnum("kind", kEvaluationKindNames, &scoring->kind);
  r.Read("cycles", &scoring->cycles);
  r.ReportUnknownKeys();
  if (scoring->cycles < 2 || scoring->cycles > 10000) {
    r.Problem("cycles",
              "must be in [2, 10000] (a trial needs a transient and a steady cycle), got " +
                  std::to_string(scoring->cycles));
  }
  if (scoring->kind == EvaluationKind::kClosedLoopTrial && !model.controller.enabled) {
    r.Problem("kind", "closed_loop_trial needs the closed loop (model.controller.enabled true)");
  }
}

// A sensor_noise level would override, in every sample, the level a sweep
// axis varies: the sweep would repeat one point.
void RejectNoiseLevelsTheAxesSweep(JsonObjectReader& r, const SweepOptions& sweep,
                                   const SensorNoiseSpread& noise) {
  const auto swept = [&](const std::string& param) {
    for (const SweepAxis* axis : {&sweep.first, sweep.second ? &*sweep.second : nullptr}) {
      if (axis && (axis->path == "model.controller.sensor." + param ||
                   axis->path == "controller.sensor." + param)) {
        return true;
      }
    }
    return false;
  };
  if (noise.force && swept("force_noise")) {
    r.Problem("robustness.sensor_noise.force",
              "sets every sample's force noise, which the sweep axis "
              "model.controller.sensor.force_noise varies: give one of them");
  }
  if (noise.torque && swept("torque_noise")) {
    r.Problem("robustness.sensor_noise.torque",
              "sets every sample's torque noise, which the sweep axis "
              "model.controller.sensor.torque_noise varies: give one of them");
  }
}

void ReadSweepAxis(JsonObjectReader& r, SweepAxis* axis) {
  r.ReadRequired("param", &axis->path);
  r.ReadRequired("from", &axis->from);
  r.ReadRequired("to", &axis->to);
  r.Read("steps", &axis->steps);
  r.Read("log", &axis->log_scale);
}

void ReadSweep(JsonObjectReader r, const ModelParams& model, SweepSettings* s) {
  if (!r.present()) return;
  s->present = true;
  ReadSweepAxis(r, &s->options.first);
  JsonObjectReader second = r.Object("second");
  if (second.present()) {
    SweepAxis axis;
    ReadSweepAxis(second, &axis);
    second.ReportUnknownKeys();
    s->options.second = axis;
  }
  r.Read("threads", &s->options.threads);
  r.Read("chunk_size", &s->options.chunk_size);
  r.Read("chunk_transient_periods", &s->options.chunk_transient_periods);
  r.Read("locate_bifurcations", &s->options.locate_bifurcations);
  r.Read("bisection_steps", &s->options.bisection_steps);
  ReadScoring(r.Object("evaluation"), model, &s->scoring);
  ReadRobustness(r.Object("robustness"), model, &s->robustness);
  if (s->robustness.robust && s->scoring.kind != EvaluationKind::kClosedLoopTrial) {
    r.Problem("robustness",
              "is for closed-loop trial sweeps (evaluation.kind \"closed_loop_trial\")");
  }
  RejectNoiseLevelsTheAxesSweep(r, s->options, s->robustness.options.sensor_noise);
  r.ReportUnknownKeys();
  ValidationReport rules = Validate(s->options, model);
  // Validate() names the axes "sweep" and "sweep.second"; the JSON keys are
  // param/from/to/steps/log under them, threads at the top of the section.
  for (const auto& p : rules.problems()) {
    r.report()->Add(p.path.rfind("sweep", 0) == 0 ? p.path : "sweep." + p.path, p.message);
  }
}

// Reads the array of objects at `key` item by item (`read_item` on each, its
// unknown keys reported); false when the list is longer than the limit
// (reported, not read). A missing key is no list and no problem.
template <typename ReadItem>
bool ReadObjectArray(JsonObjectReader& r, const char* key, ReadItem&& read_item) {
  const json* value = r.Get(key);
  if (value == nullptr) return true;
  if (!value->is_array()) {
    r.Problem(key, "must be an array, got " + DescribeJson(*value));
    return true;
  }
  if (TooLong(r, key, *value)) return false;
  for (std::size_t i = 0; i < value->size(); ++i) {
    JsonObjectReader item(&(*value)[i], r.PathOf(key) + "[" + std::to_string(i) + "]", r.report());
    read_item(item);
    item.ReportUnknownKeys();
  }
  return true;
}

// optimize.variables, objective and constraints, with their rules.
void ReadDesignProblem(JsonObjectReader& r, const ModelParams& model, OptimizeSettings* s) {
  const bool variables_read = ReadObjectArray(r, "variables", [&](JsonObjectReader& item) {
    DesignVariable v;
    v.initial = std::numeric_limits<double>::quiet_NaN();
    item.Read("name", &v.name);
    item.ReadRequired("path", &v.path);
    item.ReadRequired("lower", &v.lower);
    item.ReadRequired("upper", &v.upper);
    item.Read("log", &v.log_scale);
    item.Read("initial", &v.initial);
    if (v.name.empty()) v.name = v.path;
    const ValidationReport rules = Validate(v, model);
    item.report()->Merge(rules, item.path());
    s->variables.push_back(v);
  });
  const bool objective_read = ReadObjectArray(r, "objective", [&](JsonObjectReader& item) {
    ObjectiveTerm t;
    item.ReadRequired("metric", &t.metric);
    item.Read("weight", &t.weight);
    item.Read("scale", &t.scale);
    std::size_t goal = 0;
    if (item.ReadChoice("goal", {"minimize", "maximize"}, &goal)) t.maximize = goal == 1;
    s->objective.terms.push_back(t);
  });
  const bool constraints_read = ReadObjectArray(r, "constraints", [&](JsonObjectReader& item) {
    MetricConstraint c;
    item.ReadRequired("metric", &c.metric);
    item.Read("lower", &c.lower);
    item.Read("upper", &c.upper);
    item.Read("scale", &c.scale);
    s->objective.constraints.push_back(c);
  });
  if (variables_read && s->variables.empty()) {
    r.Problem("variables", "is required: at least one design variable");
  }
  // Objective/constraint rules with their JSON paths.
  if (objective_read && constraints_read) {
    const ValidationReport objective_rules = Validate(s->objective);
    for (const auto& p : objective_rules.problems()) r.report()->Add(r.PathOf(p.path), p.message);
  }
}

// The optimiser's own settings (optimize.backend ...) and their rules.
void ReadOptimizerOptions(JsonObjectReader& r, OptimizerOptions* o) {
  r.Read("backend", &o->backend);
  r.Read("max_evaluations", &o->max_evaluations);
  r.Read("xtol_rel", &o->xtol_rel);
  r.Read("ftol_rel", &o->ftol_rel);
  r.Read("multistart", &o->multistart);
  int seed = static_cast<int>(o->seed);
  if (r.Read("seed", &seed)) o->seed = static_cast<unsigned>(seed);
  r.Read("failure_penalty", &o->failure_penalty);
  r.Read("fd_step", &o->fd_step);
  r.Read("ipopt_tolerance", &o->ipopt_tolerance);
  r.ReadEnum("gradient", kGradientMethodNames, &o->gradient);
}

// optimize.pareto: the front's metrics (required) and levels.
void ReadPareto(JsonObjectReader pareto, ParetoOptions* settings) {
  if (!pareto.present()) return;
  const json* list = pareto.Get("metrics");
  if (list == nullptr || !list->is_array()) {
    pareto.Problem("metrics", "is required: an array of {metric, goal, scale}");
  } else {
    ReadObjectArray(pareto, "metrics", [&](JsonObjectReader& item) {
      ParetoMetric m;
      item.ReadRequired("metric", &m.metric);
      item.Read("scale", &m.scale);
      std::size_t goal = 0;
      if (item.ReadChoice("goal", {"minimize", "maximize"}, &goal)) m.maximize = goal == 1;
      settings->metrics.push_back(m);
    });
  }
  pareto.Read("levels", &settings->levels);
  pareto.ReportUnknownKeys();
  const ValidationReport pareto_rules = Validate(*settings);
  for (const auto& p : pareto_rules.problems()) pareto.report()->Add(p.path, p.message);
}

// optimize.materials: catalogue names to optimise the design for, each.
void ReadMaterials(JsonObjectReader& r, std::vector<std::string>* names) {
  const json* materials = r.Get("materials");
  if (materials == nullptr) return;
  if (!materials->is_array()) {
    r.Problem("materials", "must be an array of catalogue names, got " + DescribeJson(*materials));
    return;
  }
  if (TooLong(r, "materials", *materials)) return;
  for (std::size_t i = 0; i < materials->size(); ++i) {
    const json& m = (*materials)[i];
    const std::string path = "materials[" + std::to_string(i) + "]";
    if (!m.is_string() || FindMaterial(m.get<std::string>()) == nullptr) {
      r.Problem(path,
                "must be a catalogue material (" + MaterialNames() + "), got " + DescribeJson(m));
    } else {
      names->push_back(m.get<std::string>());
    }
  }
}

void ReadOptimize(JsonObjectReader r, const ModelParams& model, OptimizeSettings* s) {
  if (!r.present()) return;
  s->present = true;
  ReadDesignProblem(r, model, s);
  ReadOptimizerOptions(r, &s->optimizer);
  RobustnessSettings robustness;
  ReadRobustness(r.Object("robustness"), model, &robustness);
  s->robust = robustness.robust;
  s->robustness = robustness.options;
  ReadScoring(r.Object("evaluation"), model, &s->scoring);
  ReadPareto(r.Object("pareto"), &s->pareto);
  if (!s->pareto.metrics.empty() && s->scoring.kind != EvaluationKind::kOrbit) {
    r.Problem("pareto",
              "scores designs by their orbit: not with evaluation.kind \"closed_loop_trial\"");
  }
  const ValidationReport optimizer_rules = Validate(s->optimizer);
  for (const auto& p : optimizer_rules.problems()) r.report()->Add(p.path, p.message);
  ReadMaterials(r, &s->materials);
  r.ReportUnknownKeys();
}

// "notes": a string, or an array of strings (lines) for long traces.
void ReadNotes(JsonObjectReader& r, std::string* notes) {
  const json* value = r.Get("notes");
  if (value == nullptr) return;
  if (value->is_string()) {
    *notes = value->get<std::string>();
    return;
  }
  if (!value->is_array()) {
    r.Problem("notes", "must be a string or an array of strings, got " + DescribeJson(*value));
    return;
  }
  std::string text;
  for (std::size_t i = 0; i < value->size(); ++i) {
    const json& line = (*value)[i];
    if (!line.is_string()) {
      r.Problem("notes[" + std::to_string(i) + "]", "must be a string, got " + DescribeJson(line));
      continue;
    }
    text += (i == 0 ? "" : "\n") + line.get<std::string>();
  }
  *notes = text;
}

}  // namespace

OrbitSettings StudyOrbitSettings(const Study& study) {
  OrbitSettings s;
  s.solver = study.solver;
  s.map = study.poincare_settings.map;
  s.orbit = study.poincare_settings.orbit;
  return s;
}

std::vector<NamedRange> StudyRanges() {
  std::vector<NamedRange> rows;
  AppendRanges(ModelRanges(), "model", &rows);
  for (NamedRange& row : rows) {
    if (row.name == "model.gravity") row.range = kStudyGravity;
  }
  AppendRanges(InitialStateRanges(), "initial_state", &rows);
  AppendRanges(SolverRanges(), "solver", &rows);
  AppendRanges({{"floor.restitution.impact_speed", kImpactSpeed}}, "model", &rows);
  AppendRanges({{"cycles", kPeriodCount},
                {"max_wall_time_s", kWallTime},
                {"output_interval", kOutputInterval}},
               "simulate", &rows);
  AppendRanges(ReturnMapOptionRanges(), "poincare", &rows);
  AppendRanges(OrbitOptionRanges(), "poincare", &rows);
  AppendRanges({{"error_evolution_periods", kPeriodCount}}, "poincare", &rows);
  return rows;
}

namespace {

// The Poincare section a study may use: time only in closed loop, and the
// initial state's time (mod T), which becomes the section time.
void CheckPoincareSection(Study* study_out, ValidationReport* report_out) {
  Study& study = *study_out;
  ValidationReport& report = *report_out;
  if (study.poincare_settings.map.section != PoincareSection::kTime &&
      study.model.controller.enabled) {
    // The sampled controller's grid and observer mode are not coordinates of
    // an event section (model/return_map.h).
    report.Add("poincare.section",
               "'" + ToString(study.poincare_settings.map.section) +
                   "' is for the open loop; with model.controller.enabled use \"time\"");
  }
  // The map's first point is the initial state, so the section is its time
  // (mod T); another section time would need a state there.
  double& section = study.poincare_settings.map.section_time;
  const double t0 = study.initial_state.time;
  // The hand period: the sine's, or the span of a measured trajectory's samples.
  const TrajectoryParams& trajectory = study.model.hand.trajectory;
  const std::vector<double>& samples = trajectory.csv.time;
  const double period = trajectory.type == TrajectoryType::kSine ? trajectory.sine.period
                        : samples.size() >= 2                    ? samples.back() - samples.front()
                                                                 : 0.0;
  if (study.poincare.contains("section_time") && period > 0.0) {
    const double k = std::round((section - t0) / period);
    if (std::abs(section - t0 - k * period) > 1e-12 * std::max(1.0, std::abs(t0))) {
      report.Add("poincare.section_time",
                 "must equal initial_state.time (" + FormatNumber(t0) +
                     ") modulo the hand period " + FormatNumber(period) +
                     ": the section is where the initial state lies; got " + FormatNumber(section));
    }
  }
  section = t0;
}

}  // namespace

StudyParseResult ParseStudy(const json& root, const std::string& base_dir) {
  StudyParseResult result;
  Study& study = result.study;
  ValidationReport& report = result.report;
  // The same content gives the same hash whatever the key order, layout and
  // spelling of its numbers.
  study.content_hash = Fnv1aHex(CanonicalJson(root).dump());

  JsonObjectReader r(&root, "", &report);
  r.Ignore("$schema");  // for editors only
  if (r.ReadRequired("schema_version", &study.schema_version) &&
      study.schema_version != kStudySchemaVersion) {
    r.Problem("schema_version", "must be " + std::to_string(kStudySchemaVersion) +
                                    " (the version this build reads), got " +
                                    std::to_string(study.schema_version));
  }
  if (r.ReadRequired("name", &study.name) && study.name.empty()) {
    r.Problem("name", "must not be empty, got \"\"");
  }
  ReadNotes(r, &study.notes);
  ReadModel(r.RequiredObject("model"), base_dir, &study);
  study.has_initial_state = root.is_object() && root.contains("initial_state");
  ReadInitialState(r.Object("initial_state"), &study.initial_state);
  ReadSolver(r.Object("solver"), &study.solver);
  ReadSimulate(r.Object("simulate"), &study);
  if (study.has_initial_state) {
    report.Merge(Validate(study.initial_state, study.model), "initial_state");
  }
  study.poincare = r.RawObject("poincare");
  // Parsed from the raw copy, so a non-object is reported once (above).
  ReadPoincare(JsonObjectReader(&study.poincare, "poincare", &report), &study.poincare_settings);
  CheckPoincareSection(&study, &report);
  study.sweep = r.RawObject("sweep");
  if (study.sweep.is_object() && !study.sweep.empty()) {
    ReadSweep(JsonObjectReader(&study.sweep, "sweep", &report), study.model, &study.sweep_settings);
  }
  study.optimize = r.RawObject("optimize");
  if (study.optimize.is_object() && !study.optimize.empty()) {
    ReadOptimize(JsonObjectReader(&study.optimize, "optimize", &report), study.model,
                 &study.optimize_settings);
  }
  // A closed-loop trial starts where the study's initial state puts the
  // ball and the observer's guess.
  const auto needs_start = [&](const DesignScoring& scoring, const char* path) {
    if (scoring.kind == EvaluationKind::kClosedLoopTrial && !study.has_initial_state) {
      report.Add(path, "closed_loop_trial needs the study's initial_state (the trial's start)");
    }
  };
  needs_start(study.optimize_settings.scoring, "optimize.evaluation.kind");
  needs_start(study.sweep_settings.scoring, "sweep.evaluation.kind");
  study.export_section = r.RawObject("export");
  r.ReportUnknownKeys();
  return result;
}

StudyParseResult ParseStudyText(const std::string& text, const std::string& base_dir,
                                const std::string& source) {
  ValidationReport syntax;
  json root;
  StudyParseResult result;
  if (ParseJsonText(text, source, &root, &syntax)) result = ParseStudy(root, base_dir);
  result.report.Merge(syntax);
  result.study.source_path = source;
  return result;
}

StudyParseResult LoadStudy(const std::string& path) {
  StudyParseResult result;
  result.study.source_path = path;
  // Result files record the study's path as JSON text, which must be UTF-8:
  // refused here, before any work, rather than after an optimisation.
  if (!IsValidUtf8(path)) {
    result.report.Add(ValidUtf8(path),
                      "the file name is not valid UTF-8 (results record it as "
                      "JSON text); rename the file");
    return result;
  }
  std::string text, error;
  if (!ReadInputFile(path, kMaxStudyFileBytes, &text, &error)) {
    result.report.Add(path, "cannot read the study file: " + error);
    return result;
  }
  return ParseStudyText(text, std::filesystem::path(path).parent_path().string(), path);
}

bool LoadStudyOrReport(const std::string& path, std::ostream& err, StudyParseResult* parsed) {
  *parsed = LoadStudy(path);
  if (parsed->ok()) return true;
  err << path << ": " << parsed->report.problems().size() << " problem(s)\n"
      << parsed->report.ToString();
  return false;
}

}  // namespace dribble
