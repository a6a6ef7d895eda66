#pragma once
// GMRES (Saad and Schultz 1986) for A x = b with a right preconditioner M: it minimises the residual
// b - A M^-1 u over the Krylov space of A M^-1. The residual the Givens rotations track drifts from the
// true one once it is many orders below |b| (rounding in the Arnoldi basis), so convergence is
// confirmed with the true residual b - A x, and GMRES restarts from x while iterations remain. The
// multigrid's systems converge in a handful of iterations (core/aggregation_multigrid.h); a system that
// does not within the limit goes to the direct solver instead.
#include <Eigen/Core>

#include <cmath>
#include <vector>

namespace rheo {

class Gmres {
public:
  struct Outcome {
    int iterations = 0;      // taken, over all restarts
    bool converged = false;  // false: the limit was reached first, or the iteration broke down (a
                             // singular A M^-1, or values not finite); x is then no solution
  };
  /// x = A^-1 b from x = 0, until |b - A x| <= relTol |b| (2-norm), within maxIterations (in all, over
  /// the restarts). multiply(in, out): out = A in; precondition(in, out): out = M^-1 in (n values each).
  template <class Multiply, class Precondition>
  Outcome solve(int n, const double* b, double* x, double relTol, int maxIterations, Multiply&& multiply,
                Precondition&& precondition) {
    using Vector = Eigen::Map<Eigen::VectorXd>;
    const int m = maxIterations;
    if (basis_.size() < static_cast<size_t>(n) * (m + 1)) {
      basis_.assign(static_cast<size_t>(n) * (m + 1), 0.0);
      preconditioned_.assign(static_cast<size_t>(n) * m, 0.0);
    }
    residual_.resize(n);
    h_.setZero(m + 1, m);
    g_.setZero(m + 1);
    cs_.resize(m);
    sn_.resize(m);
    const auto v = [&](int j) { return Vector(basis_.data() + static_cast<size_t>(n) * j, n); };
    const auto z = [&](int j) { return Vector(preconditioned_.data() + static_cast<size_t>(n) * j, n); };
    const Eigen::Map<const Eigen::VectorXd> bv(b, n);
    Vector xv(x, n);
    xv.setZero();
    const double bNorm = bv.norm();
    if (!(bNorm > 0.0)) return {0, bNorm == 0.0};  // b = 0: x = 0; NaN: no solution
    const double target = relTol * bNorm;
    residual_ = bv;
    double residualNorm = bNorm;
    int total = 0;
    while (total < m) {
      const int available = m - total;
      v(0) = residual_ / residualNorm;
      g_.setZero();
      g_[0] = residualNorm;
      int k = 0;
      bool converged = false;
      while (k < available && !converged) {
        precondition(v(k).data(), z(k).data());
        Vector w = v(k + 1);
        multiply(z(k).data(), w.data());
        for (int j = 0; j <= k; ++j) {  // modified Gram-Schmidt
          h_(j, k) = v(j).dot(w);
          w -= h_(j, k) * v(j);
        }
        h_(k + 1, k) = w.norm();
        if (h_(k + 1, k) > 0.0) w /= h_(k + 1, k);
        for (int j = 0; j < k; ++j) {  // the earlier Givens rotations on the new column
          const double t = cs_[j] * h_(j, k) + sn_[j] * h_(j + 1, k);
          h_(j + 1, k) = -sn_[j] * h_(j, k) + cs_[j] * h_(j + 1, k);
          h_(j, k) = t;
        }
        const double d = std::hypot(h_(k, k), h_(k + 1, k));
        if (!(d > 0.0)) return {total + k + 1, false};  // A M^-1 singular on this space, or not finite
        cs_[k] = h_(k, k) / d;
        sn_[k] = h_(k + 1, k) / d;
        h_(k, k) = d;
        h_(k + 1, k) = 0.0;
        g_[k + 1] = -sn_[k] * g_[k];
        g_[k] = cs_[k] * g_[k];
        ++k;
        converged = std::abs(g_[k]) <= target;  // the rotations' estimate
      }
      total += k;
      const Eigen::VectorXd y = h_.topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(g_.head(k));
      for (int j = 0; j < k; ++j) xv += y[j] * z(j);
      multiply(x, residual_.data());  // the true residual
      residual_ = bv - residual_;
      residualNorm = residual_.norm();
      if (!std::isfinite(residualNorm)) return {total, false};
      if (residualNorm <= target) return {total, true};
    }
    return {total, false};
  }

private:
  std::vector<double> basis_, preconditioned_;  // V (n x (m + 1)) and Z = M^-1 V (n x m), by columns
  Eigen::MatrixXd h_;                           // the Hessenberg matrix, rotated to upper triangular
  Eigen::VectorXd g_, residual_;
  std::vector<double> cs_, sn_;
};

}  // namespace rheo
