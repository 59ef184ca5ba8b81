// The shared voxel grid.

#include "voxel_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "radix_sort.h"

namespace slipnav::perception::internal {

PlaneFit FitPlane(const Moments& m) {
  PlaneFit f;
  if (m.n < 3.0) return f;
  f.centroid = m.Mean();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(m.Scatter());
  f.lambda = es.eigenvalues().cwiseMax(0.0);
  f.eigvec = es.eigenvectors();
  Eigen::Vector3d n = f.eigvec.col(0);
  if (n.z() < 0.0 || (n.z() == 0.0 && (n.x() < 0.0 || (n.x() == 0.0 && n.y() < 0.0)))) n = -n;
  f.n = n.normalized();
  f.d = -f.n.dot(f.centroid);
  // Not on a line: the middle eigenvalue is a real spread.
  f.valid = f.lambda(1) > 1e-10 * std::max(1.0, f.lambda(2)) && std::isfinite(f.d);
  return f;
}

namespace {

// A kept point by its voxel's dense key (ix·ny + iy)·nz + iz over the cloud's extent, which has as
// few bits as the extent needs (three radix passes for a 200 m field, where a fixed 21 bits an axis
// took five). The point is carried along so that accumulation reads sequentially.
struct Entry {
  std::uint64_t key;
  std::int32_t point;
  float x, y, z;
};

struct Keys {
  Eigen::Vector3d origin;
  double inv;
  std::uint64_t nx, ny, nz;
  int bits;
  std::uint64_t Ix(const Eigen::Vector3f& q) const { return static_cast<std::uint64_t>((q.cast<double>() - origin).x() * inv); }
  std::uint64_t Key(const Eigen::Vector3f& q) const {
    const Eigen::Vector3d p = q.cast<double>() - origin;
    const auto ix = static_cast<std::uint64_t>(p.x() * inv), iy = static_cast<std::uint64_t>(p.y() * inv),
               iz = static_cast<std::uint64_t>(p.z() * inv);
    return (ix * ny + iy) * nz + iz;
  }
};

// Below this many points a cloud's voxels are sorted on one thread: the parts would not pay for
// the threads' hand-off.
constexpr std::size_t kMinPointsOnThreads = 20000;

// How many contiguous runs a cloud's n points are cut into, a thread each: one below
// kMinPointsOnThreads.
std::size_t InputRuns(std::size_t n, int threads) {
  return n >= kMinPointsOnThreads ? static_cast<std::size_t>(ThreadCount(threads)) : 1;
}

// Calls fn(p, begin, end) for each run p of the n points, [begin, end), each on a thread.
template <class Fn>
void ForEachInputRun(std::size_t n, std::size_t runs, Fn&& fn) {
  ParallelFor(static_cast<std::int64_t>(runs), static_cast<int>(runs), [&](std::int64_t p, int) {
    const auto q = static_cast<std::size_t>(p);
    fn(q, n / runs * q + std::min(q, n % runs), n / runs * (q + 1) + std::min(q + 1, n % runs));
  });
}

// The kept points' indices slab by slab (runs of whole x rows of voxels, each of `slab_points` or
// fewer unless one row holds more), each slab's in the input's order; `first[s]` where slab s starts
// in `order`. One slab: `order` left empty. On `threads` threads, each counting and then placing a
// run of the input: a run's points of a slab go after those of the runs before it, so the order
// is the input's for any thread count.
void PointsBySlab(const std::vector<Eigen::Vector3f>& pts, const BigVector<char>& keep, const Keys& k,
                  std::size_t slab_points, int threads, BigVector<std::int32_t>* order, std::vector<std::size_t>* first) {
  const std::size_t n = pts.size();
  const std::size_t parts = InputRuns(n, threads);
  std::vector<std::vector<std::uint32_t>> per_row(parts, std::vector<std::uint32_t>(k.nx, 0));
  ForEachInputRun(n, parts, [&](std::size_t p, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
      if (keep[i]) ++per_row[p][k.Ix(pts[i])];
  });
  std::vector<std::int32_t> slab_of_row(k.nx, 0);
  std::vector<std::size_t> count{0};
  for (std::size_t r = 0; r < k.nx; ++r) {
    std::size_t in_row = 0;
    for (const auto& rows : per_row) in_row += rows[r];
    if (count.back() > 0 && count.back() + in_row > slab_points) count.push_back(0);
    slab_of_row[r] = static_cast<std::int32_t>(count.size() - 1);
    count.back() += in_row;
  }
  const std::size_t slabs = count.size();
  first->assign(slabs + 1, 0);
  if (slabs < 2) return;
  for (std::size_t s = 0; s < slabs; ++s) (*first)[s + 1] = (*first)[s] + count[s];
  // Where run p places its next point of slab s: after slab s's points of the runs before it.
  std::vector<std::vector<std::size_t>> next(parts, std::vector<std::size_t>(slabs, 0));
  for (std::size_t p = 0; p < parts; ++p)
    for (std::size_t r = 0; r < k.nx; ++r) next[p][slab_of_row[r]] += per_row[p][r];
  for (std::size_t s = 0; s < slabs; ++s) {
    std::size_t at = (*first)[s];
    for (std::size_t p = 0; p < parts; ++p) std::swap(at, next[p][s]), at += next[p][s];
  }
  order->resize((*first)[slabs]);
  ForEachInputRun(n, parts, [&](std::size_t p, std::size_t begin, std::size_t end) {
    std::vector<std::size_t>& at = next[p];
    for (std::size_t i = begin; i < end; ++i)
      if (keep[i]) (*order)[at[slab_of_row[k.Ix(pts[i])]]++] = static_cast<std::int32_t>(i);
  });
}

// The voxels of the n sorted entries at `a`, written to the grid's arrays from index `at` on (they
// hold room for them), their moments accumulated in the entries' order. Each voxel's moments are
// summed in doubles about its centre and stored once it is complete. Returns the index after the
// last voxel written.
std::size_t Accumulate(const Entry* a, std::size_t n, const std::vector<float>& mu_s, bool with_mu, const Keys& k,
                       std::size_t at, VoxelGrid* g) {
  std::uint64_t last = ~0ull;
  Moments m;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::size_t v = at;  // the voxel being summed is v − 1
  const auto store = [&] {
    if (last == ~0ull) return;
    g->voxel_moments[v - 1] = VoxelMoments::Of(m);
    if (with_mu) g->mu_sum[v - 1] = static_cast<float>(m.mu_sum);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Entry& e = a[i];
    if (e.key != last) {
      store();
      g->ijk[v] = Eigen::Vector3i(static_cast<int>(e.key / k.nz / k.ny), static_cast<int>(e.key / k.nz % k.ny),
                                  static_cast<int>(e.key % k.nz));
      centre = g->Centre(v);
      ++v;
      m = Moments{};
      last = e.key;
    }
    m.AddPoint(Eigen::Vector3d(e.x, e.y, e.z) - g->origin - centre);
    if (with_mu) m.mu_sum += mu_s[e.point];
    g->point_voxel[e.point] = static_cast<std::int32_t>(v - 1);
  }
  store();
  return v;
}

// Room for `count` voxels in the grid's arrays.
void SizeVoxels(std::size_t count, bool with_mu, VoxelGrid* g) {
  g->ijk.resize(count);
  g->voxel_moments.resize(count);
  if (with_mu) g->mu_sum.resize(count);
}

// The distinct keys of a sorted array.
template <class V, class Key>
std::size_t DistinctKeys(const V& a, Key key) {
  std::size_t distinct = 0;
  for (std::size_t i = 0; i < a.size(); ++i) distinct += i == 0 || key(a[i]) != key(a[i - 1]);
  return distinct;
}

// A cloud of one slab on `threads` threads: cut into as many parts of whole x rows, each part's
// points sorted on a thread, the voxels counted, then each part's voxels accumulated on a thread
// into its place in x order — the grid of one slab, bit for bit (each voxel's points are summed
// in the input's order either way). The arrays are allocated here, on the calling thread, where a
// stream's kept blocks are lent.
void SortedVoxelsOnThreads(const std::vector<Eigen::Vector3f>& pts, const BigVector<char>& keep, std::size_t kept,
                           const std::vector<float>& mu_s, const Keys& k, int threads, VoxelGrid* g) {
  const bool with_mu = mu_s.size() == pts.size() && !mu_s.empty();
  BigVector<std::int32_t> order;
  std::vector<std::size_t> first;
  const auto n_threads = static_cast<std::size_t>(threads);
  PointsBySlab(pts, keep, k, std::max<std::size_t>(1, (kept + n_threads - 1) / n_threads), threads, &order, &first);
  if (first.size() < 3) {  // one x row holds them all: one part
    order.resize(kept);
    for (std::size_t i = 0, j = 0; i < pts.size(); ++i)
      if (keep[i]) order[j++] = static_cast<std::int32_t>(i);
    first = {0, kept};
  }
  const std::size_t parts = first.size() - 1;
  BigBuffer<Entry> entries(kept), scratch(kept);
  std::vector<std::size_t> voxels(parts + 1, 0);
  ParallelFor(static_cast<std::int64_t>(parts), threads, [&](std::int64_t p, int) {
    Entry* a = entries.data() + first[p];
    const std::size_t n = first[p + 1] - first[p];
    for (std::size_t j = 0; j < n; ++j) {
      const auto i = static_cast<std::size_t>(order[first[p] + j]);
      a[j] = {k.Key(pts[i]), static_cast<std::int32_t>(i), pts[i].x(), pts[i].y(), pts[i].z()};
    }
    if (RadixSortBetween(a, scratch.data() + first[p], n, 0, k.bits, [](const Entry& e) { return e.key; }))
      std::copy(scratch.data() + first[p], scratch.data() + first[p + 1], a);
    for (std::size_t j = 0; j < n; ++j) voxels[p + 1] += j == 0 || a[j].key != a[j - 1].key;
  });
  for (std::size_t p = 0; p < parts; ++p) voxels[p + 1] += voxels[p];
  SizeVoxels(voxels[parts], with_mu, g);
  ParallelFor(static_cast<std::int64_t>(parts), threads, [&](std::int64_t p, int) {
    Accumulate(entries.data() + first[p], first[p + 1] - first[p], mu_s, with_mu, k, voxels[p], g);
  });
}

// The voxels and their moments, in (ix, iy, iz) order: the kept points sorted by key (radix_sort.h;
// accumulating in the scan order of a LiDAR instead misses the cache on every point), slab by slab
// for a large cloud, each slab sorted twice (once for its keys alone, to count the voxels the grid
// must hold, once for its entries) so that the grid's arrays are allocated once at their size.
void SortedVoxels(const std::vector<Eigen::Vector3f>& pts, const BigVector<char>& keep, const std::vector<float>& mu_s,
                  const Keys& k, std::size_t slab_points, int threads, VoxelGrid* g) {
  if (threads > 1 && pts.size() >= kMinPointsOnThreads) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) kept += keep[i] != 0;
    if (kept <= slab_points) {  // one slab
      SortedVoxelsOnThreads(pts, keep, kept, mu_s, k, threads, g);
      return;
    }
  }
  const bool with_mu = mu_s.size() == pts.size() && !mu_s.empty();
  BigVector<std::int32_t> order;
  std::vector<std::size_t> first;
  PointsBySlab(pts, keep, k, slab_points, threads, &order, &first);
  const std::size_t slabs = first.size() - 1;
  const auto fill = [&](std::size_t s, BigVector<Entry>* a) {
    a->clear();
    const auto add = [&](std::size_t i) { a->push_back({k.Key(pts[i]), static_cast<std::int32_t>(i), pts[i].x(), pts[i].y(), pts[i].z()}); };
    if (slabs == 1) {
      a->reserve(pts.size());
      for (std::size_t i = 0; i < pts.size(); ++i)
        if (keep[i]) add(i);
    } else {
      a->reserve(first[s + 1] - first[s]);
      for (std::size_t j = first[s]; j < first[s + 1]; ++j) add(static_cast<std::size_t>(order[j]));
    }
    RadixSort(a, 0, k.bits, [](const Entry& e) { return e.key; });
  };
  BigVector<Entry> a;
  std::size_t unique = 0;
  if (slabs == 1) {
    fill(0, &a);
    unique = DistinctKeys(a, [](const Entry& e) { return e.key; });
  } else {
    BigVector<std::uint64_t> keys;
    for (std::size_t s = 0; s < slabs; ++s) {
      keys.clear();
      keys.reserve(first[s + 1] - first[s]);
      for (std::size_t j = first[s]; j < first[s + 1]; ++j) keys.push_back(k.Key(pts[static_cast<std::size_t>(order[j])]));
      const auto itself = [](std::uint64_t key) { return key; };
      RadixSort(&keys, 0, k.bits, itself);
      unique += DistinctKeys(keys, itself);
    }
  }
  SizeVoxels(unique, with_mu, g);
  std::size_t at = 0;
  for (std::size_t s = 0; s < slabs; ++s) {
    if (slabs > 1) fill(s, &a);
    at = Accumulate(a.data(), a.size(), mu_s, with_mu, k, at, g);
  }
}

}  // namespace

