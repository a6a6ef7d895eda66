#include "core/reduced_newton_solver.h"

#include "core/aggregation_multigrid.h"
#include "core/lu_soundness.h"
#include "core/split_lu.h"

#include <klu.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace rheo {

struct ReducedNewtonSolver::Klu {
  klu_common common{};
  klu_symbolic* symbolic = nullptr;
  klu_numeric* numeric = nullptr;
  Klu() { klu_defaults(&common); }
  ~Klu() {
    if (numeric) klu_free_numeric(&numeric, &common);
    if (symbolic) klu_free_symbolic(&symbolic, &common);
  }
};

ReducedNewtonSolver::ReducedNewtonSolver(int n, bool splitLargeK, std::vector<double> points,
                                         int multigridFrom)
    : n_(n),
      klu_(std::make_unique<Klu>()),
      splitLargeK_(splitLargeK),
      points_(std::move(points)),
      multigridFrom_(multigridFrom) {}
ReducedNewtonSolver::~ReducedNewtonSolver() = default;

bool ReducedNewtonSolver::analyse(const Eigen::Map<const Sparse>& J) {
  nonZeros_ = -1;  // until the analysis is complete
  const std::int64_t n = n_, total = J.rows(), m = total - 2 * n;
  if (J.cols() != total || m < 0 || !J.isCompressed()) return false;
  xOne_.assign(n, -1);
  mustBeZero_.clear();
  vv_.clear();
  vx_.clear();
  vs_.clear();
  msv_.clear();
  states_.assign(m, InternalState{});
  std::vector<std::vector<Entry>> vsOf(m);
  std::vector<std::map<int, MsvEntry>> msvOf(m);
  std::vector<std::int64_t> diagonal(m, -1);
  const std::int64_t* outer = J.outerIndexPtr();
  const std::int64_t* inner = J.innerIndexPtr();
  for (std::int64_t c = 0; c < total; ++c)
    for (std::int64_t p = outer[c]; p < outer[c + 1]; ++p) {
      const std::int64_t r = inner[p];
      if (r < n) {  // x rows: [0  I  0]
        if (c == n + r)
          xOne_[r] = p;
        else
          mustBeZero_.push_back(p);
      } else if (r < 2 * n) {
        const int i = static_cast<int>(r - n);
        if (c < n)
          vx_.push_back({p, i, static_cast<int>(c)});
        else if (c < 2 * n)
          vv_.push_back({p, i, static_cast<int>(c - n)});
        else
          vsOf[c - 2 * n].push_back({p, i, static_cast<int>(c - 2 * n)});
      } else {
        const std::int64_t k = r - 2 * n;
        if (c < 2 * n) {
          const int j = static_cast<int>(c < n ? c : c - n);
          MsvEntry& e = msvOf[k].try_emplace(j, MsvEntry{j, -1, -1}).first->second;
          (c < n ? e.sx : e.sv) = p;
        } else if (c - 2 * n == k) {
          diagonal[k] = p;
        } else {
          mustBeZero_.push_back(p);  // s_k' must not depend on another s
        }
      }
    }
  for (std::int64_t i = 0; i < n; ++i)
    if (xOne_[i] < 0) return false;

  // K's pattern: J_vv, J_vx, the diagonal, and the couplings through each internal state.
  std::vector<std::vector<int>> rowsOfColumn(n);
  for (const Entry& e : vv_) rowsOfColumn[e.col].push_back(e.row);
  for (const Entry& e : vx_) rowsOfColumn[e.col].push_back(e.row);
  for (int i = 0; i < n; ++i) rowsOfColumn[i].push_back(i);
  for (std::int64_t k = 0; k < m; ++k)
    for (const auto& [j, unused] : msvOf[k])
      for (const Entry& e : vsOf[k]) rowsOfColumn[j].push_back(e.row);
  kp_.assign(n + 1, 0);
  ki_.clear();
  for (std::int64_t j = 0; j < n; ++j) {
    std::vector<int>& rows = rowsOfColumn[j];
    std::sort(rows.begin(), rows.end());
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    ki_.insert(ki_.end(), rows.begin(), rows.end());
    kp_[j + 1] = static_cast<int>(ki_.size());
  }
  const auto kPosition = [this](int i, int j) {
    return static_cast<int>(std::lower_bound(ki_.begin() + kp_[j], ki_.begin() + kp_[j + 1], i) -
                            ki_.begin());
  };
  kOfVv_.clear();
  kOfVx_.clear();
  kOfCoupling_.clear();
  kOfDiagonal_.clear();
  for (const Entry& e : vv_) kOfVv_.push_back(kPosition(e.row, e.col));
  for (const Entry& e : vx_) kOfVx_.push_back(kPosition(e.row, e.col));
  for (int i = 0; i < n; ++i) kOfDiagonal_.push_back(kPosition(i, i));
  for (std::int64_t k = 0; k < m; ++k) {
    InternalState& s = states_[k];
    s.diagonal = diagonal[k];
    s.begin = static_cast<int>(vs_.size());
    vs_.insert(vs_.end(), vsOf[k].begin(), vsOf[k].end());
    s.end = static_cast<int>(vs_.size());
    s.msvBegin = static_cast<int>(msv_.size());
    for (const auto& [j, e] : msvOf[k]) msv_.push_back(e);
    s.msvEnd = static_cast<int>(msv_.size());
    s.kBegin = static_cast<int>(kOfCoupling_.size());
    for (const Entry& v : vsOf[k])
      for (int jj = s.msvBegin; jj < s.msvEnd; ++jj) kOfCoupling_.push_back(kPosition(v.row, msv_[jj].col));
  }

  // CSR orders of J_vx and J_vs for the solve (rows: velocities; columns: positions, internal states).
  const auto byRow = [n = n_](const std::vector<Entry>& entries, std::vector<int>& start,
                              std::vector<int>& column, std::vector<std::int64_t>& at) {
    start.assign(n + 1, 0);
    for (const Entry& e : entries) ++start[e.row + 1];
    for (int i = 0; i < n; ++i) start[i + 1] += start[i];
    column.assign(entries.size(), 0);
    at.assign(entries.size(), 0);
    std::vector<int> next(start.begin(), start.end() - 1);
    for (const Entry& e : entries) {
      const int q = next[e.row]++;
      column[q] = e.col;
      at[q] = e.a;
    }
  };
  byRow(vx_, vxRowStart_, vxCol_, vxAt_);
  byRow(vs_, vsRowStart_, vsState_, vsAt_);
  vxRowValue_.assign(vxAt_.size(), 0.0);
  vsRowValue_.assign(vsAt_.size(), 0.0);
  sxValue_.assign(msv_.size(), 0.0);
  w_.assign(m, 0.0);

  Klu& klu = *klu_;
  if (klu.numeric) klu_free_numeric(&klu.numeric, &klu.common);
  if (klu.symbolic) klu_free_symbolic(&klu.symbolic, &klu.common);
  split_ = splitLargeK_ ? SplitLu::analyse(n_, kp_, ki_) : nullptr;
  multigrid_ = multigridFrom_ > 0 && n_ >= multigridFrom_ && static_cast<int>(points_.size()) == n_
                   ? AggregationMultigrid::analyse(n_, kp_, ki_, points_)
                   : nullptr;
  multigridSet_ = false;
  // K whole is analysed when it is first factored whole: a split K may never be.
  if (!split_ && !analyseWholeK()) return false;
  splitFactored_ = false;
  kx_.assign(ki_.size(), 0.0);
  dInv_.assign(m, 1.0);
  msvValue_.assign(msv_.size(), 0.0);
  t_.assign(m, 0.0);
  dv_.assign(n, 0.0);
  nonZeros_ = J.nonZeros();
  return true;
}

