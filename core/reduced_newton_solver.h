#pragma once
// A direct solver for CVODE's Newton systems A d = r, A = I - gamma J, that uses the structure of a
// mechanical system with internal states instead of factoring the whole matrix:
//   y = [x (n) | v (n) | s (m)],  x' = v exactly,  s_k' depends on s only through s_k itself,
// so that A_xx = I, A_xv = -gamma I, A_xs = 0 and A_ss is diagonal. Then
//   d_x = r_x + gamma d_v,   d_s = A_ss^-1 (r_s - A_sx r_x - (gamma A_sx + A_sv) d_v),
// and one sparse system of size n is left for d_v:
//   K = A_vv + gamma A_vx - A_vs A_ss^-1 (gamma A_sx + A_sv).
// For the object's mesh that is 2N unknowns instead of 4N + NE (about 3.5 times fewer) with the
// mesh's own node adjacency as pattern, which cuts the factorisation cost by an order of magnitude.
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <cstdint>

namespace rheo {

class ReducedNewtonSolver {
public:
  using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, std::int64_t>;

  /// n: number of positions (= velocities); the rest of the state are internal states.
  explicit ReducedNewtonSolver(int n) : n_(n) {}

  /// Forms and factors K from the Newton matrix A (CSC). False when A does not have the structure
  /// above or K is singular.
  bool setup(const Eigen::Map<const Sparse>& A);
  /// Solves A d = r in place (r in, d out) for the A of the last setup.
  void solve(double* r) const;

private:
  using Factor = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  int n_;
  double gamma_ = 0.0;
  Sparse Avx_, Avs_, Asx_, Msv_;  // Msv_ = gamma A_sx + A_sv
  Eigen::VectorXd dInv_;          // 1 / A_ss,kk
  Eigen::SparseLU<Factor, Eigen::COLAMDOrdering<int>> lu_;
  Eigen::Index analyzedNonZeros_ = -1;
  mutable Eigen::VectorXd t_, rhs_, dv_;
};

}  // namespace rheo