void BuildVoxelGrid(const std::vector<Eigen::Vector3f>& pts, const BigVector<char>& keep,
                    const std::vector<float>& mu_s, double voxel_m, VoxelGrid* g, std::size_t slab_points, int threads) {
  g->size = voxel_m;
  // The kept points' box, from each run's on threads (a minimum is the same in any order).
  const std::size_t parts = InputRuns(pts.size(), threads);
  std::vector<Eigen::Vector3f> part_lo(parts, Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity()));
  std::vector<Eigen::Vector3f> part_hi(parts, -part_lo.front());
  ForEachInputRun(pts.size(), parts, [&](std::size_t p, std::size_t begin, std::size_t end) {
    Eigen::Vector3f l = part_lo[p], h = part_hi[p];
    for (std::size_t i = begin; i < end; ++i)
      if (keep[i]) {
        l = l.cwiseMin(pts[i]);
        h = h.cwiseMax(pts[i]);
      }
    part_lo[p] = l;
    part_hi[p] = h;
  });
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t p = 0; p < parts; ++p) {
    lo = lo.cwiseMin(part_lo[p].cast<double>());
    hi = hi.cwiseMax(part_hi[p].cast<double>());
  }
  g->origin = lo - Eigen::Vector3d::Constant(voxel_m);
  const Eigen::Vector3d cells = (hi - g->origin) / voxel_m;
  if ((cells.array() > kMaxCells - 2).any())
    throw std::invalid_argument("the cloud spans " + std::to_string((hi - lo).maxCoeff()) + " m: more than 2^21 voxels of " +
                                std::to_string(voxel_m) + " m along an axis (crop it, or use larger voxels)");
  g->point_voxel.assign(pts.size(), -1);
  g->ijk.clear();
  g->voxel_moments.clear();
  g->mu_sum.clear();
  Keys k{g->origin, 1.0 / voxel_m, static_cast<std::uint64_t>(cells.x()) + 2, static_cast<std::uint64_t>(cells.y()) + 2,
         static_cast<std::uint64_t>(cells.z()) + 2, 1};
  while (k.bits < 64 && (std::uint64_t{1} << k.bits) < k.nx * k.ny * k.nz) ++k.bits;
  SortedVoxels(pts, keep, mu_s, k, slab_points, ThreadCount(threads), g);
  // The columns: runs of voxels with the same (ix, iy), in (ix, iy) order.
  const std::size_t nv = g->ijk.size();
  BigVector<Eigen::Vector2i> col_xy;
  g->column_first.clear();
  for (std::size_t v = 0; v < nv; ++v)
    if (v == 0 || g->ijk[v].x() != g->ijk[v - 1].x() || g->ijk[v].y() != g->ijk[v - 1].y()) {
      col_xy.emplace_back(g->ijk[v].x(), g->ijk[v].y());
      g->column_first.push_back(static_cast<std::int32_t>(v));
    }
  g->column_first.push_back(static_cast<std::int32_t>(nv));
  g->columns.Build(col_xy);
}

