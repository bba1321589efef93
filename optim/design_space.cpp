#include "optim/design_space.h"

#include <cmath>
#include <stdexcept>

#include "model/physics/finger.h"
#include "model/system/parameter_path.h"

namespace dribble {

namespace {

bool IsAreaMoment(const std::string& path) {
  return path == "finger.area_moment" || path == "model.finger.area_moment";
}

}  // namespace

void SetDesignParameter(ModelParams* params, const std::string& path, double value) {
  if (IsAreaMoment(path)) {
    params->finger.thickness = std::cbrt(12.0 * value / params->finger.width);
    return;
  }
  double* p = FindParameter(params, path);
  if (p == nullptr) throw std::invalid_argument("unknown design parameter '" + path + "'");
  *p = value;
}

double GetDesignParameter(const ModelParams& params, const std::string& path) {
  if (IsAreaMoment(path)) return StripAreaMoment(params.finger.width, params.finger.thickness);
  ModelParams copy = params;
  const double* p = FindParameter(&copy, path);
  if (p == nullptr) throw std::invalid_argument("unknown design parameter '" + path + "'");
  return *p;
}

ValidationReport Validate(const DesignVariable& v, const ModelParams& base) {
  ValidationReport report;
  ModelParams copy = base;
  if (!IsAreaMoment(v.path) && FindParameter(&copy, v.path) == nullptr) {
    std::string list = "finger.area_moment";
    for (const auto& p : ParameterPaths()) list += ", " + p;
    report.Add("path", "unknown parameter '" + v.path + "' (expected one of: " + list + ")");
  }
  report.RequireFinite("lower", v.lower);
  report.RequireFinite("upper", v.upper);
  if (!(v.upper > v.lower)) {
    report.Add("upper",
               "must be > lower (" + FormatNumber(v.lower) + "), got " + FormatNumber(v.upper));
  }
  if (v.log_scale && !(v.lower > 0.0)) {
    report.Add("lower", "must be > 0 for a log-scaled variable, got " + FormatNumber(v.lower));
  }
  if (!std::isnan(v.initial) && !(v.initial >= v.lower && v.initial <= v.upper)) {
    report.Add("initial", "must lie in [lower, upper] = [" + FormatNumber(v.lower) + ", " +
                              FormatNumber(v.upper) + "], got " + FormatNumber(v.initial));
  }
  return report;
}

DesignSpace::DesignSpace(std::vector<DesignVariable> variables, const ModelParams& base)
    : variables_(std::move(variables)), base_(base) {
  ValidationReport report;
  if (variables_.empty()) report.Add("variables", "needs at least one design variable");
  for (std::size_t i = 0; i < variables_.size(); ++i) {
    if (variables_[i].name.empty()) variables_[i].name = variables_[i].path;
    report.Merge(Validate(variables_[i], base), "variables[" + std::to_string(i) + "]");
  }
  if (!report.ok()) throw InvalidParameters(report);
}

std::vector<std::string> DesignSpace::names() const {
  std::vector<std::string> out;
  for (const auto& v : variables_) out.push_back(v.name);
  return out;
}

std::vector<double> DesignSpace::ToPhysical(const std::vector<double>& u) const {
  std::vector<double> x(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) {
    const DesignVariable& v = variables_[i];
    x[i] = v.log_scale ? v.lower * std::pow(v.upper / v.lower, u[i])
                       : v.lower + (v.upper - v.lower) * u[i];
  }
  return x;
}

std::vector<double> DesignSpace::ToScaled(const std::vector<double>& x) const {
  std::vector<double> u(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const DesignVariable& v = variables_[i];
    u[i] = v.log_scale ? std::log(x[i] / v.lower) / std::log(v.upper / v.lower)
                       : (x[i] - v.lower) / (v.upper - v.lower);
  }
  return u;
}

std::vector<double> DesignSpace::Initial() const {
  std::vector<double> x;
  for (const auto& v : variables_) {
    const double value = std::isnan(v.initial) ? GetDesignParameter(base_, v.path) : v.initial;
    x.push_back(std::min(v.upper, std::max(v.lower, value)));
  }
  return x;
}

ModelParams DesignSpace::Apply(const ModelParams& base, const std::vector<double>& x) const {
  ModelParams p = base;
  // The area moment depends on the width: set widths first.
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i = 0; i < variables_.size(); ++i) {
      if (IsAreaMoment(variables_[i].path) == (pass == 1)) {
        SetDesignParameter(&p, variables_[i].path, x[i]);
      }
    }
  }
  return p;
}

std::vector<double> DesignSpace::Read(const ModelParams& params) const {
  std::vector<double> x;
  for (const auto& v : variables_) x.push_back(GetDesignParameter(params, v.path));
  return x;
}

}  // namespace dribble
