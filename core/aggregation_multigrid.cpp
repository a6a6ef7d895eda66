#include "core/aggregation_multigrid.h"

#include "core/gmres.h"
#include "core/two_threads.h"

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rheo {
namespace {

constexpr int kRigidModes = 3;          // two translations and a rotation
constexpr int kCoarsestUnknowns = 400;  // a level this small is solved by a sparse LU
constexpr int kMaxLevels = 10;
constexpr int kSweeps = 2;  // Gauss-Seidel sweeps before and after the coarse correction
// Power iterations for the spectral radius of D^-1 A, which sets the prolongator's damping
// omega = 4 / (3 rho) (the usual choice for smoothed aggregation).
constexpr int kPowerIterations = 10;

// A sparse matrix by rows, columns sorted. The hierarchy's patterns are fixed once built, so the
// products below are split into a pattern (once) and values (each setup, into the same arrays).
struct Csr {
  int rows = 0, cols = 0;
  std::vector<int> start{0}, column;
  std::vector<double> value;
  int nonZeros() const { return start.back(); }
};

// Row r of the pattern of a * b, appended to `out` (sorted); `mark` has b.cols entries, all -1.
void productRowPattern(const Csr& a, const Csr& b, int r, std::vector<int>& out, std::vector<int>& mark) {
  const size_t first = out.size();
  for (int q = a.start[r]; q < a.start[r + 1]; ++q) {
    const int k = a.column[q];
    for (int p = b.start[k]; p < b.start[k + 1]; ++p)
      if (mark[b.column[p]] < 0) {
        mark[b.column[p]] = 0;
        out.push_back(b.column[p]);
      }
  }
  for (size_t k = first; k < out.size(); ++k) mark[out[k]] = -1;
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
}

Csr productPattern(const Csr& a, const Csr& b) {
  Csr c;
  c.rows = a.rows;
  c.cols = b.cols;
  c.start.assign(a.rows + 1, 0);
  std::vector<int> mark(b.cols, -1);
  for (int r = 0; r < a.rows; ++r) {
    productRowPattern(a, b, r, c.column, mark);
    c.start[r + 1] = static_cast<int>(c.column.size());
  }
  c.value.assign(c.column.size(), 0.0);
  return c;
}

// The values of rows [first, end) of c = a * b (c has the pattern of productPattern(a, b)); `where`
// has b.cols entries.
void productValues(const Csr& a, const Csr& b, Csr& c, int first, int end, std::vector<int>& where) {
  for (int r = first; r < end; ++r) {
    for (int q = c.start[r]; q < c.start[r + 1]; ++q) {
      where[c.column[q]] = q;
      c.value[q] = 0.0;
    }
    for (int q = a.start[r]; q < a.start[r + 1]; ++q) {
      const int k = a.column[q];
      const double v = a.value[q];
      for (int p = b.start[k]; p < b.start[k + 1]; ++p) c.value[where[b.column[p]]] += v * b.value[p];
    }
  }
}

// The pattern of a^T, and for each of its entries the position of its value in a.
Csr transposePattern(const Csr& a, std::vector<int>& from) {
  Csr t;
  t.rows = a.cols;
  t.cols = a.rows;
  t.start.assign(a.cols + 1, 0);
  for (int q = 0; q < a.nonZeros(); ++q) ++t.start[a.column[q] + 1];
  std::partial_sum(t.start.begin(), t.start.end(), t.start.begin());
  t.column.resize(a.nonZeros());
  t.value.assign(a.nonZeros(), 0.0);
  from.resize(a.nonZeros());
  std::vector<int> fill(t.start.begin(), t.start.end() - 1);
  for (int r = 0; r < a.rows; ++r)
    for (int q = a.start[r]; q < a.start[r + 1]; ++q) {
      const int k = fill[a.column[q]]++;
      t.column[k] = r;
      from[k] = q;
    }
  return t;
}

// Nodes in breadth-first order from `start`, each further component from its lowest node.
std::vector<int> breadthFirst(const std::vector<std::vector<int>>& neighbours, int start) {
  const int n = static_cast<int>(neighbours.size());
  std::vector<int> order;
  order.reserve(n);
  std::vector<char> seen(n, 0);
  int next = 0;
  for (int root = start; static_cast<int>(order.size()) < n;) {
    seen[root] = 1;
    order.push_back(root);
    for (size_t head = order.size() - 1; head < order.size(); ++head)
      for (int j : neighbours[order[head]])
        if (!seen[j]) {
          seen[j] = 1;
          order.push_back(j);
        }
    while (next < n && seen[next]) ++next;
    root = next;
  }
  return order;
}

// out = m in (or out += m in), rows [0, split) on one thread and the rest on the other.
void rowsTimes(TwoThreads& threads, const Csr& m, int split, const double* in, double* out, bool add) {
  threads.run([&](int half) {
    for (int r = half == 0 ? 0 : split; r < (half == 0 ? split : m.rows); ++r) {
      double sum = 0.0;
      for (int q = m.start[r]; q < m.start[r + 1]; ++q) sum += m.value[q] * in[m.column[q]];
      out[r] = add ? out[r] + sum : sum;
    }
  });
}

bool allFinite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

}  // namespace

struct AggregationMultigrid::Level {
  int bs = 2;      // unknowns a block: a node's two on the mesh, an aggregate's three rigid motions above
  int blocks = 0;  // block rows
  int split = 0;   // the first block of the second half
  Csr A;
  // The smoother's copy of A without its diagonal blocks: each row's entries of its own half, then those
  // of the other half (read from the values before the sweep).
  std::vector<int> start, ownEnd, column, from;  // per row: [start, ownEnd) own, [ownEnd, start[r + 1]) other
  std::vector<double> value;
  std::vector<int> crossing;         // the unknowns that the other half reads
  std::vector<int> diagonalFrom;     // bs x bs a block: the positions of its entries in A, or -1
  std::vector<double> blockInverse;  // bs x bs a block, row-major
  std::vector<double> rigid;         // the near-null space, rows x 3, row-major
  // To the next level: the tentative prolongator T, A T, P = T - omega D^-1 A T, R = P^T, A P.
  Csr tentative, at, P, R, ap;
  std::vector<int> rFrom;            // R's values from P's
  std::vector<int> pFromT, pFromAt;  // per entry of P: its entry in T (or -1); per entry of A T: in P
  std::vector<double> x, b, r, before;

  int rows() const { return blocks * bs; }
  int firstBlock(int half) const { return half == 0 ? 0 : split; }
  int endBlock(int half) const { return half == 0 ? split : blocks; }
  int half(int block) const { return block < split ? 0 : 1; }
  void allocate() {
    for (auto* v : {&x, &b, &r, &before}) v->assign(rows(), 0.0);
  }
};

struct AggregationMultigrid::Coarsest {
  using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  Sparse A;
  Eigen::SparseLU<Sparse> lu;
  bool analysed = false;
  Eigen::VectorXd x;
};

struct AggregationMultigrid::Krylov {
  Gmres gmres;
  std::vector<int> where[2];  // the products' workspaces, one a half
};

AggregationMultigrid::AggregationMultigrid()
    : coarsest_(std::make_unique<Coarsest>()),
      threads_(std::make_unique<TwoThreads>()),
      krylov_(std::make_unique<Krylov>()) {}
AggregationMultigrid::~AggregationMultigrid() = default;

std::unique_ptr<AggregationMultigrid> AggregationMultigrid::analyse(int n,
                                                                    const std::vector<int>& columnStart,
                                                                    const std::vector<int>& rows,
                                                                    const std::vector<double>& points) {
  if (n < 2 || n % 2 != 0 || static_cast<int>(points.size()) != n ||
      static_cast<int>(columnStart.size()) != n + 1)
    return nullptr;
  if (!allFinite(points)) return nullptr;
  bool onePlace = true;
  for (int k = 2; k < n && onePlace; k += 2) onePlace = points[k] == points[0] && points[k + 1] == points[1];
  if (onePlace) return nullptr;  // no rotation to speak of
  const int nodes = n / 2;
  std::vector<std::vector<int>> neighbours(nodes);
  for (int j = 0; j < n; ++j)
    for (int q = columnStart[j]; q < columnStart[j + 1]; ++q) {
      const int a = rows[q] / 2, b = j / 2;
      if (a == b) continue;
      neighbours[a].push_back(b);
      neighbours[b].push_back(a);
    }
  for (auto& list : neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  // A peripheral start: the last node of a breadth-first order from node 0.
  const std::vector<int> order = breadthFirst(neighbours, breadthFirst(neighbours, 0).back());

  std::unique_ptr<AggregationMultigrid> mg(new AggregationMultigrid());
  mg->n_ = n;
  mg->newOfNode_.assign(nodes, 0);
  for (int k = 0; k < nodes; ++k) mg->newOfNode_[order[k]] = k;
  const auto newIndex = [&](int unknown) { return 2 * mg->newOfNode_[unknown / 2] + unknown % 2; };

  // The finest level's pattern in the new order, and where each of its values comes from in K.
  auto level = std::make_unique<Level>();
  level->bs = 2;
  level->blocks = nodes;
  level->split = (nodes + 1) / 2;
  Csr& A = level->A;
  A.rows = A.cols = n;
  const int nonZeros = columnStart[n];
  A.start.assign(n + 1, 0);
  for (int q = 0; q < nonZeros; ++q) ++A.start[newIndex(rows[q]) + 1];
  std::partial_sum(A.start.begin(), A.start.end(), A.start.begin());
  std::vector<std::pair<int, int>> entries(nonZeros);  // (column, K's position), by row
  std::vector<int> fill(A.start.begin(), A.start.end() - 1);
  for (int j = 0; j < n; ++j)
    for (int q = columnStart[j]; q < columnStart[j + 1]; ++q)
      entries[fill[newIndex(rows[q])]++] = {newIndex(j), q};
  A.column.resize(nonZeros);
  A.value.assign(nonZeros, 0.0);
  mg->sourceOf_.resize(nonZeros);
  for (int r = 0; r < n; ++r) {
    std::sort(entries.begin() + A.start[r], entries.begin() + A.start[r + 1]);
    for (int q = A.start[r]; q < A.start[r + 1]; ++q) {
      A.column[q] = entries[q].first;
      mg->sourceOf_[q] = entries[q].second;
    }
  }

  // The rigid motions about the centroid, the rotation scaled by the mesh's radius (all three O(1)).
  double cx = 0.0, cy = 0.0;
  for (int i = 0; i < nodes; ++i) {
    cx += points[2 * i];
    cy += points[2 * i + 1];
  }
  cx /= nodes;
  cy /= nodes;
  double radius = 0.0;
  for (int i = 0; i < nodes; ++i)
    radius = std::max(radius, std::hypot(points[2 * i] - cx, points[2 * i + 1] - cy));
  level->rigid.assign(static_cast<size_t>(n) * kRigidModes, 0.0);
  for (int i = 0; i < nodes; ++i) {
    double* x = &level->rigid[static_cast<size_t>(2 * mg->newOfNode_[i]) * kRigidModes];
    double* y = x + kRigidModes;
    x[0] = 1.0;
    x[2] = -(points[2 * i + 1] - cy) / radius;
    y[1] = 1.0;
    y[2] = (points[2 * i] - cx) / radius;
  }
  level->allocate();
  mg->levels_.push_back(std::move(level));
  mg->rhs_.resize(n);
  mg->solution_.resize(n);
  return mg;
}

std::vector<int> AggregationMultigrid::levelSizes() const {
  std::vector<int> sizes;
  for (const auto& level : levels_) sizes.push_back(level->rows());
  return sizes;
}

bool AggregationMultigrid::setValues(const double* values) {
  Csr& A = levels_.front()->A;
  for (size_t q = 0; q < sourceOf_.size(); ++q) A.value[q] = values[sourceOf_[q]];
  if (!allFinite(A.value)) return false;
  if (!built_) {  // the hierarchy's structure, from the first K; a failure here is for good
    built_ = true;
    usable_ = buildHierarchy();
    return usable_;
  }
  if (!usable_) return false;
  for (size_t l = 0; l + 1 < levels_.size(); ++l)
    if (!computeLevel(static_cast<int>(l))) return false;
  return factorCoarsest();
}

// The levels' structure: each level's aggregates from its block graph, the tentative prolongator from
// their rigid motions, and the patterns of the products to the next level. Roots are taken in the level's
// order when none of their neighbours is taken yet (each with all its neighbours), then every block left
// joins an aggregate next to it.
bool AggregationMultigrid::buildHierarchy() {
  // The block graph that is aggregated. On the mesh: the blocks that are not zero at the first K (a node
  // an arm holds may have a row of zeros but for its diagonal even where the pattern has more). Above:
  // aggregates that hold neighbours on the level below, not the wider pattern of P^T A P (whose
  // neighbourhoods would make aggregates of a dozen and more aggregates and a poor coarse space).
  std::vector<std::vector<int>> neighbours(levels_.front()->blocks);
  for (int i = 0; i < levels_.front()->blocks; ++i) {
    const Level& L = *levels_.front();
    auto& list = neighbours[i];
    for (int r = L.bs * i; r < L.bs * i + L.bs; ++r)
      for (int q = L.A.start[r]; q < L.A.start[r + 1]; ++q)
        if (L.A.column[q] / L.bs != i && L.A.value[q] != 0.0) list.push_back(L.A.column[q] / L.bs);
  }
  for (int l = 0;; ++l) {
    Level& L = *levels_[l];
    const int bs = L.bs;
    if (L.rows() <= kCoarsestUnknowns || l + 1 == kMaxLevels) break;
    layoutSmoother(l);
    for (auto& list : neighbours) {
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
    }
    // Blocks in no aggregate, which only the smoother solves: a row of its own block only (a held node),
    // and then a row that reaches only such blocks (a node among held ones).
    std::vector<char> isolated(L.blocks, 0);
    for (bool more = true; more;) {
      more = false;
      for (int i = 0; i < L.blocks; ++i)
        if (!isolated[i] && neighbours[i].empty()) {
          isolated[i] = 1;
          more = true;
        }
      for (auto& list : neighbours)
        list.erase(std::remove_if(list.begin(), list.end(), [&](int j) { return isolated[j] != 0; }),
                   list.end());
    }
    std::vector<int> aggregate(L.blocks, -1);
    std::vector<int> rootOf;  // each aggregate's first block
    for (int i = 0; i < L.blocks; ++i) {
      if (isolated[i] || aggregate[i] >= 0) continue;
      if (std::any_of(neighbours[i].begin(), neighbours[i].end(), [&](int j) { return aggregate[j] >= 0; }))
        continue;
      const int a = static_cast<int>(rootOf.size());
      rootOf.push_back(i);
      aggregate[i] = a;
      for (int j : neighbours[i]) aggregate[j] = a;
    }
    const std::vector<int> ofRoots = aggregate;
    for (int i = 0; i < L.blocks; ++i) {
      if (isolated[i] || aggregate[i] >= 0) continue;
      for (int j : neighbours[i])
        if (ofRoots[j] >= 0) {
          aggregate[i] = ofRoots[j];
          break;
        }
      if (aggregate[i] < 0) return false;  // cannot happen: the roots are maximal
    }
    const int count = static_cast<int>(rootOf.size());
    if (count == 0 || kRigidModes * count >= L.rows() * 4 / 5) break;  // no coarsening to speak of
    // The aggregates of the first half (by their roots) first: the next level's halves.
    std::vector<int> renumber(count);
    int next = 0, firstHalf = 0;
    for (int half = 0; half < 2; ++half)
      for (int a = 0; a < count; ++a)
        if (L.half(rootOf[a]) == half) {
          renumber[a] = next++;
          firstHalf += half == 0;
        }
    std::vector<std::vector<int>> members(count);
    for (int i = 0; i < L.blocks; ++i)
      if (aggregate[i] >= 0) members[renumber[aggregate[i]]].push_back(i);
    std::vector<std::vector<int>> coarseNeighbours(count);
    for (int i = 0; i < L.blocks; ++i)
      if (aggregate[i] >= 0)
        for (int j : neighbours[i])
          if (aggregate[j] >= 0 && aggregate[j] != aggregate[i])
            coarseNeighbours[renumber[aggregate[i]]].push_back(renumber[aggregate[j]]);
    neighbours = std::move(coarseNeighbours);

    auto coarse = std::make_unique<Level>();
    coarse->bs = kRigidModes;
    coarse->blocks = count;
    coarse->split = firstHalf;
    coarse->rigid.assign(static_cast<size_t>(count) * kRigidModes * kRigidModes, 0.0);
    // T by rows: each block's rows hold the QR factor Q of its aggregate's rigid motions.
    Csr& T = L.tentative;
    T.rows = L.rows();
    T.cols = count * kRigidModes;
    T.start.assign(T.rows + 1, 0);
    std::vector<double> q(static_cast<size_t>(T.rows) * kRigidModes, 0.0);
    for (int a = 0; a < count; ++a) {
      const int m = static_cast<int>(members[a].size()) * bs;
      if (m < kRigidModes) return false;
      Eigen::MatrixXd modes(m, kRigidModes);
      for (int k = 0; k < static_cast<int>(members[a].size()); ++k)
        for (int d = 0; d < bs; ++d)
          for (int c = 0; c < kRigidModes; ++c)
            modes(k * bs + d, c) = L.rigid[static_cast<size_t>(members[a][k] * bs + d) * kRigidModes + c];
      const Eigen::HouseholderQR<Eigen::MatrixXd> qr(modes);
      const Eigen::MatrixXd thinQ = qr.householderQ() * Eigen::MatrixXd::Identity(m, kRigidModes);
      const Eigen::MatrixXd r = qr.matrixQR().topRows(kRigidModes).triangularView<Eigen::Upper>();
      // Rank: the aggregate's nodes must not lie on one point (the meshes refuse coincident nodes).
      for (int c = 0; c < kRigidModes; ++c)
        if (!(std::abs(r(c, c)) > 1e-10 * std::abs(r(0, 0)))) return false;
      for (int k = 0; k < static_cast<int>(members[a].size()); ++k)
        for (int d = 0; d < bs; ++d)
          for (int c = 0; c < kRigidModes; ++c)
            q[static_cast<size_t>(members[a][k] * bs + d) * kRigidModes + c] = thinQ(k * bs + d, c);
      for (int i = 0; i < kRigidModes; ++i)
        for (int c = 0; c < kRigidModes; ++c)
          coarse->rigid[static_cast<size_t>(a * kRigidModes + i) * kRigidModes + c] = r(i, c);
    }
    for (int i = 0; i < L.blocks; ++i)
      for (int d = 0; d < bs; ++d) {
        const int row = bs * i + d;
        if (aggregate[i] >= 0)
          for (int c = 0; c < kRigidModes; ++c) {
            T.column.push_back(renumber[aggregate[i]] * kRigidModes + c);
            T.value.push_back(q[static_cast<size_t>(row) * kRigidModes + c]);
          }
        T.start[row + 1] = static_cast<int>(T.column.size());
      }
    // The patterns to the next level. P's rows of one block share a pattern: T's and A T's columns on
    // any of the block's rows (D^-1 mixes them).
    L.at = productPattern(L.A, T);
    Csr& P = L.P;
    P.rows = T.rows;
    P.cols = T.cols;
    P.start.assign(P.rows + 1, 0);
    L.pFromT.clear();
    L.pFromAt.assign(L.at.nonZeros(), -1);
    std::vector<int> blockColumns, where(P.cols, -1);
    for (int i = 0; i < L.blocks; ++i) {
      blockColumns.clear();
      for (int d = 0; d < bs; ++d) {
        const int row = bs * i + d;
        for (int k = T.start[row]; k < T.start[row + 1]; ++k) blockColumns.push_back(T.column[k]);
        for (int k = L.at.start[row]; k < L.at.start[row + 1]; ++k) blockColumns.push_back(L.at.column[k]);
      }
      std::sort(blockColumns.begin(), blockColumns.end());
      blockColumns.erase(std::unique(blockColumns.begin(), blockColumns.end()), blockColumns.end());
      for (int d = 0; d < bs; ++d) {
        const int row = bs * i + d;
        for (int c : blockColumns) {
          where[c] = static_cast<int>(P.column.size());
          P.column.push_back(c);
          L.pFromT.push_back(-1);
        }
        for (int k = T.start[row]; k < T.start[row + 1]; ++k) L.pFromT[where[T.column[k]]] = k;
        P.start[row + 1] = static_cast<int>(P.column.size());
      }
      // Where each entry of A T on the block's rows goes in P's first row of the block (the same
      // columns on every row of it).
      for (int d = 0; d < bs; ++d) {
        const int row = bs * i + d;
        for (int k = L.at.start[row]; k < L.at.start[row + 1]; ++k)
          L.pFromAt[k] = where[L.at.column[k]] - (P.start[bs * i + bs] - P.start[bs * i]) / bs * (bs - 1);
      }
    }
    P.value.assign(P.column.size(), 0.0);
    L.R = transposePattern(P, L.rFrom);
    L.ap = productPattern(L.A, P);
    coarse->A = productPattern(L.R, L.ap);
    coarse->allocate();
    levels_.push_back(std::move(coarse));
    for (auto& w : krylov_->where)  // the three products' right factors have T's columns
      if (static_cast<int>(w.size()) < T.cols) w.assign(T.cols, -1);
    if (!computeLevel(l)) return false;
  }
  return factorCoarsest();  // alone for a small K
}

// The smoother's layout of level l: own half first, then the other half; no diagonal blocks.
void AggregationMultigrid::layoutSmoother(int l) {
  Level& L = *levels_[l];
  const int bs = L.bs, n = L.rows();
  L.start.assign(n + 1, 0);
  L.ownEnd.assign(n, 0);
  L.column.clear();
  L.from.clear();
  L.diagonalFrom.assign(static_cast<size_t>(L.blocks) * bs * bs, -1);
  std::vector<char> crosses(n, 0);
  for (int r = 0; r < n; ++r) {
    const int i = r / bs, h = L.half(i);
    L.start[r] = static_cast<int>(L.column.size());
    for (int pass = 0; pass < 2; ++pass) {
      for (int q = L.A.start[r]; q < L.A.start[r + 1]; ++q) {
        const int c = L.A.column[q], j = c / bs;
        if (j == i) {
          if (pass == 0)
            L.diagonalFrom[static_cast<size_t>(i) * bs * bs + (r - bs * i) * bs + (c - bs * i)] = q;
          continue;
        }
        if ((L.half(j) == h) != (pass == 0)) continue;
        L.column.push_back(c);
        L.from.push_back(q);
        if (pass == 1) crosses[c] = 1;
      }
      if (pass == 0) L.ownEnd[r] = static_cast<int>(L.column.size());
    }
  }
  L.start[n] = static_cast<int>(L.column.size());
  L.value.assign(L.from.size(), 0.0);
  L.crossing.clear();
  for (int c = 0; c < n; ++c)
    if (crosses[c]) L.crossing.push_back(c);
}

// Level l's smoother from its values, and the next level's matrix (l is not the coarsest, which has no
// smoother: its LU solves it).
bool AggregationMultigrid::computeLevel(int l) {
  Level& L = *levels_[l];
  const int bs = L.bs, n = L.rows();
  for (size_t k = 0; k < L.from.size(); ++k) L.value[k] = L.A.value[L.from[k]];
  L.blockInverse.resize(static_cast<size_t>(L.blocks) * bs * bs);
  for (int i = 0; i < L.blocks; ++i) {
    Eigen::Matrix3d block = Eigen::Matrix3d::Identity();
    for (int r = 0; r < bs; ++r)
      for (int c = 0; c < bs; ++c) {
        const int q = L.diagonalFrom[static_cast<size_t>(i) * bs * bs + r * bs + c];
        block(r, c) = q >= 0 ? L.A.value[q] : 0.0;
      }
    Eigen::Matrix3d inverse;
    bool invertible = false;
    double determinant = 0.0;
    block.computeInverseAndDetWithCheck(inverse, determinant, invertible, 0.0);
    if (!invertible || !std::isfinite(determinant)) return false;
    for (int r = 0; r < bs; ++r)
      for (int c = 0; c < bs; ++c)
        L.blockInverse[static_cast<size_t>(i) * bs * bs + r * bs + c] = inverse(r, c);
  }

  // rho(D^-1 A) by power iteration from a fixed start.
  std::vector<double>& u = L.x;
  std::vector<double>& w = L.r;
  for (int k = 0; k < n; ++k) u[k] = 1.0 + 0.5 * std::sin(1.0 + k);
  double rho = 0.0;
  for (int it = 0; it < kPowerIterations; ++it) {
    const double norm = Eigen::Map<Eigen::VectorXd>(u.data(), n).norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) return false;
    for (double& x : u) x /= norm;
    multiply(l, u.data(), w.data());
    for (int i = 0; i < L.blocks; ++i) {
      const double* inverse = &L.blockInverse[static_cast<size_t>(i) * bs * bs];
      for (int r = 0; r < bs; ++r) {
        double sum = 0.0;
        for (int c = 0; c < bs; ++c) sum += inverse[r * bs + c] * w[bs * i + c];
        u[bs * i + r] = sum;
      }
    }
    rho = Eigen::Map<Eigen::VectorXd>(u.data(), n).norm();
  }
  if (!(rho > 0.0) || !std::isfinite(rho)) return false;
  const double omega = 4.0 / (3.0 * rho);

  Level& C = *levels_[l + 1];
  // A T, then P = T - omega D^-1 A T, by the fine level's halves.
  threads_->run([&](int half) {
    productValues(L.A, L.tentative, L.at, bs * L.firstBlock(half), bs * L.endBlock(half),
                  krylov_->where[half]);
  });
  threads_->run([&](int half) {
    for (int i = L.firstBlock(half); i < L.endBlock(half); ++i) {
      const double* inverse = &L.blockInverse[static_cast<size_t>(i) * bs * bs];
      const int width = (L.P.start[bs * i + bs] - L.P.start[bs * i]) / bs;
      for (int d = 0; d < bs; ++d) {
        const int row = bs * i + d;
        for (int k = L.P.start[row]; k < L.P.start[row + 1]; ++k) {
          const int t = L.pFromT[k];
          L.P.value[k] = t >= 0 ? L.tentative.value[t] : 0.0;
        }
        for (int e = 0; e < bs; ++e) {
          const double scale = omega * inverse[d * bs + e];
          for (int k = L.at.start[bs * i + e]; k < L.at.start[bs * i + e + 1]; ++k)
            L.P.value[L.pFromAt[k] + d * width] -= scale * L.at.value[k];
        }
      }
    }
  });
  for (size_t k = 0; k < L.rFrom.size(); ++k) L.R.value[k] = L.P.value[L.rFrom[k]];
  threads_->run([&](int half) {
    productValues(L.A, L.P, L.ap, bs * L.firstBlock(half), bs * L.endBlock(half), krylov_->where[half]);
  });
  threads_->run([&](int half) {
    productValues(L.R, L.ap, C.A, C.bs * C.firstBlock(half), C.bs * C.endBlock(half), krylov_->where[half]);
  });
  return allFinite(C.A.value);
}

bool AggregationMultigrid::factorCoarsest() {
  const Level& L = *levels_.back();  // its values are set; it needs no smoother
  Coarsest& c = *coarsest_;
  c.A = Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor, int>>(
      L.A.rows, L.A.cols, L.A.nonZeros(), L.A.start.data(), L.A.column.data(), L.A.value.data());
  if (!c.analysed) {
    c.lu.analyzePattern(c.A);
    c.analysed = true;
  }
  c.lu.factorize(c.A);
  return c.lu.info() == Eigen::Success;
}

void AggregationMultigrid::multiply(int l, const double* x, double* y) {
  const Level& L = *levels_[l];
  rowsTimes(*threads_, L.A, L.bs * L.split, x, y, false);
}

namespace {
template <int BS>
void sweepBlocks(const std::vector<int>& start, const std::vector<int>& ownEnd,
                 const std::vector<int>& column, const std::vector<double>& value,
                 const std::vector<double>& blockInverse, const double* before, double* x, const double* b,
                 int first, int end, bool forward) {
  const int count = end - first;
  for (int k = 0; k < count; ++k) {
    const int i = forward ? first + k : end - 1 - k;
    double sum[BS];
    for (int d = 0; d < BS; ++d) {
      const int r = BS * i + d;
      double s = b[r];
      for (int q = start[r]; q < ownEnd[r]; ++q) s -= value[q] * x[column[q]];
      for (int q = ownEnd[r]; q < start[r + 1]; ++q) s -= value[q] * before[column[q]];
      sum[d] = s;
    }
    const double* inverse = &blockInverse[static_cast<size_t>(i) * BS * BS];
    for (int d = 0; d < BS; ++d) {
      double y = 0.0;
      for (int c = 0; c < BS; ++c) y += inverse[d * BS + c] * sum[c];
      x[BS * i + d] = y;
    }
  }
}
}  // namespace

void AggregationMultigrid::smooth(int l, double* x, const double* b, bool forward) {
  Level& L = *levels_[l];
  for (int c : L.crossing) L.before[c] = x[c];
  threads_->run([&](int half) {
    const int first = L.firstBlock(half), end = L.endBlock(half);
    if (L.bs == 2)
      sweepBlocks<2>(L.start, L.ownEnd, L.column, L.value, L.blockInverse, L.before.data(), x, b, first, end,
                     forward);
    else
      sweepBlocks<3>(L.start, L.ownEnd, L.column, L.value, L.blockInverse, L.before.data(), x, b, first, end,
                     forward);
  });
}

void AggregationMultigrid::cycle(int l, double* x, const double* b) {
  Level& L = *levels_[l];
  const int n = L.rows();
  if (l + 1 == static_cast<int>(levels_.size())) {
    Coarsest& c = *coarsest_;
    c.x = c.lu.solve(Eigen::Map<const Eigen::VectorXd>(b, n));
    std::copy(c.x.data(), c.x.data() + n, x);
    return;
  }
  std::fill(x, x + n, 0.0);
  for (int s = 0; s < kSweeps; ++s) smooth(l, x, b, true);
  Level& C = *levels_[l + 1];
  multiply(l, x, L.r.data());
  for (int k = 0; k < n; ++k) L.r[k] = b[k] - L.r[k];
  rowsTimes(*threads_, L.R, C.bs * C.split, L.r.data(), C.b.data(), false);
  cycle(l + 1, C.x.data(), C.b.data());
  rowsTimes(*threads_, L.P, L.bs * L.split, C.x.data(), x, true);
  for (int s = 0; s < kSweeps; ++s) smooth(l, x, b, false);
}

bool AggregationMultigrid::solve(double* b, double relTol, int maxIterations) {
  const int nodes = n_ / 2;
  for (int i = 0; i < nodes; ++i) {
    rhs_[2 * newOfNode_[i]] = b[2 * i];
    rhs_[2 * newOfNode_[i] + 1] = b[2 * i + 1];
  }
  const Gmres::Outcome outcome = krylov_->gmres.solve(
      n_, rhs_.data(), solution_.data(), relTol, maxIterations,
      [this](const double* in, double* out) { multiply(0, in, out); },
      [this](const double* in, double* out) { cycle(0, out, in); });
  lastIterations_ = outcome.iterations;
  for (int i = 0; i < nodes; ++i) {
    b[2 * i] = solution_[2 * newOfNode_[i]];
    b[2 * i + 1] = solution_[2 * newOfNode_[i] + 1];
  }
  return outcome.converged;
}

}  // namespace rheo
