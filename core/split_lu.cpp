#include "core/split_lu.h"

#include "core/lu_soundness.h"
#include "core/two_threads.h"

#include <camd.h>
#include <klu.h>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>

namespace rheo {
namespace {

// Below this many unknowns one KLU factorisation is cheap, and the split's fixed costs (the dense
// separator, two hand-offs between the threads per solve) would show. Set 1's first 2 s on finer
// meshes (0.006 kg a node), split against whole, in a quiet hour: 919 nodes (1 838 unknowns) 0.19 s
// against 0.20 s, 1 951 nodes 0.48 s against 0.58 s, 4 921 nodes 1.40-1.42 s against 2.24-2.29 s.
constexpr int kMinUnknowns = 1500;
// A separator larger than this share of the unknowns makes the dense part too costly.
constexpr int kMaxSeparatorShare = 8;  // |S| <= n / 8

// Column k of L (without its unit diagonal) or of U (without its diagonal), as KLU keeps it in LUbx: its
// row indices (ints), then its values, in units of doubles.
struct FactorColumn {
  const int* rows;
  const double* values;
  int length;
};
FactorColumn factorColumn(const double* lu, const int* start, const int* length, int k) {
  const int units = static_cast<int>((sizeof(int) * static_cast<size_t>(length[k]) + 7) / 8);
  return {reinterpret_cast<const int*>(lu + start[k]), lu + start[k] + units, length[k]};
}

}  // namespace

// One bordered half: its unknowns D (first) and the separator S (last), its matrix and KLU's factors.
struct SplitLu::Half {
  std::vector<int> unknowns;  // K's index of each local unknown
  int nd = 0, ns = 0;
  std::vector<int> bp, bi;  // B's pattern (CSC, sorted rows)
  std::vector<int> source;  // position in K's values of each entry of B
  std::vector<double> bx;
  std::vector<int> order;  // CAMD's: D first, then S
  klu_common common{};
  klu_symbolic* symbolic = nullptr;
  klu_numeric* numeric = nullptr;
  double flops = 0.0;
  bool partialPivoting = false;  // KLU's diagonal preference grew the pivots once: not used again
  // The trailing S x S blocks of L (unit lower) and U, and their product, in KLU's pivotal order.
  Eigen::MatrixXd lss, uss, product;
  std::vector<double> y;  // solve workspace: the half's unknowns in pivotal order
  Outcome outcome = Outcome::Unsound;

