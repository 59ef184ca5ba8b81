// The terrain map and its 2.5D index.

#include "slipnav/maps/terrain_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>  // cross products

#include "slipnav/common/parallel.h"

namespace slipnav::maps {
namespace {

[[noreturn]] void Invalid(const std::string& what) { throw std::invalid_argument("terrain map: " + what); }

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// Distance from p to the segment [a, b] in the plane.
double PointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Do the closed segments [p1, p2] and [q1, q2] intersect?
bool SegmentsIntersect(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2, const Eigen::Vector2d& q1,
                       const Eigen::Vector2d& q2) {
  const Eigen::Vector2d r = p2 - p1, s = q2 - q1;
  const double d1 = Cross2(r, q1 - p1), d2 = Cross2(r, q2 - p1);
  const double d3 = Cross2(s, p1 - q1), d4 = Cross2(s, p2 - q1);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  auto on = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p, double cross) {
    return std::abs(cross) <= 1e-12 * (1.0 + (b - a).squaredNorm()) && p.x() >= std::min(a.x(), b.x()) - 1e-12 &&
           p.x() <= std::max(a.x(), b.x()) + 1e-12 && p.y() >= std::min(a.y(), b.y()) - 1e-12 &&
           p.y() <= std::max(a.y(), b.y()) + 1e-12;
  };
  return on(p1, p2, q1, d1) || on(p1, p2, q2, d2) || on(q1, q2, p1, d3) || on(q1, q2, p2, d4);
}

}  // namespace

double PlanarSurface::InclinationRad() const { return std::acos(std::clamp(n_W.z(), -1.0, 1.0)); }

bool ContainsXY(const std::vector<Eigen::Vector3d>& poly, double x, double y) {
  const size_t n = poly.size();
  bool inside = false;
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const double xi = poly[i].x(), yi = poly[i].y(), xj = poly[j].x(), yj = poly[j].y();
    // On the edge counts as inside (the box first: a point lies in the boxes of few edges, and the
    // length's hypot is the dearest part of the test).
    if (x >= std::min(xi, xj) - 1e-12 && x <= std::max(xi, xj) + 1e-12 && y >= std::min(yi, yj) - 1e-12 &&
        y <= std::max(yi, yj) + 1e-12 &&
        std::abs((xj - xi) * (y - yi) - (yj - yi) * (x - xi)) <= 1e-12 * (1.0 + std::hypot(xj - xi, yj - yi)))
      return true;
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

double DistanceToBoundaryXY(const std::vector<Eigen::Vector3d>& poly, double x, double y) {
  double best = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d p(x, y);
  for (size_t i = 0; i < poly.size(); ++i)
    best = std::min(best, PointSegmentDistance(p, poly[i].head<2>(), poly[(i + 1) % poly.size()].head<2>()));
  return best;
}

bool NearBoundaryXY(const std::vector<Eigen::Vector3d>& poly, double x, double y, double d) {
  const Eigen::Vector2d p(x, y);
  // The boxes are widened by far more than the rounding of their bounds, so that only the edges
  // certainly beyond d are skipped and every other one is decided by the distance itself.
  const double margin = d + 1e-9 * (1.0 + std::abs(x) + std::abs(y) + d);
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector3d& a = poly[i];
    const Eigen::Vector3d& b = poly[(i + 1) % poly.size()];
    if (x < std::min(a.x(), b.x()) - margin || x > std::max(a.x(), b.x()) + margin ||
        y < std::min(a.y(), b.y()) - margin || y > std::max(a.y(), b.y()) + margin)
      continue;
    if (PointSegmentDistance(p, a.head<2>(), b.head<2>()) <= d) return true;
  }
  return false;
}

