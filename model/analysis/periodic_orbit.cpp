#include "model/analysis/periodic_orbit.h"

#include <algorithm>

#include <Eigen/SVD>

namespace dribble {

std::string OutcomeName(const PeriodicOrbit& orbit) {
  return orbit.status == OrbitStatus::kSimulationFailed ? ToString(orbit.failure)
                                                        : ToString(orbit.status);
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
    out->status = OrbitStatus::kSimulationFailed;
    out->failure = status.outcome;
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

// M - I on the free coordinates: the matrix of Newton's equations.
Eigen::MatrixXd NewtonMatrix(const Eigen::MatrixXd& monodromy, const std::vector<int>& free) {
  const int nf = static_cast<int>(free.size());
  Eigen::MatrixXd a(nf, nf);
  for (int r = 0; r < nf; ++r) {
    for (int c = 0; c < nf; ++c) a(r, c) = monodromy(free[r], free[c]) - (r == c ? 1.0 : 0.0);
  }
  return a;
}

// SVD for least-squares solves in which singular values below 1e-9 of the
// largest (neutral directions) are dropped.
Eigen::JacobiSVD<Eigen::MatrixXd> LeastSquaresSvd(const Eigen::MatrixXd& a) {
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
      out.status = OrbitStatus::kSimulationFailed;
      out.failure = status.outcome;
      out.message = "transient: " + status.message;
      return out;
    }
    y = states.back();
  }
  const int n = map.dimension();
  // `eval` is always the map at y; `exact` says whether its monodromy is the
  // true one at y, `with_metrics` whether it carries the period's metrics.
  MapEvaluation eval = map.Evaluate(y, MapOutputs::Monodromy());
  bool exact = true;
  bool with_metrics = false;
  if (!eval.ok()) {
    out.status = OrbitStatus::kSimulationFailed;
    out.failure = eval.status.outcome;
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
  // The Newton matrix M_ff - I: true at the last map with a monodromy, then
  // (kBroyden) corrected by each accepted step.
  Eigen::MatrixXd newton_matrix = NewtonMatrix(eval.monodromy, free);
  // Makes `eval` the map at y with its true monodromy (and, `metrics`, the
  // period's metrics); false, `eval` unchanged and `failure` saying why, if
  // that map fails (a map with sensitivities can fail where the plain one
  // did not: a grazing event has no saltation matrix). The residual stays
  // that of the map Newton iterates on: with sensitivities CVODES takes
  // other steps (its corrector refreshes the Jacobian at other times), and
  // the images differ by about the integration error (2e-8 in 6-DoF at rtol
  // 1e-10, more than the 4e-9 floor), so the two maps' residuals do not
  // compare; the matrices agree to that relative accuracy.
  SimulationStatus failure;
  auto complete = [&](bool metrics) {
    if (exact && (with_metrics || !metrics)) return true;
    MapEvaluation fresh = map.Evaluate(y, MapOutputs{!exact, metrics});
    if (!fresh.ok()) {
      failure = fresh.status;
      return false;
    }
    if (exact) {
      eval.metrics = fresh.metrics;  // the metrics alone: keep the monodromy
    } else {
      eval = std::move(fresh);
      newton_matrix = NewtonMatrix(eval.monodromy, free);
      exact = true;
    }
    with_metrics = metrics;
    return true;
  };
  auto lost = [&](const std::string& what) {
    out.status = OrbitStatus::kSimulationFailed;
    out.failure = failure.outcome;
    out.message = what + ": " + failure.message;
    out.fixed_point = y;
    out.residual = residual.norm();
    return out;
  };
  const bool sensitivity = map.monodromy_method() == MonodromyMethod::kSensitivity;
  const bool update_matrix = options.jacobian != NewtonJacobian::kExact;
  while (out.newton_iterations < options.max_iterations) {
    out.residual = residual.norm();
    if (out.residual < options.tolerance) break;
    const double floor = AccuracyFloor(map, y, options);
    // Below the accuracy floor the residual is integration noise: a step
    // can only reduce it by chance, backtracking cannot help, and a secant
    // update on noise would spoil the matrix. One full step, kept if it
    // halves the residual; otherwise Newton has converged to the accuracy.
    const bool in_noise = update_matrix && out.residual < floor;
    // Least-squares Newton step: (M - I) dy = -r on the free coordinates;
    // singular values below 1e-9 of the largest (neutral directions) are
    // dropped. A Broyden update changes the matrix only along the step,
    // which is orthogonal to the dropped directions, so they stay dropped.
    const Eigen::VectorXd free_step = -LeastSquaresSvd(newton_matrix).solve(residual);
    Eigen::VectorXd step = Eigen::VectorXd::Zero(n);
    for (int k = 0; k < nf; ++k) step[free[k]] = free_step[k];
    double alpha = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < (in_noise ? 1 : 12); ++ls, alpha *= 0.5) {
      const Eigen::VectorXd trial = y + alpha * step;
      // kExact: a finite-difference monodromy costs 2n maps, so a trial is
      // judged on its image alone and the monodromy is computed only once it
      // is accepted (sensitivities come with the trial's own integration).
      const bool trial_monodromy = sensitivity && !update_matrix;
      MapEvaluation trial_eval = map.Evaluate(trial, MapOutputs{trial_monodromy, false});
      if (!trial_eval.ok()) continue;
      const Eigen::VectorXd trial_residual = free_residual(trial_eval.image - trial);
      const double trial_norm = trial_residual.norm();
      const double required = in_noise ? 0.5 : 1.0 - 1e-4 * alpha;
      if (trial_norm < required * out.residual) {
        if (!sensitivity && !update_matrix) {
          trial_eval = map.Evaluate(trial, MapOutputs::Monodromy());
          if (!trial_eval.ok()) continue;
        }
        if (!update_matrix) {
          newton_matrix = NewtonMatrix(trial_eval.monodromy, free);
        } else if (options.jacobian == NewtonJacobian::kBroyden && !in_noise) {
          // Good Broyden: the secant condition B s = r(y + s) - r(y) on the
          // step taken, B unchanged orthogonal to it.
          const Eigen::VectorXd s_free = alpha * free_step;
          newton_matrix += (trial_residual - residual - newton_matrix * s_free) *
                           s_free.transpose() / s_free.squaredNorm();
        }
        const double ratio = trial_norm / out.residual;
        y = trial;
        eval = std::move(trial_eval);
        residual = trial_residual;
        exact = !update_matrix;
        with_metrics = false;
        accepted = true;
        // Slow progress on a stale matrix: a true one for the next step
        // (above the floor; below it the ratio measures noise). If that map
        // fails the stale matrix goes on.
        if (update_matrix && ratio > options.refresh_ratio && trial_norm >= options.tolerance &&
            trial_norm >= AccuracyFloor(map, y, options)) {
          complete(false);
        }
        break;
      }
    }
    ++out.newton_iterations;
    if (!accepted && residual.norm() < floor) break;
    if (!accepted && !exact) {
      // The line search failed on a stale matrix: retry with a true one
      // before giving up (the iteration still counts, so this terminates).
      if (!complete(false)) return lost("monodromy at the iterate");
      continue;
    }
    if (!accepted) {
      out.fixed_point = y;
      out.residual = residual.norm();
      CheckPeriodK(map, y, options, &out);
      return out;
    }
  }
  // The reported monodromy is the true one at the fixed point and the
  // metrics are of that point's period: one map with both unless the last
  // one already had them.
  if (!complete(true)) return lost("monodromy and metrics at the last iterate");
  out.residual = residual.norm();
  out.fixed_point = y;
  out.monodromy = eval.monodromy;
  out.metrics = eval.metrics;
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
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd = LeastSquaresSvd(NewtonMatrix(monodromy, free));
  Eigen::MatrixXd rhs(nf, parameter_jacobian.cols());
  for (int r = 0; r < nf; ++r) rhs.row(r) = parameter_jacobian.row(free[r]);
  const Eigen::MatrixXd free_tangent = -svd.solve(rhs);
  Eigen::MatrixXd tangent = Eigen::MatrixXd::Zero(map.dimension(), parameter_jacobian.cols());
  for (int r = 0; r < nf; ++r) tangent.row(free[r]) = free_tangent.row(r);
  return tangent;
}

}  // namespace dribble
