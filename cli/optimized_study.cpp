#include "cli/optimized_study.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/study_writer.h"
#include "model/analysis/flight_section.h"
#include "model/analysis/return_map.h"
#include "model/system/parameter_path.h"
#include "optim/design_evaluation.h"
#include "optim/design_space.h"

namespace dribble {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// The study's model with the optimum's material and design.
ModelParams OptimumParams(const Study& study, const std::string& material,
                          const std::vector<double>& design) {
  ModelParams params = study.model;
  if (material != params.finger.material.name) {
    if (const Material* m = FindMaterial(material)) params.finger.material = *m;
  }
  return DesignSpace(study.optimize_settings.variables, params).Apply(params, design);
}

// The optimum's state on its orbit at the section, as the optimiser solved it.
bool OrbitStart(const DribbleModel& model, const Study& study, HybridState* start,
                std::string* message) {
  const OrbitSolution solution =
      SolveDesignOrbit(model, StudyStart(study), StudyOrbitSettings(study));
  if (!solution.ok()) {
    *message = "the optimum has no periodic orbit: " + solution.orbit.message;
    return false;
  }
  start->x = solution.on_orbit.state;
  start->t = solution.on_orbit.time;
  start->mode = model.ModeAt(start->t, start->x);
  return true;
}

// The design's own values into the study's model section. The area moment
// is a thickness in the file.
// An array element (finger.mount[1], controller.setpoint[0]) is written
// with every element of its array, so that an array the study leaves out
// is complete ([dx, dz], not [null, dz]).
void SetArrayParameter(json* model, const std::string& element_path, const ModelParams& params) {
  ModelParams values = params;
  const std::string array = element_path.substr(0, element_path.find('['));
  for (int k = 0;; ++k) {
    const std::string path = array + "[" + std::to_string(k) + "]";
    const double* value = FindParameter(&values, path);
    if (value == nullptr) return;
    SetJsonParameter(model, path, *value);
  }
}

void ApplyDesign(const Study& study, const ModelParams& params, json* root) {
  json& model = (*root)["model"];
  for (const DesignVariable& v : study.optimize_settings.variables) {
    const bool area = v.path == "finger.area_moment" || v.path == "model.finger.area_moment";
    const std::string path = area ? "finger.thickness" : v.path;
    if (path.find('[') != std::string::npos) {
      SetArrayParameter(&model, path, params);
    } else {
      SetJsonParameter(&model, path, GetDesignParameter(params, path));
    }
  }
}

}  // namespace

void SetJsonParameter(json* model, const std::string& path, double value) {
  std::string key = path.rfind("model.", 0) == 0 ? path.substr(6) : path;
  if (key == "finger.youngs_modulus") key = "finger.material.youngs_modulus";
  std::vector<std::string> parts;
  std::stringstream in(key);
  for (std::string part; std::getline(in, part, '.');) parts.push_back(part);
  json* node = model;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    json& child = (*node)[parts[i]];
    // A catalogue name becomes {"name": ...} so a material value can be set.
    if (child.is_string()) child = json{{"name", child.get<std::string>()}};
    node = &child;
  }
  const std::string& last = parts.back();
  const auto bracket = last.find('[');
  if (bracket == std::string::npos) {
    (*node)[last] = value;
  } else {
    (*node)[last.substr(0, bracket)][std::stoul(last.substr(bracket + 1))] = value;
  }
}

OptimizedStudy WriteOptimizedStudy(const Study& study, const std::string& material,
                                   const std::vector<double>& design, const std::string& out_dir) {
  OptimizedStudy out;
  const ModelParams params = OptimumParams(study, material, design);
  InitialState initial = study.initial_state;
  if (!params.controller.enabled) {
    const DribbleModel model(params, study.initial_state.position);
    HybridState start;
    if (!OrbitStart(model, study, &start, &out.message)) return out;
    const FlightSection section = PlaceSectionInFlight(model, study.solver, start);
    if (!section.ok) {
      out.message = "the optimum's orbit: " + section.message;
      return out;
    }
    initial = section.state;
    out.moved = section.moved;
    out.event_distance_s = section.event_distance_s;
    out.initial_state_on_orbit = true;
  }
  out.section_time = initial.time;
  const std::string note =
      "Written by dribble optimize from " + study.source_path + " (hash " + study.content_hash +
      "): the optimum's design" +
      (out.initial_state_on_orbit ? ", with initial_state on its periodic orbit, in flight"
                                  : "; closed loop: the study's initial_state is kept") +
      ".";
  const std::string path =
      (fs::path(out_dir.empty() ? "." : out_dir) / "optimized_study.json").string();
  const WrittenStudy written =
      WriteStudyVariant(study, initial, study.name + "_optimum", note, path, [&](json* root) {
        if (material != study.model.finger.material.name) {
          (*root)["model"]["finger"]["material"] = material;
        }
        ApplyDesign(study, params, root);
      });
  out.path = written.path;
  out.hash = written.hash;
  out.ok = written.ok;
  out.message = written.ok ? "" : "the optimum's study: " + written.message;
  return out;
}

}  // namespace dribble
