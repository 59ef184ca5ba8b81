// Ring gaps of a single LiDAR scan: BridgeScanGaps() (docs/perception.md, "Single scans").

#include "scan_gaps.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <map>

#include <Eigen/Geometry>

namespace slipnav::perception::internal {
namespace {

// Two voxels consecutive along a ray, on ground regions, farther apart than a voxel.
struct GapPair {
  std::int32_t a, b;
  double start;  ///< where the unobserved ground begins, as a fraction of the way from a to b
};

bool GroundRegion(const Regions& r, std::int32_t label, double min_nz) {
  return label >= 0 && r.plane[label].valid && std::abs(r.plane[label].n.z()) >= min_nz;
}

// Which (i, j) columns of the grid hold voxels, one bit each over the grid's XY extent, in tiles of
// 8 × 8 columns (a word each), and each set bit's column: the march below steps through mostly
// empty columns, a bit costs less than a search of the column index, a ray reads one word for the
// steps it takes through a tile, and it crosses an empty tile at once. Not kept (every lookup
// falls back to the column index) where the extent would need over 2^22 tiles.
class ColumnMask {
 public:
  static constexpr int kTile = 8;  // columns along each side of a tile

  explicit ColumnMask(const VoxelGrid& g) {
    if (g.Size() == 0) return;
    Eigen::AlignedBox2i box;
    for (std::size_t v = 0; v < g.Size(); ++v) box.extend(Eigen::Vector2i(g.ijk[v].head<2>()));
    x0_ = box.min().x(), y0_ = box.min().y();
    nx_ = static_cast<std::int64_t>(box.max().x()) - x0_ + 1;
    ny_ = static_cast<std::int64_t>(box.max().y()) - y0_ + 1;
    ty_ = (ny_ + kTile - 1) / kTile;
    const std::int64_t tiles = (nx_ + kTile - 1) / kTile * ty_;
    if (tiles > (std::int64_t{1} << 22)) return;
    tiles_.assign(static_cast<std::size_t>(tiles), 0);
    const std::size_t columns = g.Columns();
    for (std::size_t k = 0; k < columns; ++k) {
      const Eigen::Vector3i& c = g.ijk[g.column_first[k]];
      tiles_[TileOf(c.x(), c.y())] |= BitOf(c.x(), c.y());
    }
    // Each tile's columns, in the order of their bits.
    first_.assign(tiles_.size() + 1, 0);
    for (std::size_t t = 0; t < tiles_.size(); ++t) first_[t + 1] = first_[t] + std::popcount(tiles_[t]);
    column_.assign(columns, -1);
    for (std::size_t k = 0; k < columns; ++k) {
      const Eigen::Vector3i& c = g.ijk[g.column_first[k]];
      column_[Slot(TileOf(c.x(), c.y()), BitOf(c.x(), c.y()))] = static_cast<std::int32_t>(k);
    }
  }
  /// Whether the mask is kept (else every column may hold voxels).
  bool Kept() const { return !tiles_.empty(); }
  /// Whether column (ix, iy) lies inside the grid's XY extent.
  bool Inside(int ix, int iy) const {
    const std::int64_t x = static_cast<std::int64_t>(ix) - x0_, y = static_cast<std::int64_t>(iy) - y0_;
    return x >= 0 && y >= 0 && x < nx_ && y < ny_;
  }
  /// The tile of column (ix, iy), inside the extent: its index, its bits and its first column.
  std::size_t Tile(int ix, int iy, std::uint64_t* bits, int* tile_x0, int* tile_y0) const {
    const std::int64_t x = static_cast<std::int64_t>(ix) - x0_, y = static_cast<std::int64_t>(iy) - y0_;
    *tile_x0 = static_cast<int>(x0_ + (x / kTile) * kTile);
    *tile_y0 = static_cast<int>(y0_ + (y / kTile) * kTile);
    const std::size_t t = TileOf(ix, iy);
    *bits = tiles_[t];
    return t;
  }
  /// Column (ix, iy)'s bit in its tile's word.
  std::uint64_t BitOf(int ix, int iy) const {
    const std::int64_t x = static_cast<std::int64_t>(ix) - x0_, y = static_cast<std::int64_t>(iy) - y0_;
    return std::uint64_t{1} << ((x % kTile) * kTile + y % kTile);
  }
  /// The column (the grid's column index) of a set bit of tile t.
  std::int32_t Column(std::size_t t, std::uint64_t bit) const { return column_[Slot(t, bit)]; }
  /// The columns of the extent.
  std::int64_t ExtentColumns() const { return nx_ * ny_; }
  /// Over the extent, how many of its columns hold a voxel with `flagged` set, summed over the
  /// columns at or before each in x and in y (a summed-area table of (nx + 1) × (ny + 1)), for
  /// AnyFlagged().
  std::vector<std::int32_t> FlaggedColumns(const VoxelGrid& g, const BigVector<char>& flagged) const {
    const std::int64_t w = ny_ + 1;
    std::vector<std::int32_t> sat(static_cast<std::size_t>((nx_ + 1) * w), 0);
    for (std::size_t k = 0; k < g.Columns(); ++k) {
      bool any = false;
      for (std::int32_t v = g.column_first[k]; v < g.column_first[k + 1] && !any; ++v) any = flagged[v];
      if (!any) continue;
      const Eigen::Vector3i& c = g.ijk[g.column_first[k]];
      sat[static_cast<std::size_t>((c.x() - x0_ + 1) * w + (c.y() - y0_ + 1))] = 1;
    }
    for (std::int64_t x = 1; x <= nx_; ++x)
      for (std::int64_t y = 1; y < w; ++y)
        sat[x * w + y] += sat[(x - 1) * w + y] + sat[x * w + y - 1] - sat[(x - 1) * w + y - 1];
    return sat;
  }
  /// Whether one of columns [ix0, ix1] × [iy0, iy1] (clipped to the extent) holds a flagged voxel,
  /// by the table of FlaggedColumns().
  bool AnyFlagged(const std::vector<std::int32_t>& sat, std::int64_t ix0, std::int64_t iy0, std::int64_t ix1,
                  std::int64_t iy1) const {
    const std::int64_t w = ny_ + 1;
    const std::int64_t ax = std::max<std::int64_t>(ix0 - x0_, 0), ay = std::max<std::int64_t>(iy0 - y0_, 0);
    const std::int64_t bx = std::min<std::int64_t>(ix1 - x0_, nx_ - 1) + 1, by = std::min<std::int64_t>(iy1 - y0_, ny_ - 1) + 1;
    if (ax >= bx || ay >= by) return false;
    return sat[bx * w + by] - sat[ax * w + by] - sat[bx * w + ay] + sat[ax * w + ay] > 0;
  }

