// The multigrid-preconditioned GMRES of large meshes (core/aggregation_multigrid.h) on the kind of matrix
// it is for: K = I + a L, L a network of axial springs on the engine's own hexagonal meshes of the
// paper's disc, a of 1e6 (K dominated by the network, as in a run), and the rows of held nodes their
// diagonal only. Against a sparse LU, and its iterations against the mesh's size: a multigrid's
// iterations stay about the same as the mesh is refined, a one-level method's grow with it.
// These K are ill-conditioned: even the LU's solution leaves a residual of 1e-10 to 4e-9 |b| (91 to
// 9 919 nodes), so the tolerances asked for here stay well above that. The held rows make the residual
// stay near |b| for the first 4-5 iterations: their values reach the free rows through couplings of
// about a, so the free rows' residual falls below |b| only once their solution is right to about 1 / a
// (2 such iterations at a = 1e3, 8 at 1e9, none without held nodes). After that it falls by 10 each
// iteration on every mesh.
#include "core/aggregation_multigrid.h"
#include "core/mesh.h"
#include "core/shape.h"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <QtTest>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

using namespace rheo;

namespace {

using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

struct System {
  int n = 0;
  Sparse K;
  std::vector<int> columnStart, rows;
  std::vector<double> points;
};

// rings rings of 6 k nodes (1 + 3 rings (rings + 1) nodes); `held` boundary nodes, and the nodes of
// `alsoHeld`, keep their diagonal only. As in the engine's K, their rows keep the mesh's pattern, with zeros.
System makeSystem(int rings, int held, double a = 1e6, const std::vector<int>& alsoHeld = {}) {
  MeshSpec spec;
  spec.ringNodes.clear();
  for (int k = 1; k < rings; ++k) spec.ringNodes.push_back(6 * k);
  spec.boundaryNodes = 6 * rings;
  const Mesh mesh = generateMesh(*makeCurve(paperCircle()), spec);
  System s;
  s.n = 2 * mesh.nodeCount();
  std::vector<char> isHeld(mesh.nodeCount(), 0);
  const int nb = static_cast<int>(mesh.boundary.size());
  for (int c = 0; c < held; ++c) isHeld[mesh.boundary[c * nb / held]] = 1;
  for (int i : alsoHeld) isHeld[i] = 1;
  std::vector<Eigen::Triplet<double>> t;
  for (int k = 0; k < s.n; ++k) t.emplace_back(k, k, 1.0);
  for (const auto& e : mesh.elements) {
    const Vec2 d = mesh.nodes[e[1]] - mesh.nodes[e[0]];
    const Eigen::Matrix2d block =
        a * d * d.transpose() / d.squaredNorm() / d.norm() * 0.01;  // stiffer when short
    for (int p = 0; p < 2; ++p)
      for (int q = 0; q < 2; ++q) {
        const int i = e[p], j = e[q];
        for (int r = 0; r < 2; ++r)
          for (int c = 0; c < 2; ++c)
            t.emplace_back(2 * i + r, 2 * j + c, isHeld[i] ? 0.0 : (p == q ? 1.0 : -1.0) * block(r, c));
      }
  }
  s.K.resize(s.n, s.n);
  s.K.setFromTriplets(t.begin(), t.end());
  s.K.makeCompressed();
  s.columnStart.assign(s.K.outerIndexPtr(), s.K.outerIndexPtr() + s.n + 1);
  s.rows.assign(s.K.innerIndexPtr(), s.K.innerIndexPtr() + s.K.nonZeros());
  for (const Vec2& p : mesh.nodes) {
    s.points.push_back(p.x());
    s.points.push_back(p.y());
  }
  return s;
}

// The multigrid of s, analysed and set to s's values; null when either failed.
std::unique_ptr<AggregationMultigrid> multigridFor(const System& s) {
  auto mg = AggregationMultigrid::analyse(s.n, s.columnStart, s.rows, s.points);
  return mg && mg->setValues(s.K.valuePtr()) ? std::move(mg) : nullptr;
}

Eigen::VectorXd randomVector(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::VectorXd v(n);
  for (int k = 0; k < n; ++k) v(k) = g(rng);
  return v;
}

}  // namespace