bool ReducedNewtonSolver::setJacobian(const Eigen::Map<const Sparse>& J) {
  factored_ = false;  // j_ changes below, also when the new J is refused
  hasJacobian_ = false;
  if (J.nonZeros() != nonZeros_ && !analyse(J)) return false;
  j_.assign(J.valuePtr(), J.valuePtr() + J.nonZeros());
  // The reduction relies on the structure: checked on the values.
  for (std::int64_t p : xOne_)
    if (j_[p] != 1.0) return false;
  for (std::int64_t p : mustBeZero_)
    if (j_[p] != 0.0) return false;
  for (size_t q = 0; q < vxAt_.size(); ++q) vxRowValue_[q] = j_[vxAt_[q]];
  for (size_t q = 0; q < vsAt_.size(); ++q) vsRowValue_[q] = j_[vsAt_[q]];
  for (size_t jj = 0; jj < msv_.size(); ++jj) sxValue_[jj] = msv_[jj].sx >= 0 ? j_[msv_[jj].sx] : 0.0;
  hasJacobian_ = true;
  return true;
}

bool ReducedNewtonSolver::factor(double gamma) {
  if (!hasJacobian_ || !(gamma > 0.0)) return false;
  // CVODE also sets up at a fixed age (every 20 steps) when neither J nor gamma changed, as in Set 1's
  // last 50 s at the step limit: K would be the same, and so would its factors.
  if (factored_ && gamma == gamma_) return true;
  gamma_ = gamma;
  const double g2 = gamma * gamma;
  std::fill(kx_.begin(), kx_.end(), 0.0);
  for (int d : kOfDiagonal_) kx_[d] = 1.0;
  for (size_t e = 0; e < vv_.size(); ++e) kx_[kOfVv_[e]] -= gamma * j_[vv_[e].a];
  for (size_t e = 0; e < vx_.size(); ++e) kx_[kOfVx_[e]] -= g2 * j_[vx_[e].a];
  for (size_t jj = 0; jj < msv_.size(); ++jj)
    msvValue_[jj] =
        (msv_[jj].sx >= 0 ? gamma * j_[msv_[jj].sx] : 0.0) + (msv_[jj].sv >= 0 ? j_[msv_[jj].sv] : 0.0);
  for (size_t k = 0; k < states_.size(); ++k) {
    const InternalState& s = states_[k];
    dInv_[k] = 1.0 / (1.0 - (s.diagonal >= 0 ? gamma * j_[s.diagonal] : 0.0));
    const int width = s.msvEnd - s.msvBegin;
    for (int ii = s.begin; ii < s.end; ++ii) {
      const double w = g2 * j_[vs_[ii].a] * dInv_[k];
      const int* kRow = &kOfCoupling_[s.kBegin + (ii - s.begin) * width];
      for (int jj = 0; jj < width; ++jj) kx_[kRow[jj]] -= w * msvValue_[s.msvBegin + jj];
    }
  }
  // The multigrid when it can serve this K (its block inverses and coarsest matrix regular); the LU else.
  multigridSet_ = multigrid_ && multigrid_->setValues(kx_.data());
  factored_ = multigridSet_ || factorK();
  return factored_;
}

