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

void BuildVoxelGrid(const std::vector<Eigen::Vector3f>& pts, const BigVector<char>& keep,
                    const std::vector<float>& mu_s, double voxel_m, VoxelGrid* g) {
  g->size = voxel_m;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!keep[i]) continue;
    const Eigen::Vector3d p = pts[i].cast<double>();
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  g->origin = lo - Eigen::Vector3d::Constant(voxel_m);
  const Eigen::Vector3d cells = (hi - g->origin) / voxel_m;
  if ((cells.array() > kMaxCells - 2).any())
    throw std::invalid_argument("the cloud spans " + std::to_string((hi - lo).maxCoeff()) + " m: more than 2^21 voxels of " +
                                std::to_string(voxel_m) + " m along an axis (crop it, or use larger voxels)");
  const bool with_mu = mu_s.size() == pts.size() && !mu_s.empty();
  g->point_voxel.assign(pts.size(), -1);
  g->ijk.clear();
  g->moments.clear();
  // Keys of the kept points, sorted (radix_sort.h): the voxels then come out in (ix, iy, iz) order
  // — a column's voxels contiguous, neighbours near each other in memory — and their moments
  // accumulate sequentially. (Accumulating in the scan order of a LiDAR instead misses the cache on
  // every point.) The key is dense, (ix·ny + iy)·nz + iz over the cloud's extent, so that it has
  // as few bits as the extent needs: three passes for a 200 m field, where a fixed 21 bits an axis
  // took five.
  const double inv = 1.0 / voxel_m;
  const std::uint64_t ny = static_cast<std::uint64_t>(cells.y()) + 2, nz = static_cast<std::uint64_t>(cells.z()) + 2;
  const std::uint64_t nx = static_cast<std::uint64_t>(cells.x()) + 2;
  int key_bits = 1;
  while (key_bits < 64 && (std::uint64_t{1} << key_bits) < nx * ny * nz) ++key_bits;
  struct Entry {
    std::uint64_t first;   // voxel key
    std::int32_t second;   // point index
    float x, y, z;         // the point, carried along so that accumulation reads sequentially
  };
  BigVector<Entry> a;
  a.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!keep[i]) continue;
    const Eigen::Vector3d p = pts[i].cast<double>() - g->origin;
    const auto ix = static_cast<std::uint64_t>(p.x() * inv), iy = static_cast<std::uint64_t>(p.y() * inv),
               iz = static_cast<std::uint64_t>(p.z() * inv);
    a.push_back({(ix * ny + iy) * nz + iz, static_cast<std::int32_t>(i), pts[i].x(), pts[i].y(), pts[i].z()});
  }
  RadixSort(&a, 0, key_bits, [](const Entry& e) { return e.first; });
  std::size_t unique = 0;
  for (std::size_t k = 0; k < a.size(); ++k) unique += k == 0 || a[k].first != a[k - 1].first;
  g->ijk.reserve(unique);
  g->moments.reserve(unique);
  std::uint64_t last = ~0ull;
  for (const Entry& e : a) {
    const std::uint64_t key = e.first;
    const std::int32_t i = e.second;
    if (key != last) {
      g->ijk.emplace_back(static_cast<int>(key / nz / ny), static_cast<int>(key / nz % ny), static_cast<int>(key % nz));
      g->moments.emplace_back();
      last = key;
    }
    const Eigen::Vector3d p = Eigen::Vector3d(e.x, e.y, e.z) - g->origin;
    Moments& m = g->moments.back();
    m.n += 1.0;
    m.s += p;
    m.ss.noalias() += p * p.transpose();
    if (with_mu) {
      m.mu_sum += mu_s[i];
      m.mu_n += 1.0;
    }
    g->point_voxel[i] = static_cast<std::int32_t>(g->ijk.size() - 1);
  }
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

void BuildNeighbours(double radius_m, VoxelGrid* g) {
  const int r = static_cast<int>(std::ceil(radius_m / g->size - 1e-9));
  const double r2 = (radius_m / g->size) * (radius_m / g->size) + 1e-9;
  const std::size_t n = g->Size();
  // The columns of a row (one ix) are contiguous, sorted by iy.
  const ColumnIndex& column = g->columns;
  const BigVector<std::int32_t>& col_first = g->column_first;
  const std::size_t ncols = g->Columns();
  g->nb_start.assign(n + 1, 0);
  g->nb.clear();
  g->nb.reserve(n * 24);
  // Row by row, the columns of the disc around each column: for each dx, a cursor into row x + dx
  // that only moves forward as iy grows (no lookup per neighbour column). Neighbours come out by
  // dx, then dy, then iz — the order every later sum over a neighbourhood sees.
  const int span = 2 * r + 1;
  std::vector<std::int32_t> cursor(span), row_end(span);
  struct Near {
    std::int32_t column;
    int d2xy;
  };
  std::vector<Near> near;
  for (std::size_t k0 = 0; k0 < ncols;) {
    const int x = g->ijk[col_first[k0]].x();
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
          if (dx * dx + dy * dy <= r2) near.push_back({m, dx * dx + dy * dy});
        }
      }
      for (std::int32_t v = col_first[k]; v < col_first[k + 1]; ++v) {
        const int z = g->ijk[v].z();
        for (const Near& o : near)
          for (std::int32_t u = col_first[o.column]; u < col_first[o.column + 1]; ++u) {
            const int dz = g->ijk[u].z() - z;
            if (dz > r) break;
            if (u == v || o.d2xy + dz * dz > r2) continue;
            g->nb.push_back(u);
          }
        g->nb_start[v + 1] = static_cast<std::int32_t>(g->nb.size());
      }
    }
    k0 = static_cast<std::size_t>(re);
  }
}

}  // namespace slipnav::perception::internal
