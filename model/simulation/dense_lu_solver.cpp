#include "model/simulation/dense_lu_solver.h"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <new>

#include <Eigen/LU>

namespace dribble {

namespace {

struct DenseLu {
  explicit DenseLu(int n) : lu(n), scratch(n) {}
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;  // sized once: no allocation per step
  Eigen::VectorXd scratch;                  // x and b may alias
  IntegratorProfile* profile = nullptr;
  double clock_overhead_s = 0.0;
  sunindextype last_flag = SUNLS_SUCCESS;
};

DenseLu& Content(SUNLinearSolver s) { return *static_cast<DenseLu*>(s->content); }

SUNLinearSolver_Type Type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID Id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int Initialize(SUNLinearSolver s) {
  Content(s).last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

int Setup(SUNLinearSolver s, SUNMatrix a) {
  DenseLu& c = Content(s);
  ScopedTimer timer(c.profile ? &c.profile->linear_setup : nullptr, c.clock_overhead_s);
  const auto n = static_cast<Eigen::Index>(SUNDenseMatrix_Rows(a));
  c.lu.compute(Eigen::Map<const Eigen::MatrixXd>(SUNDenseMatrix_Data(a), n, n));
  // A zero pivot is recoverable for CVODES (it retries with a smaller step),
  // as SUNLinSol_Dense reports it.
  const auto& u = c.lu.matrixLU();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (u(i, i) == 0.0) {
      c.last_flag = static_cast<sunindextype>(i + 1);
      return SUNLS_LUFACT_FAIL;
    }
  }
  c.last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

int Solve(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, realtype) {
  DenseLu& c = Content(s);
  ScopedTimer timer(c.profile ? &c.profile->linear_solve : nullptr, c.clock_overhead_s);
  const Eigen::Index n = c.scratch.size();
  c.scratch = c.lu.solve(Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(b), n));
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(x), n) = c.scratch;
  c.last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

sunindextype LastFlag(SUNLinearSolver s) { return Content(s).last_flag; }

int Space(SUNLinearSolver s, long* real_words, long* int_words) {
  const long n = static_cast<long>(Content(s).scratch.size());
  *real_words = n * n + n;
  *int_words = 2 * n;
  return SUNLS_SUCCESS;
}

int Free(SUNLinearSolver s) {
  if (s == nullptr) return SUNLS_SUCCESS;
  delete static_cast<DenseLu*>(s->content);
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return SUNLS_SUCCESS;
}

}  // namespace

SUNLinearSolver MakeDenseLuSolver(int n, SUNContext context, IntegratorProfile* profile,
                                  double clock_overhead_s) {
  SUNLinearSolver s = SUNLinSolNewEmpty(context);
  if (s == nullptr) return nullptr;
  // Plain new (not nothrow): Free deletes with the matching operator delete
  // even where a program replaces only the plain forms (closed_loop_test's
  // allocation counter does).
  DenseLu* content = nullptr;
  try {
    content = new DenseLu(n);
  } catch (const std::bad_alloc&) {
    SUNLinSolFreeEmpty(s);
    return nullptr;
  }
  content->profile = profile;
  content->clock_overhead_s = clock_overhead_s;
  s->content = content;
  s->ops->gettype = Type;
  s->ops->getid = Id;
  s->ops->initialize = Initialize;
  s->ops->setup = Setup;
  s->ops->solve = Solve;
  s->ops->lastflag = LastFlag;
  s->ops->space = Space;
  s->ops->free = Free;
  return s;
}

}  // namespace dribble
