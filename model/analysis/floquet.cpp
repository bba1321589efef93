#include "model/analysis/floquet.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace dribble {

namespace {

// What a neutral eigenvector means, from its largest state component.
std::string Meaning(const std::string& coordinate) {
  if (coordinate == "ball_x") return "lateral position of the ball across the finger (x)";
  if (coordinate == "ball_y") return "contact position along the finger (family of orbits)";
  if (coordinate == "ball_wz") return "spin about the vertical (no torsional friction)";
  if (coordinate == "ball_vx" || coordinate == "ball_vy") return "lateral drift velocity";
  if (coordinate == "ball_wx" || coordinate == "ball_wy") return "horizontal spin";
  return "multiplier 1 in " + coordinate;
}

}  // namespace

FloquetAnalysis AnalyseMonodromy(const Eigen::MatrixXd& monodromy,
                                 const std::vector<std::string>& names, double neutral_tolerance) {
  FloquetAnalysis out;
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(monodromy, true);
  const Eigen::VectorXcd values = solver.eigenvalues();
  const Eigen::MatrixXcd vectors = solver.eigenvectors();
  std::vector<int> order(values.size());
  for (int i = 0; i < values.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return std::abs(values[a]) > std::abs(values[b]); });
  for (int i : order) {
    const std::complex<double> m = values[i];
    out.multipliers.push_back(m);
    if (std::abs(m - 1.0) < neutral_tolerance) {
      NeutralDirection n;
      n.multiplier = m;
      std::vector<int> idx(vectors.rows());
      for (int k = 0; k < vectors.rows(); ++k) idx[k] = k;
      std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
        return std::abs(vectors(a, i)) > std::abs(vectors(b, i));
      });
      for (int k = 0; k < std::min<int>(2, idx.size()); ++k) {
        if (std::abs(vectors(idx[k], i)) > 1e-6) n.dominant_coordinates.push_back(names[idx[k]]);
      }
      // Name the direction by the symmetry coordinate it moves most (x, y or
      // spin about z) when that carries a significant share of the vector.
      const double largest = std::abs(vectors(idx.front(), i));
      std::string meaning_coordinate =
          n.dominant_coordinates.empty() ? "" : n.dominant_coordinates.front();
      for (const char* symmetry : {"ball_x", "ball_y", "ball_wz"}) {
        for (int k = 0; k < vectors.rows(); ++k) {
          if (names[k] == symmetry && std::abs(vectors(k, i)) > 0.1 * largest &&
              meaning_coordinate.rfind("ball_", 0) == 0 &&
              std::string(symmetry) != meaning_coordinate &&
              (meaning_coordinate != "ball_x" && meaning_coordinate != "ball_y" &&
               meaning_coordinate != "ball_wz")) {
            meaning_coordinate = symmetry;
          }
        }
      }
      n.meaning = meaning_coordinate.empty() ? "" : Meaning(meaning_coordinate);
      out.neutral.push_back(n);
    } else {
      out.spectral_radius = std::max(out.spectral_radius, std::abs(m));
    }
  }
  out.stable = out.spectral_radius < 1.0;
  return out;
}

InstabilityKind ClassifyMultiplier(std::complex<double> m) {
  if (std::abs(m.imag()) > 1e-6 * std::max(1.0, std::abs(m)))
    return InstabilityKind::kNeimarkSacker;
  return m.real() > 0.0 ? InstabilityKind::kFold : InstabilityKind::kPeriodDoubling;
}

std::complex<double> CriticalMultiplier(const FloquetAnalysis& floquet, double neutral_tolerance) {
  std::complex<double> best = 0.0;
  for (const std::complex<double>& m : floquet.multipliers) {
    if (std::abs(m - 1.0) < neutral_tolerance) continue;
    if (std::abs(m) > std::abs(best)) best = m;
  }
  return best;
}

}  // namespace dribble
