// SplitLu: a large mesh-like matrix factored as two bordered halves and a dense separator gives the
// solutions of a whole LU (Eigen's SparseLU here), also after refactoring with new values; small or
// densely coupled matrices are not split; a half whose pivots would leave it is refused.
#include "core/split_lu.h"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <QtTest>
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

}  // namespace

class TestSplitLu : public QObject {
  Q_OBJECT
private slots:
  void solvesAsAWholeLuDoes() {
    const Sparse K = gridMatrix(50, 1);  // 5 000 unknowns
    const auto split = analyse(K);
    QVERIFY(split);
    // A level of the grid: a line of 50 nodes (100 unknowns), well under n / 8.
    QVERIFY2(split->separatorSize() >= 100 && split->separatorSize() <= 200,
             qPrintable(QString::number(split->separatorSize())));
    std::mt19937 rng(2);
    std::normal_distribution<double> g;
    for (unsigned values : {1u, 3u}) {  // the first factorisation, then a refactorisation with new values
      const Sparse A = gridMatrix(50, values);
      QVERIFY(split->factor(A.valuePtr()));
      QVERIFY(split->halfFlops(0) > 0.0 && split->halfFlops(1) > 0.0);
      Eigen::SparseLU<Sparse> whole(A);
      QCOMPARE(whole.info(), Eigen::Success);
      for (int k = 0; k < 3; ++k) {
        Eigen::VectorXd b(A.rows());
        for (Eigen::Index i = 0; i < b.size(); ++i) b(i) = g(rng);
        Eigen::VectorXd x = b;
        split->solve(x.data());
        const Eigen::VectorXd reference = whole.solve(b);
        QVERIFY2(relativeDifference(x, reference) < 1e-13,
                 qPrintable(QString::number(relativeDifference(x, reference))));
        QVERIFY((A * x - b).norm() < 1e-13 * b.norm() * A.cwiseAbs().sum() / static_cast<double>(A.rows()));
      }
    }
  }

  void smallAndDenselyCoupledMatricesAreNotSplit() {
    QVERIFY(!analyse(gridMatrix(20, 1)));  // 800 unknowns: one KLU factorisation is cheap
    // Every unknown coupled to unknown 0: two levels only, no separator small enough.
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
  // mix the halves: refused (ReducedNewtonSolver then factors K whole). Its only entry in its own half
  // is a pivot like any other.
  void aPivotOutsideItsHalfIsRefused() {
    const Sparse K = gridMatrix(50, 1);
    const auto split = analyse(K);
    QVERIFY(split);
    std::vector<bool> inSeparator(K.rows(), false);
    for (int j : split->separator()) inSeparator[j] = true;
    // An unknown beside the separator: its column has separator rows and rows of its own half.
    int column = -1, separatorRow = -1, ownRow = -1;
    for (int j = 0; j < K.cols() && column < 0; ++j) {
      if (inSeparator[j]) continue;
      int s = -1, o = -1;
      for (Sparse::InnerIterator it(K, j); it; ++it)
        if (inSeparator[it.row()])
          s = static_cast<int>(it.row());
        else if (it.row() != j)
          o = static_cast<int>(it.row());
      if (s >= 0 && o >= 0) column = j, separatorRow = s, ownRow = o;
    }
    QVERIFY(column >= 0);
    const auto onlyEntry = [&](int row) {
      Sparse A = K;
      for (Sparse::InnerIterator it(A, column); it; ++it) it.valueRef() = it.row() == row ? 1.0 : 0.0;
      return A;
    };
    QVERIFY(split->factor(K.valuePtr()));
    QVERIFY(!split->factor(onlyEntry(separatorRow).valuePtr()));
    const Sparse own = onlyEntry(ownRow);
    QVERIFY(split->factor(own.valuePtr()));
    Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(K.rows(), -1.0, 1.0), x = b;
    split->solve(x.data());
    QVERIFY((own * x - b).norm() < 1e-10 * b.norm());
    QVERIFY(split->factor(K.valuePtr()));  // and back: sound factors again
  }
};

QTEST_APPLESS_MAIN(TestSplitLu)
#include "tst_split_lu.moc"