bool ReducedNewtonSolver::factorK() {
  // A large K in two halves at once, with the same kinds of tests of its factors as K whole below. When
  // the split is unsound at these values, K whole this time; when it cannot serve K (a half would pivot
  // on the separator), K whole from then on.
  splitFactored_ = false;
  if (split_) {
    const bool checkGrowth = !(gamma_ < 10.0 * pivotGamma_ && gamma_ > 0.1 * pivotGamma_);
    switch (split_->factor(kx_.data(), checkGrowth)) {
      case SplitLu::Outcome::Sound:
        if (checkGrowth) pivotGamma_ = gamma_;
        splitFactored_ = true;
        return true;
      case SplitLu::Outcome::Refused: split_.reset(); break;
      case SplitLu::Outcome::Unsound: break;
    }
  }
  Klu& klu = *klu_;
  if (!klu.symbolic && !analyseWholeK()) return false;
  // Soundness tests of a factorisation (core/lu_soundness.h): KLU's condition estimate and its reciprocal
  // pivot growth.
  const auto conditioned = [&] {
    return klu_rcond(klu.symbolic, klu.numeric, &klu.common) == 1 &&
           klu.common.rcond >= minReciprocalCondition();
  };
  const auto lowGrowth = [&] {
    return klu_rgrowth(kp_.data(), ki_.data(), kx_.data(), klu.symbolic, klu.numeric, &klu.common) == 1 &&
           klu.common.rgrowth >= kMinReciprocalGrowth;
  };
  // Refactor with the old pivot order while its factors stay sound. Within a factor of 10 of the gamma
  // it was chosen or last checked at, the condition estimate is the test; farther (K ~ I at tiny gamma, so
  // its pivots may say little about K at large gamma) the pivot growth is checked too. The diagonal pivots
  // of the first, tiny gamma held at every later gamma of the paper's runs: Set 1 factors once from
  // scratch instead of 7 times, Task 2 robust once instead of 32-46, with the same results to the bit
  // (KLU picks those pivots again when it starts afresh). A refactor costs half a factorisation.
  if (klu.numeric &&
      klu_refactor(kp_.data(), ki_.data(), kx_.data(), klu.symbolic, klu.numeric, &klu.common) == 1 &&
      conditioned()) {
    if (gamma_ < 10.0 * pivotGamma_ && gamma_ > 0.1 * pivotGamma_) return true;
    if (lowGrowth()) {
      pivotGamma_ = gamma_;
      return true;
    }
  }
  if (klu.numeric) klu_free_numeric(&klu.numeric, &klu.common);
  // From scratch: KLU's default pivoting first (it prefers the diagonal, which keeps the fill low), plain
  // partial pivoting when that grows the pivots (the robust loop's K, whose held-node rows carry gains
  // near 1e7 1/s^2, loses two digits otherwise).
  // Once that happened, this system gets partial pivoting from then on: its later K are alike.
  pivotGamma_ = gamma_;
  for (;;) {
    klu.common.tol = partialPivoting_ ? 1.0 : 0.001;
    klu.numeric = klu_factor(kp_.data(), ki_.data(), kx_.data(), klu.symbolic, &klu.common);
    if (klu.numeric == nullptr || klu.common.status != KLU_OK) return false;
    if (partialPivoting_ || (lowGrowth() && conditioned())) return true;
    klu_free_numeric(&klu.numeric, &klu.common);
    partialPivoting_ = true;
  }
}