Eigen::Vector3d PolygonCentroid(const std::vector<Eigen::Vector3d>& poly) {
  // Newell normal, then signed fan triangles along it (also right for non-convex polygons).
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < poly.size(); ++i) normal += poly[i].cross(poly[(i + 1) % poly.size()]);
  if (normal.norm() == 0.0) return poly.empty() ? Eigen::Vector3d::Zero() : poly.front();
  normal.normalize();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double area = 0.0;
  for (size_t i = 1; i + 1 < poly.size(); ++i) {
    const double a = 0.5 * (poly[i] - poly[0]).cross(poly[i + 1] - poly[0]).dot(normal);
    sum += a * (poly[0] + poly[i] + poly[i + 1]) / 3.0;
    area += a;
  }
  return area != 0.0 ? Eigen::Vector3d(sum / area) : poly.front();
}

TerrainMap::TerrainMap(std::vector<PlanarSurface> surfaces, std::vector<Edge> edges, std::vector<SurfacePair> pairs,
                       IndexOptions index, const Eigen::Vector3d& frame_origin_m)
    : surfaces_(std::move(surfaces)),
      edges_(std::move(edges)),
      pairs_(std::move(pairs)),
      index_(index),
      frame_origin_m_(frame_origin_m) {
  Validate();
  BuildIndex(1);
}

void TerrainMap::Assign(std::vector<PlanarSurface> surfaces, std::vector<Edge> edges, std::vector<SurfacePair> pairs,
                        IndexOptions index, const Eigen::Vector3d& frame_origin_m, int threads) {
  Clear();
  surfaces_ = std::move(surfaces);
  edges_ = std::move(edges);
  pairs_ = std::move(pairs);
  index_ = index;
  frame_origin_m_ = frame_origin_m;
  try {
    Validate();
    BuildIndex(threads);
  } catch (...) {
    Clear();
    throw;
  }
}

void TerrainMap::Clear() {
  surfaces_.clear();
  edges_.clear();
  pairs_.clear();
  index_ = IndexOptions{};
  frame_origin_m_.setZero();
  origin_.setZero();
  max_xy_.setZero();
  nx_ = ny_ = 0;
  cell_surfaces_.Clear();
  cell_edges_.Clear();
}

void TerrainMap::CellLists::Clear() {
  tiles_x = 0;
  tile_slot.clear();
  start.clear();
  values.clear();
}

void TerrainMap::Validate() const {
  if (!Finite(frame_origin_m_)) Invalid("frame_origin_m must be finite");
  if (!(index_.resolution_m > 0.0) || !std::isfinite(index_.resolution_m))
    Invalid("index resolution_m = " + std::to_string(index_.resolution_m) + ": must be > 0");
  const SurfaceId ns = static_cast<SurfaceId>(surfaces_.size());
  for (SurfaceId i = 0; i < ns; ++i) {
    const PlanarSurface& s = surfaces_[i];
    const std::string who = "surface " + std::to_string(i);
    if (!Finite(s.n_W) || std::abs(s.n_W.norm() - 1.0) > 1e-9) Invalid(who + ": normal must be a unit vector");
    if (s.n_W.z() < 0.0) Invalid(who + ": normal must point up (n_z >= 0)");
    if (!std::isfinite(s.offset_m)) Invalid(who + ": offset_m must be finite");
    if (s.boundary_W.size() < 3) Invalid(who + ": boundary needs at least 3 points");
    for (const auto& p : s.boundary_W)
      if (!Finite(p)) Invalid(who + ": boundary has a non-finite point");
    if (!(s.mu_s > 0.0) || !std::isfinite(s.mu_s)) Invalid(who + ": mu_s must be > 0");
  }
  for (size_t e = 0; e < edges_.size(); ++e) {
    const Edge& ed = edges_[e];
    const std::string who = "edge " + std::to_string(e);
    if (ed.surface1 < 0 || ed.surface1 >= ns || ed.surface2 < 0 || ed.surface2 >= ns)
      Invalid(who + ": surface ids out of range");
    if (!Finite(ed.a_W) || !Finite(ed.b_W) || !std::isfinite(ed.dihedral_rad) || !std::isfinite(ed.step_height_m))
      Invalid(who + ": non-finite value");
  }
  for (size_t p = 0; p < pairs_.size(); ++p) {
    const SurfacePair& pr = pairs_[p];
    if (pr.surface1 < 0 || pr.surface1 >= ns || pr.surface2 < 0 || pr.surface2 >= ns ||
        pr.edge < -1 || pr.edge >= static_cast<EdgeId>(edges_.size()))
      Invalid("pair " + std::to_string(p) + ": ids out of range");
  }
}

