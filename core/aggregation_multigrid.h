#pragma once
// An iterative solve of the reduced Newton systems K d = b of large meshes (core/reduced_newton_solver.h):
// GMRES (core/gmres.h) preconditioned by one V-cycle of smoothed aggregation (Vanek, Mandel and Brezina,
// Computing 56, 1996). A sparse LU of a planar mesh costs about N^1.5 per factorisation, and its factors
// outgrow the cache (docs/performance.md, "Finer meshes"); a V-cycle costs about N.
//
// K's unknowns come in pairs, a node's x and y (velocity); at the steps of a run K is dominated by the
// mesh's viscous and elastic network, which barely acts on rigid motions. So the coarse spaces are built
// from the rigid motions of aggregates of neighbouring nodes: two translations and a rotation each
// (three unknowns a block on the coarse levels). The tentative prolongator of each aggregate is the QR
// factor of its rigid motions; it is smoothed by one damped block-Jacobi step, P = (I - omega D^-1 A) T,
// and the coarse matrix is the Galerkin product P^T A P. A node whose row holds only its own block (a
// node an arm holds) belongs to no aggregate: the smoother solves its row exactly.
//
// The aggregates and the tentative prolongators depend on K's pattern and the rest positions only; they
// are built at the first setValues() and kept. Each setValues() recomputes the numbers: the smoothed
// prolongators, the coarse matrices, the smoother's block inverses and the coarsest LU.
//
// Both cores: every level's unknowns are numbered in two halves of the mesh (a breadth-first order
// from a peripheral node, so the halves meet along one front), and the smoother and the products run each
// half on its own thread (core/two_threads.h). The block Gauss-Seidel smoother sweeps each half in order
// and reads the other half's values as they were before the sweep ("hybrid" Gauss-Seidel), so the results
// do not depend on the threads' timing.
#include <memory>
#include <vector>

namespace rheo {

class TwoThreads;

class AggregationMultigrid {
public:
  /// For the n x n pattern of K (CSC, sorted rows) with the unknowns as planar points x0 y0 x1 y1 ...
  /// and those points' rest positions (n values, m). Null when n is odd or the points are not finite
  /// or all at one place.
  static std::unique_ptr<AggregationMultigrid> analyse(int n, const std::vector<int>& columnStart,
                                                       const std::vector<int>& rows,
                                                       const std::vector<double>& points);
  ~AggregationMultigrid();
  AggregationMultigrid(const AggregationMultigrid&) = delete;
  AggregationMultigrid& operator=(const AggregationMultigrid&) = delete;

  /// Takes K's values (in the analysed CSC order). False when they are not finite, or a block of the
  /// smoother or the coarsest matrix is singular: solve() may then not be called. The first call builds
  /// the hierarchy, and its failure is for good (every later call returns false).
  bool setValues(const double* values);
  /// Solves K x = b in place to a residual of at most relTol |b| (2-norm) within maxIterations GMRES
  /// iterations. False when it did not get there (b is then overwritten, but not with a solution).
  bool solve(double* b, double relTol, int maxIterations);
  /// GMRES iterations of the last solve().
  int lastIterations() const { return lastIterations_; }
  /// Unknowns of each level, the finest first.
  std::vector<int> levelSizes() const;

private:
  struct Level;
  struct Coarsest;
  AggregationMultigrid();
  bool buildHierarchy();
  void layoutSmoother(int l);
  bool computeLevel(int l);
  bool factorCoarsest();
  void cycle(int l, double* x, const double* b);
  void smooth(int l, double* x, const double* b, bool forward);
  void multiply(int l, const double* x, double* y);

  int n_ = 0;
  std::vector<int> newOfNode_;  // K's node -> its number in the levels' order
  std::vector<int> sourceOf_;   // finest level's value k <- K's value sourceOf_[k]
  std::vector<double> rigid_;   // n x 3 near-null space in the finest order, row-major
  std::vector<std::unique_ptr<Level>> levels_;
  std::unique_ptr<Coarsest> coarsest_;
  std::unique_ptr<TwoThreads> threads_;
  bool built_ = false;
  bool usable_ = false;
  int lastIterations_ = 0;
  std::vector<double> rhs_, solution_;  // in the finest order
  struct Krylov;
  std::unique_ptr<Krylov> krylov_;
};

}  // namespace rheo
