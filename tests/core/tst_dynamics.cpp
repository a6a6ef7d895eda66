// The coupled object-and-arms system: the paper's default mesh, rest stays rest, the analytic
// Jacobian the integrator relies on against central finite differences of the right-hand side, and
// the integrator's shortcuts (the reduced Newton solve, the refilled Jacobian, the sampled
// polynomial) against the plain computations they replace.
#include "core/coupled_dynamics.h"
#include "core/mesh.h"
#include "core/reduced_newton_solver.h"
#include "core/scenario.h"
#include "core/shape.h"
#include "core/simulation.h"
#include "core/smallest_eigenvalue.h"
#include "core/stiff_integrator.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <QtTest>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <random>

using namespace rheo;

namespace {

// The paper's disc, or with rings > 0 a finer hexagonal mesh of it: rings rings of 6 k nodes,
// 1 + 3 rings (rings + 1) nodes in all.
DynamicsModel makeModel(int contacts, bool mismatch, bool robust, int rings = 0) {
  DynamicsModel m;
  const auto circle = makeCurve(paperCircle());
  MeshSpec spec;
  if (rings > 0) {
    spec.ringNodes.clear();
    for (int k = 1; k < rings; ++k) spec.ringNodes.push_back(6 * k);
    spec.boundaryNodes = 6 * rings;
  }
  m.mesh = generateMesh(*circle, spec);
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

// J as the reduced solver takes it (J compressed; the map views J's arrays).
Eigen::Map<const SparseMatrix> mapped(const SparseMatrix& J) {
  return {J.rows(), J.cols(), J.nonZeros(), J.outerIndexPtr(), J.innerIndexPtr(), J.valuePtr()};
}

// The nodes' rest positions, x0 y0 x1 y1 ... (m): the multigrid's rigid motions are taken about them.
std::vector<double> restPoints(const CoupledDynamics& dyn) {
  const Eigen::VectorXd rest = dyn.restState();
  return std::vector<double>(rest.data(), rest.data() + 2 * dyn.nodeCount());
}

// The state after 0.05 s of a CVODE run of dyn with the reduced solve, the options set by `configure`
// (the fine-mesh comparisons of its solvers); the run's statistics into `statistics` when given.
Eigen::VectorXd runBriefly(const CoupledDynamics& dyn,
                           const std::function<void(StiffIntegrator::Options&)>& configure,
                           std::string* statistics = nullptr) {
  StiffIntegrator::Options o;
  o.relTol = 1e-5;
  o.absTol = Eigen::VectorXd::Constant(dyn.size(), 1e-8);
  o.secondOrderSize = 2 * dyn.nodeCount();
  configure(o);
  StiffIntegrator integrator(
      dyn.restState(), 0.0, [&dyn](double, const double* s, double* d) { return dyn.rhs(s, d); },
      [&dyn](double, const double* s, SparseMatrix& J) { return dyn.jacobian(s, J); }, o);
  if (!integrator.advanceTo(0.05)) qFatal("the run stopped");
  if (statistics) *statistics = integrator.statistics();
  return integrator.state();
}

}  // namespace

class TestDynamics : public QObject {
  Q_OBJECT
private slots:
  // The robust bound's closed form against Eigen's solver, and where the answer is known.
  void smallestEigenvalueOfASymmetric2x2() {
    QCOMPARE(smallestEigenvalue((Eigen::Matrix2d() << 3.0, 0.0, 0.0, -2.0).finished()), -2.0);
    QCOMPARE(smallestEigenvalue((Eigen::Matrix2d() << 5.0, 4.0, 4.0, 5.0).finished()), 1.0);  // 5 -+ 4
    QCOMPARE(smallestEigenvalue(Eigen::Matrix2d::Identity()), 1.0);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < 1000; ++k) {
      const double scale = std::pow(10.0, 6.0 * u(rng));  // kg-sized and far from it
      Eigen::Matrix2d m;
      m << u(rng), u(rng), 0.0, u(rng);
      m = scale * (m + m.transpose()).eval();
      const double expected = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(m).eigenvalues()(0);
      const double largest = m.cwiseAbs().maxCoeff();
      QVERIFY2(std::abs(smallestEigenvalue(m) - expected) <= 1e-14 * largest,
               qPrintable(QString::number(smallestEigenvalue(m) - expected)));
    }
    // Only the lower triangle counts.
    QCOMPARE(smallestEigenvalue((Eigen::Matrix2d() << 5.0, 99.0, 4.0, 5.0).finished()), 1.0);
  }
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
    QVERIFY2(worst < 2e-3, qPrintable(QString("worst relative error %1 at (%2, %3): analytic %4")
                                          .arg(worst)
                                          .arg(worstRow)
                                          .arg(worstCol)
                                          .arg(Jd(worstRow, worstCol))));
  }

  // A second call into the same matrix refills the values in place; it must equal a fresh assembly.
  void jacobianRefilledInPlaceEqualsFreshAssembly() {
    const CoupledDynamics dyn(makeModel(12, true, true));
    SparseMatrix reused, fresh;
    QCOMPARE(dyn.jacobian(perturbedState(dyn, 1).data(), reused), 0);
    const Eigen::VectorXd y = perturbedState(dyn, 2);
    QCOMPARE(dyn.jacobian(y.data(), reused), 0);
    QCOMPARE(dyn.jacobian(y.data(), fresh), 0);
    QCOMPARE(reused.nonZeros(), fresh.nonZeros());
    QCOMPARE(Eigen::MatrixXd(reused - fresh).cwiseAbs().maxCoeff(), 0.0);
    QVERIFY(Eigen::MatrixXd(fresh).cwiseAbs().maxCoeff() > 0.0);
  }

  // The reduced solve (2N unknowns) must solve the whole Newton system A d = r, A = I - gamma J, after
  // factorisations from scratch and refactorisations with an earlier pivot order alike.
  void reducedNewtonSolveSolvesTheWholeSystem_data() { jacobianAgainstFiniteDifferences_data(); }
  void reducedNewtonSolveSolvesTheWholeSystem() {
    QFETCH(bool, mismatch);
    QFETCH(bool, robust);
    const CoupledDynamics dyn(makeModel(12, mismatch, robust));
    const Eigen::VectorXd y = perturbedState(dyn, 3);
    SparseMatrix J;
    QCOMPARE(dyn.jacobian(y.data(), J), 0);
    ReducedNewtonSolver solver(2 * dyn.nodeCount());
    std::mt19937 rng(5);
    std::normal_distribution<double> g;
    // 1e-6 and 3e-3 factor from scratch (gamma moved by more than 10x); 5e-3 refactors with the pivot
    // order of 3e-3; the next two use a second Jacobian at new values, refactored, then from scratch.
    // A setup with the same gamma and Jacobian keeps the factors (CVODE's fixed-age setups); the same
    // gamma with the first Jacobian again must not.
    SparseMatrix J2;
    QCOMPARE(dyn.jacobian(perturbedState(dyn, 4).data(), J2), 0);
    const std::pair<double, const SparseMatrix*> setups[] = {
        {1e-6, &J}, {3e-3, &J}, {5e-3, &J}, {4e-3, &J2}, {1e-4, &J2}, {1e-4, &J2}, {1e-4, &J}};
    const SparseMatrix* last = nullptr;
    for (const auto& [gamma, jacobian] : setups) {
      if (jacobian != last) QVERIFY(solver.setJacobian(mapped(*jacobian)));
      last = jacobian;
      QVERIFY(solver.factor(gamma));
      SparseMatrix I(dyn.size(), dyn.size());
      I.setIdentity();
      const SparseMatrix A = I - gamma * *jacobian;
      Eigen::VectorXd r(dyn.size());
      for (Eigen::Index k = 0; k < r.size(); ++k) r(k) = g(rng);
      Eigen::VectorXd d = r;
      solver.solve(d.data());
      // As accurate as an LU of the whole matrix (the robust loop's gains make A ill-conditioned).
      const Eigen::VectorXd reference = Eigen::MatrixXd(A).partialPivLu().solve(r);
      const double residual = (A * d - r).norm() / r.norm();
      const double referenceResidual = (A * reference - r).norm() / r.norm();
      QVERIFY2(residual < std::max(10.0 * referenceResidual, 1e-13),
               qPrintable(QString("gamma %1: relative residual %2, whole-matrix LU %3")
                              .arg(gamma)
                              .arg(residual)
                              .arg(referenceResidual)));
    }
  }

  // On a fine mesh K is factored as two halves on two threads (core/split_lu.h): its solves must be
  // as accurate as those of K factored whole, with the robust loop's high-gain rows too. At this
  // perturbed state the robust K at the larger gammas is factored whole: the split does not serve it
  // (a Task 2 robust run on 1 951 nodes, measured, kept the split for all 496 setups of its first 0.3 s).
  void splitAndWholeReducedSolvesAgree_data() {
    QTest::addColumn<bool>("robust");
    QTest::newRow("computed torque") << false;
    QTest::newRow("robust loop") << true;
  }
  void splitAndWholeReducedSolvesAgree() {
    QFETCH(bool, robust);
    const CoupledDynamics dyn(makeModel(24, robust, robust, 26));  // 2 107 nodes, 4 214 velocities
    QCOMPARE(dyn.nodeCount(), 2107);
    SparseMatrix J;
    QCOMPARE(dyn.jacobian(perturbedState(dyn, 3).data(), J), 0);
    const Eigen::Map<const SparseMatrix> map = mapped(J);
    ReducedNewtonSolver split(2 * dyn.nodeCount()), whole(2 * dyn.nodeCount(), false);
    QVERIFY(split.setJacobian(map) && whole.setJacobian(map));
    std::mt19937 rng(7);
    std::normal_distribution<double> g;
    SparseMatrix I(dyn.size(), dyn.size());
    I.setIdentity();
    for (double gamma : {1e-6, 1e-4, 3e-3, 5e-3}) {  // afresh, then refactored with the first pivots
      QVERIFY(split.factor(gamma) && whole.factor(gamma));
      QVERIFY(!whole.splitsK());
      QVERIFY(split.splitsK() || robust);
      if (!split.splitsK()) qInfo("gamma %g: K factored whole", gamma);
      const SparseMatrix A = I - gamma * J;
      Eigen::VectorXd r(dyn.size());
      for (Eigen::Index k = 0; k < r.size(); ++k) r(k) = g(rng);
      Eigen::VectorXd a = r, b = r;
      split.solve(a.data());
      whole.solve(b.data());
      const double residualSplit = (A * a - r).norm() / r.norm(),
                   residualWhole = (A * b - r).norm() / r.norm();
      QVERIFY2(residualSplit < std::max(10.0 * residualWhole, 1e-13),
               qPrintable(QString("gamma %1: relative residual %2, whole %3")
                              .arg(gamma)
                              .arg(residualSplit)
                              .arg(residualWhole)));
      QVERIFY2((a - b).norm() < 1e-8 * b.norm(), qPrintable(QString("gamma %1").arg(gamma)));
    }
  }

  // A CVODE run on a fine mesh with K split and whole: the same trajectory up to rounding.
  void splitAndWholeGiveTheSameRun() {
    const CoupledDynamics dyn(makeModel(24, false, false, 26));  // 2 107 nodes
    const Eigen::VectorXd a = runBriefly(dyn, [](StiffIntegrator::Options& o) { o.splitLargeK = true; });
    const Eigen::VectorXd b = runBriefly(dyn, [](StiffIntegrator::Options& o) { o.splitLargeK = false; });
    const double moved = (b - dyn.restState()).head(2 * dyn.nodeCount()).cwiseAbs().maxCoeff();
    const double worst = (a - b).head(2 * dyn.nodeCount()).cwiseAbs().maxCoeff();
    QVERIFY2(moved > 1e-4, qPrintable(QString("nodes moved %1 m").arg(moved)));  // the run did something
    QVERIFY2(worst < 1e-9, qPrintable(QString("positions differ by %1 m").arg(worst)));
  }

  // On large meshes K is solved by GMRES with a multigrid V-cycle (core/aggregation_multigrid.h). To a tight
  // tolerance it must give the LU's solution of the whole system; at the engines' tolerance it must get
  // there in a few iterations on every setup, without falling back to the LU.
  void multigridSolvesTheWholeSystem_data() { splitAndWholeReducedSolvesAgree_data(); }
  void multigridSolvesTheWholeSystem() {
    QFETCH(bool, robust);
    const CoupledDynamics dyn(makeModel(24, robust, robust, 26));  // 2 107 nodes, 4 214 velocities
    SparseMatrix J;
    QCOMPARE(dyn.jacobian(perturbedState(dyn, 3).data(), J), 0);
    const Eigen::Map<const SparseMatrix> map = mapped(J);
    const int n = 2 * dyn.nodeCount();
    const std::vector<double> points = restPoints(dyn);
    ReducedNewtonSolver tight(n, true, points, 1), usual(n, true, points, 1), direct(n);
    tight.setMultigridLimits(1e-11, 60);
    QVERIFY(tight.setJacobian(map) && usual.setJacobian(map) && direct.setJacobian(map));
    std::mt19937 rng(7);
    std::normal_distribution<double> g;
    long solves = 0;
    for (double gamma : {1e-6, 1e-4, 3e-3, 5e-3}) {
      QVERIFY(tight.factor(gamma) && usual.factor(gamma) && direct.factor(gamma));
      QVERIFY(tight.iteratesK() && usual.iteratesK() && !direct.iteratesK());
      Eigen::VectorXd r(dyn.size());
      for (Eigen::Index k = 0; k < r.size(); ++k) r(k) = g(rng);
      Eigen::VectorXd a = r, b = r, c = r;
      QVERIFY(tight.solve(a.data()) && usual.solve(b.data()) && direct.solve(c.data()));
      ++solves;
      // K's residual at 1e-11 of its right-hand side (whose norm is up to 1e5 times r's): the LU's solution
      // to 1e-9 (measured: up to 4.5e-11).
      const double tightOff = (a - c).norm() / c.norm(), usualOff = (b - c).norm() / c.norm();
      qInfo("gamma %g: %.2e off the LU, at the engines' tolerance %.2e (%ld iterations so far)", gamma,
            tightOff, usualOff, usual.multigridCounts().iterations);
      QVERIFY2(tightOff < 1e-9, qPrintable(QString("gamma %1: %2 off the LU").arg(gamma).arg(tightOff)));
      // The engines' tolerance, 1e-3 of K's right-hand side: within a few per cent of the LU's solution
      // (measured: up to 0.8 %), which CVODE's Newton iteration corrects like a stale Jacobian's error.
      QVERIFY2(usualOff < 3e-2, qPrintable(QString("gamma %1: %2 off the LU").arg(gamma).arg(usualOff)));
    }
    QCOMPARE(usual.multigridCounts().solves, solves);
    QCOMPARE(usual.multigridCounts().fallbacks, 0L);
    // Measured: 16 iterations for the four solves with computed torque, 57 with the robust loop at this
    // perturbed state (whose random velocities and stretches stiffen its high-gain rows; a Task 2 robust
    // run on 9 919 nodes took 3.9 a solve over its first 0.3 s).
    QVERIFY2(usual.multigridCounts().iterations <= (robust ? 16 : 6) * solves,
             qPrintable(QString("%1 GMRES iterations for %2 solves")
                            .arg(usual.multigridCounts().iterations)
                            .arg(solves)));
    QCOMPARE(tight.multigridCounts().fallbacks, 0L);
  }

  // A solve that does not reach its tolerance falls back to the LU for that setup: the same solution as
  // the LU's, and the next setup tries the multigrid again.
  void multigridFallsBackToTheLu() {
    const CoupledDynamics dyn(makeModel(24, false, false, 26));
    SparseMatrix J;
    QCOMPARE(dyn.jacobian(perturbedState(dyn, 3).data(), J), 0);
    const Eigen::Map<const SparseMatrix> map = mapped(J);
    const int n = 2 * dyn.nodeCount();
    const std::vector<double> points = restPoints(dyn);
    ReducedNewtonSolver failing(n, true, points, 1), direct(n);
    failing.setMultigridLimits(1e-30, 1);  // never met
    QVERIFY(failing.setJacobian(map) && direct.setJacobian(map));
    std::mt19937 rng(9);
    std::normal_distribution<double> g;
    for (double gamma : {1e-4, 3e-3}) {
      QVERIFY(failing.factor(gamma) && direct.factor(gamma));
      QVERIFY(failing.iteratesK());
      for (int k = 0; k < 2; ++k) {  // the second solve of the setup goes to the LU directly
        Eigen::VectorXd r(dyn.size());
        for (Eigen::Index q = 0; q < r.size(); ++q) r(q) = g(rng);
        Eigen::VectorXd a = r, b = r;
        QVERIFY(failing.solve(a.data()) && direct.solve(b.data()));
        QVERIFY(!failing.iteratesK());
        QVERIFY2(
            (a - b).cwiseAbs().maxCoeff() <= 1e-14 * b.cwiseAbs().maxCoeff(),
            qPrintable(QString("gamma %1: %2 off the LU").arg(gamma).arg((a - b).cwiseAbs().maxCoeff())));
      }
    }
    QCOMPARE(failing.multigridCounts().solves, 2L);
    QCOMPARE(failing.multigridCounts().fallbacks, 2L);
  }

  // A CVODE run on a fine mesh with K by multigrid and by LU: the same trajectory to well within the
  // integration tolerance, with no fall-back to the LU.
  void multigridAndLuGiveTheSameRun() {
    const CoupledDynamics dyn(makeModel(24, false, false, 26));  // 2 107 nodes
    std::string iterated, factored;
    const Eigen::VectorXd a = runBriefly(
        dyn, [](StiffIntegrator::Options& o) { o.multigridFromUnknowns = 1; }, &iterated);
    const Eigen::VectorXd b = runBriefly(
        dyn, [](StiffIntegrator::Options& o) { o.multigridFromUnknowns = 0; }, &factored);
    const double moved = (b - dyn.restState()).head(2 * dyn.nodeCount()).cwiseAbs().maxCoeff();
    const double worst = (a - b).head(2 * dyn.nodeCount()).cwiseAbs().maxCoeff();
    qInfo("multigrid: %s", iterated.c_str());
    qInfo("LU: %s", factored.c_str());
    QVERIFY2(moved > 1e-4, qPrintable(QString("nodes moved %1 m").arg(moved)));
    QVERIFY2(worst < 1e-7, qPrintable(QString("positions differ by %1 m").arg(worst)));
    QVERIFY(iterated.find("multigrid solves") != std::string::npos);
    QVERIFY(iterated.find(", 0 by LU after all") != std::string::npos);
    QVERIFY(factored.find("multigrid") == std::string::npos);
  }

  // A matrix without the mechanical structure is refused, not solved wrongly.
  void reducedNewtonSolveRefusesOtherStructures() {
    const CoupledDynamics dyn(makeModel(6, false, false));
    SparseMatrix J;
    QCOMPARE(dyn.jacobian(dyn.restState().data(), J), 0);
    const auto refused = [&dyn](SparseMatrix A) {
      A.makeCompressed();
      ReducedNewtonSolver solver(2 * dyn.nodeCount());
      return !solver.setJacobian(mapped(A));
    };
    QVERIFY(!refused(J));
    const int n = 2 * dyn.nodeCount(), s = 4 * dyn.nodeCount();
    SparseMatrix otherVelocity = J;
    otherVelocity.coeffRef(0, n + 5) = 0.5;  // x' depending on a velocity other than its own
    QVERIFY(refused(otherVelocity));
    SparseMatrix scaledVelocity = J;
    scaledVelocity.coeffRef(3, n + 3) = 2.0;  // x' = 2 v
    QVERIFY(refused(scaledVelocity));
    SparseMatrix coupledStates = J;
    coupledStates.coeffRef(s + 1, s + 2) = 0.5;  // s_1' depending on s_2
    QVERIFY(refused(coupledStates));
  }

  // Samples come from the last step's polynomial for some components: it must be CVODE's own
  // interpolant there, and its rate the derivative of it.
  void localPolynomialIsTheIntegratorsInterpolant() {
    const CoupledDynamics dyn(makeModel(12, false, false));
    StiffIntegrator::Options o;
    o.relTol = 1e-5;
    o.absTol = Eigen::VectorXd::Constant(dyn.size(), 1e-8);
    o.secondOrderSize = 2 * dyn.nodeCount();
    StiffIntegrator integrator(
        dyn.restState(), 0.0, [&dyn](double, const double* s, double* d) { return dyn.rhs(s, d); },
        [&dyn](double, const double* s, SparseMatrix& J) { return dyn.jacobian(s, J); }, o);
    StiffIntegrator::LocalPolynomial p;
    QVERIFY(!integrator.localPolynomial(p));  // no step yet
    for (int k = 0; k < dyn.size(); k += 7) p.components.push_back(k);
    Eigen::VectorXd full, values, later;
    double checked = 0;
    while (integrator.time() < 0.2) {
      const double t0 = integrator.time();
      QVERIFY(integrator.step(1.0));
      QVERIFY(integrator.localPolynomial(p));
      QCOMPARE(p.tn, integrator.time());
      for (double f : {0.0, 0.3, 0.77, 1.0}) {
        const double h = integrator.time() - t0;
        const double t = t0 + f * h;
        QVERIFY(integrator.interpolate(t, full));
        values.resize(static_cast<Eigen::Index>(p.components.size()));
        p.values(t, static_cast<int>(p.components.size()), values.data());
        for (size_t j = 0; j < p.components.size(); ++j) {
          const int i = p.components[j];
          QVERIFY(std::abs(values[j] - full[i]) <= 1e-12 * (1.0 + std::abs(full[i])));
        }
        if (f == 0.0 || f == 1.0) continue;
        // The rate against a central difference of the interpolant inside the step.
        const double dt = 1e-3 * h;
        Eigen::VectorXd before, after;
        QVERIFY(integrator.interpolate(t - dt, before));
        QVERIFY(integrator.interpolate(t + dt, after));
        for (size_t j = 0; j < p.components.size(); ++j) {
          const int i = p.components[j];
          const double slope = (after[i] - before[i]) / (2 * dt);
          const double rate = p.rate(static_cast<int>(j), t);
          // The quotient's own round-off: a few ulps of the values over 2 dt.
          const double roundOff = 8 * std::numeric_limits<double>::epsilon() *
                                  std::max(std::abs(after[i]), std::abs(before[i])) / (2 * dt);
          QVERIFY2(std::abs(rate - slope) <= 1e-4 * std::abs(slope) + roundOff + 1e-12,
                   qPrintable(QString("component %1 at t = %2: rate %3, difference quotient %4")
                                  .arg(i)
                                  .arg(t)
                                  .arg(rate)
                                  .arg(slope)));
        }
        ++checked;
      }
    }
    QVERIFY(checked > 20);
  }

  // The reduced Newton solve changes the round-off, not the trajectory: a Set 1 transient with it and
  // with KLU on the whole system (EngineChecks::wholeNewton) ends in the same place.
  void reducedAndFullNewtonGiveTheSameRun() {
    Scenario s = loadScenario(RHEOSHAPE_SOURCE_DIR "/resources/scenarios/paper-set1-square-n12.json");
    s.integrator.tEnd = 0.5;
    Simulation reduced(s);
    QVERIFY(reduced.run() == RunStatus::Finished);
    Simulation full(s, SetupMode::Run, EngineChecks{.wholeNewton = true});
    QVERIFY(full.run() == RunStatus::Finished);
    const auto a = reduced.snapshot().nodes, b = full.snapshot().nodes;
    double worst = 0.0;
    for (size_t k = 0; k < a.size(); ++k) worst = std::max(worst, (a[k] - b[k]).norm());
    QVERIFY2(worst < 1e-9, qPrintable(QString("nodes differ by %1 m").arg(worst)));
    QCOMPARE(reduced.recording().samples.size(), full.recording().samples.size());
    const double rmsA = reduced.recording().samples.back().rmsError,
                 rmsB = full.recording().samples.back().rmsError;
    QVERIFY(std::abs(rmsA - rmsB) < 1e-9);
  }
};

QTEST_APPLESS_MAIN(TestDynamics)
#include "tst_dynamics.moc"
