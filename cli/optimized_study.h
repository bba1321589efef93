#pragma once
/// `optimize --out` writes optimized_study.json: the study with the optimum's
/// design (and material) applied and its initial state on the optimum's
/// periodic orbit, at a section in flight (model/analysis/flight_section.h),
/// so that simulate and poincare on it start on the optimum's dribble.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/study.h"

namespace dribble {

struct OptimizedStudy {
  bool ok = false;
  std::string message;                  ///< why it was not written, when !ok
  std::string path;                     ///< the file written
  std::string hash;                     ///< its content hash (as `validate` prints it)
  double section_time = 0;              ///< initial_state.time written [s]
  double event_distance_s = 0;          ///< from the section to the nearest contact event [s]
  bool moved = false;                   ///< the section moved from the study's initial_state.time
  bool initial_state_on_orbit = false;  ///< false in closed loop: the study's is kept
};

/// Writes `out_dir`/optimized_study.json for the optimum `design` (physical
/// units, in the order of the study's optimize.variables) of `material`
/// (a catalogue name, or the study's own material's name). Relative file
/// paths of the study (hand.trajectory.file, $schema) are rewritten
/// relative to `out_dir`. The file is parsed back before it counts as
/// written: ok false (with the reason) when the optimum's orbit cannot be
/// solved, has no instant in flight far enough from its events, or the
/// written study does not parse.
/// Sets the number at a parameter path ("model.finger.width",
/// "finger.mount[0]", "finger.youngs_modulus") in a study's `model` object,
/// creating objects on the way; a material given by its catalogue name
/// becomes {"name": ...} so that one of its values can be set. Used for the
/// optimum's design and by the Python module's Study.with_values.
void SetJsonParameter(nlohmann::json* model, const std::string& path, double value);

OptimizedStudy WriteOptimizedStudy(const Study& study, const std::string& material,
                                   const std::vector<double>& design, const std::string& out_dir);

}  // namespace dribble
