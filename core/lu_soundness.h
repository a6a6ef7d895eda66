#pragma once
// When a sparse LU's factors count as sound: the tests ReducedNewtonSolver applies to K and SplitLu to
// each of its halves.
#include <cmath>
#include <limits>

namespace rheo {

/// Least reciprocal condition estimate (KLU's rcond): eps^(2/3), SUNDIALS' own test in its KLU solver.
inline double minReciprocalCondition() {
  static const double value = std::pow(std::numeric_limits<double>::epsilon(), 2.0 / 3.0);
  return value;
}
/// Least reciprocal pivot growth: sound factors of K show 0.6 - 1, a bad pivot order 0.008.
inline constexpr double kMinReciprocalGrowth = 0.1;

}  // namespace rheo
