#pragma once
// A direct solver for CVODE's Newton systems A d = r, A = I - gamma J, that uses the structure of a
// mechanical system with internal states instead of factoring the whole matrix:
//   y = [x (n) | v (n) | s (m)],  x' = v exactly,  s_k' depends on s only through s_k itself,
// so that J_xv = I, the rest of J's x rows is zero and J_ss is diagonal. With D = I - gamma J_ss,
//   d_x = r_x + gamma d_v,   d_s = D^-1 (t + gamma (gamma J_sx + J_sv) d_v),  t = r_s + gamma J_sx r_x,
// and one sparse system of size n is left for d_v:
//   K = I - gamma J_vv - gamma^2 J_vx - gamma^2 J_vs D^-1 (gamma J_sx + J_sv).
// For the object's mesh that is 2N unknowns instead of 4N + NE (about 3.5 times fewer) with the
// mesh's own node adjacency as pattern.
//
// CVODE refactors with a new gamma far more often than it re-evaluates J (Set 1: 37 setups, 5
// Jacobians), and J's pattern never changes. So the first Jacobian works out, once, where every entry
// of J goes in K; later factorisations only run through that list and let KLU refactor K with the
// pivot order it chose the first time. K is formed from J and gamma directly: CVODE never forms A.
#include <Eigen/SparseCore>
#include <cstdint>
#include <memory>
#include <vector>

namespace rheo {

class AggregationMultigrid;
class SplitLu;

class ReducedNewtonSolver {
public:
  using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, std::int64_t>;

  /// n: number of positions (= velocities); the rest of the state are internal states. splitLargeK:
  /// factor a large K as two halves on two threads (core/split_lu.h); false for comparisons.
  /// points: the positions' rest values when they are planar points (x0 y0 x1 y1 ..., m), or empty. With
  /// them a K of at least multigridFrom unknowns (0: none) is solved by multigrid-preconditioned GMRES
  /// (core/aggregation_multigrid.h) instead of an LU.
  explicit ReducedNewtonSolver(int n, bool splitLargeK = true, std::vector<double> points = {},
                               int multigridFrom = 0);
  ~ReducedNewtonSolver();
  ReducedNewtonSolver(const ReducedNewtonSolver&) = delete;
  ReducedNewtonSolver& operator=(const ReducedNewtonSolver&) = delete;

  /// Takes the Jacobian J (CSC, the same pattern on every call; copied). False when J does not have
  /// the structure above.
  bool setJacobian(const Eigen::Map<const Sparse>& J);
  /// Forms and factors K for A = I - gamma J with the last Jacobian. False when K is singular.
  bool factor(double gamma);
  /// Solves A d = r in place (r in, d out) for the A of the last factor(). False when K had to be
  /// factored after all (an iterative solve did not converge) and was singular.
  bool solve(double* r);
  /// The last factorisation of K was of two halves (core/split_lu.h): a large mesh, the split sound.
  bool splitsK() const { return splitFactored_; }
  /// The solves of the current setup iterate: it was the multigrid's, and no solve has fallen back to the LU.
  bool iteratesK() const { return multigridSet_; }