bool TerrainMap::CellOf(double x, double y, int* ix, int* iy) const {
  if (nx_ == 0) return false;
  const double fx = (x - origin_.x()) / index_.resolution_m, fy = (y - origin_.y()) / index_.resolution_m;
  if (!(fx >= 0.0 && fy >= 0.0 && fx <= nx_ && fy <= ny_)) return false;  // also rejects NaN
  *ix = std::min(static_cast<int>(fx), nx_ - 1);
  *iy = std::min(static_cast<int>(fy), ny_ - 1);
  return true;
}

namespace {

// The index's grid: cells of r from lo, nx × ny of them.
struct IndexGrid {
  Eigen::Vector2d lo;
  double r;
  int nx, ny;
  Eigen::Vector2d Center(int ix, int iy) const { return {lo.x() + (ix + 0.5) * r, lo.y() + (iy + 0.5) * r}; }
  // Cell of a coordinate, clamped while still a double (a point far off the map must not overflow int).
  int Cell(double v, double origin, int n, int pad) const {
    return static_cast<int>(std::clamp(std::floor((v - origin) / r) + pad, 0.0, static_cast<double>(n - 1)));
  }
  // The cells of the box spanned by a and b, one cell of margin on each side.
  void Range(const Eigen::Vector2d& a, const Eigen::Vector2d& b, int* x0, int* x1, int* y0, int* y1) const {
    *x0 = Cell(std::min(a.x(), b.x()), lo.x(), nx, -1);
    *x1 = Cell(std::max(a.x(), b.x()), lo.x(), nx, +1);
    *y0 = Cell(std::min(a.y(), b.y()), lo.y(), ny, -1);
    *y1 = Cell(std::max(a.y(), b.y()), lo.y(), ny, +1);
  }
};

}  // namespace

// One counting sort of the (cell, value) pairs into flat lists, in the order found. No per-cell
// vector: a long map has a million cells, and a million small allocations cost more than the rest
// of the index. Only the tiles with entries get slots: a scan's stray returns can stretch the
// index over millions of cells that hold nothing.
void TerrainMap::CellLists::Build(int nx, int ny, std::vector<Entry>* found) {
  tiles_x = (nx + kTile - 1) / kTile;
  const int tiles_y = (ny + kTile - 1) / kTile;
  const auto tile_of = [&](std::int32_t cell) {
    return static_cast<std::size_t>(cell / nx / kTile) * tiles_x + cell % nx / kTile;
  };
  // The tiles with entries, in tile order, each kTile² slots; then each entry's cell becomes its slot.
  tile_slot.assign(static_cast<std::size_t>(tiles_x) * tiles_y, 0);
  for (const Entry& e : *found) tile_slot[tile_of(e.cell)] = 1;
  std::int32_t slots = 0;
  for (std::int32_t& t : tile_slot) {
    t = t ? slots : -1;
    if (t >= 0) slots += kTile * kTile;
  }
  for (Entry& e : *found) e.cell = tile_slot[tile_of(e.cell)] + e.cell / nx % kTile * kTile + e.cell % nx % kTile;
  // A counting sort of the entries on their slot: the counts summed up give each slot's end;
  // placing the entries from the last down leaves it at the slot's start, each slot's entries in
  // their order.
  start.assign(static_cast<std::size_t>(slots) + 1, 0);
  for (const Entry& e : *found) ++start[static_cast<std::size_t>(e.cell)];
  for (std::size_t k = 1; k < start.size() - 1; ++k) start[k] += start[k - 1];
  values.resize(found->size());
  for (auto e = found->rbegin(); e != found->rend(); ++e) values[static_cast<std::size_t>(--start[static_cast<std::size_t>(e->cell)])] = e->value;
  start.back() = static_cast<std::int32_t>(found->size());
  found->clear();
}

