#pragma once
/// The boundary between dribble_optim and its Ipopt plug-in
/// (libdribble_ipopt.so, optim/ipopt_plugin.cpp), which RunIpopt loads on
/// first use (ipopt_backend.cpp). Why a plug-in: Ipopt and the sequential
/// MUMPS it links bring 13 shared libraries (BLAS, LAPACK, gfortran,
/// Scotch ...) whose loading and relocation cost every command about
/// 3.5 ms of CPU at start-up, while only `optimize` with the ipopt back-end
/// uses them (docs/performance.md, start-up).
///
/// Only virtual calls and standard-library types cross the boundary, so the
/// plug-in needs no symbol of the executable.
#include <string>
#include <vector>

namespace dribble {

/// The design problem as the plug-in sees it, in the scaled design u in [0, 1]^n.
class IpoptProblem {
 public:
  virtual ~IpoptProblem() = default;
  virtual int NumVariables() const = 0;
  virtual int NumConstraints() const = 0;
  virtual bool StopRequested() const = 0;
  /// The objective (NaN when the evaluation failed) and the m constraints
  /// at u; false for a failed evaluation.
  virtual bool Evaluate(const std::vector<double>& u, double* f, std::vector<double>* g) = 0;
  /// The parameter-sensitivity gradient at u (DesignProblem::Gradient):
  /// df/du (n) and dg/du (m x n, row j = dg_j/du); false if it failed.
  virtual bool Gradient(const std::vector<double>& u, double h, std::vector<double>* grad_f,
                        std::vector<double>* jac_g) = 0;
};

struct IpoptSettings {
  int max_iterations = 100;
  double tolerance = 1e-6;
  double fd_step = 1e-4;              ///< central differences in u, one-sided at a bound
  bool sensitivity_gradient = false;  ///< IpoptProblem::Gradient instead of differences
};

struct IpoptOutcome {
  std::string status;  ///< Ipopt's return status
  bool ok = false;
  std::vector<double> u;  ///< the final point (u0 if Ipopt gave none)
};

}  // namespace dribble

/// The plug-in's one entry point: Ipopt from u0 on `problem`.
extern "C" void dribble_run_ipopt(dribble::IpoptProblem* problem, const std::vector<double>* u0,
                                  const dribble::IpoptSettings* settings,
                                  dribble::IpoptOutcome* outcome);