  /// The iterative solves so far: how many, their GMRES iterations, and the setups whose K was factored
  /// after all because a solve did not reach the tolerance in kMultigridIterations.
  struct MultigridCounts {
    long solves = 0, iterations = 0, fallbacks = 0;
  };
  const MultigridCounts& multigridCounts() const { return multigridCounts_; }
  /// Other limits than kMultigridTolerance and kMultigridIterations (for tests: a solve that cannot
  /// converge exercises the fall-back to the LU).
  void setMultigridLimits(double relTol, int iterations) {
    multigridTolerance_ = relTol;
    multigridIterations_ = iterations;
  }
  /// The multigrid's residual tolerance, relative to the right-hand side (2-norm), and its iteration limit.
  /// In the 19 927-node transient a tolerance of 1e-3 takes about as many steps, Newton iterations and
  /// setups as the LU (203, 362 and 40 against 192, 339 and 38); 1e-2 took 370-386 Newton iterations.
  static constexpr double kMultigridTolerance = 1e-3;
  /// The engines' threshold for the multigrid (docs/performance.md, "Finer meshes").
  static constexpr int kMultigridFromUnknowns = 10000;
  static constexpr int kMultigridIterations = 30;

private:
  // Where the entries of J go; positions are indices into J's value array.
  struct Entry {
    std::int64_t a;  // position in J
    int row, col;    // within their blocks
  };
  struct InternalState {    // one s_k: its column of J_vs and its row of J_sx / J_sv
    int begin, end;         // its J_vs entries in vs_
    int msvBegin, msvEnd;   // its merged row of gamma J_sx + J_sv in msv_ (one per velocity column)
    int kBegin;             // (end - begin) x (msvEnd - msvBegin) positions in K, row-major, in kOfCoupling_
    std::int64_t diagonal;  // position of J_ss(k, k), or -1 when it is structurally zero
  };
  struct MsvEntry {
    int col;
    std::int64_t sx, sv;  // positions of J_sx(k, col), J_sv(k, col), or -1
  };

  bool analyse(const Eigen::Map<const Sparse>& J);
  bool factorK();
  bool analyseWholeK();  // KLU's symbolic analysis of K's pattern
  bool solveK();

  int n_;
  std::int64_t nonZeros_ = -1;            // J's, at analysis
  std::vector<std::int64_t> xOne_;        // positions of J_xv(i, i) = 1
  std::vector<std::int64_t> mustBeZero_;  // any other x-row or off-diagonal s-s entry
  std::vector<Entry> vv_, vx_, vs_;       // row/col within blocks: vv (i, j), vx (i, j), vs (i, k)
  std::vector<MsvEntry> msv_;
  std::vector<InternalState> states_;
  std::vector<int> kOfVv_, kOfVx_, kOfCoupling_, kOfDiagonal_;  // positions in K's values

  // K in CSC (int indices for KLU) and its factorisation.
  std::vector<int> kp_, ki_;
  std::vector<double> kx_;
  struct Klu;  // KLU's objects (klu.h stays out of this header)
  std::unique_ptr<Klu> klu_;
  bool splitLargeK_;
  std::unique_ptr<SplitLu> split_;  // K in two halves (large meshes), while the split can serve K
  bool splitFactored_ = false;      // the current factors are split_'s
  std::vector<double> points_;      // the positions' rest values, for the multigrid's rigid motions
  int multigridFrom_ = 0;
  std::unique_ptr<AggregationMultigrid> multigrid_;
  bool multigridSet_ = false;  // the last setup was the multigrid's: solves iterate, no factors yet
  MultigridCounts multigridCounts_;
  double multigridTolerance_ = kMultigridTolerance;
  int multigridIterations_ = kMultigridIterations;

  // Values of the last Jacobian and factorisation.
  std::vector<double> j_;  // J's values
  bool hasJacobian_ = false;
  bool factored_ = false;  // the factors are those of the last Jacobian at gamma_
  double gamma_ = 0.0;
  double pivotGamma_ = 0.0;       // the gamma the pivot order was chosen or last checked at
  bool partialPivoting_ = false;  // KLU's diagonal preference grew the pivots once: not used again
  // The solve's sums row by row, their values copied out of J at each Jacobian: J_vx r_x (CSR), J_vs w
  // (CSR over the velocity rows) and J_sx r_x (one value per merged entry of msv_, 0 where J_sx has none).
  std::vector<int> vxRowStart_, vxCol_, vsRowStart_, vsState_;
  std::vector<std::int64_t> vxAt_, vsAt_;  // positions in J, in CSR order
  std::vector<double> vxRowValue_, vsRowValue_, sxValue_;
  std::vector<double> w_;         // gamma D^-1 t, per internal state
  std::vector<double> dInv_;      // 1 / (1 - gamma J_ss,kk)
  std::vector<double> msvValue_;  // gamma J_sx + J_sv, merged per row
  std::vector<double> t_, dv_;
  std::vector<double> rhsK_;  // K's right-hand side, kept for a direct solve after an iterative one failed
};

}  // namespace rheo
