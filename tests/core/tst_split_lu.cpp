// SplitLu: a large mesh-like matrix factored as two bordered halves and a dense separator gives the
// solutions of a whole LU (Eigen's SparseLU here): after refactoring with new values, with pivots off the
// diagonal in the separator's block, and with a half that needs plain partial pivoting. Small or densely
// coupled matrices are not split; a half whose pivots would leave it is refused.
#include "core/split_lu.h"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <QtTest>
#include <limits>
#include <random>

using namespace rheo;

namespace {

using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

// A K-like matrix on a side x side grid of nodes with 2 unknowns each: each node coupled to its 8
// neighbours and itself by 2 x 2 blocks, unsymmetric values, diagonally heavy.
Sparse gridMatrix(int side, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Triplet<double, int>> t;
  const auto node = [side](int i, int j) { return i * side + j; };
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      for (int di = -1; di <= 1; ++di)
        for (int dj = -1; dj <= 1; ++dj) {
          const int i2 = i + di, j2 = j + dj;
          if (i2 < 0 || j2 < 0 || i2 >= side || j2 >= side) continue;
          for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b) {
              const int r = 2 * node(i, j) + a, c = 2 * node(i2, j2) + b;
              t.emplace_back(r, c, r == c ? 20.0 + u(rng) : u(rng));
            }
        }
  Sparse K(2 * side * side, 2 * side * side);
  K.setFromTriplets(t.begin(), t.end());
  K.makeCompressed();
  return K;
}

std::unique_ptr<SplitLu> analyse(const Sparse& K) {
  const std::vector<int> start(K.outerIndexPtr(), K.outerIndexPtr() + K.cols() + 1);
  const std::vector<int> rows(K.innerIndexPtr(), K.innerIndexPtr() + K.nonZeros());
  return SplitLu::analyse(static_cast<int>(K.cols()), start, rows);
}

double relativeDifference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

// The split's solutions of A x = b for a few right-hand sides against Eigen's SparseLU, as the worst
// relative difference.
double worstAgainstSparseLu(SplitLu& split, const Sparse& A) {
  Eigen::SparseLU<Sparse> whole(A);
  if (whole.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  std::mt19937 rng(2);
  std::normal_distribution<double> g;
  double worst = 0.0;
  for (int k = 0; k < 3; ++k) {
    Eigen::VectorXd b(A.rows());
    for (Eigen::Index i = 0; i < b.size(); ++i) b(i) = g(rng);
    Eigen::VectorXd x = b;
    split.solve(x.data());
    worst = std::max(worst, relativeDifference(x, whole.solve(b)));
  }
  return worst;
}

// Which of the n unknowns are the split's separator.
std::vector<bool> separatorMask(const SplitLu& split, Eigen::Index n) {
  std::vector<bool> mask(static_cast<size_t>(n), false);
  for (int j : split.separator()) mask[static_cast<size_t>(j)] = true;
  return mask;
}

// The value of A(row, col), which must be in the pattern.
double& entry(Sparse& A, int row, int col) {
  for (Sparse::InnerIterator it(A, col); it; ++it)
    if (it.row() == row) return it.valueRef();
  qFatal("(%d, %d) is not in the pattern", row, col);
}

}  // namespace

class TestSplitLu : public QObject {
  Q_OBJECT
private slots:
  void solvesAsAWholeLuDoes() {
    const Sparse K = gridMatrix(50, 1);  // 5 000 unknowns
    const auto split = analyse(K);
    QVERIFY(split);
    // Breadth-first levels from a corner of this grid are L-shaped: 130-160 unknowns, under n / 8.
    QVERIFY2(split->separatorSize() >= 100 && split->separatorSize() <= 200,
             qPrintable(QString::number(split->separatorSize())));
    for (unsigned values : {1u, 3u}) {  // the first factorisation, then a refactorisation with new values
      const Sparse A = gridMatrix(50, values);
      QCOMPARE(split->factor(A.valuePtr()), SplitLu::Outcome::Sound);
      QVERIFY(split->halfFlops(0) > 0.0 && split->halfFlops(1) > 0.0);
      const double worst = worstAgainstSparseLu(*split, A);
      QVERIFY2(worst < 1e-13, qPrintable(QString::number(worst)));
    }
  }