 private:
  std::size_t TileOf(int ix, int iy) const {
    const std::int64_t x = static_cast<std::int64_t>(ix) - x0_, y = static_cast<std::int64_t>(iy) - y0_;
    return static_cast<std::size_t>((x / kTile) * ty_ + y / kTile);
  }
  std::size_t Slot(std::size_t t, std::uint64_t bit) const {
    return static_cast<std::size_t>(first_[t] + std::popcount(tiles_[t] & (bit - 1)));
  }
  std::int64_t x0_{0}, y0_{0}, nx_{0}, ny_{0}, ty_{0};
  std::vector<std::uint64_t> tiles_;
  std::vector<std::int32_t> first_, column_;
};

// Where the ray p + t·u (grid coordinates, metres) leaves the tile of columns [x0, x0 + n) ×
// [y0, y0 + n) of side `size`: the least t on its far side in x or y.
double TileExit(const Eigen::Vector2d& p, const Eigen::Vector2d& u, int x0, int y0, int n, double size) {
  double t = std::numeric_limits<double>::infinity();
  if (u.x() != 0.0) t = std::min(t, ((u.x() > 0.0 ? x0 + n : x0) * size - p.x()) / u.x());
  if (u.y() != 0.0) t = std::min(t, ((u.y() > 0.0 ? y0 + n : y0) * size - p.y()) / u.y());
  return t;
}

// ⌊x⌋ for |x| < 2^31 (grid coordinates), without the call std::floor is on baseline x86-64.
int FloorToInt(double x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<double>(i));
}

// Voxel v's ray from the sensor (at sensor_xy, world): v's centroid p (grid coordinates), its
// range in XY and the ray's direction (where the range is not zero).
struct Ray {
  Eigen::Vector3d p;
  double range;
  Eigen::Vector2d u;
};
Ray RayOf(const VoxelGrid& g, const Eigen::Vector2d& sensor_xy, std::int32_t v) {
  Ray r;
  r.p = g.Mean(v);
  const Eigen::Vector2d d = (g.origin + r.p).head<2>() - sensor_xy;
  r.range = d.norm();
  r.u = d / r.range;
  return r;
}

// A ring is at most this many voxels wide along the ray (noise across it, a grazing incidence);
// occupied columns running on farther are dense ground, with no ring gap to bridge.
constexpr double kRingWidth = 3.0;

// The next voxel beyond `v` along its ray from the sensor (at sensor_xy, world), found by marching
// the (i, j) columns on that ray in half-voxel steps, past the width of v's own ring: the first
// occupied column after an empty stretch of more than 1.5 voxels, within the ring gap
// (scan_gap_per_range × range, scan_gap_max_m), gives its voxel nearest in height, when the gap
// rises at most half as much as it runs (a face is no ground between two rings). −1 on dense
// ground (occupied columns running on past a ring's width), where nothing lies within the gap, or
// where the gap is a face. Voxels with `skip` set are no returns (outliers).
// Marching the columns instead of binning the rays by azimuth keeps every ring in reach however
// far it lies: a bin of fixed angle is narrower than a voxel near the sensor and skips rings.
std::int32_t NextAlongRay(const VoxelGrid& g, const ColumnMask& mask, const PerceptionConfig& c,
                          const Eigen::Vector2d& sensor_xy, std::int32_t v, const BigVector<char>* skip,
                          double* start = nullptr, std::int32_t* last_sample = nullptr) {
  const auto [p, range, u] = RayOf(g, sensor_xy, v);
  std::int32_t unused = 0;
  std::int32_t& taken = last_sample ? *last_sample : unused;  // the last sample taken
  taken = 0;
  if (range < g.size) return -1;
  const double max_gap = std::min(c.scan_gap_max_m, c.scan_gap_per_range * range);
  const double step = 0.5 * g.size;
  const Eigen::Vector2i own = g.ijk[v].head<2>();
  double reached = 0.0;  // how far the occupied columns run on from v without a gap
  // The samples t = k · step; those inside an empty tile are skipped together (a sample within
  // 1e-9 m of the tile's far side is taken again, never one beyond it skipped).
  const auto last = static_cast<std::int64_t>(std::floor((max_gap + 1e-12) / step));
  int last_ix = own.x(), last_iy = own.y();
  taken = static_cast<std::int32_t>(std::min<std::int64_t>(last, std::numeric_limits<std::int32_t>::max()));
  for (std::int64_t i = 1; i <= last; ++i) {
    const double t = static_cast<double>(i) * step;
    const Eigen::Vector2d q = (p.head<2>() + t * u) / g.size;
    const int ix = FloorToInt(q.x()), iy = FloorToInt(q.y());
    // v's own column, or the one the last step was in: that one was empty, or the march went on
    // past it (a column that ends the march is never visited again).
    if (ix == last_ix && iy == last_iy) continue;
    last_ix = ix;
    last_iy = iy;
    std::int32_t k = -1;  // the column
    if (mask.Kept()) {
      if (!mask.Inside(ix, iy)) {  // the ray has left the grid's extent, for good
        taken = static_cast<std::int32_t>(i);
        return -1;
      }
      std::uint64_t bits = 0;
      int x0 = 0, y0 = 0;
      const std::size_t tile = mask.Tile(ix, iy, &bits, &x0, &y0);
      if (bits == 0) {
        const double exit = TileExit(p.head<2>(), u, x0, y0, ColumnMask::kTile, g.size);
        i = std::max(i, static_cast<std::int64_t>(std::ceil((exit - 1e-9) / step)) - 1);
        continue;
      }
      const std::uint64_t bit = mask.BitOf(ix, iy);
      if (!(bits & bit)) continue;
      k = mask.Column(tile, bit);
    } else {
      k = g.columns.Find(ix, iy);
      if (k < 0) continue;
    }
    std::int32_t best = -1;
    double best_dz = 0.0;
    for (std::int32_t w = g.column_first[k]; w < g.column_first[k + 1]; ++w) {
      if (skip && (*skip)[w]) continue;
      const double dz = std::abs(g.MeanZ(w) - p.z());
      if (best < 0 || dz < best_dz) best = w, best_dz = dz;
    }
    if (best < 0) continue;
    const double gap = (g.Mean(best).head<2>() - p.head<2>()).norm();
    if (gap <= reached + 1.5 * g.size) {  // the ring's own width, or dense ground
      if (gap > kRingWidth * g.size) {
        taken = static_cast<std::int32_t>(i);
        return -1;
      }
      reached = std::max(reached, gap);
      continue;
    }
    if (start) *start = reached / gap;
    taken = static_cast<std::int32_t>(i);
    return best_dz <= 0.5 * (gap - reached) ? best : -1;
  }
  return -1;
}

// Whether the march from v, to its sample `last_sample`, visited no column with a voxel flagged
// in `sat` (ColumnMask::FlaggedColumns): every sample lies on the segment to the last one, within
// the box of its ends' columns (one column wider for the rounding).
bool ReachClear(const VoxelGrid& g, const ColumnMask& mask, const std::vector<std::int32_t>& sat,
                const Eigen::Vector2d& sensor_xy, std::int32_t v, std::int32_t last_sample) {
  const auto [p, range, u] = RayOf(g, sensor_xy, v);
  if (range < g.size) return true;  // no march
  const Eigen::Vector2d a = p.head<2>() / g.size, b = (p.head<2>() + last_sample * (0.5 * g.size) * u) / g.size;
  return !mask.AnyFlagged(sat, static_cast<std::int64_t>(std::floor(std::min(a.x(), b.x()))) - 1,
                          static_cast<std::int64_t>(std::floor(std::min(a.y(), b.y()))) - 1,
                          static_cast<std::int64_t>(std::floor(std::max(a.x(), b.x()))) + 1,
                          static_cast<std::int64_t>(std::floor(std::max(a.y(), b.y()))) + 1);
}

// Voxels and the next along their ray across a ring gap, both on ground regions. Where the march
// before found no voxel (`march`) and no column it passed holds an outlier, marching again past
// the outliers finds none either — worth a table of the outliers' columns where such voxels are
// many against the grid's extent (dense ground, not a sparse scan's rings).
std::vector<GapPair> RingGaps(const VoxelGrid& g, const PerceptionConfig& c, const Eigen::Vector2d& sensor_xy,
                              const Regions& r, const RingMarch* march) {
  const double min_nz = std::cos(c.obstacle_slope_rad);
  const ColumnMask mask(g);
  bool reuse = march && march->none_within.size() == g.Size() && march->sensor_xy == sensor_xy && mask.Kept();
  if (reuse) {
    std::int64_t none = 0;  // voxels whose march found none
    for (const std::uint8_t k : march->none_within) none += k > 0;
    reuse = 4 * none >= mask.ExtentColumns();
  }
  const std::vector<std::int32_t> outlier_columns = reuse ? mask.FlaggedColumns(g, r.outlier) : std::vector<std::int32_t>{};
  std::vector<std::int32_t> next(g.Size(), -1);
  std::vector<double> start(g.Size(), 0.0);
  ForEachVoxel(g.Size(), c.threads, [&](std::int32_t v) {
    if (r.outlier[v] || !GroundRegion(r, r.label[v], min_nz)) return;
    if (reuse && march->none_within[v] > 0 &&
        ReachClear(g, mask, outlier_columns, sensor_xy, v, march->none_within[v] - 1))
      return;
    next[v] = NextAlongRay(g, mask, c, sensor_xy, v, &r.outlier, &start[v]);
  });
  std::vector<GapPair> gaps;
  for (std::size_t i = 0; i < g.Size(); ++i) {
    const auto v = static_cast<std::int32_t>(i);
    const std::int32_t w = next[v];
    if (w >= 0 && GroundRegion(r, r.label[w], min_nz)) gaps.push_back({v, w, start[v]});
  }
  return gaps;
}

// A plane fitted to `n` points is wide enough in two directions for its normal to mean something:
// their spread across (the σ of its second eigenvalue) is at least 5 cm. A nearly straight ring
// arc's is not.
bool Wide(const PlaneFit& f, double n) {
  constexpr double kWide2 = 0.05 * 0.05;  // [m²]
  return f.valid && f.lambda(1) / n > kWide2;
}

// Two regions' points, `a` and `b` with their union `u`, are one plane: each side within
// assign_rms_m of the union's plane, and the union's normal within merge_angle of the normal of
// each side that is wide enough in two directions for its own normal to mean something (a nearly
// straight ring arc is not; a landing is, and a tilted plane through it and a tread above it is
// not one plane).
bool OnePlane(const PerceptionConfig& c, const Moments& a, const Moments& b, const Moments& u, double min_nz) {
  const PlaneFit f = FitPlane(u);
  const double rms2 = c.assign_rms_m * c.assign_rms_m;
  if (!f.valid || std::abs(f.n.z()) < min_nz || f.MeanSquaredDistance(a) > rms2 || f.MeanSquaredDistance(b) > rms2)
    return false;
  for (const Moments* side : {&a, &b}) {
    const PlaneFit fs = FitPlane(*side);
    if (Wide(fs, side->n) && AngleBetween(fs.n, f.n) > c.merge_angle_rad) return false;
  }
  return true;
}

// The two voxels of a gap lie on each other's region plane within step_min_height_m, where that
// region is wide enough in two directions for its plane to mean something: a ring that continues
// on the same ground. Behind a drop (a step down seen from above, its riser hidden) the ray's next
// return lies below the plane it left, and the gap is the drop's shadow, not unobserved ground; a
// drop lower than a step is none.
bool OnEachOthersPlane(const VoxelGrid& g, const PerceptionConfig& c, const Regions& r, const GapPair& p) {
  const double rms2 = c.step_min_height_m * c.step_min_height_m;
  for (const auto& [from, to] : {std::pair{p.a, p.b}, std::pair{p.b, p.a}}) {
    const std::int32_t k = r.label[from];
    if (k < 0 || !Wide(r.plane[k], r.moments[k].n)) continue;
    const Eigen::Vector3d q = g.Mean(to);
    const double d = r.plane[k].n.dot(q) + r.plane[k].d;
    if (d * d > rms2) return false;
  }
  return true;
}

// Merges the regions on the two sides of ring gaps where their union is one plane within
// assign_rms_m, the best-supported pairs first. A merged set keeps its lowest id and is refitted;
// the other ids are left empty. Regions that merge with none keep their plane as it is (their
// core refits and vertical snapping stay).
void MergeAcrossGaps(const VoxelGrid& g, const PerceptionConfig& c, const std::vector<GapPair>& gaps, Regions* r) {
  std::map<std::pair<std::int32_t, std::int32_t>, int> support;
  for (const GapPair& p : gaps) {
    const std::int32_t a = r->label[p.a], b = r->label[p.b];
    if (a != b && OnEachOthersPlane(g, c, *r, p)) ++support[{std::min(a, b), std::max(a, b)}];
  }
  std::vector<std::pair<int, std::pair<std::int32_t, std::int32_t>>> order;
  for (const auto& [ab, n] : support)
    if (n >= 2) order.push_back({n, ab});
  std::stable_sort(order.begin(), order.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  const std::size_t nr = r->plane.size();
  UnionFind sets(nr);
  std::vector<Moments> set = r->moments;  // per representative: the moments of its set
  const double min_nz = std::cos(c.obstacle_slope_rad);
  for (const auto& [n, ab] : order) {
    const std::int32_t a = sets.Find(ab.first), b = sets.Find(ab.second);
    if (a == b) continue;
    Moments u = set[a];
    u.Add(set[b]);
    if (!OnePlane(c, set[a], set[b], u, min_nz)) continue;
    sets.Unite(a, b);
    set[std::min(a, b)] = u;
  }
  for (auto& l : r->label)
    if (l >= 0) l = sets.Find(l);
  for (std::size_t k = 0; k < nr; ++k) {
    const auto id = static_cast<std::int32_t>(k);
    if (sets.Find(id) != id) {
      r->plane[k] = PlaneFit{};
      r->moments[k] = Moments{};
    } else if (set[k].n != r->moments[k].n) {
      r->moments[k] = set[k];
      r->plane[k] = FitPlane(set[k]);
    }
  }
}

// A voxel's neighbourhood is a line: no plane, or a spread across it (its second eigenvalue's
// σ) under half a voxel — a ring arc, with the range noise across it.
bool LineLikeVoxel(const VoxelGrid& g, std::int32_t v) {
  const Moments m = NeighbourhoodMoments(g, v);
  return LineLike(g, m, FitPlane(m));
}

// Appends `extra` (voxel, neighbour), sorted by voxel, to the neighbour lists, each new neighbour
// once, in place: the lists move up from the last voxel to the first, so that no second copy of
// them is made (they are the grid's largest array).
void MergeNeighbours(const std::vector<std::pair<std::int32_t, std::int32_t>>& extra, VoxelGrid* g,
                     std::vector<char>* gained) {
  BigVector<std::int32_t>& nb = g->nb;
  BigVector<std::int32_t>& start = g->nb_start;
  // Which of them are new: not in the voxel's list, nor earlier in `extra` for the same voxel.
  std::vector<char> fresh(extra.size(), 0);
  std::size_t added = 0;
  for (std::size_t k = 0; k < extra.size(); ++k) {
    const auto [v, u] = extra[k];
    const bool listed = std::find(nb.begin() + start[v], nb.begin() + start[v + 1], u) != nb.begin() + start[v + 1];
    bool repeated = false;
    for (std::size_t j = k; j > 0 && extra[j - 1].first == v && !repeated; --j) repeated = fresh[j - 1] && extra[j - 1].second == u;
    fresh[k] = !listed && !repeated;
    added += fresh[k];
    if (gained && fresh[k]) (*gained)[v] = 1;
  }
  if (added == 0) return;
  const std::size_t old_size = nb.size();
  nb.resize(old_size + added);
  // From the last voxel down: its list moves up by the new neighbours of the voxels before it
  // and itself; the new ones follow the list.
  std::size_t shift = added;
  std::size_t k = extra.size();
  for (std::size_t v = g->Size(); v-- > 0 && shift > 0;) {
    std::size_t mine = 0;
    std::size_t kb = k;
    while (kb > 0 && static_cast<std::size_t>(extra[kb - 1].first) == v) --kb;
    for (std::size_t j = kb; j < k; ++j) mine += fresh[j];
    const std::size_t begin = static_cast<std::size_t>(start[v]), end = static_cast<std::size_t>(start[v + 1]);
    const std::size_t base = shift - mine;  // where the list starts, relative to its old start
    std::copy_backward(nb.begin() + begin, nb.begin() + end, nb.begin() + end + base);
    std::size_t out = end + base;
    for (std::size_t j = kb; j < k; ++j)
      if (fresh[j]) nb[out++] = extra[j].second;
    start[v + 1] = static_cast<std::int32_t>(end + shift);
    shift = base;
    k = kb;
  }
}

// The cells of the grid's (i, j) raster on the segment between two voxels' centroids, each to
// `near_a` up to the fraction `t` of the way and to `near_b` beyond.
void SegmentCells(const VoxelGrid& g, std::int32_t a, std::int32_t b, double t, std::vector<Eigen::Vector2i>* near_a,
                  std::vector<Eigen::Vector2i>* near_b) {
  const Eigen::Vector2d pa = g.Mean(a).head<2>() / g.size, pb = g.Mean(b).head<2>() / g.size;
  const int steps = static_cast<int>(std::ceil(2.0 * (pb - pa).norm()));
  for (int s = 1; s < steps; ++s) {
    const double f = static_cast<double>(s) / steps;
    const Eigen::Vector2d q = pa + (pb - pa) * f;
    (f <= t ? near_a : near_b)->emplace_back(static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())));
  }
}

