#include "model/simulation/small_vector_ops.h"

#include <nvector/nvector_serial.h>

#include <cmath>
#include <cstring>

namespace dribble {

namespace {

double* Data(N_Vector v) { return NV_DATA_S(v); }
sunindextype Length(N_Vector v) { return NV_LENGTH_S(v); }

// z = sum_j c_j X_j, entry by entry: four entries at a time in registers
// over all terms, then one store each. Any X_j may be z itself (entry i of
// the result depends on entry i of the inputs alone, read before it is written).
int LinearCombination(int nvec, realtype* c, N_Vector* X, N_Vector z) {
  if (nvec < 1) return -1;
  constexpr int kMaxTerms = 32;
  if (nvec > kMaxTerms) return -1;
  const double* x[kMaxTerms];
  for (int j = 0; j < nvec; ++j) x[j] = Data(X[j]);
  double* out = Data(z);
  const sunindextype n = Length(z);
  sunindextype i = 0;
  for (; i + 4 <= n; i += 4) {
    double a0 = c[0] * x[0][i], a1 = c[0] * x[0][i + 1], a2 = c[0] * x[0][i + 2],
           a3 = c[0] * x[0][i + 3];
    for (int j = 1; j < nvec; ++j) {
      const double cj = c[j];
      const double* xj = x[j] + i;
      a0 += cj * xj[0];
      a1 += cj * xj[1];
      a2 += cj * xj[2];
      a3 += cj * xj[3];
    }
    out[i] = a0;
    out[i + 1] = a1;
    out[i + 2] = a2;
    out[i + 3] = a3;
  }
  for (; i < n; ++i) {
    double a = c[0] * x[0][i];
    for (int j = 1; j < nvec; ++j) a += c[j] * x[j][i];
    out[i] = a;
  }
  return 0;
}

void LinearSum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  const double* xd = Data(x);
  const double* yd = Data(y);
  double* zd = Data(z);
  const sunindextype n = Length(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
}

void Scale(realtype c, N_Vector x, N_Vector z) {
  const double* xd = Data(x);
  double* zd = Data(z);
  const sunindextype n = Length(z);
  if (c == 1.0) {
    if (xd != zd) std::memcpy(zd, xd, static_cast<std::size_t>(n) * sizeof(double));
    return;
  }
  for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
}

void Const(realtype c, N_Vector z) {
  double* zd = Data(z);
  const sunindextype n = Length(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c;
}

realtype WrmsNorm(N_Vector x, N_Vector w) {
  const double* xd = Data(x);
  const double* wd = Data(w);
  const sunindextype n = Length(x);
  double s0 = 0.0, s1 = 0.0;
  sunindextype i = 0;
  for (; i + 2 <= n; i += 2) {
    const double p0 = xd[i] * wd[i], p1 = xd[i + 1] * wd[i + 1];
    s0 += p0 * p0;
    s1 += p1 * p1;
  }
  for (; i < n; ++i) s0 += (xd[i] * wd[i]) * (xd[i] * wd[i]);
  return std::sqrt((s0 + s1) / static_cast<double>(n));
}

}  // namespace

void InstallSmallVectorOps(N_Vector v) {
  v->ops->nvlinearcombination = LinearCombination;
  v->ops->nvlinearsum = LinearSum;
  v->ops->nvscale = Scale;
  v->ops->nvconst = Const;
  v->ops->nvwrmsnorm = WrmsNorm;
}

}  // namespace dribble
