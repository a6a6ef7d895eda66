#include "core/vector_kernels.h"

#include <nvector/nvector_serial.h>

#include <algorithm>
#include <cmath>

namespace rheo {

namespace {

double* data(N_Vector v) { return NV_DATA_S(v); }
sunindextype length(N_Vector v) { return NV_LENGTH_S(v); }

void linearSum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  const sunindextype n = length(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];  // z may be x or y: elementwise
}

void scale(realtype c, N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  const sunindextype n = length(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
}

void constant(realtype c, N_Vector z) { std::fill(data(z), data(z) + length(z), c); }

realtype weightedRmsNorm(N_Vector x, N_Vector w) {
  const double* xd = data(x);
  const double* wd = data(w);
  const sunindextype n = length(x);
  // Four partial sums: lets the compiler keep several additions in flight.
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  sunindextype i = 0;
  for (; i + 4 <= n; i += 4) {
    const double a = xd[i] * wd[i], b = xd[i + 1] * wd[i + 1], c = xd[i + 2] * wd[i + 2],
                 d = xd[i + 3] * wd[i + 3];
    s0 += a * a, s1 += b * b, s2 += c * c, s3 += d * d;
  }
  for (; i < n; ++i) s0 += (xd[i] * wd[i]) * (xd[i] * wd[i]);
  return std::sqrt(((s0 + s1) + (s2 + s3)) / static_cast<double>(n));
}

// z = sum_j c_j X_j. z may be one of the X_j (CVODE passes z = X_0): each block of z is summed in a
// local buffer first.
// NOLINTNEXTLINE(readability-non-const-parameter): the signature is N_Vector_Ops' own
int linearCombination(int count, realtype* c, N_Vector* X, N_Vector z) {
  constexpr sunindextype kBlock = 128;
  double sum[kBlock];
  const sunindextype n = length(z);
  double* zd = data(z);
  for (sunindextype begin = 0; begin < n; begin += kBlock) {
    const sunindextype width = std::min(kBlock, n - begin);
    const double* x0 = data(X[0]) + begin;
    for (sunindextype i = 0; i < width; ++i) sum[i] = c[0] * x0[i];
    for (int j = 1; j < count; ++j) {
      const double cj = c[j];
      const double* xj = data(X[j]) + begin;
      for (sunindextype i = 0; i < width; ++i) sum[i] += cj * xj[i];
    }
    std::copy(sum, sum + width, zd + begin);
  }
  return 0;
}

// Z_j = a_j x + Y_j (Z_j may be Y_j).
// NOLINTNEXTLINE(readability-non-const-parameter): the signature is N_Vector_Ops' own
int scaleAddMulti(int count, realtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  const sunindextype n = length(x);
  const double* xd = data(x);
  for (int j = 0; j < count; ++j) {
    const double aj = a[j];
    const double* yd = data(Y[j]);
    double* zd = data(Z[j]);
    for (sunindextype i = 0; i < n; ++i) zd[i] = aj * xd[i] + yd[i];
  }
  return 0;
}

}  // namespace

void useFastVectorKernels(N_Vector v) {
  v->ops->nvlinearsum = &linearSum;
  v->ops->nvscale = &scale;
  v->ops->nvconst = &constant;
  v->ops->nvwrmsnorm = &weightedRmsNorm;
  v->ops->nvlinearcombination = &linearCombination;
  v->ops->nvscaleaddmulti = &scaleAddMulti;
}

}  // namespace rheo
