#pragma once
/// Named tolerances of the tests, each after its source: the round-off of
/// double arithmetic, the digits a text writer keeps, the solver tolerance
/// a run used, or the digits a reference value is quoted to. A reader of an
/// EXPECT_NEAR sees where its width comes from; a tolerance only one test
/// needs stays next to that test as a named constexpr citing its source.
/// Also the reference orbit the tests start from (PaperInitialState()).
#include <limits>

#include "model/simulation/solver_params.h"

namespace dribble::testing {

// ---------------------------------------------------- double round-off

/// One ulp of 1.0 (2.2e-16), the unit the round-off bounds below count in.
inline constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
/// One or two operations on O(1) values against the same formula: a few
/// ulps (1e-15 = 4.5 kEpsilon).
inline constexpr double kUlpRoundOff = 1e-15;
/// A closed form of O(1) values evaluated in a different order, or a chain
/// of tens to thousands of operations (iterations, recursions, a root
/// solve): a few ulps per operation, with margin (1e-12 = 4500 kEpsilon).
inline constexpr double kRoundOff = 1e-12;
/// kRoundOff relative to the compared value, for values far from 1.
inline constexpr double kRelativeRoundOff = 1e-12;

// ----------------------------------------------- values re-read from text

/// A number written with 17 significant digits ("%.17g": FormatFull in
/// cli/output_writers.h, the store's Number in cli/store_command.cpp) or
/// by nlohmann::json's shortest round-trip dump, and parsed back: the same
/// double. 1e-15 leaves a few ulps of an O(1) value for arithmetic on the
/// numbers read.
inline constexpr double kSeventeenDigitText = 1e-15;
/// SVG coordinates in mm with 3 decimals (Fixed(v, 3), SvgCanvas::N in
/// cli/part_writers.cpp): each is within half of 1e-3 mm, a difference of
/// two within a whole.
inline constexpr double kSvgThreeDecimals_mm = 1e-3;

// ------------------------------------------------- solver tolerances

/// The shipped studies' solver.rtol (studies/*.json), the SolverParams default.
inline constexpr double kStudyRtol = SolverParams{}.rtol;
/// TightSolver()'s default rtol (tests/test_support.h).
inline constexpr double kTightSolverRtol = 1e-10;
/// Global error of a run at relative tolerance rtol: the integrators hold
/// each step's local error to rtol, and over the steps of a few periods it
/// accumulates to well below 100 rtol (measured against the closed forms of
/// ballistic_flight_test.cpp and event_location_test.cpp).
inline constexpr double kGlobalErrorPerRtol = 100.0;
/// The integration error of a quantity of size `scale` from a run at `rtol`.
inline constexpr double IntegrationTolerance(double rtol, double scale = 1.0) {
  return kGlobalErrorPerRtol * rtol * scale;
}

// ------------------------------------------------------ quoted values

/// One unit in the last digit of `value` quoted to `digits` significant
/// digits (docs/theory.md tables, a catalogue, a printed reference run):
/// the quoted value is within half of it, a whole unit also absorbs a
/// last-digit difference of the reference's own rounding.
inline constexpr double UnitInLastDigit(double value, int digits) {
  const double v = value < 0.0 ? -value : value;
  double unit = 1.0;  // 10^floor(log10 v)
  while (unit * 10.0 <= v) unit *= 10.0;
  while (unit > v) unit /= 10.0;
  for (int k = 1; k < digits; ++k) unit /= 10.0;
  return unit;
}

// ------------------------------------------------- the reference orbit

/// A state near the stable period-1 orbit of the paper's 1-DoF model at
/// t = 0, in flight and falling (studies/paper_1dof.json and default.json
/// initial_state, found by simulating, to 4 decimals): ball centre height
/// [m] and vertical velocity [m/s].
inline constexpr double kPaperOrbitHeight_m = 0.6214;
inline constexpr double kPaperOrbitVelocity_mps = -3.8673;

}  // namespace dribble::testing
