#pragma once
/// Faster replacements for the serial N_Vector's hottest operations on the
/// short vectors of this model (6 to ~200 entries), installed into one
/// vector's operation table: every N_VClone of it (the integrator's own
/// stage and work vectors) inherits them.
///
/// Why: an ERKStep step of Verner's 8(7) pair is 15 linear combinations of
/// up to 15 vectors, a norm and a few copies. SUNDIALS' serial
/// N_VLinearCombination sweeps the output once per term (a load and a store
/// of z for every multiply-add, not vectorised in Debian's -O2 build); here
/// each output entry is summed in registers over all terms, one store each.
/// The data layout and every other operation stay the serial vector's, so
/// N_VGetArrayPointer and the rest of SUNDIALS work unchanged.
#include <sundials/sundials_nvector.h>

namespace dribble {

/// Replaces linear combination, linear sum, scale, constant and the
/// weighted RMS norm in `v`'s operation table (a serial N_Vector).
void InstallSmallVectorOps(N_Vector v);

}  // namespace dribble