namespace {

// Marks the cells of window [x0, x1] × [y0, y1] near the polygon's boundary (1: the centre within
// half a diagonal of a side, so the polygon test is needed there). The margin is widened by a part
// in a million: a vertex on a cell's corner (perception's boundaries lie on its voxel grid) is
// exactly half a diagonal from the centre, and rounding must not leave that cell unmarked.
void MarkBoundaryCells(const PlanarSurface& s, const IndexGrid& g, int x0, int x1, int y0, int y1, std::vector<char>* mark) {
  const int w = x1 - x0 + 1;
  const double half_diagonal = 0.5 * std::sqrt(2.0) * g.r * (1.0 + 1e-6);
  const size_t nv = s.boundary_W.size();
  for (size_t k = 0; k < nv; ++k) {
    const Eigen::Vector2d p = s.boundary_W[k].head<2>(), q = s.boundary_W[(k + 1) % nv].head<2>();
    int sx0, sx1, sy0, sy1;
    g.Range(p, q, &sx0, &sx1, &sy0, &sy1);
    for (int iy = std::max(sy0, y0); iy <= std::min(sy1, y1); ++iy)
      for (int ix = std::max(sx0, x0); ix <= std::min(sx1, x1); ++ix)
        if (PointSegmentDistance(g.Center(ix, iy), p, q) <= half_diagonal)
          (*mark)[static_cast<size_t>(iy - y0) * w + (ix - x0)] = 1;
  }
}

// Marks the window's cells wholly inside the polygon (2), by scanlines through the cell centres
// with ContainsXY's crossing rule: each side adds its crossings to the rows it spans (a side crosses
// row iy when its ends lie on either side of the row's centre line), then each row's crossings,
// sorted, pair up into runs of inside cells. (Testing every side against every row cost rows ×
// sides: quadratic in the length of a long surface.)
void MarkInsideCells(const PlanarSurface& s, const IndexGrid& g, int x0, int x1, int y0, int y1, std::vector<char>* mark,
                     std::vector<std::pair<int, double>>* crossings) {
  const int w = x1 - x0 + 1;
  const Eigen::Vector2d lo = g.lo;
  const double r = g.r;
  const size_t nv = s.boundary_W.size();
  crossings->clear();
  for (size_t k = 0; k < nv; ++k) {
    const Eigen::Vector3d& p = s.boundary_W[k];
    const Eigen::Vector3d& q = s.boundary_W[(k + 1) % nv];
    const double ya = std::min(p.y(), q.y()), yb = std::max(p.y(), q.y());
    const int r0 = static_cast<int>(std::clamp(std::floor((ya - lo.y()) / r - 0.5) - 1.0, double(y0), double(y1)));
    const int r1 = static_cast<int>(std::clamp(std::ceil((yb - lo.y()) / r - 0.5) + 1.0, double(y0), double(y1)));
    for (int iy = r0; iy <= r1; ++iy) {
      const double yc = lo.y() + (iy + 0.5) * r;
      if ((p.y() > yc) != (q.y() > yc))
        crossings->emplace_back(iy, p.x() + (yc - p.y()) * (q.x() - p.x()) / (q.y() - p.y()));
    }
  }
  std::sort(crossings->begin(), crossings->end());
  const auto& cr = *crossings;
  for (size_t k = 0; k + 1 < cr.size();) {
    const int iy = cr[k].first;
    size_t e = k;
    while (e < cr.size() && cr[e].first == iy) ++e;
    for (size_t j = k; j + 1 < e; j += 2) {
      const int ia = std::max(x0, static_cast<int>(std::ceil((cr[j].second - lo.x()) / r - 0.5)));
      const int ib = std::min(x1, static_cast<int>(std::floor((cr[j + 1].second - lo.x()) / r - 0.5)));
      for (int ix = ia; ix <= ib; ++ix) {
        char& m = (*mark)[static_cast<size_t>(iy - y0) * w + (ix - x0)];
        if (m == 0) m = 2;
      }
    }
    k = e;
  }
}

}  // namespace