// The height of plane f over the grid point q (XY), f no steeper than an obstacle.
double HeightOn(const PlaneFit& f, const Eigen::Vector2d& q) { return -(f.n.x() * q.x() + f.n.y() * q.y() + f.d) / f.n.z(); }

// A ring gap between two regions on different planes that meet inside it: continuous ground whose
// slope changes between two rings (a road's crown, the foot of a ramp), each plane holding it up to
// the line where they meet. The planes must be wide enough in two directions to mean something,
// within scan_gap_crease_max of each other, and meet on the unobserved part of the way between the
// two voxels: their heights along it cross, or come within step_min_height_m at one end (a lower
// step is none). A step (parallel planes apart) or planes that meet beyond the gap leave it
// unobserved. Sets *t, the fraction of the way from p.a to p.b
// where A's ground gives way to B's, and *meet whether that is a line where two planes meet (not
// an arc's end).
bool CreaseAcross(const VoxelGrid& g, const PerceptionConfig& c, const Regions& r, const GapPair& p, double* t,
                  bool* meet) {
  const std::int32_t ka = r.label[p.a], kb = r.label[p.b];
  if (ka < 0 || kb < 0 || ka == kb) return false;
  const PlaneFit &fa = r.plane[ka], &fb = r.plane[kb];
  const bool wide_a = Wide(fa, r.moments[ka].n), wide_b = Wide(fb, r.moments[kb].n);
  if (wide_a != wide_b) {
    // A ring arc (its plane meaningless across it) on the plane of a wide region across the gap:
    // that region's ground up to the arc.
    const PlaneFit& wide = wide_a ? fa : fb;
    const Eigen::Vector3d q = g.Mean(wide_a ? p.b : p.a);
    if (std::abs(wide.n.dot(q) + wide.d) > c.step_min_height_m) return false;
    *t = wide_a ? 1.0 : 0.0;
    *meet = false;
    return true;
  }
  if (!wide_a || !(c.scan_gap_crease_max_rad > 0.0) || AngleBetween(fa.n, fb.n) > c.scan_gap_crease_max_rad) return false;
  // On the unobserved part of the way, from where a's ring ends (p.start) to b: a meeting line
  // behind it, under a's observed ground, would hand that ground to b's plane.
  const Eigen::Vector2d qa = g.Mean(p.a).head<2>(), qb = g.Mean(p.b).head<2>();
  const Eigen::Vector2d qs = qa + p.start * (qb - qa);
  const double f0 = HeightOn(fa, qs) - HeightOn(fb, qs), f1 = HeightOn(fa, qb) - HeightOn(fb, qb);
  *meet = true;
  if ((f0 <= 0.0) != (f1 <= 0.0)) {
    *t = p.start + (1.0 - p.start) * f0 / (f0 - f1);
    return true;
  }
  if (std::min(std::abs(f0), std::abs(f1)) > c.step_min_height_m) return false;
  *t = std::abs(f1) < std::abs(f0) ? 1.0 : p.start;
  return true;
}