void ColumnIndex::Build(const BigVector<Eigen::Vector2i>& xy) {
  ys_.resize(xy.size());
  row_start_.clear();
  if (xy.empty()) return;
  x0_ = xy.front().x();
  const int x1 = xy.back().x();
  row_start_.assign(static_cast<std::size_t>(x1 - x0_) + 2, 0);
  for (std::size_t i = 0; i < xy.size(); ++i) {
    ys_[i] = xy[i].y();
    ++row_start_[static_cast<std::size_t>(xy[i].x() - x0_) + 1];
  }
  for (std::size_t r = 1; r < row_start_.size(); ++r) row_start_[r] += row_start_[r - 1];
}

namespace {

// The neighbour lists of the voxels of columns [k_begin, k_end) — whole rows — appended to `nb`;
// each voxel's end in it goes to end[v]. With `stop`, its voxels are counted row by row, and the
// rows left are skipped once the count (of every part) is above stop->most: false then.
bool NeighboursOfRows(const VoxelGrid& g, int r, int r2, std::size_t k_begin, std::size_t k_end,
                      BigVector<std::int32_t>* nb, std::int32_t* end, SparseStop* stop) {
  // The columns of a row (one ix) are contiguous, sorted by iy.
  const ColumnIndex& column = g.columns;
  const BigVector<std::int32_t>& col_first = g.column_first;
  // Row by row, the columns of the disc around each column: for each dx, a cursor into row x + dx
  // that only moves forward as iy grows (no lookup per neighbour column). Neighbours come out by
  // dx, then dy, then iz — the order every later sum over a neighbourhood sees.
  const int span = 2 * r + 1;
  std::vector<std::int32_t> cursor(span), row_end(span);
  struct Near {
    std::int32_t column;
    int d2xy;
    std::int32_t from;  // its first voxel not below the current voxel's iz − r (columns are sorted by iz)
  };
  std::vector<Near> near;
  for (std::size_t k0 = k_begin; k0 < k_end;) {
    if (stop && stop->count.load(std::memory_order_relaxed) > stop->most) return false;
    std::size_t counted = 0;
    const int x = g.ijk[col_first[k0]].x();
    std::int32_t rb, re;
    column.Row(x, &rb, &re);
    for (int dx = -r; dx <= r; ++dx) column.Row(x + dx, &cursor[dx + r], &row_end[dx + r]);
    for (std::int32_t k = rb; k < re; ++k) {
      const int y = column.y(k);
      near.clear();
      for (int dx = -r; dx <= r; ++dx) {
        std::int32_t& c = cursor[dx + r];
        const std::int32_t e = row_end[dx + r];
        while (c < e && column.y(c) < y - r) ++c;
        for (std::int32_t m = c; m < e && column.y(m) <= y + r; ++m) {
          const int dy = column.y(m) - y;
          if (dx * dx + dy * dy <= r2) near.push_back({m, dx * dx + dy * dy, col_first[m]});
        }
      }
      for (std::int32_t v = col_first[k]; v < col_first[k + 1]; ++v) {
        const std::size_t listed = nb->size();
        const int z = g.ijk[v].z();
        for (Near& o : near) {
          const std::int32_t last = col_first[o.column + 1];
          while (o.from < last && g.ijk[o.from].z() < z - r) ++o.from;  // v's iz only grows
          for (std::int32_t u = o.from; u < last; ++u) {
            const int dz = g.ijk[u].z() - z;
            if (dz > r) break;
            if (u == v || o.d2xy + dz * dz > r2) continue;
            nb->push_back(u);
          }
        }
        end[v] = static_cast<std::int32_t>(nb->size());
        if (stop)
          counted += IsOutlierVoxel(static_cast<std::int64_t>(nb->size() - listed), g.Points(v), stop->min_neighbours,
                                    stop->min_points);
      }
    }
    if (counted > 0) stop->count.fetch_add(counted, std::memory_order_relaxed);
    k0 = static_cast<std::size_t>(re);
  }
  return true;
}

}  // namespace

