// Ring gaps of a single LiDAR scan: BridgeScanGaps() (docs/perception.md, "Single scans").

#include "scan_gaps.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace slipnav::perception::internal {
namespace {

// Two voxels consecutive along a ray, on ground regions, farther apart than a voxel.
struct GapPair {
  std::int32_t a, b;
};

bool GroundRegion(const Regions& r, std::int32_t label, double min_nz) {
  return label >= 0 && r.plane[label].valid && std::abs(r.plane[label].n.z()) >= min_nz;
}

// Every voxel by azimuth bin and range from the sensor (the world origin).
std::vector<RayHit> RayHits(const VoxelGrid& g, const PerceptionConfig& c) {
  std::vector<RayHit> hits;
  hits.reserve(g.Size());
  for (std::size_t v = 0; v < g.Size(); ++v) {
    const Eigen::Vector3d p = g.WorldCentroid(static_cast<std::int32_t>(v));
    const double range = std::hypot(p.x(), p.y());
    if (range < g.size) continue;
    const auto bin = static_cast<std::int64_t>(std::floor(std::atan2(p.y(), p.x()) / c.scan_gap_azimuth_step_rad));
    hits.push_back({bin, range, static_cast<std::int32_t>(v)});
  }
  std::sort(hits.begin(), hits.end(), [](const RayHit& x, const RayHit& y) {
    if (x.azimuth_bin != y.azimuth_bin) return x.azimuth_bin < y.azimuth_bin;
    return x.range_m != y.range_m ? x.range_m < y.range_m : x.voxel < y.voxel;
  });
  return hits;
}

// Two hits consecutive along one ray, farther apart than neighbours and within a ring gap.
bool AcrossRingGap(const VoxelGrid& g, const PerceptionConfig& c, const RayHit& h0, const RayHit& h1) {
  if (h0.azimuth_bin != h1.azimuth_bin) return false;
  const double gap = h1.range_m - h0.range_m;
  return gap > 1.5 * g.size && gap <= std::min(c.scan_gap_max_m, c.scan_gap_per_range * h0.range_m);
}

// A voxel's neighbourhood is a line: no plane, or a spread across it under a quarter voxel.
bool LineLike(const VoxelGrid& g, std::int32_t v) {
  const Moments m = NeighbourhoodMoments(g, v);
  const PlaneFit f = FitPlane(m);
  return !f.valid || f.lambda(1) / m.n < 0.0625 * g.size * g.size;
}

// Consecutive hits of one ray, both on ground regions, with a gap a ring spacing can explain.
std::vector<GapPair> RingGaps(const VoxelGrid& g, const PerceptionConfig& c, const Regions& r,
                              const std::vector<RayHit>& hits) {
  const double min_nz = std::cos(c.obstacle_slope_rad);
  std::vector<GapPair> gaps;
  for (std::size_t i = 0; i + 1 < hits.size(); ++i) {
    const RayHit &h0 = hits[i], &h1 = hits[i + 1];
    if (!AcrossRingGap(g, c, h0, h1)) continue;
    if (!GroundRegion(r, r.label[h0.voxel], min_nz) || !GroundRegion(r, r.label[h1.voxel], min_nz)) continue;
    gaps.push_back({h0.voxel, h1.voxel});
  }
  return gaps;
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
  constexpr double kWide2 = 0.05 * 0.05;  // [m²]: the spread across (σ²), below which a normal is not trusted
  for (const Moments* side : {&a, &b}) {
    const PlaneFit fs = FitPlane(*side);
    const bool wide = fs.valid && fs.lambda(1) / side->n > kWide2;
    if (wide && AngleBetween(fs.n, f.n) > c.merge_angle_rad) return false;
  }
  return true;
}

// Merges the regions on the two sides of ring gaps where their union is one plane within
// assign_rms_m, the best-supported pairs first. A merged set keeps its lowest id and is refitted;
// the other ids are left empty. Regions that merge with none keep their plane as it is (their
// core refits and vertical snapping stay).
void MergeAcrossGaps(const PerceptionConfig& c, const std::vector<GapPair>& gaps, Regions* r) {
  std::map<std::pair<std::int32_t, std::int32_t>, int> support;
  for (const GapPair& p : gaps) {
    const std::int32_t a = r->label[p.a], b = r->label[p.b];
    if (a != b) ++support[{std::min(a, b), std::max(a, b)}];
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

// The cells of the grid's (i, j) raster on the segment between two voxels' centroids.
void SegmentCells(const VoxelGrid& g, std::int32_t a, std::int32_t b, std::vector<Eigen::Vector2i>* out) {
  const Eigen::Vector2d pa = g.moments[a].Mean().head<2>() / g.size, pb = g.moments[b].Mean().head<2>() / g.size;
  const int steps = static_cast<int>(std::ceil(2.0 * (pb - pa).norm()));
  for (int s = 1; s < steps; ++s) {
    const Eigen::Vector2d q = pa + (pb - pa) * (static_cast<double>(s) / steps);
    out->emplace_back(static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())));
  }
}

}  // namespace

std::vector<RayHit> AddRingNeighbours(const PerceptionConfig& c, VoxelGrid* g) {
  if (!(c.scan_gap_per_range > 0.0) || g->Size() == 0) return {};
  std::vector<RayHit> hits = RayHits(*g, c);
  std::vector<std::vector<std::int32_t>> extra(g->Size());
  bool any = false;
  for (std::size_t i = 0; i + 1 < hits.size(); ++i) {
    const RayHit &h0 = hits[i], &h1 = hits[i + 1];
    if (!AcrossRingGap(*g, c, h0, h1)) continue;
    const double dz = std::abs(g->WorldCentroid(h1.voxel).z() - g->WorldCentroid(h0.voxel).z());
    if (dz > 0.5 * (h1.range_m - h0.range_m)) continue;  // a face, not ground between two rings
    if (LineLike(*g, h0.voxel)) extra[h0.voxel].push_back(h1.voxel), any = true;
    if (LineLike(*g, h1.voxel)) extra[h1.voxel].push_back(h0.voxel), any = true;
  }
  if (!any) return hits;
  BigVector<std::int32_t> start(g->Size() + 1, 0), nb;
  nb.reserve(g->nb.size() + hits.size());
  for (std::size_t v = 0; v < g->Size(); ++v) {
    for (int k = g->nb_start[v]; k < g->nb_start[v + 1]; ++k) nb.push_back(g->nb[k]);
    for (const std::int32_t u : extra[v]) nb.push_back(u);
    start[v + 1] = static_cast<std::int32_t>(nb.size());
  }
  g->nb_start = std::move(start);
  g->nb = std::move(nb);
  return hits;
}

GapFill BridgeScanGaps(const VoxelGrid& g, const PerceptionConfig& c, std::vector<RayHit> hits, Regions* r) {
  GapFill fill;
  if (c.scan_gap_per_range > 0.0 && !r->plane.empty()) {
    // Outliers are no returns: along a ray the voxels on either side of one are consecutive.
    hits.erase(std::remove_if(hits.begin(), hits.end(), [&](const RayHit& h) { return r->outlier[h.voxel] != 0; }),
               hits.end());
    const std::vector<GapPair> gaps = RingGaps(g, c, *r, hits);
    MergeAcrossGaps(c, gaps, r);
    fill.cells.resize(r->plane.size());
    for (const GapPair& p : gaps) {
      const std::int32_t k = r->label[p.a];
      if (k >= 0 && k == r->label[p.b]) SegmentCells(g, p.a, p.b, &fill.cells[k]);
    }
  }
  fill.cells.resize(r->plane.size());
  return fill;
}

}  // namespace slipnav::perception::internal
