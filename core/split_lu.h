#pragma once
// A sparse LU for large meshes that uses both cores: a graph separator S splits the unknowns into two
// halves that do not touch,
//   K = [A11  0   A1S]
//       [ 0  A22  A2S]
//       [AS1 AS2  ASS],
// and KLU factors the two bordered halves B1 = [A11 A1S; AS1 ASS], B2 = [A22 A2S; AS2 diag(ASS)] at
// the same time, each on its own thread, with S ordered last (CAMD). The trailing S x S blocks of their
// factors give the Schur complement S = ASS - AS1 A11^-1 A1S - AS2 A22^-1 A2S, factored densely (S is
// one breadth-first level across the mesh: 162 of the 9 842 unknowns at 4 921 nodes). A solve runs the
// halves' triangular solves in parallel too.
//
// Each half is factored from its own values in a fixed order, so the results do not depend on the
// threads' timing. They differ from one KLU factorisation of K by rounding only.
//
// The triangular solves and the trailing blocks read KLU's factors through klu_numeric's public
// fields (Lip, Llen, Uip, Ulen, LUbx, Udiag): each column's row indices, then its values.
// tst_split_lu checks the solutions against Eigen's SparseLU.
#include <functional>
#include <memory>
#include <vector>

namespace rheo {

class TwoThreads;

class SplitLu {
public:
  /// A split of the n x n pattern (CSC, sorted rows), or null when the graph has no separator small
  /// enough to pay (a small or densely coupled matrix).
  static std::unique_ptr<SplitLu> analyse(int n, const std::vector<int>& columnStart,
                                          const std::vector<int>& rows);
  ~SplitLu();
  SplitLu(const SplitLu&) = delete;
  SplitLu& operator=(const SplitLu&) = delete;

  enum class Outcome {
    Sound,    // factored; solve() may be called
    Unsound,  // singular or ill-conditioned (a half or the separator) at these values
    Refused,  // a half would need a pivot from the separator's rows: the split cannot serve this matrix
  };
  /// Factors the matrix with these values (the analysed pattern). The pivot order of the first
  /// factorisation is kept while its factors stay sound: the condition estimate, and with checkGrowth
  /// the pivot growth too.
  Outcome factor(const double* values, bool checkGrowth = true);
  /// Solves K x = b in place; only after a factor() that was Sound (others leave no usable factors).
  void solve(double* b);

  /// K's indices of the separator's unknowns.
  const std::vector<int>& separator() const { return separator_; }
  int separatorSize() const { return static_cast<int>(separator_.size()); }
  /// Flops of the last factorisation afresh of each half, as KLU counts them.
  double halfFlops(int half) const;
  /// The half had to use plain partial pivoting (KLU's diagonal preference grew its pivots).
  bool partialPivoting(int half) const;

private:
  struct Half;
  SplitLu();
  Outcome factorHalf(int half, const double* values, bool checkGrowth);
  static void extractTrailing(Half& half);
  static double dGrowth(const Half& half);
  void forwardHalf(int half, const double* b);
  void backHalf(int half, double* b);

  std::vector<int> separator_;  // K's index of each separator unknown
  std::unique_ptr<Half> halves_[2];
  std::unique_ptr<TwoThreads> threads_;  // the halves' factorisations and solves
  struct Dense;
  std::unique_ptr<Dense> schur_;
};

}  // namespace rheo
