#pragma once
// A direct solver for CVODE's Newton systems A d = r, A = I - gamma J, that uses the structure of a
// mechanical system with internal states instead of factoring the whole matrix:
//   y = [x (n) | v (n) | s (m)],  x' = v exactly,  s_k' depends on s only through s_k itself,
// so that A_xx = I, A_xv = -gamma I, A_xs = 0 and A_ss is diagonal. Then
//   d_x = r_x + gamma d_v,   d_s = A_ss^-1 (r_s - A_sx r_x - (gamma A_sx + A_sv) d_v),
// and one sparse system of size n is left for d_v:
//   K = A_vv + gamma A_vx - A_vs A_ss^-1 (gamma A_sx + A_sv).
// For the object's mesh that is 2N unknowns instead of 4N + NE (about 3.5 times fewer) with the
// mesh's own node adjacency as pattern.
//
// CVODE refactors with a new gamma far more often than it re-evaluates J (Set 1: 50 setups, 7
// Jacobians), and A's pattern never changes. So the first setup works out, once, where every entry
// of A goes in K; later setups only run through that list and let KLU refactor K with the pivot
// order it chose the first time.
#include <Eigen/SparseCore>
#include <cstdint>
#include <memory>
#include <vector>

namespace rheo {

class ReducedNewtonSolver {
public:
  using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, std::int64_t>;

  /// n: number of positions (= velocities); the rest of the state are internal states.
  explicit ReducedNewtonSolver(int n);
  ~ReducedNewtonSolver();
  ReducedNewtonSolver(const ReducedNewtonSolver&) = delete;
  ReducedNewtonSolver& operator=(const ReducedNewtonSolver&) = delete;

  /// Forms and factors K from the Newton matrix A (CSC, the same pattern on every call). False
  /// when A does not have the structure above or K is singular.
  bool setup(const Eigen::Map<const Sparse>& A);
  /// Solves A d = r in place (r in, d out) for the A of the last setup.
  void solve(double* r) const;

private:
  // Where the entries of A go; positions are indices into A's value array.
  struct Entry {
    std::int64_t a;  // position in A
    int row, col;    // within their blocks
  };
  struct InternalState {    // one s_k: its column of A_vs and its row of A_sx / A_sv
    int begin, end;         // its A_vs entries in vs_
    int msvBegin, msvEnd;   // its merged row of gamma A_sx + A_sv in msv_ (one per velocity column)
    int kBegin;             // (end - begin) x (msvEnd - msvBegin) positions in K, row-major, in kOfCoupling_
    std::int64_t diagonal;  // position of A_ss(k, k)
  };
  struct MsvEntry {
    int col;
    std::int64_t sx, sv;  // positions of A_sx(k, col), A_sv(k, col), or -1
  };

  bool analyse(const Eigen::Map<const Sparse>& A);
  bool factor();

  int n_;
  std::int64_t nonZeros_ = -1;            // A's, at analysis
  std::vector<std::int64_t> xIdentity_;   // positions of A_xx(i, i)
  std::vector<std::int64_t> xGamma_;      // positions of A_xv(i, i)
  std::vector<std::int64_t> mustBeZero_;  // any other x-row or off-diagonal s-s entry
  std::vector<Entry> vv_, vx_, vs_;       // row/col within blocks: vv (i, j), vx (i, j), vs (i, k)
  std::vector<MsvEntry> msv_;
  std::vector<InternalState> states_;
  std::vector<int> kOfVv_, kOfVx_, kOfCoupling_;  // positions in K's values

  // K in CSC (int indices for KLU) and its factorisation.
  std::vector<int> kp_, ki_;
  std::vector<double> kx_;
  struct Klu;  // KLU's objects (klu.h stays out of this header)
  std::unique_ptr<Klu> klu_;

  // Values of the last setup.
  std::vector<double> a_;  // A's values
  double gamma_ = 0.0;
  double pivotGamma_ = 0.0;       // the gamma of the last factorisation from scratch
  bool partialPivoting_ = false;  // KLU's diagonal preference grew the pivots once: not used again
  std::vector<double> dInv_;      // 1 / A_ss,kk
  std::vector<double> msvValue_;
  mutable std::vector<double> t_, dv_;
};

}  // namespace rheo
