#pragma once
// The voxel grid that every stage shares: per-voxel point moments, sorted by (ix, iy, iz), the
// column table that finds a voxel, and the neighbour lists (voxels within the neighbour radius),
// searched once.

#include <algorithm>
#include <atomic>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "big_vector.h"
#include "slipnav/common/parallel.h"

namespace slipnav::perception::internal {

/// Calls fn(begin, end) for the blocks of 4096 voxels that cover [0, n), on `threads` threads (0:
/// one per core): what a block needs of its own (a scratch vector) it makes once.
template <class Fn>
void ForEachVoxelBlock(std::size_t n, int threads, Fn&& fn) {
  constexpr std::int64_t kBlock = 4096;
  const auto count = static_cast<std::int64_t>(n);
  const std::int64_t blocks = (count + kBlock - 1) / kBlock;
  const int used = blocks < 2 ? 1 : ThreadCount(threads);
  ParallelFor(blocks, used, [&](std::int64_t b, int) {
    fn(static_cast<std::int32_t>(b * kBlock), static_cast<std::int32_t>(std::min(count, (b + 1) * kBlock)));
  });
}

/// Calls fn(v) for every voxel v in [0, n) on `threads` threads (0: one per core), in blocks of
/// 4096 so that a thread's voxels are neighbours in memory. fn must write only v's own slots: the
/// results are then the same for any thread count.
template <class Fn>
void ForEachVoxel(std::size_t n, int threads, Fn&& fn) {
  ForEachVoxelBlock(n, threads, [&](std::int32_t begin, std::int32_t end) {
    for (std::int32_t v = begin; v < end; ++v) fn(v);
  });
}

/// Calls fn(i) for every input point i in [0, n) the same way, in blocks of 4096 on `threads`
/// threads; fn must write only point i's own slots.
template <class Fn>
void ForEachPoint(std::size_t n, int threads, Fn&& fn) {
  ForEachVoxel(n, threads, std::forward<Fn>(fn));
}

/// Point moments: count, Σp, Σppᵀ (in grid coordinates, relative to the grid origin; its six
/// distinct entries), and the friction field's sum where the cloud has one. What regions and
/// neighbourhoods sum; the grid keeps each voxel's as VoxelMoments.
struct Moments {
  double n{0.0};
  Eigen::Vector3d s{Eigen::Vector3d::Zero()};
  std::array<double, 6> ss{};  ///< Σppᵀ: xx, xy, xz, yy, yz, zz
  double mu_sum{0.0}, mu_n{0.0};
  void AddPoint(const Eigen::Vector3d& p) {
    n += 1.0;
    s += p;
    ss[0] += p.x() * p.x();
    ss[1] += p.x() * p.y();
    ss[2] += p.x() * p.z();
    ss[3] += p.y() * p.y();
    ss[4] += p.y() * p.z();
    ss[5] += p.z() * p.z();
  }
  void Add(const Moments& o) {
    n += o.n;
    s += o.s;
    for (int k = 0; k < 6; ++k) ss[k] += o.ss[k];
    mu_sum += o.mu_sum;
    mu_n += o.mu_n;
  }
  /// The moments of the same points moved by c (Σp → Σp + n c, Σppᵀ → Σppᵀ + c Σpᵀ + Σp cᵀ + n c cᵀ).
  void Translate(const Eigen::Vector3d& c) {
    ss[0] += 2.0 * c.x() * s.x() + n * c.x() * c.x();
    ss[1] += c.x() * s.y() + s.x() * c.y() + n * c.x() * c.y();
    ss[2] += c.x() * s.z() + s.x() * c.z() + n * c.x() * c.z();
    ss[3] += 2.0 * c.y() * s.y() + n * c.y() * c.y();
    ss[4] += c.y() * s.z() + s.y() * c.z() + n * c.y() * c.z();
    ss[5] += 2.0 * c.z() * s.z() + n * c.z() * c.z();
    s += n * c;
  }
  Eigen::Vector3d Mean() const { return s / n; }
  Eigen::Matrix3d SecondMoment() const {  ///< Σppᵀ
    Eigen::Matrix3d m;
    m << ss[0], ss[1], ss[2], ss[1], ss[3], ss[4], ss[2], ss[4], ss[5];
    return m;
  }
  Eigen::Matrix3d Scatter() const { return SecondMoment() - s * s.transpose() / n; }  ///< Σ(p − c)(p − c)ᵀ
};

/// One voxel's point moments as the grid stores them, 40 B instead of Moments' 96: about the
/// voxel's centre c, where every point lies within half a voxel, in floats (24 bits resolve a
/// 5 cm voxel's offsets to 3 nm, and a sum of them is accumulated in doubles before it is
/// stored), the count as an integer. Friction sums are kept beside them, only for a cloud that has
/// them. VoxelGrid::MomentsOf() gives them back in grid coordinates: Σp = Σq + n c and
/// Σppᵀ = Σqqᵀ + c Σqᵀ + Σq cᵀ + n c cᵀ, with q = p − c.
struct VoxelMoments {
  std::uint32_t n{0};
  std::array<float, 3> s{};   ///< Σq
  std::array<float, 6> ss{};  ///< Σqqᵀ: xx, xy, xz, yy, yz, zz
  /// From moments accumulated about the centre.
  static VoxelMoments Of(const Moments& about_centre) {
    VoxelMoments v;
    v.n = static_cast<std::uint32_t>(about_centre.n);
    for (int k = 0; k < 3; ++k) v.s[k] = static_cast<float>(about_centre.s[k]);
    for (int k = 0; k < 6; ++k) v.ss[k] = static_cast<float>(about_centre.ss[k]);
    return v;
  }
  /// The moments in the frame where the voxel's centre is at c (no friction sums).
  Moments About(const Eigen::Vector3d& c) const {
    Moments m;
    m.n = n;
    m.s = Eigen::Vector3d(s[0], s[1], s[2]);
    for (int k = 0; k < 6; ++k) m.ss[k] = ss[k];
    m.Translate(c);
    return m;
  }
};

/// A plane n·p + d = 0 fitted to moments (grid coordinates), with its eigenvalues (ascending).
struct PlaneFit {
  Eigen::Vector3d n{Eigen::Vector3d::UnitZ()};
  double d{0.0};
  Eigen::Vector3d centroid{Eigen::Vector3d::Zero()};
  Eigen::Vector3d lambda{Eigen::Vector3d::Zero()};
  Eigen::Matrix3d eigvec{Eigen::Matrix3d::Identity()};
  bool valid{false};
  double Curvature() const { return lambda.sum() > 0 ? lambda(0) / lambda.sum() : 1.0; }
  /// Mean squared distance of the points of `m` to the plane.
  double MeanSquaredDistance(const Moments& m) const {
    return std::max(0.0, (n.dot(m.SecondMoment() * n) + 2.0 * d * n.dot(m.s) + m.n * d * d) / m.n);
  }
};

/// Fits by the eigen-decomposition of the scatter; normal oriented up (n_z ≥ 0; for a vertical
/// plane, n_x ≥ 0, then n_y ≥ 0). valid needs ≥ 3 points not on a line.
PlaneFit FitPlane(const Moments& m);

/// Voxels along an axis at most: a dense key (ix·ny + iy)·nz + iz of three such axes fits 64 bits.
inline constexpr int kMaxCells = (1 << 21) - 2;

/// Columns (ix, iy), given in sorted order, found by a row table and a binary search within the row:
/// the rows are contiguous in memory, so a neighbourhood's lookups stay in the cache (a hash table
/// of a large cloud misses it on every lookup).
class ColumnIndex {
 public:
  void Build(const BigVector<Eigen::Vector2i>& sorted_xy);
  std::int32_t Find(int x, int y) const {
    std::int32_t b = 0, e = 0;
    Row(x, &b, &e);
    const std::int32_t k = LowerBound(b, e, y);
    return k != e && ys_[k] == y ? k : -1;
  }
  /// The columns of row x: indices [*begin, *end).
  void Row(int x, std::int32_t* begin, std::int32_t* end) const {
    const long r = static_cast<long>(x) - x0_;
    if (r < 0 || r + 1 >= static_cast<long>(row_start_.size())) {
      *begin = *end = 0;
      return;
    }
    *begin = row_start_[r];
    *end = row_start_[r + 1];
  }
  int y(std::int32_t i) const { return ys_[i]; }
  /// The first column of [begin, end) (within one row) whose y is at least `y`.
  std::int32_t LowerBound(std::int32_t begin, std::int32_t end, int y) const {
    return static_cast<std::int32_t>(std::lower_bound(ys_.begin() + begin, ys_.begin() + end, y) - ys_.begin());
  }