// A ring's end before a gap and the voxel beyond it (their centroids in grid coordinates).
struct RingEnd {
  std::int32_t a, b;
  Eigen::Vector3d qa, qb;
};

// The ends across the gaps `rays` (indices into gaps) of one pair of regions, in the order of
// their azimuth about the sensor (grid XY): the near voxels with no occupied column beyond them on
// their ray before the gap (the voxels of a ring's last few columns all lead across it), each with
// its far voxel; of several leading to one far voxel, the nearest to it.
std::vector<RingEnd> RingEnds(const VoxelGrid& g, const std::vector<GapPair>& gaps, const std::vector<std::size_t>& rays,
                              const Eigen::Vector2d& sensor) {
  std::map<std::int32_t, std::int32_t> end_of;  // far voxel → the near ring's end before it
  for (const std::size_t i : rays) {
    const Eigen::Vector2d qa = g.Mean(gaps[i].a).head<2>(), qb = g.Mean(gaps[i].b).head<2>();
    if (gaps[i].start * (qb - qa).norm() > 0.5 * g.size) continue;
    const auto [it, fresh] = end_of.try_emplace(gaps[i].b, gaps[i].a);
    if (!fresh && (qa - qb).squaredNorm() < (g.Mean(it->second).head<2>() - qb).squaredNorm()) it->second = gaps[i].a;
  }
  std::vector<std::pair<double, RingEnd>> by_azimuth;
  for (const auto& [b, a] : end_of) {
    const RingEnd e{a, b, g.Mean(a), g.Mean(b)};
    const Eigen::Vector2d d = e.qb.head<2>() - sensor;
    by_azimuth.push_back({std::atan2(d.y(), d.x()), e});
  }
  if (by_azimuth.empty()) return {};
  // Azimuths from the first end's, so that an arc across the −x axis stays in one piece.
  const double first = by_azimuth.front().first;
  for (auto& [az, e] : by_azimuth) az = std::remainder(az - first, 2.0 * M_PI);
  std::stable_sort(by_azimuth.begin(), by_azimuth.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<RingEnd> ends;
  for (const auto& [az, e] : by_azimuth) ends.push_back(e);
  return ends;
}

// Whether the ends [begin, end) lie on one plane `f` of `m`, their moments: within assign_rms_m,
// each within step_min_height_m.
bool EndsOnOnePlane(const PerceptionConfig& c, const std::vector<RingEnd>& ends, std::size_t begin, std::size_t end,
                    const Moments& m, PlaneFit* f) {
  *f = FitPlane(m);
  if (!f->valid || f->MeanSquaredDistance(m) > c.assign_rms_m * c.assign_rms_m) return false;
  for (std::size_t k = begin; k < end; ++k)
    for (const Eigen::Vector3d& q : {ends[k].qa, ends[k].qb})
      if (std::abs(f->n.dot(q) + f->d) > c.step_min_height_m) return false;
  return true;
}

// A run of consecutive ends along the rings, [begin, end) of the ends, and their moments (both
// voxels of each end, one point each).
struct EndRun {
  std::size_t begin, end;
  Moments ends;
};

// The runs of consecutive ends along the rings that lie on one plane, each grown end by end as
// long as they do.
std::vector<EndRun> PlanarRuns(const PerceptionConfig& c, const std::vector<RingEnd>& ends) {
  std::vector<EndRun> runs;
  std::size_t begin = 0;
  Moments m;
  PlaneFit f;
  for (std::size_t k = 0; k <= ends.size(); ++k) {
    bool extend = k < ends.size() && k > begin;
    if (extend && k - begin >= 2) {  // three ends or more: do they still lie on one plane?
      Moments grown = m;
      grown.AddPoint(ends[k].qa);
      grown.AddPoint(ends[k].qb);
      extend = EndsOnOnePlane(c, ends, begin, k + 1, grown, &f);
    }
    if (!extend && k > begin) {
      runs.push_back({begin, k, m});
      begin = k;
      m = Moments{};
    }
    if (k < ends.size()) {
      m.AddPoint(ends[k].qa);
      m.AddPoint(ends[k].qb);
    }
  }
  return runs;
}

// A ramp across the run of ends from region ka's ring to region kb's, their planes within
// scan_gap_crease_max of each other (where both are wide enough to mean something) and meeting
// nowhere inside the gap: the plane through the ends, where they lie on one (EndsOnOnePlane), wide
// along the rings, ground, rising away from the sensor, and tilted at most scan_gap_ramp_max from
// each ring's plane that means something.
bool RampAcross(const PerceptionConfig& c, const Regions& r, std::int32_t ka, std::int32_t kb,
                const std::vector<RingEnd>& ends, const EndRun& run, GapFill::Ramp* ramp) {
  if (static_cast<int>(run.end - run.begin) < c.scan_gap_ramp_min_rays) return false;
  const bool wide_a = Wide(r.plane[ka], r.moments[ka].n), wide_b = Wide(r.plane[kb], r.moments[kb].n);
  PlaneFit f;
  if (!EndsOnOnePlane(c, ends, run.begin, run.end, run.ends, &f) || f.n.z() < std::cos(c.obstacle_slope_rad) ||
      !Wide(f, run.ends.n))
    return false;
  // Ground that falls away beyond a ring's end may be a drop's shadow (its riser hidden from the
  // sensor), and a drop stays a gap: a ramp only rises, the far ring above the near one's plane
  // (above its end, where the near ring is an arc whose plane means nothing across it).
  for (std::size_t k = run.begin; k < run.end; ++k)
    if ((wide_a ? r.plane[ka].n.dot(ends[k].qb) + r.plane[ka].d : ends[k].qb.z() - ends[k].qa.z()) < 0.0) return false;
  if ((wide_a && AngleBetween(r.plane[ka].n, f.n) > c.scan_gap_ramp_max_rad) ||
      (wide_b && AngleBetween(r.plane[kb].n, f.n) > c.scan_gap_ramp_max_rad))
    return false;
  ramp->inner = ka;
  ramp->outer = kb;
  ramp->plane = f;
  ramp->ends = run.ends;
  return true;
}

using RegionPair = std::pair<std::int32_t, std::int32_t>;

// The ramps across the gaps `rays` of each (near, far) pair of regions, run by run along the rings
// (PlanarRuns), except between two regions whose planes meet inside the gap along two rays
// (`creases`: their support, by (lower, higher) id) — a crease, whatever the other rays say — or
// are farther apart than scan_gap_crease_max. A ramp covers only what nothing holds — no voxel's
// column, no gap a region fills — from where the near ring's occupied columns end.
void AddRamps(const VoxelGrid& g, const PerceptionConfig& c, const Regions& r, const Eigen::Vector2d& sensor,
              const std::vector<GapPair>& gaps, const std::map<RegionPair, std::vector<std::size_t>>& rays,
              const std::map<RegionPair, int>& creases, GapFill* fill) {
  std::vector<GapFill::Ramp> ramps;
  std::vector<std::vector<std::size_t>> ramp_rays;
  for (const auto& [ab, across] : rays) {
    const auto [ka, kb] = ab;
    const auto crease = creases.find({std::min(ka, kb), std::max(ka, kb)});
    if (crease != creases.end() && crease->second >= 2) continue;
    if (Wide(r.plane[ka], r.moments[ka].n) && Wide(r.plane[kb], r.moments[kb].n) &&
        AngleBetween(r.plane[ka].n, r.plane[kb].n) > c.scan_gap_crease_max_rad)
      continue;
    const std::vector<RingEnd> ends = RingEnds(g, gaps, across, sensor);
    for (const EndRun& run : PlanarRuns(c, ends)) {
      GapFill::Ramp ramp;
      if (!RampAcross(c, r, ka, kb, ends, run, &ramp)) continue;
      // The run's gaps: those that lead to one of its far voxels.
      std::vector<std::int32_t> far;
      for (std::size_t k = run.begin; k < run.end; ++k) far.push_back(ends[k].b);
      std::sort(far.begin(), far.end());
      std::vector<std::size_t> run_rays;
      for (const std::size_t i : across)
        if (std::binary_search(far.begin(), far.end(), gaps[i].b)) run_rays.push_back(i);
      ramps.push_back(std::move(ramp));
      ramp_rays.push_back(std::move(run_rays));
    }
  }
  if (ramps.empty()) return;
  // The ramps' cells in unobserved columns, then those a region's gap fill holds struck off
  // (looked up in the ramps' few cells, sorted, not the other way round).
  const auto before = [](const Eigen::Vector2i& x, const Eigen::Vector2i& y) {
    return x.x() < y.x() || (x.x() == y.x() && x.y() < y.y());
  };
  std::vector<std::pair<Eigen::Vector2i, std::size_t>> candidates;  // (cell, ramp)
  for (std::size_t k = 0; k < ramps.size(); ++k) {
    std::vector<Eigen::Vector2i> ring, cells;
    for (const std::size_t i : ramp_rays[k]) SegmentCells(g, gaps[i].a, gaps[i].b, gaps[i].start, &ring, &cells);
    for (const Eigen::Vector2i& q : cells)
      if (g.columns.Find(q.x(), q.y()) < 0) candidates.emplace_back(q, k);
  }
  std::sort(candidates.begin(), candidates.end(), [&](const auto& x, const auto& y) {
    return before(x.first, y.first) || (x.first == y.first && x.second < y.second);
  });
  std::vector<char> held(candidates.size(), 0);
  const auto cell_before = [&](const auto& x, const Eigen::Vector2i& q) { return before(x.first, q); };
  for (const auto& cells : fill->cells)
    for (const Eigen::Vector2i& q : cells)
      for (auto it = std::lower_bound(candidates.begin(), candidates.end(), q, cell_before);
           it != candidates.end() && it->first == q; ++it)
        held[it - candidates.begin()] = 1;
  for (std::size_t i = 0; i < candidates.size(); ++i)
    if (!held[i]) ramps[candidates[i].second].cells.push_back(candidates[i].first);
  for (GapFill::Ramp& ramp : ramps)
    if (!ramp.cells.empty()) fill->ramps.push_back(std::move(ramp));
}

// The ground of ring gaps: within one region where both voxels lie on each other's plane; between
// two regions, where their planes meet inside the gap or one is a ring arc on the other's plane
// (CreaseAcross), along at least two rays; else a ramp between them (RampAcross).
void FillGaps(const VoxelGrid& g, const PerceptionConfig& c, const Regions& r, const Eigen::Vector2d& sensor,
              const std::vector<GapPair>& gaps, GapFill* fill) {
  std::vector<double> crease(gaps.size(), -1.0);
  std::vector<char> meet(gaps.size(), 0);
  std::map<RegionPair, int> support;
  std::map<RegionPair, std::vector<std::size_t>> ramp_rays;  // by (near, far) region
  for (std::size_t i = 0; i < gaps.size(); ++i) {
    const GapPair& p = gaps[i];
    const std::int32_t ka = r.label[p.a], kb = r.label[p.b];
    if (ka >= 0 && ka == kb) {
      if (OnEachOthersPlane(g, c, r, p)) SegmentCells(g, p.a, p.b, 1.0, &fill->cells[ka], &fill->cells[ka]);
    } else if (bool m = false; CreaseAcross(g, c, r, p, &crease[i], &m)) {
      meet[i] = m;
      ++support[{std::min(ka, kb), std::max(ka, kb)}];
    } else if (ka >= 0 && kb >= 0 && c.scan_gap_ramp_max_rad > 0.0) {
      ramp_rays[{ka, kb}].push_back(i);
    }
  }
  for (std::size_t i = 0; i < gaps.size(); ++i) {
    if (crease[i] < 0.0) continue;
    const std::int32_t ka = r.label[gaps[i].a], kb = r.label[gaps[i].b];
    if (support[{std::min(ka, kb), std::max(ka, kb)}] < 2) continue;
    SegmentCells(g, gaps[i].a, gaps[i].b, crease[i], &fill->cells[ka], &fill->cells[kb]);
    if (!meet[i]) continue;
    const Eigen::Vector2d qa = g.Mean(gaps[i].a).head<2>(), qb = g.Mean(gaps[i].b).head<2>();
    fill->creases.push_back({gaps[i].a, gaps[i].b, qa + crease[i] * (qb - qa)});
  }
  AddRamps(g, c, r, sensor, gaps, ramp_rays, support, fill);
}

}  // namespace