namespace {

// The runs' entries one after the other, into *all (emptied first); the runs are emptied.
template <class Entry>
void JoinRuns(std::vector<std::vector<Entry>>* runs, std::vector<Entry>* all) {
  std::size_t entries = 0;
  for (const auto& f : *runs) entries += f.size();
  all->clear();
  all->reserve(entries);
  for (auto& f : *runs) {
    all->insert(all->end(), f.begin(), f.end());
    std::vector<Entry>().swap(f);
  }
  runs->clear();
}

}  // namespace

void TerrainMap::BuildIndex(int threads) {
  if (surfaces_.empty()) return;
  Eigen::Vector2d lo = surfaces_.front().boundary_W.front().head<2>(), hi = lo;
  for (const auto& s : surfaces_)
    for (const auto& p : s.boundary_W) {
      lo = lo.cwiseMin(p.head<2>());
      hi = hi.cwiseMax(p.head<2>());
    }
  const double r = index_.resolution_m;
  origin_ = lo;
  max_xy_ = hi;
  const double cells_x = std::ceil((hi.x() - lo.x()) / r), cells_y = std::ceil((hi.y() - lo.y()) / r);
  if (cells_x * cells_y > 1e7)  // about 1 GB of lists at the limit before (found by fuzzing); perception stays under 4 M
    Invalid("index of " + std::to_string(cells_x) + " x " + std::to_string(cells_y) +
            " cells: resolution_m too fine for the map's extent");
  nx_ = std::max(1, static_cast<int>(cells_x));
  ny_ = std::max(1, static_cast<int>(cells_y));
  const IndexGrid g{lo, r, nx_, ny_};

  // Surfaces → cells: every cell within half a diagonal of the polygon (conservative). Entries are
  // 2·id + 1 for a cell wholly inside the surface, 2·id for one on its boundary, surface by surface
  // (so each cell's entries come out in id order). The surfaces go in fixed runs, each run's
  // entries found by one thread and the runs joined in order: the same lists for any count.
  constexpr std::int64_t kRun = 64;
  const std::int64_t runs = (static_cast<std::int64_t>(surfaces_.size()) + kRun - 1) / kRun;
  std::vector<std::vector<CellLists::Entry>> found_in(static_cast<std::size_t>(runs));
  ParallelFor(runs, ThreadCount(threads), [&](std::int64_t run, int) {
    std::vector<CellLists::Entry>& found = found_in[static_cast<std::size_t>(run)];
    std::vector<char> mark;
    std::vector<std::pair<int, double>> crossings;  // (row, x) where a side crosses a row's centre line
    const auto end = std::min<std::int64_t>((run + 1) * kRun, static_cast<std::int64_t>(surfaces_.size()));
    for (auto id = static_cast<SurfaceId>(run * kRun); id < static_cast<SurfaceId>(end); ++id) {
      const PlanarSurface& s = surfaces_[id];
      if (s.n_W.z() < index_.min_normal_z) continue;  // steep: never "under" a point
      Eigen::Vector2d a = s.boundary_W.front().head<2>(), b = a;
      for (const auto& p : s.boundary_W) {
        a = a.cwiseMin(p.head<2>());
        b = b.cwiseMax(p.head<2>());
      }
      int x0, x1, y0, y1;
      g.Range(a, b, &x0, &x1, &y0, &y1);
      const int w = x1 - x0 + 1, h = y1 - y0 + 1;
      mark.assign(static_cast<size_t>(w) * h, 0);
      MarkBoundaryCells(s, g, x0, x1, y0, y1, &mark);
      MarkInsideCells(s, g, x0, x1, y0, y1, &mark, &crossings);
      for (int iy = y0; iy <= y1; ++iy)
        for (int ix = x0; ix <= x1; ++ix) {
          const char m = mark[static_cast<size_t>(iy - y0) * w + (ix - x0)];
          if (m) found.push_back({iy * nx_ + ix, 2 * id + (m == 2 ? 1 : 0)});
        }
    }
  });
  std::vector<CellLists::Entry> found;
  JoinRuns(&found_in, &found);
  cell_surfaces_.Build(nx_, ny_, &found);

  // Edges → cells, the same way.
  const double half_diagonal = 0.5 * std::sqrt(2.0) * r;
  const std::int64_t edge_runs = (static_cast<std::int64_t>(edges_.size()) + kRun - 1) / kRun;
  found_in.resize(static_cast<std::size_t>(edge_runs));
  ParallelFor(edge_runs, ThreadCount(threads), [&](std::int64_t run, int) {
    std::vector<CellLists::Entry>& found_here = found_in[static_cast<std::size_t>(run)];
    const auto end = std::min<std::int64_t>((run + 1) * kRun, static_cast<std::int64_t>(edges_.size()));
    for (auto id = static_cast<EdgeId>(run * kRun); id < static_cast<EdgeId>(end); ++id) {
      const Eigen::Vector2d a = edges_[id].a_W.head<2>(), b = edges_[id].b_W.head<2>();
      int x0, x1, y0, y1;
      g.Range(a, b, &x0, &x1, &y0, &y1);
      for (int iy = y0; iy <= y1; ++iy)
        for (int ix = x0; ix <= x1; ++ix)
          if (PointSegmentDistance(g.Center(ix, iy), a, b) <= half_diagonal) found_here.push_back({iy * nx_ + ix, id});
    }
  });
  JoinRuns(&found_in, &found);
  cell_edges_.Build(nx_, ny_, &found);
}

