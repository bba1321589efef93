// The ERKStep back-end's Runge-Kutta pair (model/simulation/verner_table.cpp):
// Verner's 8(7) coefficients as transcribed satisfy their order conditions
// and integrate at eighth order, and SUNDIALS 6.4's first-same-as-last
// reuse of the last stage is right. That reuse takes the last stage's f as
// f(t + h, y_{n+1}) whenever the stage sits at c = 1: the slope the next
// step starts from and the dense output's end slope. Verner's 13th stage
// sits at c = 1 but is not the new solution (it serves the 7th-order
// estimate), so without the appended stage that slope is wrong.

// arkode_butcher.h uses FILE without including <cstdio>: keep this order.
// clang-format off
#include <cstdio>
#include <arkode/arkode_butcher.h>
// clang-format on
#include <arkode/arkode_erkstep.h>
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <vector>

#include "model/simulation/verner_table.h"

namespace dribble {
namespace {

// A forced pendulum, theta'' = -sin(theta) + cos(t) / 5, from (1, 0) over
// [0, 10]: smooth, non-linear, without a closed form, so it is compared
// with itself at 2560 steps, whose error is (128)^8 below that of 20.
constexpr double kEnd = 10.0;
int Rhs(realtype t, N_Vector y, N_Vector ydot, void*) {
  const double* v = N_VGetArrayPointer(y);
  double* d = N_VGetArrayPointer(ydot);
  d[0] = v[1];
  d[1] = -std::sin(v[0]) + 0.2 * std::cos(t);
  return 0;
}

// The slope ARKODE keeps at the end of one step of `table` from (1, 0)
// with h = 1 (the dense output's derivative there), minus f there.
double EndSlopeError(ARKodeButcherTable table) {
  SUNContext context = nullptr;
  EXPECT_EQ(SUNContext_Create(nullptr, &context), 0);
  N_Vector y = N_VNew_Serial(2, context), slope = N_VNew_Serial(2, context),
           f = N_VNew_Serial(2, context);
  N_VGetArrayPointer(y)[0] = 1.0;
  N_VGetArrayPointer(y)[1] = 0.0;
  void* memory = ERKStepCreate(&Rhs, 0.0, y, context);
  EXPECT_EQ(ERKStepSetTable(memory, table), ARK_SUCCESS);
  EXPECT_EQ(ERKStepSetFixedStep(memory, 1.0), ARK_SUCCESS);
  EXPECT_EQ(ERKStepSetInterpolantDegree(memory, 3), ARK_SUCCESS);
  realtype t = 0.0;
  EXPECT_GE(ERKStepEvolve(memory, 1.0, y, &t, ARK_ONE_STEP), 0);
  EXPECT_EQ(ERKStepGetDky(memory, t, 1, slope), ARK_SUCCESS);
  Rhs(t, y, f, nullptr);
  const double error = std::hypot(N_VGetArrayPointer(slope)[0] - N_VGetArrayPointer(f)[0],
                                  N_VGetArrayPointer(slope)[1] - N_VGetArrayPointer(f)[1]);
  ERKStepFree(&memory);
  for (N_Vector v : {y, slope, f}) N_VDestroy(v);
  SUNContext_Free(&context);
  return error;
}

// theta(10) by `steps` fixed steps of `table`.
double IntegrateFixed(ARKodeButcherTable table, int steps) {
  SUNContext context = nullptr;
  EXPECT_EQ(SUNContext_Create(nullptr, &context), 0);
  N_Vector y = N_VNew_Serial(2, context);
  N_VGetArrayPointer(y)[0] = 1.0;
  N_VGetArrayPointer(y)[1] = 0.0;
  void* memory = ERKStepCreate(&Rhs, 0.0, y, context);
  EXPECT_EQ(ERKStepSetTable(memory, table), ARK_SUCCESS);
  EXPECT_EQ(ERKStepSetFixedStep(memory, kEnd / steps), ARK_SUCCESS);
  EXPECT_EQ(ERKStepSetStopTime(memory, kEnd), ARK_SUCCESS);
  EXPECT_EQ(ERKStepSetMaxNumSteps(memory, 10 * steps), ARK_SUCCESS);
  realtype t = 0.0;
  EXPECT_GE(ERKStepEvolve(memory, kEnd, y, &t, ARK_NORMAL), 0);
  const double value = N_VGetArrayPointer(y)[0];
  ERKStepFree(&memory);
  N_VDestroy(y);
  SUNContext_Free(&context);
  return value;
}

// The observed order between 10 and 20 steps (errors ~2e-7 and ~5e-10 for
// an 8th-order method: far above rounding) against 2560.
double ObservedOrder(ARKodeButcherTable table) {
  const double reference = IntegrateFixed(table, 2560);
  const double coarse = IntegrateFixed(table, 10), fine = IntegrateFixed(table, 20);
  return std::log2(std::abs(coarse - reference) / std::abs(fine - reference));
}

TEST(VernerTable, SatisfiesTheOrderConditionsOfItsSolutionAndEmbedding) {
  ARKodeButcherTable table = MakeVerner87Table();
  int q = 0, p = 0;
  // ARKodeButcherTable_CheckOrder verifies the order conditions up to order
  // 6 term by term (beyond that it falls back on simplifying assumptions
  // that Verner's pairs, like the built-in Fehlberg 7(8), do not use, and
  // warns with 1): both the solution and the embedding pass all of them.
  EXPECT_GE(ARKodeButcherTable_CheckOrder(table, &q, &p, nullptr), 0);
  EXPECT_EQ(q, 6);
  EXPECT_EQ(p, 6);
  // The appended stage is the new solution: its row is b, at c = 1.
  const int s = table->stages;
  EXPECT_EQ(s, 14);
  EXPECT_DOUBLE_EQ(table->c[s - 1], 1.0);
  for (int j = 0; j < s - 1; ++j) EXPECT_DOUBLE_EQ(table->A[s - 1][j], table->b[j]);
  EXPECT_EQ(table->b[s - 1], 0.0);
  ARKodeButcherTable_Free(table);
}

TEST(VernerTable, IntegratesAtEighthOrderWithSundialsFirstSameAsLastReuse) {
  ARKodeButcherTable table = MakeVerner87Table();
  // Order 8: the error falls by 2^8 = 256 when the step halves (measured
  // 8.7 between 10 and 20 steps); the pre-asymptotic range allows less.
  EXPECT_GT(ObservedOrder(table), 7.5);
  ARKodeButcherTable_Free(table);
}

TEST(VernerTable, TheSlopeSundialsReusesAtAStepsEndIsFAtTheNewSolution) {
  // With the appended stage the reused slope is f(t + h, y_{n+1}) itself:
  // the same formula, so equal to rounding.
  ARKodeButcherTable full = MakeVerner87Table();
  EXPECT_LT(EndSlopeError(full), 1e-14);
  // Verner's own 13 stages (the last at c = 1, not the solution) give a
  // slope off by the 13th stage's error, shown here so that the test fails
  // if the reason for the appended stage ever comes back: over h = 1 that
  // error is of the 7th-order estimate's size, far above rounding.
  const int s = full->stages - 1;
  std::vector<double> a(s * s), c(s), b(s), d(s);
  for (int i = 0; i < s; ++i) {
    c[i] = full->c[i];
    b[i] = full->b[i];
    d[i] = full->d[i];
    for (int j = 0; j < s; ++j) a[i * s + j] = full->A[i][j];
  }
  ARKodeButcherTable verner =
      ARKodeButcherTable_Create(s, 8, 7, c.data(), a.data(), b.data(), d.data());
  EXPECT_GT(EndSlopeError(verner), 1e-9);
  ARKodeButcherTable_Free(verner);
  ARKodeButcherTable_Free(full);
}

}  // namespace
}  // namespace dribble
