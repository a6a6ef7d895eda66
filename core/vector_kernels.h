#pragma once
// Faster versions of the serial N_Vector's hottest operations for CVODE.
//
// CVODE spends much of a small run in vector arithmetic over the whole state (940 components for the
// paper's mesh): linear sums for the predictor and corrector, weighted RMS norms for the error and
// convergence tests, linear combinations for every interpolation. Debian's serial N_Vector runs those
// at about 6 cycles per component; these run at about one, with the same results up to the order of
// floating-point additions in the norm.
#include <sundials/sundials_nvector.h>

namespace rheo {

/// Replaces the hot operations in v's operation table. CVODE clones its work vectors from the state
/// vector, and a clone copies the table, so calling this on the state vector before CVodeInit covers
/// the whole integrator. v must be a serial N_Vector.
void useFastVectorKernels(N_Vector v);

}  // namespace rheo