SurfaceId TerrainMap::SurfaceAt(double x, double y) const {
  int ix, iy;
  if (!CellOf(x, y, &ix, &iy)) return kNoSurface;
  std::int32_t begin, end;
  cell_surfaces_.Range(ix, iy, &begin, &end);
  SurfaceId best = kNoSurface;
  double best_z = 0.0;
  for (std::int32_t k = begin; k < end; ++k) {
    const std::int32_t entry = cell_surfaces_.values[k];
    const SurfaceId id = entry >> 1;
    const PlanarSurface& s = surfaces_[id];
    if (!(entry & 1) && !ContainsXY(s.boundary_W, x, y)) continue;
    const double z = s.HeightAt(x, y);
    if (best == kNoSurface || z > best_z) {
      best = id;
      best_z = z;
    }
  }
  return best;
}

std::optional<double> TerrainMap::HeightAt(double x, double y) const {
  const SurfaceId id = SurfaceAt(x, y);
  if (id == kNoSurface) return std::nullopt;
  return surfaces_[id].HeightAt(x, y);
}

void TerrainMap::SurfacesAt(const Eigen::Matrix2Xd& points_xy, std::vector<SurfaceId>* out) const {
  out->resize(points_xy.cols());
  for (Eigen::Index i = 0; i < points_xy.cols(); ++i) (*out)[i] = SurfaceAt(points_xy(0, i), points_xy(1, i));
}