  Half() { klu_defaults(&common); }
  ~Half() {
    if (numeric) klu_free_numeric(&numeric, &common);
    if (symbolic) klu_free_symbolic(&symbolic, &common);
  }
  int size() const { return nd + ns; }
  FactorColumn lColumn(int k) const {
    return factorColumn(static_cast<const double*>(numeric->LUbx[0]), numeric->Lip, numeric->Llen, k);
  }
  FactorColumn uColumn(int k) const {
    return factorColumn(static_cast<const double*>(numeric->LUbx[0]), numeric->Uip, numeric->Ulen, k);
  }
  double scale(int k) const { return numeric->Rs ? numeric->Rs[k] : 1.0; }
};

struct SplitLu::Dense {
  Eigen::MatrixXd s;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  Eigen::VectorXd rhs, x;
  std::vector<int> diagonalAt;  // position of K(S_a, S_a) in K's values (half 1 borders with it only)
};

SplitLu::SplitLu() : schur_(std::make_unique<Dense>()) {
  Eigen::initParallel();  // Eigen's products run on both threads (its documented requirement)
  halves_[0] = std::make_unique<Half>();
  halves_[1] = std::make_unique<Half>();
}

SplitLu::~SplitLu() = default;

std::unique_ptr<SplitLu> SplitLu::analyse(int n, const std::vector<int>& columnStart,
                                          const std::vector<int>& rows) {
  if (n < kMinUnknowns) return nullptr;
  // The pattern's graph, made symmetric: the halves must not touch in either direction.
  std::vector<std::vector<int>> neighbours(n);
  for (int j = 0; j < n; ++j)
    for (int q = columnStart[j]; q < columnStart[j + 1]; ++q)
      if (rows[q] != j) {
        neighbours[j].push_back(rows[q]);
        neighbours[rows[q]].push_back(j);
      }
  // Breadth-first levels from a pseudo-peripheral unknown (three sweeps): on a mesh each level is a
  // line across it, and any level separates the ones before it from the ones after it.
  std::vector<int> level;
  const auto sweep = [&](int root) {
    level.assign(n, -1);
    std::vector<int> queue{root};
    level[root] = 0;
    for (size_t h = 0; h < queue.size(); ++h)
      for (int k : neighbours[queue[h]])
        if (level[k] < 0) {
          level[k] = level[queue[h]] + 1;
          queue.push_back(k);
        }
    return queue.size() == static_cast<size_t>(n) ? queue.back() : -1;
  };
  int root = 0;
  for (int s = 0; s < 3; ++s) {
    root = sweep(root);
    if (root < 0) return nullptr;  // not connected
  }
  const int levels = *std::max_element(level.begin(), level.end()) + 1;
  std::vector<int> count(levels, 0);
  for (int l : level) ++count[l];

  // A level near the middle, the one whose halves CAMD expects to cost the most evenly.
  int middle = 0;
  for (int below = 0; middle < levels && below + count[middle] < n / 2; ++middle) below += count[middle];
  std::unique_ptr<SplitLu> best;
  double bestCost = std::numeric_limits<double>::infinity();
  for (int cut = std::max(1, middle - 3); cut <= std::min(levels - 2, middle + 3); ++cut) {
    int below = 0;
    for (int l = 0; l < cut; ++l) below += count[l];
    const int above = n - below - count[cut];
    // A small separator that leaves one half tiny (a densely coupled unknown) saves nothing.
    if (count[cut] * kMaxSeparatorShare > n || 4 * std::min(below, above) < n) continue;
    std::unique_ptr<SplitLu> split(new SplitLu());
    for (int j = 0; j < n; ++j)
      if (level[j] == cut) split->separator_.push_back(j);
    const int ns = static_cast<int>(split->separator_.size());
    double cost = 0.0;
    for (int h = 0; h < 2; ++h) {
      Half& half = *split->halves_[h];
      for (int j = 0; j < n; ++j)
        if (h == 0 ? level[j] < cut : level[j] > cut) half.unknowns.push_back(j);
      half.nd = static_cast<int>(half.unknowns.size());
      half.ns = ns;
      half.unknowns.insert(half.unknowns.end(), split->separator_.begin(), split->separator_.end());
      std::vector<int> local(n, -1);
      for (int a = 0; a < half.size(); ++a) local[half.unknowns[a]] = a;
      // B: K's rows and columns of the half; half 1's S x S block is K's diagonal there only.
      half.bp.assign(1, 0);
      std::vector<std::pair<int, int>> column;  // (local row, position in K)
      for (int a = 0; a < half.size(); ++a) {
        const int j = half.unknowns[a];
        column.clear();
        for (int q = columnStart[j]; q < columnStart[j + 1]; ++q) {
          const int r = local[rows[q]];
          if (r < 0 || (h == 1 && a >= half.nd && r >= half.nd && rows[q] != j)) continue;
          column.emplace_back(r, q);
        }
        std::sort(column.begin(), column.end());
        for (const auto& [r, q] : column) {
          half.bi.push_back(r);
          half.source.push_back(q);
        }
        half.bp.push_back(static_cast<int>(half.bi.size()));
      }
      half.bx.assign(half.bi.size(), 0.0);
      // CAMD with the separator constrained to come last; D's pivots must stay in D.
      std::vector<int> constraint(half.size(), 0);
      std::fill(constraint.begin() + half.nd, constraint.end(), 1);
      half.order.resize(half.size());
      double control[CAMD_CONTROL], info[CAMD_INFO];
      camd_defaults(control);
      bool ordered = camd_order(half.size(), half.bp.data(), half.bi.data(), half.order.data(), control, info,
                                constraint.data()) == CAMD_OK;
      for (int k = 0; k < half.nd && ordered; ++k) ordered = half.order[k] < half.nd;
      cost = ordered ? std::max(cost, 2.0 * info[CAMD_NMULTSUBS_LU] + info[CAMD_NDIV])
                     : std::numeric_limits<double>::infinity();
    }
    cost += 2.0 / 3.0 * std::pow(static_cast<double>(ns), 3.0);  // the dense separator
    if (cost < bestCost) {
      bestCost = cost;
      best = std::move(split);
    }
  }
  if (!best) return nullptr;
  for (auto& half : best->halves_) {
    half->common.btf = 0;  // one block: the trailing S x S block must be the last columns
    half->symbolic = klu_analyze_given(half->size(), half->bp.data(), half->bi.data(), half->order.data(),
                                       half->order.data(), &half->common);
    if (!half->symbolic) return nullptr;
  }
  Dense& d = *best->schur_;
  for (int j : best->separator_) {
    const auto begin = rows.begin() + columnStart[j], end = rows.begin() + columnStart[j + 1];
    const auto at = std::lower_bound(begin, end, j);
    if (at == end || *at != j) return nullptr;  // half 1 borders with K's diagonal on S
    d.diagonalAt.push_back(static_cast<int>(at - rows.begin()));
  }
  best->threads_ = std::make_unique<TwoThreads>();
  return best;
}

SplitLu::Outcome SplitLu::factorHalf(int h, const double* values, bool checkGrowth) {
  Half& half = *halves_[h];
  for (size_t k = 0; k < half.source.size(); ++k) half.bx[k] = values[half.source[k]];
  const auto conditioned = [&half] {
    return klu_rcond(half.symbolic, half.numeric, &half.common) == 1 &&
           half.common.rcond >= minReciprocalCondition();
  };
  const auto lowGrowth = [&half] { return dGrowth(half) >= kMinReciprocalGrowth; };
  // ReducedNewtonSolver's policy for K whole (its factorK): the old pivot order while it stays sound;
  // afresh with KLU's diagonal preference, then with plain partial pivoting when that grows the pivots
  // (from then on for this half). A pivot of D's columns taken from an S row would mix the halves:
  // refused. Unsound or refused factors are not kept (a refactorisation would reuse their pivots).
  if (half.numeric &&
      klu_refactor(half.bp.data(), half.bi.data(), half.bx.data(), half.symbolic, half.numeric,
                   &half.common) == 1 &&
      conditioned() && (!checkGrowth || lowGrowth())) {
    extractTrailing(half);
    return Outcome::Sound;
  }
  for (;;) {
    if (half.numeric) klu_free_numeric(&half.numeric, &half.common);
    half.common.tol = half.partialPivoting ? 1.0 : 0.001;
    half.numeric = klu_factor(half.bp.data(), half.bi.data(), half.bx.data(), half.symbolic, &half.common);
    if (!half.numeric) return Outcome::Unsound;  // singular (KLU freed its factors)
    bool pivotsInD = half.common.status == KLU_OK;
    for (int k = 0; k < half.nd && pivotsInD; ++k) pivotsInD = half.numeric->Pnum[k] < half.nd;
    if (pivotsInD && conditioned() && (half.partialPivoting || lowGrowth())) break;
    klu_free_numeric(&half.numeric, &half.common);
    if (!pivotsInD) return Outcome::Refused;
    if (half.partialPivoting) return Outcome::Unsound;
    half.partialPivoting = true;
  }
  if (klu_flops(half.symbolic, half.numeric, &half.common) == 1) half.flops = half.common.flops;
  extractTrailing(half);
  return Outcome::Sound;
}

// KLU's reciprocal pivot growth (klu_rgrowth) over D's columns only: min over them of the largest scaled
// entry of B's column over the largest of U's. The separator's columns end in the Schur complement, whose
// entries may well exceed B's there (half 1 borders with diag(A_SS) only); the dense LU of S pivots them.
double SplitLu::dGrowth(const Half& half) {
  const klu_numeric& f = *half.numeric;
  std::vector<double> rowScale(half.size(), 1.0);  // by B's row (KLU keeps them in pivotal order)
  if (f.Rs)
    for (int k = 0; k < half.size(); ++k) rowScale[f.Pnum[k]] = f.Rs[k];
  const double* udiag = static_cast<const double*>(f.Udiag);
  const int* q = half.symbolic->Q;
  double growth = 1.0;
  for (int k = 0; k < half.nd; ++k) {
    double largestB = 0.0, largestU = std::abs(udiag[k]);
    for (int p = half.bp[q[k]]; p < half.bp[q[k] + 1]; ++p)
      largestB = std::max(largestB, std::abs(half.bx[p]) / rowScale[half.bi[p]]);
    const FactorColumn u = half.uColumn(k);
    for (int r = 0; r < u.length; ++r) largestU = std::max(largestU, std::abs(u.values[r]));
    if (largestU > 0.0) growth = std::min(growth, largestB / largestU);
  }
  return growth;
}

void SplitLu::extractTrailing(Half& half) {
  // The trailing blocks: columns nd.. of L (rows below the diagonal, all in S) and of U (rows in S).
  const int nd = half.nd, ns = half.ns;
  half.lss.setIdentity(ns, ns);
  half.uss.setZero(ns, ns);
  const double* udiag = static_cast<const double*>(half.numeric->Udiag);
  for (int k = nd; k < nd + ns; ++k) {
    const FactorColumn l = half.lColumn(k), u = half.uColumn(k);
    for (int q = 0; q < l.length; ++q) half.lss(l.rows[q] - nd, k - nd) = l.values[q];
    for (int q = 0; q < u.length; ++q)
      if (u.rows[q] >= nd) half.uss(u.rows[q] - nd, k - nd) = u.values[q];
    half.uss(k - nd, k - nd) = udiag[k];
  }
  half.product.noalias() = half.lss.triangularView<Eigen::UnitLower>() * half.uss;
}

SplitLu::Outcome SplitLu::factor(const double* values, bool checkGrowth) {
  const std::function<void(int)> job = [&](int h) {
    halves_[h]->outcome = factorHalf(h, values, checkGrowth);
  };
  threads_->run(job);
  for (const auto& half : halves_)
    if (half->outcome == Outcome::Refused) return Outcome::Refused;
  for (const auto& half : halves_)
    if (half->outcome != Outcome::Sound) return Outcome::Unsound;
  // S = sum over the halves of R_S P_S^T (L_SS U_SS) Q_S^T, less the diagonal half 1 was bordered with.
  Dense& d = *schur_;
  const int ns = static_cast<int>(separator_.size());
  d.s.setZero(ns, ns);
  for (const auto& half : halves_) {
    const int nd = half->nd;
    const int* p = half->numeric->Pnum;
    const int* q = half->symbolic->Q;
    for (int l = 0; l < ns; ++l) {
      const int column = q[nd + l] - nd;
      for (int k = 0; k < ns; ++k) d.s(p[nd + k] - nd, column) += half->scale(nd + k) * half->product(k, l);
    }
  }
  for (int a = 0; a < ns; ++a) d.s(a, a) -= values[d.diagonalAt[a]];
  d.lu.compute(d.s);
  return d.lu.rcond() >= minReciprocalCondition() ? Outcome::Sound : Outcome::Unsound;
}

void SplitLu::forwardHalf(int h, const double* b) {
  Half& half = *halves_[h];
  const int nd = half.nd, n = half.size();
  half.y.resize(n);
  const int* p = half.numeric->Pnum;
  for (int k = 0; k < nd; ++k) half.y[k] = b[half.unknowns[p[k]]] / half.scale(k);
  std::fill(half.y.begin() + nd, half.y.end(), 0.0);
  // L y = y over D's columns (unit lower, by columns). S's right side is 0 here, so its part becomes
  // -L_Sd z, and -A_Sd A_dd^-1 b_d = R_S P_S^T (-L_Sd z): solve() adds it to S's right side.
  for (int k = 0; k < nd; ++k) {
    const double yk = half.y[k];
    if (yk == 0.0) continue;
    const FactorColumn l = half.lColumn(k);
    for (int q = 0; q < l.length; ++q) half.y[l.rows[q]] -= l.values[q] * yk;
  }
}

void SplitLu::backHalf(int h, double* b) {
  Half& half = *halves_[h];
  const int nd = half.nd, n = half.size();
  const int* q = half.symbolic->Q;
  // x_d = U_dd^-1 (z - U_dS x_S): x_S in this half's column order, its U columns applied to D's rows only.
  for (int k = n - 1; k >= nd; --k) {
    const double xk = schur_->x[q[k] - nd];
    const FactorColumn u = half.uColumn(k);
    for (int r = 0; r < u.length; ++r)
      if (u.rows[r] < nd) half.y[u.rows[r]] -= u.values[r] * xk;
  }
  // U_dd y = y (upper, by columns, diagonal apart)
  const double* udiag = static_cast<const double*>(half.numeric->Udiag);
  for (int k = nd - 1; k >= 0; --k) {
    const double yk = half.y[k] /= udiag[k];
    const FactorColumn u = half.uColumn(k);
    for (int r = 0; r < u.length; ++r) half.y[u.rows[r]] -= u.values[r] * yk;
  }
  for (int k = 0; k < nd; ++k) b[half.unknowns[q[k]]] = half.y[k];
}

void SplitLu::solve(double* b) {
  threads_->run([&](int h) { forwardHalf(h, b); });
  Dense& d = *schur_;
  const int ns = static_cast<int>(separator_.size());
  d.rhs.resize(ns);
  for (int a = 0; a < ns; ++a) d.rhs[a] = b[separator_[a]];
  for (const auto& half : halves_) {
    const int nd = half->nd;
    const int* p = half->numeric->Pnum;
    for (int k = 0; k < ns; ++k) d.rhs[p[nd + k] - nd] += half->scale(nd + k) * half->y[nd + k];
  }
  d.x = d.lu.solve(d.rhs);
  threads_->run([&](int h) { backHalf(h, b); });
  for (int a = 0; a < ns; ++a) b[separator_[a]] = d.x[a];
}

double SplitLu::halfFlops(int half) const { return halves_[half]->flops; }
bool SplitLu::partialPivoting(int half) const { return halves_[half]->partialPivoting; }

}  // namespace rheo