class TestAggregationMultigrid : public QObject {
  Q_OBJECT
private slots:
  // To a tight tolerance, the LU's solution; the residual it reaches is the true one.
  void solvesToTheLusSolution() {
    const System s = makeSystem(17, 36);  // 919 nodes
    auto mg = multigridFor(s);
    QVERIFY(mg);
    QVERIFY(mg->levelSizes().size() >= 2);
    const Eigen::VectorXd b = randomVector(s.n, 1);
    Eigen::VectorXd x = b;
    QVERIFY(mg->solve(x.data(), 1e-8, 60));
    Eigen::SparseLU<Sparse> lu(s.K);
    QCOMPARE(lu.info(), Eigen::Success);
    const Eigen::VectorXd reference = lu.solve(b);
    QVERIFY2((s.K * x - b).norm() <= 1e-8 * b.norm(),
             qPrintable(QString::number((s.K * x - b).norm() / b.norm())));
    // |K^-1| is about 1 (K = I + a L), so the error is about the residual.
    QVERIFY2((x - reference).norm() < 1e-7 * reference.norm(),
             qPrintable(QString("%1 off the LU").arg((x - reference).norm() / reference.norm())));
  }

  // The multigrid's defining property: about as many iterations on a mesh of 9 919 nodes as on one of 331
  // (12, 13 and 14 to 1e-6; with the coarse levels aggregated on P^T A P's wider pattern it was 12, 14
  // and 19).
  void iterationsStayFlatAsTheMeshIsRefined() {
    std::vector<int> iterations;
    for (int rings : {10, 26, 57}) {  // 331, 2 107 and 9 919 nodes
      const System s = makeSystem(rings, 36);
      auto mg = multigridFor(s);
      QVERIFY(mg);
      Eigen::VectorXd x = randomVector(s.n, 2);
      QVERIFY(mg->solve(x.data(), 1e-6, 60));
      iterations.push_back(mg->lastIterations());
      QString sizes;
      for (int size : mg->levelSizes()) sizes += QString(" %1").arg(size);
      qInfo("%d nodes: %d iterations to 1e-6, levels%s", s.n / 2, mg->lastIterations(), qPrintable(sizes));
    }
    QVERIFY2(iterations.back() <= iterations.front() + 3, "the iterations grow with the mesh");
    QVERIFY(iterations.back() <= 16);
  }

  // The halves run on two threads; the sweeps read the other half's values from before each sweep, so
  // the same system gives the same bits every time. (On a machine with one usable core the halves run one
  // after the other, and this checks only that a setup and a solve repeat exactly.)
  void repeatedSolvesGiveTheSameBits() {
    const System s = makeSystem(26, 24);
    auto mg = multigridFor(s);
    QVERIFY(mg);
    const Eigen::VectorXd b = randomVector(s.n, 3);
    Eigen::VectorXd first = b;
    QVERIFY(mg->solve(first.data(), 1e-6, 30));
    for (int k = 0; k < 5; ++k) {
      QVERIFY(mg->setValues(s.K.valuePtr()));
      Eigen::VectorXd again = b;
      QVERIFY(mg->solve(again.data(), 1e-6, 30));
      QCOMPARE((again - first).cwiseAbs().maxCoeff(), 0.0);
    }
  }

  // New values on the same pattern (a new gamma): the hierarchy is kept and recomputed.
  void followsNewValues() {
    System s = makeSystem(26, 36);
    auto mg = multigridFor(s);
    QVERIFY(mg);
    for (double scale : {10.0, 0.01}) {
      Sparse K = s.K;
      for (int j = 0; j < s.n; ++j)
        for (Sparse::InnerIterator it(K, j); it; ++it)
          it.valueRef() = (it.row() == j ? 1.0 : 0.0) + scale * (it.value() - (it.row() == j ? 1.0 : 0.0));
      QVERIFY(mg->setValues(K.valuePtr()));
      const Eigen::VectorXd b = randomVector(s.n, 4);
      Eigen::VectorXd x = b;
      QVERIFY(mg->solve(x.data(), 1e-6, 60));
      QVERIFY((K * x - b).norm() <= 1e-6 * b.norm());
    }
  }

