#include "model/periodic_orbit.h"

#include <algorithm>

#include <Eigen/SVD>

namespace dribble {

std::string ToString(OrbitStatus status) {
  switch (status) {
    case OrbitStatus::kConverged: return "converged";
    case OrbitStatus::kNoOrbit: return "no_orbit";
    case OrbitStatus::kPeriodKFound: return "period_k_found";
    case OrbitStatus::kBallLost: return "ball_lost";
    case OrbitStatus::kNotConverged: return "not_converged";
  }
  return "unknown";
}

namespace {

// The smallest residual the map's integration error allows: 10 rtol |y|.
double AccuracyFloor(const ReturnMap& map, const Eigen::VectorXd& y, const OrbitOptions& options) {
  return std::max(options.tolerance, 10.0 * map.solver().rtol * std::max(1.0, y.norm()));
}

// When Newton fails: does the motion settle on a period-k cycle instead?
void CheckPeriodK(ReturnMap& map, const Eigen::VectorXd& start, const OrbitOptions& options,
                  PeriodicOrbit* out) {
  SimulationStatus status;
  const int total = options.period_check_transient + 2 * options.max_period_to_check;
  const std::vector<Eigen::VectorXd> states = map.Iterate(start, total, &status);
  if (!status.ok()) {
    out->status = OrbitStatus::kBallLost;
    out->message = "forward simulation from the last iterate: " + status.message;
    return;
  }
  const Eigen::VectorXd& last = states.back();
  const double scale = std::max(1.0, last.norm());
  for (int k = 1; k <= options.max_period_to_check; ++k) {
    const Eigen::VectorXd& back = states[states.size() - 1 - k];
    if ((last - back).norm() < 1e-6 * scale) {
      if (k == 1) {
        out->status = OrbitStatus::kNotConverged;
        out->message = "Newton did not converge, but the forward simulation settles on a period-1 "
                       "cycle: retry from the transient (poincare.transient_periods)";
      } else {
        out->status = OrbitStatus::kPeriodKFound;
        out->period = k;
        out->message = "the motion settles on a period-" + std::to_string(k) + " cycle";
      }
      out->fixed_point = last;
      return;
    }
  }
  out->status = OrbitStatus::kNoOrbit;
  out->message = "no period-1 orbit near the guess and no period-k cycle (k <= " +
                 std::to_string(options.max_period_to_check) + ") after " +
                 std::to_string(options.period_check_transient) + " periods";
}

// Coordinates Newton solves for. In closed loop the lateral position is set
// by the controller's set-point, not neutral: nothing is pinned.
std::vector<int> FreeCoordinates(const ReturnMap& map, const OrbitOptions& options) {
  std::vector<int> free;
  const std::vector<std::string> names = map.coordinate_names();
  for (int i = 0; i < map.dimension(); ++i) {
    if (map.closed_loop() ||
        std::find(options.pinned.begin(), options.pinned.end(), names[i]) == options.pinned.end()) {
      free.push_back(i);
    }
  }
  return free;
}

// SVD of M - I on the free coordinates, for least-squares solves in which
// singular values below 1e-9 of the largest (neutral directions) are dropped.
Eigen::JacobiSVD<Eigen::MatrixXd> NewtonMatrixSvd(const Eigen::MatrixXd& monodromy,
                                                  const std::vector<int>& free) {
  const int nf = static_cast<int>(free.size());
  Eigen::MatrixXd a(nf, nf);
  for (int r = 0; r < nf; ++r) {
    for (int c = 0; c < nf; ++c) a(r, c) = monodromy(free[r], free[c]) - (r == c ? 1.0 : 0.0);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(1e-9);
  return svd;
}

}  // namespace

PeriodicOrbit FindPeriodicOrbit(ReturnMap& map, const Eigen::VectorXd& guess,
                                const OrbitOptions& options) {
  PeriodicOrbit out;
  Eigen::VectorXd y = guess;
  if (options.transient_periods > 0) {
    SimulationStatus status;
    const std::vector<Eigen::VectorXd> states = map.Iterate(y, options.transient_periods, &status);
    if (!status.ok()) {
      out.status = OrbitStatus::kBallLost;
      out.message = "transient: " + status.message;
      return out;
    }
    y = states.back();
  }
  const int n = map.dimension();
  MapEvaluation eval = map.Evaluate(y, true);
  if (!eval.ok()) {
    out.status = OrbitStatus::kBallLost;
    out.message = eval.status.message;
    out.fixed_point = y;
    return out;
  }
  // Newton runs on the free coordinates only.
  const std::vector<int> free = FreeCoordinates(map, options);
  const int nf = static_cast<int>(free.size());
  auto free_residual = [&](const Eigen::VectorXd& r) {
    Eigen::VectorXd out_r(nf);
    for (int k = 0; k < nf; ++k) out_r[k] = r[free[k]];
    return out_r;
  };
  Eigen::VectorXd residual = free_residual(eval.image - y);
  for (int it = 0; it < options.max_iterations; ++it) {
    out.residual = residual.norm();
    if (out.residual < options.tolerance) break;
    // Least-squares Newton step: (M - I) dy = -r on the free coordinates;
    // singular values below 1e-9 of the largest (neutral directions) are
    // dropped.
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd = NewtonMatrixSvd(eval.monodromy, free);
    const Eigen::VectorXd free_step = -svd.solve(residual);
    Eigen::VectorXd step = Eigen::VectorXd::Zero(n);
    for (int k = 0; k < nf; ++k) step[free[k]] = free_step[k];
    double alpha = 1.0;
    bool accepted = false;
    // A finite-difference monodromy costs 2n maps: a trial is judged on its
    // image alone and the monodromy is computed only once it is accepted
    // (sensitivities come with the trial's own integration).
    const bool monodromy_with_trial = map.monodromy_method() == MonodromyMethod::kSensitivity;
    for (int ls = 0; ls < 12; ++ls, alpha *= 0.5) {
      const Eigen::VectorXd trial = y + alpha * step;
      MapEvaluation trial_eval = map.Evaluate(trial, monodromy_with_trial);
      if (!trial_eval.ok()) continue;
      const Eigen::VectorXd trial_residual = free_residual(trial_eval.image - trial);
      if (trial_residual.norm() < (1.0 - 1e-4 * alpha) * out.residual) {
        if (!monodromy_with_trial) {
          trial_eval = map.Evaluate(trial, true);
          if (!trial_eval.ok()) continue;
        }
        y = trial;
        eval = std::move(trial_eval);
        residual = trial_residual;
        accepted = true;
        break;
      }
    }
    ++out.newton_iterations;
    if (!accepted && residual.norm() < AccuracyFloor(map, y, options)) break;
    if (!accepted) {
      out.fixed_point = y;
      out.residual = residual.norm();
      CheckPeriodK(map, y, options, &out);
      return out;
    }
  }
  out.residual = residual.norm();
  out.fixed_point = y;
  out.monodromy = eval.monodromy;
  // Metrics cost work at every step: once, on the converged orbit.
  const MapEvaluation final_eval = map.Evaluate(y, false, true);
  if (final_eval.ok()) out.metrics = final_eval.metrics;
  out.floquet = AnalyseMonodromy(eval.monodromy, map.coordinate_names(), options.neutral_tolerance);
  if (out.residual < options.tolerance) {
    out.status = OrbitStatus::kConverged;
  } else if (out.residual < AccuracyFloor(map, y, options)) {
    // Newton cannot go below the integration error of the map.
    out.status = OrbitStatus::kConverged;
    out.message = "converged to the integration accuracy: residual " +
                  FormatNumber(out.residual) + " (tolerance " + FormatNumber(options.tolerance) +
                  ", 10 rtol |y| = " + FormatNumber(AccuracyFloor(map, y, options)) + ")";
  } else {
    out.status = OrbitStatus::kNotConverged;
    out.message = "residual " + FormatNumber(out.residual) + " after " +
                  std::to_string(out.newton_iterations) + " Newton iterations";
  }
  return out;
}

Eigen::MatrixXd OrbitParameterTangent(const ReturnMap& map, const Eigen::MatrixXd& monodromy,
                                      const Eigen::MatrixXd& parameter_jacobian,
                                      const OrbitOptions& options) {
  const std::vector<int> free = FreeCoordinates(map, options);
  const int nf = static_cast<int>(free.size());
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd = NewtonMatrixSvd(monodromy, free);
  Eigen::MatrixXd rhs(nf, parameter_jacobian.cols());
  for (int r = 0; r < nf; ++r) rhs.row(r) = parameter_jacobian.row(free[r]);
  const Eigen::MatrixXd free_tangent = -svd.solve(rhs);
  Eigen::MatrixXd tangent = Eigen::MatrixXd::Zero(map.dimension(), parameter_jacobian.cols());
  for (int r = 0; r < nf; ++r) tangent.row(free[r]) = free_tangent.row(r);
  return tangent;
}

}  // namespace dribble
