#include "model/physics/lugre.h"

namespace dribble {

namespace {

// Physical ranges: friction coefficients of any real pair of surfaces stay
// below 10; sigma0 up to 1e9 1/m (a bristle of 1 nm per unit load) covers
// every stiff contact (docs/model.md measures up to 1e5).
constexpr FieldRange<LuGreParams> kLuGreRanges[] = {
    {"sigma0", &LuGreParams::sigma0, Positive(1e9, "1/m")},
    {"sigma1", &LuGreParams::sigma1, NonNegative(1e4, "s/m")},
    {"sigma2", &LuGreParams::sigma2, NonNegative(1e4, "s/m")},
    {"mu_c", &LuGreParams::mu_c, Positive(10.0, "")},
    {"mu_s", &LuGreParams::mu_s, Positive(10.0, "")},
    {"v_s", &LuGreParams::v_s, Positive(100.0, "m/s")},
    {"alpha", &LuGreParams::alpha, Positive(10.0, "")},
};

}  // namespace

std::vector<Field<LuGreParams>> LuGreFields() { return Fields(kLuGreRanges); }

ValidationReport Validate(const LuGreParams& f) {
  ValidationReport report;
  if (!f.enabled) return report;
  report.RequireInRanges(f, kLuGreRanges);
  if (report.ok() && !(f.mu_s >= f.mu_c)) {
    report.Add("mu_s",
               "must be >= mu_c (" + FormatNumber(f.mu_c) + "), got " + FormatNumber(f.mu_s));
  }
  return report;
}

double SteadyStateFrictionCoefficient(const LuGreParams& p, double v) {
  const double sign = (v > 0.0) - (v < 0.0);
  return StribeckCoefficient(p, std::abs(v)) * sign + p.sigma2 * v;
}

}  // namespace dribble