  // A free node whose neighbours are all held is in no aggregate: the smoother solves its row exactly.
  void aNodeAmongHeldNodesIsSmoothedAlone() {
    // Node 0 is the centre; its six neighbours are the first ring's nodes, 1 to 6.
    const System s = makeSystem(26, 36, 1e6, {1, 2, 3, 4, 5, 6});
    std::vector<int> nodesOfColumn0;
    for (int q = s.columnStart[0]; q < s.columnStart[1]; ++q) nodesOfColumn0.push_back(s.rows[q] / 2);
    nodesOfColumn0.erase(std::unique(nodesOfColumn0.begin(), nodesOfColumn0.end()), nodesOfColumn0.end());
    QCOMPARE(nodesOfColumn0, (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
    auto mg = multigridFor(s);
    QVERIFY(mg);
    QVERIFY(mg->levelSizes().size() >= 3);
    const Eigen::VectorXd b = randomVector(s.n, 7);
    Eigen::VectorXd x = b;
    QVERIFY(mg->solve(x.data(), 1e-6, 30));
    QVERIFY((s.K * x - b).norm() <= 1e-6 * b.norm());
    QVERIFY2(mg->lastIterations() <= 16, qPrintable(QString::number(mg->lastIterations())));
  }

  // Too small to coarsen: the coarsest LU alone, exact in one iteration.
  void aSmallSystemIsSolvedByItsLu() {
    const System s = makeSystem(5, 6);  // 91 nodes, 182 unknowns
    auto mg = multigridFor(s);
    QVERIFY(mg);
    QCOMPARE(mg->levelSizes().size(), size_t(1));
    const Eigen::VectorXd b = randomVector(s.n, 5);
    Eigen::VectorXd x = b;
    QVERIFY(mg->solve(x.data(), 1e-8, 5));
    QCOMPARE(mg->lastIterations(), 1);
    QVERIFY((s.K * x - b).norm() <= 1e-8 * b.norm());
  }

  // What it cannot serve is refused, so that the caller uses its LU instead.
  void refusesWhatItCannotSolve() {
    const System s = makeSystem(17, 36);
    QVERIFY(!AggregationMultigrid::analyse(
        s.n - 1, std::vector<int>(s.columnStart.begin(), s.columnStart.end() - 1), s.rows,
        std::vector<double>(s.points.begin(), s.points.end() - 1)));
    std::vector<double> badPoints = s.points;
    badPoints[7] = std::numeric_limits<double>::quiet_NaN();
    QVERIFY(!AggregationMultigrid::analyse(s.n, s.columnStart, s.rows, badPoints));
    QVERIFY(!AggregationMultigrid::analyse(s.n, s.columnStart, s.rows, std::vector<double>(s.n, 0.01)));

    auto mg = multigridFor(s);
    QVERIFY(mg);
    std::vector<double> values(s.K.valuePtr(), s.K.valuePtr() + s.K.nonZeros());
    values[11] = std::numeric_limits<double>::infinity();
    QVERIFY(!mg->setValues(values.data()));
    // A node whose block is zero: singular.
    values.assign(s.K.valuePtr(), s.K.valuePtr() + s.K.nonZeros());
    for (int j = 0; j < s.n; ++j)
      for (int q = s.columnStart[j]; q < s.columnStart[j + 1]; ++q)
        if (s.rows[q] / 2 == 100 && j / 2 == 100) values[q] = 0.0;
    QVERIFY(!mg->setValues(values.data()));
    // Iterations that cannot reach the tolerance report it.
    QVERIFY(mg->setValues(s.K.valuePtr()));
    Eigen::VectorXd x = randomVector(s.n, 6);
    const Eigen::VectorXd b = x;
    QVERIFY(!mg->solve(x.data(), 1e-30, 3));
    QCOMPARE(mg->lastIterations(), 3);
    // x holds the third iterate: GMRES's residual never rises above x = 0's (x = b would leave about
    // 1e7 |b|). It is still near |b| here: see the top of this file.
    const double left = (s.K * x - b).norm() / b.norm();
    QVERIFY2(left <= 1.0 && x.norm() > 0.0, qPrintable(QString::number(left)));
  }
};

QTEST_APPLESS_MAIN(TestAggregationMultigrid)
#include "tst_aggregation_multigrid.moc"