bool BuildNeighbours(double radius_m, int threads, VoxelGrid* g, SparseStop* stop) {
  // Offsets (dx, dy, dz) in cells with dx² + dy² + dz² ≤ (radius / size)²: integers, so the bound
  // is its floor, and no offset beyond r = ⌊√r2⌋ along an axis is within it.
  const int r2 = NeighbourhoodCells2(radius_m, g->size);
  int r = 0;
  while ((r + 1) * (r + 1) <= r2) ++r;
  const std::size_t n = g->Size();
  const std::size_t ncols = g->Columns();
  g->nb_start.assign(n + 1, 0);
  g->nb.clear();
  // Parts of whole rows, about equal in voxels, one a thread: the first into the grid's lists, the
  // others into lists of their own appended after it (so that the lists are the same for any
  // thread count, and the copies held at once are the other parts' only).
  const int used = n < 8192 ? 1 : ThreadCount(threads);
  const auto parts = static_cast<std::size_t>(used);
  std::vector<std::size_t> part_column(parts + 1, ncols);
  part_column[0] = 0;
  for (std::size_t p = 1, k = 0; p < parts; ++p) {
    const std::size_t want = n * p / parts;  // the first voxel of part p, about
    while (k < ncols && static_cast<std::size_t>(g->column_first[k]) < want) ++k;
    while (k > 0 && k < ncols && g->ijk[g->column_first[k]].x() == g->ijk[g->column_first[k - 1]].x()) ++k;
    part_column[p] = std::max(k, part_column[p - 1]);
  }
  std::int32_t* end = g->nb_start.data() + 1;
  g->nb.reserve(n * 24);
  std::vector<BigVector<std::int32_t>> lists(parts);
  ParallelFor(static_cast<std::int64_t>(parts), used, [&](std::int64_t p, int) {
    const std::size_t k0 = part_column[p], k1 = part_column[p + 1];
    if (k0 == k1) return;
    BigVector<std::int32_t>* out = p == 0 ? &g->nb : &lists[p];
    if (p > 0) out->reserve(static_cast<std::size_t>(g->column_first[k1] - g->column_first[k0]) * 24);
    NeighboursOfRows(*g, r, r2, k0, k1, out, end, stop);
  });
  if (stop && stop->count.load() > stop->most) return false;
  for (std::size_t p = 1; p < parts; ++p) {
    const std::size_t k0 = part_column[p], k1 = part_column[p + 1];
    if (k0 == k1) continue;
    const auto base = static_cast<std::int32_t>(g->nb.size());
    for (std::int32_t v = g->column_first[k0]; v < g->column_first[k1]; ++v) end[v] += base;
    g->nb.insert(g->nb.end(), lists[p].begin(), lists[p].end());
    BigVector<std::int32_t>().swap(lists[p]);
  }
  return true;
}

}  // namespace slipnav::perception::internal
