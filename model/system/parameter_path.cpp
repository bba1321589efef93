#include "model/system/parameter_path.h"

#include <functional>
#include <utility>

namespace dribble {

namespace {

using Accessor = std::function<double*(ModelParams*)>;

// Every number of ModelFields() (the parameter tables of the structs), and
// the few that their own rules check instead of a range.
const std::vector<std::pair<std::string, Accessor>>& Table() {
  static const std::vector<std::pair<std::string, Accessor>> table = [] {
    std::vector<std::pair<std::string, Accessor>> rows;
    for (Field<ModelParams>& f : ModelFields()) rows.emplace_back(f.name, std::move(f.get));
    // The exponent's range depends on the law, the contact position's on
    // the strip's length (their Validate rules).
    rows.emplace_back("floor.exponent", [](ModelParams* p) { return &p->floor.contact.exponent; });
    rows.emplace_back("finger.contact_position",
                      [](ModelParams* p) { return &p->finger.contact_position; });
    // The older name of finger.material.youngs_modulus, which studies use.
    rows.emplace_back("finger.youngs_modulus",
                      [](ModelParams* p) { return &p->finger.material.youngs_modulus; });
    return rows;
  }();
  return table;
}

}  // namespace

double* FindParameter(ModelParams* params, const std::string& path) {
  const std::string key = path.rfind("model.", 0) == 0 ? path.substr(6) : path;
  for (const auto& [name, accessor] : Table()) {
    if (name == key) return accessor(params);
  }
  return nullptr;
}

std::vector<std::string> ParameterPaths() {
  std::vector<std::string> paths;
  for (const auto& entry : Table()) paths.push_back(entry.first);
  return paths;
}

}  // namespace dribble