bool LineLike(const VoxelGrid& g, const Moments& m, const PlaneFit& f) {
  return !f.valid || f.lambda(1) / m.n < 0.25 * g.size * g.size;
}

void AddRingNeighbours(const PerceptionConfig& c, const Eigen::Vector2d& sensor_xy, VoxelGrid* g,
                       const std::vector<char>* line_like, std::vector<char>* gained, RingMarch* march) {
  if (gained) gained->assign(g->Size(), 0);
  if (march) *march = RingMarch{};
  if (!(c.scan_gap_per_range > 0.0) || g->Size() == 0) return;
  const ColumnMask mask(*g);
  // The march, then the line tests of the voxels at either end of a ray's step, once each (a voxel
  // of the next ring is the next of several), on threads (each voxel's own slots); the lists in
  // voxel order.
  std::vector<std::int32_t> next(g->Size(), -1);
  if (march) {
    march->sensor_xy = sensor_xy;
    march->none_within.assign(g->Size(), 0);
  }
  ForEachVoxel(g->Size(), c.threads, [&](std::int32_t v) {
    std::int32_t last_sample = 0;
    next[v] = NextAlongRay(*g, mask, c, sensor_xy, v, nullptr, nullptr, &last_sample);
    if (march && next[v] < 0 && last_sample < 255) march->none_within[v] = static_cast<std::uint8_t>(last_sample + 1);
  });
  std::vector<char> line(g->Size(), 0);  // 1: a test is needed, then 2: line-like
  for (std::size_t v = 0; v < g->Size(); ++v)
    if (next[v] >= 0) line[v] = line[next[v]] = 1;
  ForEachVoxel(g->Size(), c.threads, [&](std::int32_t v) {
    if (!line[v]) return;
    const char known = line_like ? (*line_like)[v] : 0;
    line[v] = (known ? known == 2 : LineLikeVoxel(*g, v)) ? 2 : 0;
  });
  // The new neighbours (voxel, neighbour), by voxel, each voxel's in the order of the rays found.
  std::vector<std::pair<std::int32_t, std::int32_t>> extra;
  for (std::size_t i = 0; i < g->Size(); ++i) {
    const auto v = static_cast<std::int32_t>(i);
    const std::int32_t w = next[v];
    if (w < 0) continue;
    if (line[v] == 2) extra.emplace_back(v, w);
    if (line[w] == 2) extra.emplace_back(w, v);
  }
  if (extra.empty()) return;
  std::stable_sort(extra.begin(), extra.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  MergeNeighbours(extra, g, gained);
}

GapFill BridgeScanGaps(const VoxelGrid& g, const PerceptionConfig& c, const Eigen::Vector2d& sensor_xy, Regions* r,
                       const RingMarch* march) {
  GapFill fill;
  if (c.scan_gap_per_range > 0.0 && !r->plane.empty()) {
    const std::vector<GapPair> gaps = RingGaps(g, c, sensor_xy, *r, march);
    MergeAcrossGaps(g, c, gaps, r);
    fill.cells.resize(r->plane.size());
    FillGaps(g, c, *r, sensor_xy - g.origin.head<2>(), gaps, &fill);
  }
  fill.cells.resize(r->plane.size());
  return fill;
}

}  // namespace slipnav::perception::internal
