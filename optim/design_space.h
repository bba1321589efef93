#pragma once
/// The design space: named variables mapped onto model parameters by their
/// study path, with bounds and optional log scaling. Optimisers work in
/// scaled coordinates u in [0, 1]^n; they never see the model's layout.
#include <string>
#include <vector>

#include "model/core/validation.h"
#include "model/system/model_params.h"

namespace dribble {

struct DesignVariable {
  std::string name;  ///< as reported (defaults to the path)
  std::string path;  ///< model parameter path, or "finger.area_moment" (sets the thickness)
  double lower = 0.0, upper = 0.0;  ///< bounds in physical units
  bool log_scale = false;           ///< scale logarithmically (E, I_y, thickness)
  double initial = 0.0;             ///< start; NaN: the base model's value
};

/// Field names relative to the variable ("lower", "upper", "path").
ValidationReport Validate(const DesignVariable& v, const ModelParams& base);

class DesignSpace {
 public:
  /// Throws InvalidParameters (paths "variables[i].…") for invalid variables.
  DesignSpace(std::vector<DesignVariable> variables, const ModelParams& base);

  int size() const { return static_cast<int>(variables_.size()); }
  const std::vector<DesignVariable>& variables() const { return variables_; }
  std::vector<std::string> names() const;

  std::vector<double> ToPhysical(const std::vector<double>& scaled) const;
  std::vector<double> ToScaled(const std::vector<double>& physical) const;
  /// The initial design (physical units).
  std::vector<double> Initial() const;
  /// A copy of `base` with the design applied.
  ModelParams Apply(const ModelParams& base, const std::vector<double>& physical) const;
  /// The value of every variable in `params` (physical units).
  std::vector<double> Read(const ModelParams& params) const;

 private:
  std::vector<DesignVariable> variables_;
  ModelParams base_;
};

/// Sets a design variable's parameter; "finger.area_moment" sets the strip
/// thickness h = (12 I / b)^(1/3) for the current width.
void SetDesignParameter(ModelParams* params, const std::string& path, double value);
/// Reads it back (the area moment from b and h).
double GetDesignParameter(const ModelParams& params, const std::string& path);

}  // namespace dribble
