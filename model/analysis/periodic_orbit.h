#pragma once
/// Periodic orbits of the return map by Newton shooting on P(y) - y = 0,
/// with a backtracking line search and a least-squares step that ignores
/// neutral directions (M - I is singular along them).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/analysis/floquet.h"
#include "model/analysis/return_map.h"

namespace dribble {

enum class OrbitStatus {
  kConverged,     ///< period-1 orbit found
  kNoOrbit,       ///< Newton stalled and no period-k cycle was found either
  kPeriodKFound,  ///< the motion settles on a period-k cycle (k in `period`)
  /// A simulation of the map failed: PeriodicOrbit::failure says how (the
  /// ball lost, the integrator, a grazing event, ...).
  kSimulationFailed,
  kNotConverged,  ///< iteration limit reached; `residual` says how close
};
inline constexpr EnumName<OrbitStatus> kOrbitStatusNames[] = {
    {OrbitStatus::kConverged, "converged"},
    {OrbitStatus::kNoOrbit, "no_orbit"},
    {OrbitStatus::kPeriodKFound, "period_k_found"},
    {OrbitStatus::kSimulationFailed, "simulation_failed"},
    {OrbitStatus::kNotConverged, "not_converged"}};
inline std::string ToString(OrbitStatus status) { return NameOf(kOrbitStatusNames, status); }

/// Where each Newton step's matrix M_ff - I comes from. A map with forward
/// sensitivities costs several plain ones (6-DoF: 9 sensitivity columns),
/// so kBroyden and kChord run the trials without them.
enum class NewtonJacobian {
  /// The last true monodromy, corrected after every accepted step by a good
  /// Broyden rank-1 update on the free coordinates.
  kBroyden,
  /// The last true monodromy unchanged (chord method).
  kChord,
  /// A true monodromy at every iterate: every trial carries sensitivities
  /// (fd: 2n more maps per accepted step). The reference for the others.
  kExact,
};

struct OrbitOptions {
  int max_iterations = 20;
  double tolerance = 1e-10;   ///< on ||P(y) - y|| [SI units of y]
  int transient_periods = 0;  ///< forward-simulate this many periods first
  double neutral_tolerance = 1e-6;
  int max_period_to_check = 4;      ///< for kPeriodKFound
  int period_check_transient = 60;  ///< periods simulated before testing P^k(y) = y
  /// Map coordinates held at the guess by Newton (their equations dropped):
  /// the ball's lateral position, so that an open-loop orbit is found at the
  /// study's contact position rather than anywhere on the neutral family
  /// of orbits along the finger. Names absent from the map are ignored.
  std::vector<std::string> pinned = {"ball_x", "ball_y"};
  /// Not a study key: kExact and kChord are for tests and benchmarks.
  NewtonJacobian jacobian = NewtonJacobian::kBroyden;
  /// kBroyden, kChord: an accepted step that leaves more than this fraction
  /// of the residual (or a failed line search) means the matrix has gone
  /// stale: a true monodromy is computed at the iterate before the next step.
  double refresh_ratio = 0.25;
};

/// The ranges of the options a study sets ("max_iterations", "tolerance",
/// "transient_periods", "neutral_tolerance"), for the documentation and the
/// schema.
std::vector<NamedRange> OrbitOptionRanges();
/// Every rule of the options, each problem at its field's name;
/// FindPeriodicOrbit throws InvalidParameters with this report.
ValidationReport Validate(const OrbitOptions& options);

struct PeriodicOrbit {
  OrbitStatus status = OrbitStatus::kNotConverged;
  /// kSimulationFailed: what ended the failing simulation.
  SimulationOutcome failure = SimulationOutcome::kCompleted;
  std::string message;
  int period = 1;
  Eigen::VectorXd fixed_point;
  /// The true monodromy at fixed_point (forward sensitivities or central
  /// differences, ReturnMapOptions::method), never Newton's Broyden matrix.
  Eigen::MatrixXd monodromy;
  int newton_iterations = 0;
  /// ||P(y) - y|| on the free coordinates, of the map Newton iterated on:
  /// without sensitivities for kBroyden and kChord (the map with them, which
  /// gives `monodromy`, takes other steps and differs by the integration
  /// error).
  double residual = 0.0;
  FloquetAnalysis floquet;
  PeriodMetrics metrics;  ///< of one period on the orbit
  bool ok() const { return status == OrbitStatus::kConverged; }
};

/// The outcome's external name: the status, or for a failed simulation what
/// failed it ("ball_lost", "integrator_failure", "grazing", ...).
std::string OutcomeName(const PeriodicOrbit& orbit);

/// Throws InvalidParameters for options Validate rejects.
PeriodicOrbit FindPeriodicOrbit(ReturnMap& map, const Eigen::VectorXd& guess,
                                const OrbitOptions& options);

/// How the orbit y*(p) = P(y*(p), p) moves with parameter directions p_k
/// (implicit function theorem): (M - I) dy*/dp = -dP/dp, solved on the
/// coordinates Newton solves for (pinned ones held, as FindPeriodicOrbit
/// holds them) by the same SVD least squares, so neutral directions do not
/// move. `monodromy` and `parameter_jacobian` at y*
/// (ReturnMap::EvaluateWithParameters). Returns dimension x directions.
Eigen::MatrixXd OrbitParameterTangent(const ReturnMap& map, const Eigen::MatrixXd& monodromy,
                                      const Eigen::MatrixXd& parameter_jacobian,
                                      const OrbitOptions& options);

}  // namespace dribble
