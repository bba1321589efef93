#include "model/analysis/periodic_orbit.h"

#include <algorithm>

#include <Eigen/SVD>

namespace dribble {

std::string OutcomeName(const PeriodicOrbit& orbit) {
  return orbit.status == OrbitStatus::kSimulationFailed ? ToString(orbit.failure)
                                                        : ToString(orbit.status);
}

namespace {

// Newton's tolerances are on SI state norms of O(1): above 1 they accept
// anything.
constexpr Range kOrbitTolerance = Positive(1.0, "");
constexpr Range kIterationCount = {1.0, static_cast<double>(kMaxPeriodCount), ""};
constexpr Range kPeriodsBeforeNewton = {0.0, static_cast<double>(kMaxPeriodCount), ""};
// The fraction of the residual a step may leave before the matrix counts as
// stale: 0 refreshes it at every step, 1 only after a failed line search.
constexpr Range kRefreshRatio = NonNegative(1.0, "");

}  // namespace

std::vector<NamedRange> OrbitOptionRanges() {
  return {{"max_iterations", kIterationCount},
          {"tolerance", kOrbitTolerance},
          {"transient_periods", kPeriodsBeforeNewton},
          {"neutral_tolerance", kOrbitTolerance}};
}

ValidationReport Validate(const OrbitOptions& options) {
  ValidationReport report;
  report.RequireCount("max_iterations", options.max_iterations, kIterationCount);
  report.RequireInRange("tolerance", options.tolerance, kOrbitTolerance);
  report.RequireCount("transient_periods", options.transient_periods, kPeriodsBeforeNewton);
  report.RequireInRange("neutral_tolerance", options.neutral_tolerance, kOrbitTolerance);
  report.RequireCount("max_period_to_check", options.max_period_to_check, kIterationCount);
  report.RequireCount("period_check_transient", options.period_check_transient,
                      kPeriodsBeforeNewton);
  report.RequireInRange("refresh_ratio", options.refresh_ratio, kRefreshRatio);
  return report;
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
        out->message =
            "Newton did not converge, but the forward simulation settles on a period-1 "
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

// Newton shooting from a start whose map succeeded: the iterate y, the map
// `eval_` at it, the Newton matrix on the free coordinates, and the orbit
// being filled.
class NewtonShooting {
 public:
  NewtonShooting(ReturnMap& map, const OrbitOptions& options, Eigen::VectorXd y, MapEvaluation eval)
      : map_(map),
        options_(options),
        free_(FreeCoordinates(map, options)),
        sensitivity_(map.monodromy_method() == MonodromyMethod::kSensitivity),
        update_matrix_(options.jacobian != NewtonJacobian::kExact),
        y_(std::move(y)),
        eval_(std::move(eval)) {
    residual_ = FreeResidual(eval_.image - y_);
    // The Newton matrix M_ff - I: true at the last map with a monodromy,
    // then (kBroyden) corrected by each accepted step.
    newton_matrix_ = NewtonMatrix(eval_.monodromy, free_);
  }

  PeriodicOrbit Solve() {
    while (out_.newton_iterations < options_.max_iterations) {
      out_.residual = residual_.norm();
      if (out_.residual < options_.tolerance) break;
      const double floor = AccuracyFloor(map_, y_, options_);
      // Below the accuracy floor the residual is integration noise: a step
      // can only reduce it by chance, backtracking cannot help, and a
      // secant update on noise would spoil the matrix. One full step, kept
      // if it halves the residual; otherwise Newton has converged to the
      // accuracy.
      const bool accepted = Step(update_matrix_ && out_.residual < floor);
      ++out_.newton_iterations;
      if (!accepted && residual_.norm() < floor) break;
      if (!accepted && !exact_) {
        // The line search failed on a stale matrix: retry with a true one
        // before giving up (the iteration still counts, so this terminates).
        if (!Complete(false)) return Lost("monodromy at the iterate");
        continue;
      }
      if (!accepted) {
        out_.fixed_point = y_;
        out_.residual = residual_.norm();
        CheckPeriodK(map_, y_, options_, &out_);
        return out_;
      }
    }
    // The reported monodromy is the true one at the fixed point and the
    // metrics are of that point's period: one map with both unless the last
    // one already had them.
    if (!Complete(true)) return Lost("monodromy and metrics at the last iterate");
    return Converged();
  }

 private:
  Eigen::VectorXd FreeResidual(const Eigen::VectorXd& r) const {
    Eigen::VectorXd out(static_cast<Eigen::Index>(free_.size()));
    for (std::size_t k = 0; k < free_.size(); ++k) out[static_cast<Eigen::Index>(k)] = r[free_[k]];
    return out;
  }

  // Makes `eval_` the map at y with its true monodromy (and, `metrics`, the
  // period's metrics); false, `eval_` unchanged and `failure_` saying why,
  // if that map fails (a map with sensitivities can fail where the plain
  // one did not: a grazing event has no saltation matrix). The residual
  // stays that of the map Newton iterates on: with sensitivities CVODES
  // takes other steps (its corrector refreshes the Jacobian at other
  // times), and the images differ by about the integration error (2e-8 in
  // 6-DoF at rtol 1e-10, more than the 4e-9 floor), so the two maps'
  // residuals do not compare; the matrices agree to that relative accuracy.
  bool Complete(bool metrics) {
    if (exact_ && (with_metrics_ || !metrics)) return true;
    MapEvaluation fresh = map_.Evaluate(y_, MapOutputs{!exact_, metrics});
    if (!fresh.ok()) {
      failure_ = fresh.status;
      return false;
    }
    if (exact_) {
      eval_.metrics = fresh.metrics;  // the metrics alone: keep the monodromy
    } else {
      eval_ = std::move(fresh);
      newton_matrix_ = NewtonMatrix(eval_.monodromy, free_);
      exact_ = true;
    }
    with_metrics_ = metrics;
    return true;
  }

  PeriodicOrbit Lost(const std::string& what) {
    out_.status = OrbitStatus::kSimulationFailed;
    out_.failure = failure_.outcome;
    out_.message = what + ": " + failure_.message;
    out_.fixed_point = y_;
    out_.residual = residual_.norm();
    return out_;
  }

  // One least-squares Newton step, (M - I) dy = -r on the free coordinates,
  // with a backtracking line search (one full step `in_noise`); true when a
  // trial was accepted (y, the map, the residual and the matrix moved
  // there). Singular values below 1e-9 of the largest (neutral directions)
  // are dropped. A Broyden update changes the matrix only along the step,
  // which is orthogonal to the dropped directions, so they stay dropped.
  bool Step(bool in_noise) {
    const Eigen::VectorXd free_step = -LeastSquaresSvd(newton_matrix_).solve(residual_);
    Eigen::VectorXd step = Eigen::VectorXd::Zero(map_.dimension());
    for (std::size_t k = 0; k < free_.size(); ++k) {
      step[free_[k]] = free_step[static_cast<Eigen::Index>(k)];
    }
    double alpha = 1.0;
    for (int ls = 0; ls < (in_noise ? 1 : 12); ++ls, alpha *= 0.5) {
      const Eigen::VectorXd trial = y_ + alpha * step;
      // kExact: a finite-difference monodromy costs 2n maps, so a trial is
      // judged on its image alone and the monodromy is computed only once
      // it is accepted (sensitivities come with the trial's own integration).
      const bool trial_monodromy = sensitivity_ && !update_matrix_;
      MapEvaluation trial_eval = map_.Evaluate(trial, MapOutputs{trial_monodromy, false});
      if (!trial_eval.ok()) continue;
      const Eigen::VectorXd trial_residual = FreeResidual(trial_eval.image - trial);
      const double trial_norm = trial_residual.norm();
      const double required = in_noise ? 0.5 : 1.0 - 1e-4 * alpha;
      if (!(trial_norm < required * out_.residual)) continue;
      if (!sensitivity_ && !update_matrix_) {
        trial_eval = map_.Evaluate(trial, MapOutputs::Monodromy());
        if (!trial_eval.ok()) continue;
      }
      if (!update_matrix_) {
        newton_matrix_ = NewtonMatrix(trial_eval.monodromy, free_);
      } else if (options_.jacobian == NewtonJacobian::kBroyden && !in_noise) {
        // Good Broyden: the secant condition B s = r(y + s) - r(y) on the
        // step taken, B unchanged orthogonal to it.
        const Eigen::VectorXd s_free = alpha * free_step;
        newton_matrix_ += (trial_residual - residual_ - newton_matrix_ * s_free) *
                          s_free.transpose() / s_free.squaredNorm();
      }
      Accept(trial, std::move(trial_eval), trial_residual, trial_norm);
      return true;
    }
    return false;
  }

  void Accept(const Eigen::VectorXd& trial, MapEvaluation trial_eval,
              const Eigen::VectorXd& trial_residual, double trial_norm) {
    const double ratio = trial_norm / out_.residual;
    y_ = trial;
    eval_ = std::move(trial_eval);
    residual_ = trial_residual;
    exact_ = !update_matrix_;
    with_metrics_ = false;
    // Slow progress on a stale matrix: a true one for the next step (above
    // the floor; below it the ratio measures noise). If that map fails the
    // stale matrix goes on.
    if (update_matrix_ && ratio > options_.refresh_ratio && trial_norm >= options_.tolerance &&
        trial_norm >= AccuracyFloor(map_, y_, options_)) {
      Complete(false);
    }
  }

  PeriodicOrbit Converged() {
    out_.residual = residual_.norm();
    out_.fixed_point = y_;
    out_.monodromy = eval_.monodromy;
    out_.metrics = eval_.metrics;
    out_.floquet =
        AnalyseMonodromy(eval_.monodromy, map_.coordinate_names(), options_.neutral_tolerance);
    const double floor = AccuracyFloor(map_, y_, options_);
    if (out_.residual < options_.tolerance) {
      out_.status = OrbitStatus::kConverged;
    } else if (out_.residual < floor) {
      // Newton cannot go below the integration error of the map.
      out_.status = OrbitStatus::kConverged;
      out_.message = "converged to the integration accuracy: residual " +
                     FormatNumber(out_.residual) + " (tolerance " +
                     FormatNumber(options_.tolerance) + ", 10 rtol |y| = " + FormatNumber(floor) +
                     ")";
    } else {
      out_.status = OrbitStatus::kNotConverged;
      out_.message = "residual " + FormatNumber(out_.residual) + " after " +
                     std::to_string(out_.newton_iterations) + " Newton iterations";
    }
    return out_;
  }

  ReturnMap& map_;
  const OrbitOptions& options_;
  const std::vector<int> free_;
  const bool sensitivity_, update_matrix_;
  Eigen::VectorXd y_;
  // Always the map at y_; `exact_` says whether its monodromy is the true
  // one at y_, `with_metrics_` whether it carries the period's metrics.
  MapEvaluation eval_;
  bool exact_ = true, with_metrics_ = false;
  Eigen::VectorXd residual_;
  Eigen::MatrixXd newton_matrix_;
  SimulationStatus failure_;
  PeriodicOrbit out_;
};

}  // namespace

PeriodicOrbit FindPeriodicOrbit(ReturnMap& map, const Eigen::VectorXd& guess,
                                const OrbitOptions& options) {
  const ValidationReport report = Validate(options);
  if (!report.ok()) throw InvalidParameters(report);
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
  MapEvaluation eval = map.Evaluate(y, MapOutputs::Monodromy());
  if (!eval.ok()) {
    out.status = OrbitStatus::kSimulationFailed;
    out.failure = eval.status.outcome;
    out.message = eval.status.message;
    out.fixed_point = y;
    return out;
  }
  return NewtonShooting(map, options, std::move(y), std::move(eval)).Solve();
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
