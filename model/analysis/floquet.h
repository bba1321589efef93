#pragma once
/// Floquet analysis of a periodic orbit's monodromy: multipliers, the
/// neutral ones (multiplier 1 by a symmetry or a family of orbits), spectral
/// radius over the rest, and the paper's error evolution.
#include <complex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/core/enum_names.h"

namespace dribble {

struct NeutralDirection {
  std::complex<double> multiplier;
  /// largest eigenvector components, first = largest
  std::vector<std::string> dominant_coordinates;
  std::string meaning;  ///< e.g. "lateral position of the ball (x)"
};

struct FloquetAnalysis {
  std::vector<std::complex<double>> multipliers;  ///< all, sorted by modulus (largest first)
  std::vector<NeutralDirection> neutral;
  double spectral_radius = 0.0;  ///< max modulus over the non-neutral multipliers
  bool stable = false;           ///< spectral_radius < 1
};

/// How an orbit loses stability through its critical multiplier m (|m| = 1):
/// a real m = -1 doubles the period, m = +1 is a fold, a complex pair a
/// Neimark-Sacker (torus) bifurcation.
enum class InstabilityKind { kFold, kPeriodDoubling, kNeimarkSacker };
inline constexpr EnumName<InstabilityKind> kInstabilityKindNames[] = {
    {InstabilityKind::kFold, "fold"},
    {InstabilityKind::kPeriodDoubling, "period_doubling"},
    {InstabilityKind::kNeimarkSacker, "neimark_sacker"}};
inline std::string ToString(InstabilityKind k) { return NameOf(kInstabilityKindNames, k); }
InstabilityKind ClassifyMultiplier(std::complex<double> m);

/// The non-neutral multiplier of largest modulus (0 if there is none).
std::complex<double> CriticalMultiplier(const FloquetAnalysis& floquet, double neutral_tolerance);

/// `neutral_tolerance`: |multiplier - 1| below this counts as neutral.
FloquetAnalysis AnalyseMonodromy(const Eigen::MatrixXd& monodromy,
                                 const std::vector<std::string>& coordinate_names,
                                 double neutral_tolerance = 1e-6);

}  // namespace dribble
