#include "core/reduced_newton_solver.h"

#include <cmath>

namespace rheo {

bool ReducedNewtonSolver::setup(const Eigen::Map<const Sparse>& A) {
  const Eigen::Index n = n_, total = A.rows(), m = total - 2 * n;
  if (A.cols() != total || m < 0) return false;
  // The x rows must be [I  -gamma I  0]: checked, since the reduction relies on it; gamma read off.
  gamma_ = 0.0;
  const Sparse Ax = A.topRows(n);
  for (Eigen::Index col = 0; col < Ax.outerSize(); ++col)
    for (Sparse::InnerIterator it(Ax, col); it; ++it) {
      if (it.col() == it.row()) {
        if (it.value() != 1.0) return false;
      } else if (it.col() == n + it.row()) {
        if (gamma_ == 0.0) gamma_ = -it.value();
        if (it.value() != -gamma_) return false;
      } else if (it.value() != 0.0) {
        return false;
      }
    }
  if (!(gamma_ > 0.0)) return false;
  const Sparse Av = A.middleRows(n, n);
  const Sparse As = A.bottomRows(m);
  const Sparse Avv = Av.middleCols(n, n);
  Avx_ = Av.leftCols(n);
  Avs_ = Av.rightCols(m);
  Asx_ = As.leftCols(n);
  const Sparse Asv = As.middleCols(n, n);
  const Sparse Ass = As.rightCols(m);
  dInv_ = Eigen::VectorXd::Ones(m);
  for (Eigen::Index col = 0; col < Ass.outerSize(); ++col)
    for (Sparse::InnerIterator it(Ass, col); it; ++it) {
      if (it.row() != it.col()) {
        if (it.value() != 0.0) return false;  // s_k' must not depend on another s
        continue;
      }
      dInv_(col) = 1.0 / it.value();
    }
  Msv_ = gamma_ * Asx_ + Asv;
  const Sparse coupling = Avs_ * dInv_.asDiagonal() * Msv_;
  const Factor K = Factor(Avv + gamma_ * Avx_ - coupling);
  if (K.nonZeros() != analyzedNonZeros_) {
    lu_.analyzePattern(K);
    analyzedNonZeros_ = K.nonZeros();
  }
  lu_.factorize(K);
  return lu_.info() == Eigen::Success;
}

void ReducedNewtonSolver::solve(double* r) const {
  const Eigen::Index n = n_, m = static_cast<Eigen::Index>(dInv_.size());
  Eigen::Map<Eigen::VectorXd> rx(r, n), rv(r + n, n), rs(r + 2 * n, m);
  t_ = rs - Asx_ * rx;  // r_s - A_sx r_x
  rhs_ = rv - Avx_ * rx - Avs_ * dInv_.cwiseProduct(t_);
  dv_ = lu_.solve(rhs_);
  rs = dInv_.cwiseProduct(t_ - Msv_ * dv_);
  rx += gamma_ * dv_;
  rv = dv_;
}

}  // namespace rheo
