#pragma once
// Adaptive variable-order BDF integration (SUNDIALS CVODE) of y' = f(y) with an analytic sparse
// Jacobian and a sparse direct solve (KLU). CVODE reuses a factorisation over many steps and lets
// the steps grow once the object only relaxes: after the first second of a shaping run, steps of
// a sizeable fraction of a second are accurate.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace rheo {

/// sum_k c(r, k) dt^k for the rows r < rows of the coefficients c into out[r].
void evaluateTaylor(const Eigen::MatrixXd& c, int rows, double dt, double* out);

class StiffIntegrator {
public:
  using Vector = Eigen::VectorXd;
  using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, std::int64_t>;
  /// f(t, y, ydot): 0 ok, > 0 recoverable (retry with a smaller step), < 0 fatal.
  using Rhs = std::function<int(double t, const double* y, double* ydot)>;
  /// df/dy into J; the sparsity pattern must be the same on every call.
  using Jacobian = std::function<int(double t, const double* y, Sparse& J)>;

  struct Options {
    double relTol = 1e-6;
    Vector absTol;           // one per component
    double maxStep = 0.5;    // s (the engines pass the scenario's, 2 s by default)
    long maxSteps = 200000;  // per advance call
    int maxOrder = 5;        // BDF order limit (1..5)
    /// > 0: y = [x (n) | v (n) | internal states] with x' = v and each internal state's rate depending
    /// on internal states only through itself; the Newton systems are then reduced to n unknowns
    /// (core/reduced_newton_solver.h). 0: KLU on the whole system (EngineChecks::wholeNewton, for
    /// comparisons).
    int secondOrderSize = 0;
    /// With the reduced solve: factor a large K as two halves on two threads (core/split_lu.h); false
    /// for comparisons.
    bool splitLargeK = true;
    /// With the reduced solve, when x holds planar points (x0 y0 x1 y1 ...): a K of at least this many
    /// unknowns is solved by multigrid-preconditioned GMRES (core/aggregation_multigrid.h), the rigid
    /// motions taken about y0's points; 0: always by LU.
    int multigridFromUnknowns = 0;
  };

  StiffIntegrator(const Vector& y0, double t0, Rhs rhs, Jacobian jacobian, const Options& options);
  ~StiffIntegrator();
  StiffIntegrator(const StiffIntegrator&) = delete;
  StiffIntegrator& operator=(const StiffIntegrator&) = delete;

  /// The last step's interpolating polynomial for some components only, as Taylor coefficients about
  /// the step's end t_n: y_i(t) = sum_k c(j, k) (t - t_n)^k for i = components[j]. Evaluating a few
  /// hundred components at many sample times is far cheaper than interpolating the whole state.
  struct LocalPolynomial {
    double tn = 0.0;              // s
    double h = 0.0;               // s, the step's length: it spans [tn - h, tn]
    std::vector<int> components;  // indices into y
    Eigen::MatrixXd c;            // components.size() x (order + 1): one column per power
    /// The first `rows` components at t into out.
    void values(double t, int rows, double* out) const;
    double value(int j, double t) const;  // row j only
    double rate(int j, double t) const;
  };

  /// Integrates to tout (interpolating there; the internal steps may run past it).
  /// Returns false on failure; error() says why.
  bool advanceTo(double tout);
  /// One internal step, never past stopTime; state() and time() are then the step's end.
  bool step(double stopTime);
  double time() const { return t_; }
  const Vector& state() const { return y_; }
  /// The whole state at t within the last step. False before the first step.
  bool interpolate(double t, Vector& y) const;
  /// Fills p for its components from the last step (the step that ended at time()).
  /// False before the first step.
  bool localPolynomial(LocalPolynomial& p) const;
  long steps() const;
  long rhsEvaluations() const;
  long jacobianEvaluations() const;
  /// One line of CVODE counters (steps, error-test and convergence failures, Newton iterations, order).
  std::string statistics() const;
  const std::string& error() const { return error_; }

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool accept(int cvodeFlag, double tReached);  // takes CVODE's state; false (with error_) on failure
  Vector y_;
  double t_ = 0.0;
  std::string error_;
};

}  // namespace rheo
