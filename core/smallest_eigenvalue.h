#pragma once
// The smaller eigenvalue of a symmetric 2x2 matrix, in closed form. The robust bound (coupled_dynamics.cpp)
// needs it for every held node in every right-hand side; Eigen's iterative solver for it
// (tridiagonalisation, QR sweeps) cost more to run and to compile.
#include <Eigen/Core>

#include <cmath>

namespace rheo {

/// Reads the lower triangle. Accurate to the rounding of the larger eigenvalue, not of the smaller one
/// itself (mean - radius cancels for a nearly singular matrix): the bound adds a node's mass to it.
inline double smallestEigenvalue(const Eigen::Matrix2d& symmetric) {
  const double mean = 0.5 * (symmetric(0, 0) + symmetric(1, 1));
  return mean - std::hypot(0.5 * (symmetric(0, 0) - symmetric(1, 1)), symmetric(1, 0));
}

}  // namespace rheo