 private:
  int x0_{0};
  BigVector<std::int32_t> row_start_;
  BigVector<int> ys_;
};

struct VoxelGrid {
  double size{0.05};
  Eigen::Vector3d origin{Eigen::Vector3d::Zero()};  ///< world position of grid coordinate 0
  BigVector<Eigen::Vector3i> ijk;
  BigVector<VoxelMoments> voxel_moments;  ///< about each voxel's centre (MomentsOf(v): in grid coordinates)
  BigVector<float> mu_sum;                ///< per voxel, the friction field's sum; empty without one
  BigVector<std::int32_t> point_voxel;  ///< per input point, −1 where cropped
  /// The columns (ix, iy) of the voxels, in order: column k holds voxels [column_first[k],
  /// column_first[k + 1]), sorted by iz. (A hash of every voxel missed the cache on each insertion
  /// and cost a large cloud more than the lookups it served.)
  ColumnIndex columns;
  BigVector<std::int32_t> column_first;
  BigVector<std::int32_t> nb_start, nb;  ///< neighbour lists (CSR)

  std::size_t Size() const { return ijk.size(); }
  /// Voxel v's centre in grid coordinates.
  Eigen::Vector3d Centre(std::size_t v) const { return (ijk[v].cast<double>() + Eigen::Vector3d::Constant(0.5)) * size; }
  /// Voxel v's point moments in grid coordinates.
  Moments MomentsOf(std::size_t v) const {
    Moments m = voxel_moments[v].About(Centre(v));
    if (!mu_sum.empty()) {  // the friction field covers every point
      m.mu_sum = mu_sum[v];
      m.mu_n = m.n;
    }
    return m;
  }
  /// The height of the mean of voxel v's points, in grid coordinates.
  double MeanZ(std::size_t v) const {
    const VoxelMoments& m = voxel_moments[v];
    return (ijk[v].z() + 0.5) * size + m.s[2] / static_cast<double>(m.n);
  }
  /// The mean squared distance of voxel v's points to plane f (grid coordinates), from its moments
  /// about its centre c: the plane there is n·q + (n·c + d) = 0.
  double MeanSquaredDistance(const PlaneFit& f, std::size_t v) const {
    const VoxelMoments& m = voxel_moments[v];
    const Eigen::Vector3d& n = f.n;
    const double dc = n.dot(Centre(v)) + f.d;
    const double nqqn = n.x() * (n.x() * m.ss[0] + 2.0 * (n.y() * m.ss[1] + n.z() * m.ss[2])) +
                        n.y() * (n.y() * m.ss[3] + 2.0 * n.z() * m.ss[4]) + n.z() * n.z() * m.ss[5];
    const double nq = n.x() * m.s[0] + n.y() * m.s[1] + n.z() * m.s[2];
    const double count = m.n;
    return std::max(0.0, (nqqn + 2.0 * dc * nq + count * dc * dc) / count);
  }
  /// Voxel v's point count.
  double Points(std::size_t v) const { return voxel_moments[v].n; }
  /// The mean of voxel v's points, in grid coordinates.
  Eigen::Vector3d Mean(std::size_t v) const {
    const VoxelMoments& m = voxel_moments[v];
    return Centre(v) + Eigen::Vector3d(m.s[0], m.s[1], m.s[2]) / static_cast<double>(m.n);
  }
  std::size_t Columns() const { return column_first.empty() ? 0 : column_first.size() - 1; }
  /// The voxel at (ix, iy, iz), or −1.
  std::int32_t Find(int ix, int iy, int iz) const {
    const std::int32_t k = columns.Find(ix, iy);
    if (k < 0) return -1;
    for (std::int32_t v = column_first[k]; v < column_first[k + 1]; ++v)
      if (ijk[v].z() >= iz) return ijk[v].z() == iz ? v : -1;
    return -1;
  }
  /// Calls fn(v) for each voxel v of the 3 × 3 × 3 block around (ix, iy, iz), itself included, by
  /// dx, then dy, then dz (the order of three nested loops over Find(), at a search per row).
  template <class Fn>
  void ForEachInBlock(int ix, int iy, int iz, Fn&& fn) const {
    for (int dx = -1; dx <= 1; ++dx) {
      std::int32_t b = 0, e = 0;
      columns.Row(ix + dx, &b, &e);
      for (std::int32_t c = columns.LowerBound(b, e, iy - 1); c < e && columns.y(c) <= iy + 1; ++c) {
        std::int32_t v = column_first[c];
        const std::int32_t end = column_first[c + 1];
        while (v < end && ijk[v].z() < iz - 1) ++v;
        for (; v < end && ijk[v].z() <= iz + 1; ++v) fn(v);
      }
    }
  }
  Eigen::Vector3d WorldCentroid(std::size_t v) const { return origin + Mean(v); }
};

/// Points per slab of the voxel sort: a large cloud is sorted slab by slab, so that the sort's two
/// arrays of 24 B a point hold one slab (48 MB) instead of the whole cloud.
inline constexpr std::size_t kSlabPoints = std::size_t{1} << 20;

/// Builds the grid from levelled points (those with keep[i] false are skipped); the grid is the same
/// for any `slab_points` and any `threads` (0: one per core; a cloud of one slab is sorted in parts
/// on them). @throws std::invalid_argument when the extent needs more than 2^21 voxels along an axis.
void BuildVoxelGrid(const std::vector<Eigen::Vector3f>& points_world, const BigVector<char>& keep,
                    const std::vector<float>& mu_s, double voxel_m, VoxelGrid* grid,
                    std::size_t slab_points = kSlabPoints, int threads = 1);
/// The squared neighbourhood radius in whole cells: the offsets (dx, dy, dz) with
/// dx² + dy² + dz² no more than this are a voxel's neighbourhood (integers, so the bound is a floor).
inline int NeighbourhoodCells2(double radius_m, double voxel_m) {
  return static_cast<int>(std::floor((radius_m / voxel_m) * (radius_m / voxel_m) + 1e-9));
}

/// An outlier voxel: fewer than `min_neighbours` neighbours or fewer than `min_points` points.
inline bool IsOutlierVoxel(std::int64_t neighbours, double points, int min_neighbours, int min_points) {
  return neighbours < min_neighbours || points < min_points;
}

/// What BuildNeighbours counts as it goes, to stop early: the voxels with fewer than
/// `min_neighbours` neighbours or fewer than `min_points` points (the outliers of MarkOutliers),
/// and the most of them a grid may have before it is too sparse.
struct SparseStop {
  int min_neighbours{0};
  int min_points{0};
  std::size_t most{0};
  std::atomic<std::size_t> count{0};
};

/// Neighbour lists: every voxel within `radius_m` (centre to centre), excluding itself; on
/// `threads` threads (0: one per core), the same lists for any count. With `stop`, counts its
/// voxels (all of them, when it returns true) and stops once more than stop->most are counted:
/// false then, and the lists are incomplete.
bool BuildNeighbours(double radius_m, int threads, VoxelGrid* grid, SparseStop* stop = nullptr);

}  // namespace slipnav::perception::internal
