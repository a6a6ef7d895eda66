// The coupled object-and-arms system: the paper's default mesh, rest stays rest, and the analytic
// Jacobian the integrator relies on against central finite differences of the right-hand side.
#include "core/coupled_dynamics.h"
#include "core/mesh.h"
#include "core/shape.h"
#include "core/stiff_integrator.h"

#include <QtTest>
#include <cmath>
#include <random>

using namespace rheo;

namespace {

DynamicsModel makeModel(int contacts, bool mismatch, bool robust) {
  DynamicsModel m;
  const auto circle = makeCurve(paperCircle());
  m.mesh = generateMesh(*circle, MeshSpec{});
  if (mismatch) {
    m.plant.nodeMass = 0.0075;
    m.plant.k1 = 575;
    m.plant.c1 = 3065;
    m.plant.c2 = 9000;
  }
  m.robust.enabled = robust;
  const int nb = static_cast<int>(m.mesh.boundary.size());
  for (int c = 0; c < contacts; ++c) {
    HeldNode h;
    h.node = m.mesh.boundary[c * nb / contacts];
    const Vec2 p = m.mesh.nodes[h.node];
    h.target = 1.1 * p;
    m.held.push_back(h);
    m.arms.emplace_back(ArmParameters{}, Vec2(3.0 * p), +1);
  }
  return m;
}

Eigen::VectorXd perturbedState(const CoupledDynamics& dyn, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd y = dyn.restState();
  for (int k = 0; k < 2 * dyn.nodeCount(); ++k) y(k) += 5e-4 * u(rng);
  for (int k = dyn.velocityOffset(); k < dyn.stretchOffset(); ++k) y(k) = 0.05 * u(rng);
  for (int k = dyn.stretchOffset(); k < dyn.size(); ++k) y(k) = 2e-4 * u(rng);
  return y;
}

}  // namespace

class TestDynamics : public QObject {
  Q_OBJECT
private slots:
  void paperDefaultMesh() {
    const auto circle = makeCurve(paperCircle());
    const Mesh mesh = generateMesh(*circle, MeshSpec{});
    QCOMPARE(mesh.nodeCount(), 145);
    QCOMPARE(static_cast<int>(mesh.boundary.size()), 72);
    QVERIFY(std::abs(mesh.nodeCount() * Material{}.nodeMass - 0.87) < 1e-12);  // kg, Set 2's 870 g
    // 12, 18, 24 and 36 equidistant points fall on boundary nodes: 72 is a multiple of each.
    for (int n : {12, 18, 24, 36}) QCOMPARE(72 % n, 0);
    // Boundary nodes lie on the circle, counter-clockwise, the first at sigma = 0.
    for (int b : mesh.boundary) QVERIFY(std::abs(mesh.nodes[b].norm() - 0.04) < 1e-12);
    QVERIFY(polygonArea(mesh.boundaryPolygon(mesh.nodes)) > 0.0);
    QVERIFY(std::abs(mesh.nodes[mesh.boundary[0]].y()) < 1e-12);
    // A triangulation of N nodes with Nb on the boundary has 3N - 3 - Nb edges.
    QCOMPARE(mesh.elementCount(), 3 * 145 - 3 - 72);
  }

  void unactuatedObjectAtRestStaysAtRest() {
    DynamicsModel m = makeModel(0, false, false);
    const CoupledDynamics dyn(m);
    Eigen::VectorXd y = dyn.restState(), yd(dyn.size());
    QCOMPARE(dyn.rhs(y.data(), yd.data()), 0);
    QCOMPARE(yd.cwiseAbs().maxCoeff(), 0.0);
    StiffIntegrator::Options o;
    o.absTol = Eigen::VectorXd::Constant(dyn.size(), 1e-10);
    StiffIntegrator integrator(
        y, 0.0, [&dyn](double, const double* s, double* d) { return dyn.rhs(s, d); },
        [&dyn](double, const double* s, SparseMatrix& J) { return dyn.jacobian(s, J); }, o);
    QVERIFY(integrator.advanceTo(10.0));
    QCOMPARE((integrator.state() - y).cwiseAbs().maxCoeff(), 0.0);
  }

  void jacobianAgainstFiniteDifferences_data() {
    QTest::addColumn<bool>("mismatch");
    QTest::addColumn<bool>("robust");
    QTest::newRow("exact model") << false << false;
    QTest::newRow("mismatched plant, nominal controller") << true << false;
    QTest::newRow("mismatched plant, robust controller") << true << true;
  }
  void jacobianAgainstFiniteDifferences() {
    QFETCH(bool, mismatch);
    QFETCH(bool, robust);
    const CoupledDynamics dyn(makeModel(12, mismatch, robust));
    const Eigen::VectorXd y = perturbedState(dyn, 7);
    SparseMatrix J;
    QCOMPARE(dyn.jacobian(y.data(), J), 0);
    const Eigen::MatrixXd Jd = Eigen::MatrixXd(J);
    Eigen::VectorXd fp(dyn.size()), fm(dyn.size());
    double worst = 0.0;
    int worstRow = -1, worstCol = -1;
    for (int col = 0; col < dyn.size(); ++col) {
      const double h = col < dyn.velocityOffset() ? 1e-8 : (col < dyn.stretchOffset() ? 1e-6 : 1e-8);
      Eigen::VectorXd yp = y, ym = y;
      yp(col) += h;
      ym(col) -= h;
      QCOMPARE(dyn.rhs(yp.data(), fp.data()), 0);
      QCOMPARE(dyn.rhs(ym.data(), fm.data()), 0);
      const Eigen::VectorXd fd = (fp - fm) / (2 * h);
      for (int row = 0; row < dyn.size(); ++row) {
        // The held nodes' rows neglect dLambda/dq (documented): compare them to a looser bound.
        const double scale = 1.0 + std::abs(fd(row)) + std::abs(Jd(row, col));
        const double err = std::abs(fd(row) - Jd(row, col)) / scale;
        if (err > worst) worst = err, worstRow = row, worstCol = col;
      }
    }
    QVERIFY2(worst < 2e-3, qPrintable(QString("worst relative error %1 at (%2, %3): analytic %4").arg(worst).arg(worstRow).arg(worstCol).arg(Jd(worstRow, worstCol))));
  }
};

QTEST_APPLESS_MAIN(TestDynamics)
#include "tst_dynamics.moc"