bool ReducedNewtonSolver::analyseWholeK() {
  Klu& klu = *klu_;
  klu.symbolic = klu_analyze(n_, kp_.data(), ki_.data(), &klu.common);
  return klu.symbolic != nullptr;
}

// K d_v = dv_ in place: by the multigrid after its setup, by the LU otherwise, and by the LU after all when
// the iteration does not converge. False when that LU is singular.
bool ReducedNewtonSolver::solveK() {
  if (!factored_) return false;  // the last setup, or the fall-back's LU, failed
  if (multigridSet_) {
    rhsK_.assign(dv_.begin(), dv_.end());
    const bool converged = multigrid_->solve(dv_.data(), multigridTolerance_, multigridIterations_);
    ++multigridCounts_.solves;
    multigridCounts_.iterations += multigrid_->lastIterations();
    if (converged) return true;
    ++multigridCounts_.fallbacks;  // this K by LU, for the rest of its solves too
    multigridSet_ = false;
    factored_ = factorK();
    if (!factored_) return false;
    dv_ = rhsK_;
  }
  if (splitFactored_) {
    split_->solve(dv_.data());
    return true;
  }
  return klu_solve(klu_->symbolic, klu_->numeric, n_, 1, dv_.data(), &klu_->common) != 0;
}

bool ReducedNewtonSolver::solve(double* r) {
  const int n = n_;
  const double gamma = gamma_;
  double* rx = r;
  double* rv = r + n;
  double* rs = r + 2 * n;
  // t = r_s + gamma J_sx r_x;  rhs = r_v + gamma J_vx r_x + J_vs w,  w = gamma D^-1 t
  for (size_t k = 0; k < states_.size(); ++k) {
    double sum = 0.0;
    for (int jj = states_[k].msvBegin; jj < states_[k].msvEnd; ++jj) sum += sxValue_[jj] * rx[msv_[jj].col];
    t_[k] = rs[k] + gamma * sum;
    w_[k] = gamma * dInv_[k] * t_[k];
  }
  for (int i = 0; i < n; ++i) {
    double vx = 0.0, vs = 0.0;
    for (int q = vxRowStart_[i]; q < vxRowStart_[i + 1]; ++q) vx += vxRowValue_[q] * rx[vxCol_[q]];
    for (int q = vsRowStart_[i]; q < vsRowStart_[i + 1]; ++q) vs += vsRowValue_[q] * w_[vsState_[q]];
    dv_[i] = rv[i] + gamma * vx + vs;
  }
  if (!solveK()) return false;
  // d_s = D^-1 (t + gamma (gamma J_sx + J_sv) d_v);  d_x = r_x + gamma d_v
  for (size_t k = 0; k < states_.size(); ++k) {
    double sum = 0.0;
    for (int jj = states_[k].msvBegin; jj < states_[k].msvEnd; ++jj) sum += msvValue_[jj] * dv_[msv_[jj].col];
    rs[k] = dInv_[k] * (t_[k] + gamma * sum);
  }
  for (int i = 0; i < n; ++i) {
    rx[i] += gamma * dv_[i];
    rv[i] = dv_[i];
  }
  return true;
}

}  // namespace rheo