  // Tiny diagonals and large couplings within the separator: KLU pivots off the diagonal in half 0's
  // trailing S x S block, so its row order differs from its column order (a mix-up of the two shows here).
  void separatorPivotsOffTheDiagonal() {
    Sparse A = gridMatrix(50, 1);
    const auto split = analyse(A);
    QVERIFY(split);
    const std::vector<bool> inSeparator = separatorMask(*split, A.rows());
    for (int j : split->separator())
      for (Sparse::InnerIterator it(A, j); it; ++it)
        if (it.row() == j)
          it.valueRef() = 1e-6;
        else if (inSeparator[it.row()])
          it.valueRef() *= 1e4;
    QCOMPARE(split->factor(A.valuePtr()), SplitLu::Outcome::Sound);
    const double worst = worstAgainstSparseLu(*split, A);
    QVERIFY2(worst < 1e-11, qPrintable(QString::number(worst)));
  }

  // A small diagonal away from the separator: KLU's diagonal preference takes it and grows the pivots
  // (growth below 0.1), and plain partial pivoting, which finds its pivots in the half, is used instead.
  void aHalfSwitchesToPartialPivoting() {
    Sparse A = gridMatrix(50, 1);
    const auto split = analyse(A);
    QVERIFY(split);
    std::vector<bool> nearSeparator(A.rows(), false);  // in S or coupled to it
    for (int j : split->separator())
      for (Sparse::InnerIterator it(A, j); it; ++it) nearSeparator[it.row()] = true;
    int small = -1;
    for (int j = 0; j < A.cols() && small < 0; ++j) {
      bool far = !nearSeparator[j];
      for (Sparse::InnerIterator it(A, j); it && far; ++it) far = !nearSeparator[it.row()];
      if (far) small = j;
    }
    QVERIFY(small >= 0);
    entry(A, small, small) = 2e-3;
    QCOMPARE(split->factor(A.valuePtr()), SplitLu::Outcome::Sound);
    QVERIFY(split->partialPivoting(0) != split->partialPivoting(1));  // the half with that unknown only
    const double worst = worstAgainstSparseLu(*split, A);
    QVERIFY2(worst < 1e-12, qPrintable(QString::number(worst)));
  }

  void smallAndDenselyCoupledMatricesAreNotSplit() {
    QVERIFY(!analyse(gridMatrix(20, 1)));  // 800 unknowns: one KLU factorisation is cheap
    // Every unknown coupled to unknown 0: three levels, of which no middle one leaves two halves of a
    // quarter of the unknowns at least.
    Sparse K = gridMatrix(50, 1);
    std::vector<Eigen::Triplet<double, int>> t;
    for (int k = 0; k < K.outerSize(); ++k)
      for (Sparse::InnerIterator it(K, k); it; ++it) t.emplace_back(it.row(), it.col(), it.value());
    for (int i = 1; i < K.rows(); ++i) {
      t.emplace_back(0, i, 0.01);
      t.emplace_back(i, 0, 0.01);
    }
    Sparse star(K.rows(), K.cols());
    star.setFromTriplets(t.begin(), t.end());
    star.makeCompressed();
    QVERIFY(!analyse(star));
  }

  // A column of a half whose only entry is in a separator row can only be pivoted there, which would
  // mix the halves: refused, for good (ReducedNewtonSolver then factors K whole).
  void aPivotOutsideItsHalfIsRefused() {
    const Sparse K = gridMatrix(50, 1);
    const auto split = analyse(K);
    QVERIFY(split);
    const std::vector<bool> inSeparator = separatorMask(*split, K.rows());
    int column = -1, separatorRow = -1;
    for (int j = 0; j < K.cols() && column < 0; ++j)
      for (Sparse::InnerIterator it(K, j); it && !inSeparator[j]; ++it)
        if (inSeparator[it.row()]) column = j, separatorRow = static_cast<int>(it.row());
    QVERIFY(column >= 0);
    Sparse A = K;
    for (Sparse::InnerIterator it(A, column); it; ++it) it.valueRef() = it.row() == separatorRow ? 1.0 : 0.0;
    QCOMPARE(split->factor(K.valuePtr()), SplitLu::Outcome::Sound);
    QCOMPARE(split->factor(A.valuePtr()), SplitLu::Outcome::Refused);
    QCOMPARE(split->factor(K.valuePtr()), SplitLu::Outcome::Sound);  // its refused factors were not kept
    QVERIFY(worstAgainstSparseLu(*split, K) < 1e-13);
  }
};

QTEST_APPLESS_MAIN(TestSplitLu)
#include "tst_split_lu.moc"
