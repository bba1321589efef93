#include "model/physics/finger.h"

namespace dribble {

namespace {

// Physical ranges of a material: diamond's E is 1.2e12 Pa, osmium's density
// 2.3e4 kg/m^3, and no solid is stronger than about E/10 (1e11 Pa). E may
// go a thousand times past diamond: the rigid-finger limit is studied with
// the strip's E (3e14 Pa gives K(a) = 1e7 N/m for the default strip).
constexpr FieldRange<Material> kMaterialRanges[] = {
    {"youngs_modulus", &Material::youngs_modulus, Positive(1e15, "Pa")},
    {"density", &Material::density, Positive(1e5, "kg/m^3")},
    {"yield_strength", &Material::yield_strength, Positive(1e11, "Pa")},
    {"fatigue_strength", &Material::fatigue_strength, NonNegative(1e11, "Pa")},
};

// Physical ranges of the strip: a hand-held finger is shorter than 10 m and
// thinner than its width (checked below); 1e12 N/m is stiffer than any ball.
constexpr FieldRange<FingerParams> kFingerRanges[] = {
    {"width", &FingerParams::width, Positive(1.0, "m")},
    {"thickness", &FingerParams::thickness, Positive(1.0, "m")},
    {"length", &FingerParams::length, Positive(10.0, "m")},
    {"mount[0]", &FingerParams::mount_dx, Symmetric(10.0, "m")},
    {"mount[1]", &FingerParams::mount_dz, Symmetric(10.0, "m")},
    {"damping", &FingerParams::damping, NonNegative(1e12, "N s/m^2")},
    {"clamp_margin", &FingerParams::clamp_margin, NonNegative(10.0, "m")},
    {"ball_stiffness", &FingerParams::ball_stiffness, NonNegative(1e12, "N/m")},
    {"deflection_ratio_limit", &FingerParams::deflection_ratio_limit, Positive(1.0, "")},
};

}  // namespace

std::vector<Field<Material>> MaterialFields() { return Fields(kMaterialRanges); }
std::vector<Field<FingerParams>> FingerFields() { return Fields(kFingerRanges); }

ValidationReport Validate(const FingerParams& f) {
  ValidationReport report;
  ValidationReport material;
  material.RequireInRanges(f.material, kMaterialRanges);
  report.Merge(material, "material");
  report.RequireInRanges(f, kFingerRanges);
  if (!(f.contact_position > 0.0 && f.contact_position <= f.length)) {
    report.Add("contact_position", "must be in (0, length = " + FormatNumber(f.length) + "], got " +
                                       FormatNumber(f.contact_position));
  } else if (!(f.clamp_margin < f.contact_position)) {
    report.Add("clamp_margin", "must be < contact_position (" + FormatNumber(f.contact_position) +
                                   "), got " + FormatNumber(f.clamp_margin));
  }
  if (f.width > 0 && f.thickness > f.width) {
    report.Add("thickness", "must be <= width (" + FormatNumber(f.width) +
                                ") for a strip bending through its thickness, got " +
                                FormatNumber(f.thickness));
  }
  report.Merge(Validate(f.friction), "friction");
  return report;
}

double FirstNaturalFrequency(const FingerParams& f) {
  constexpr double kBeta1L = 1.8751040687;  // first root of cos(x) cosh(x) = -1
  const double area = f.width * f.thickness;
  const double l2 = f.length * f.length;
  return kBeta1L * kBeta1L / (2.0 * M_PI) *
         std::sqrt(FlexuralRigidity(f) / (f.material.density * area * l2 * l2));
}

}  // namespace dribble