std::vector<EdgeId> TerrainMap::EdgesCrossed(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  std::vector<EdgeId> found;
  if (nx_ == 0 || edges_.empty() || !a.allFinite() || !b.allFinite()) return found;
  const double r = index_.resolution_m;
  // Cells along the segment: sample it at a quarter cell and take each sample's cell.
  const double len = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(4.0 * len / r)));
  for (int k = 0; k <= steps; ++k) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / steps);
    int ix, iy;
    if (!CellOf(p.x(), p.y(), &ix, &iy)) continue;
    // The cell and its 8 neighbours: an edge listed in a cell lies within half a diagonal of it.
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int cx = ix + dx, cy = iy + dy;
        if (cx < 0 || cy < 0 || cx >= nx_ || cy >= ny_) continue;
        std::int32_t begin, end;
        cell_edges_.Range(cx, cy, &begin, &end);
        for (std::int32_t e = begin; e < end; ++e) {
          const EdgeId id = cell_edges_.values[e];
          if (std::find(found.begin(), found.end(), id) != found.end()) continue;
          if (SegmentsIntersect(a, b, edges_[id].a_W.head<2>(), edges_[id].b_W.head<2>())) found.push_back(id);
        }
      }
  }
  return found;
}

void TerrainMap::ApplyFriction(double default_mu_s, const std::vector<FrictionRegion>& regions) {
  if (!(default_mu_s > 0.0)) Invalid("default mu_s must be > 0");
  for (const auto& reg : regions)
    if (!(reg.mu_s > 0.0) || reg.polygon_xy.size() < 3)
      Invalid("friction region '" + reg.name + "': mu_s must be > 0 and the polygon needs 3 points");
  for (PlanarSurface& s : surfaces_) {
    s.mu_s = default_mu_s;
    const Eigen::Vector3d c = PolygonCentroid(s.boundary_W);
    for (const auto& reg : regions) {
      std::vector<Eigen::Vector3d> poly;
      poly.reserve(reg.polygon_xy.size());
      for (const auto& p : reg.polygon_xy) poly.emplace_back(p.x(), p.y(), 0.0);
      if (ContainsXY(poly, c.x(), c.y())) s.mu_s = reg.mu_s;
    }
  }
}

TerrainMapParts CropTerrainMapParts(const TerrainMap& map, const Eigen::AlignedBox2d& box_xy) {
  const auto& all = map.surfaces();
  std::vector<SurfaceId> new_id(all.size(), kNoSurface);
  std::vector<PlanarSurface> surfaces;
  for (size_t i = 0; i < all.size(); ++i) {
    Eigen::AlignedBox2d bb;
    for (const Eigen::Vector3d& p : all[i].boundary_W) bb.extend(p.head<2>());
    if (!bb.intersects(box_xy)) continue;
    new_id[i] = static_cast<SurfaceId>(surfaces.size());
    surfaces.push_back(all[i]);
  }
  std::vector<EdgeId> new_edge(map.edges().size(), -1);
  std::vector<Edge> edges;
  for (size_t e = 0; e < map.edges().size(); ++e) {
    Edge ed = map.edges()[e];
    if (new_id[ed.surface1] == kNoSurface || new_id[ed.surface2] == kNoSurface) continue;
    ed.surface1 = new_id[ed.surface1];
    ed.surface2 = new_id[ed.surface2];
    new_edge[e] = static_cast<EdgeId>(edges.size());
    edges.push_back(ed);
  }
  std::vector<SurfacePair> pairs;
  for (SurfacePair pr : map.pairs()) {
    if (new_id[pr.surface1] == kNoSurface || new_id[pr.surface2] == kNoSurface) continue;
    pr.surface1 = new_id[pr.surface1];
    pr.surface2 = new_id[pr.surface2];
    pr.edge = pr.edge >= 0 ? new_edge[pr.edge] : -1;
    pairs.push_back(pr);
  }
  return {std::move(surfaces), std::move(edges), std::move(pairs), map.index_options(), map.frame_origin_m()};
}

TerrainMap CropTerrainMap(const TerrainMap& map, const Eigen::AlignedBox2d& box_xy) {
  TerrainMapParts parts = CropTerrainMapParts(map, box_xy);
  return TerrainMap(std::move(parts.surfaces), std::move(parts.edges), std::move(parts.pairs), parts.index,
                    parts.frame_origin_m);
}

}  // namespace slipnav::maps
