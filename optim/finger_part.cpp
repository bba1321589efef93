#include "optim/finger_part.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "model/core/validation.h"

namespace dribble {

FingerPart MakeFingerPart(const FingerParams& finger, const PeriodMetrics& metrics,
                          double clamp_length) {
  const ValidationReport report = Validate(finger);
  if (!report.ok()) {
    throw std::invalid_argument("finger part: invalid finger:\n" + report.ToString());
  }
  const std::string clamp_problem = CheckPartDimension("clamp_length", clamp_length);
  if (!clamp_problem.empty()) throw std::invalid_argument("finger part: " + clamp_problem);
  FingerPart part;
  part.material = finger.material.name;
  part.youngs_modulus = finger.material.youngs_modulus;
  part.density = finger.material.density;
  part.yield_strength = finger.material.yield_strength;
  part.fatigue_strength = finger.material.fatigue_strength;
  part.width = finger.width;
  part.thickness = finger.thickness;
  part.free_length = finger.length;
  part.mount_dx = finger.mount_dx;
  part.mount_dz = finger.mount_dz;
  part.contact_position = finger.contact_position;
  part.clamp_length = clamp_length;

  part.area_moment = StripAreaMoment(finger.width, finger.thickness);
  part.stiffness_at_contact =
      CantileverStiffness(FlexuralRigidity(finger), finger.contact_position);
  part.first_natural_frequency = FirstNaturalFrequency(finger);
  part.mass = FingerMass(finger);
  part.peak_force = metrics.peak_hand_force;
  part.max_stress = metrics.max_stress;
  part.stress_safety_factor = metrics.stress_safety_factor;
  part.deflection_at_peak_force = part.peak_force / part.stiffness_at_contact;
  return part;
}

const std::vector<PartDimensionLimit>& PartDimensionLimits() {
  // [m]. A finger strip is held by one hand: 1 m of width or 2 m of length is
  // several times beyond any design, 0.1 m of thickness is a block.
  static const std::vector<PartDimensionLimit> limits = {
      {"width", 0.0, 1.0, true},         {"thickness", 0.0, 0.1, true},
      {"free_length", 0.0, 2.0, true},   {"contact_position", 0.0, 2.0, true},
      {"clamp_length", 0.0, 1.0, false}, {"mount_dx", -1.0, 1.0, false},
      {"mount_dz", -1.0, 1.0, false},
  };
  return limits;
}

std::string CheckPartDimension(const std::string& field, double value) {
  for (const PartDimensionLimit& limit : PartDimensionLimits()) {
    if (field != limit.field) continue;
    const bool above = limit.positive ? value > limit.lower : value >= limit.lower;
    if (std::isfinite(value) && above && value <= limit.upper) return "";
    return field + ": must be " + (limit.positive ? "> " : ">= ") + FormatNumber(limit.lower) +
           " and <= " + FormatNumber(limit.upper) + " m (the export's physical limit), got " +
           FormatNumber(value);
  }
  throw std::invalid_argument("no part dimension limit for '" + field + "'");
}

ValidationReport CheckPartDimensions(const FingerParams& finger, double clamp_length) {
  ValidationReport report;
  const std::pair<const char*, double> values[] = {
      {"width", finger.width},        {"thickness", finger.thickness},
      {"free_length", finger.length}, {"contact_position", finger.contact_position},
      {"clamp_length", clamp_length}, {"mount_dx", finger.mount_dx},
      {"mount_dz", finger.mount_dz}};
  for (const auto& [field, value] : values) {
    const std::string problem = CheckPartDimension(field, value);
    if (!problem.empty()) report.Add(field, problem.substr(problem.find(": ") + 2));
  }
  if (report.ok() && finger.contact_position > finger.length) {
    report.Add("contact_position", "must be <= free_length = " + FormatNumber(finger.length) +
                                       " m, got " + FormatNumber(finger.contact_position));
  }
  return report;
}

std::vector<double> NearbyGauges(double thickness, const std::vector<double>& gauges,
                                 int per_side) {
  if (gauges.empty()) throw std::invalid_argument("gauge list is empty");
  if (!std::isfinite(thickness)) {
    throw std::invalid_argument("thickness must be finite, got " + FormatNumber(thickness));
  }
  std::vector<double> sorted = gauges;
  for (double g : sorted) {
    if (!(std::isfinite(g) && g > 0.0)) {
      throw std::invalid_argument("gauge must be finite and > 0, got " + FormatNumber(g));
    }
  }
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  // Decimal gauges are not exact in binary: a design on a gauge is at it.
  const double tolerance = 1e-9 * sorted.back();
  const auto at_or_above =
      std::lower_bound(sorted.begin(), sorted.end(), thickness - tolerance) - sorted.begin();
  const long first = std::max(0L, static_cast<long>(at_or_above) - per_side);
  const long last =
      std::min(static_cast<long>(sorted.size()), static_cast<long>(at_or_above) + per_side);
  return std::vector<double>(sorted.begin() + first, sorted.begin() + last);
}

}  // namespace dribble
