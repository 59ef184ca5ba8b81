// The perception pipeline: SegmentCloud().

#include <chrono>
#include <cstdio>
#include <cmath>
#include <functional>
#include <string>
#include <string_view>

#include <Eigen/Geometry>

#include "big_vector.h"
#include "boundary.h"
#include "edges.h"
#include "level.h"
#include "point_fields.h"
#include "regions.h"
#include "scan_gaps.h"
#include "slipnav/perception/pipeline.h"
#include "voxel_grid.h"

namespace slipnav::perception {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Below this |n_z| a surface's boundary is traced in its own vertical plane instead of in XY.
constexpr double kVerticalNz = 0.3;

}  // namespace

namespace {
// `consumable`: nullptr, or cloud.points itself, which the levelled points may take over.
void Run(const Cloud& cloud, std::vector<Eigen::Vector3f>* consumable, const PerceptionConfig& c,
         const Progress& progress, SegmentResult* result);
}  // namespace

Segmenter::Segmenter(PerceptionConfig config) : config_(std::move(config)), pool_(std::make_unique<internal::BlockPool>()) {
  ValidatePerceptionConfig(config_);
}
Segmenter::~Segmenter() = default;
Segmenter::Segmenter(Segmenter&&) noexcept = default;
Segmenter& Segmenter::operator=(Segmenter&&) noexcept = default;

SegmentResult Segmenter::Segment(const Cloud& cloud, const Progress& progress) {
  SegmentResult out;
  Segment(cloud, &out, progress);
  return out;
}

void Segmenter::Segment(const Cloud& cloud, SegmentResult* result, const Progress& progress) {
  SegmentInPool(cloud, nullptr, result, progress);
}

void Segmenter::Segment(Cloud&& cloud, SegmentResult* result, const Progress& progress) {
  SegmentInPool(cloud, &cloud.points, result, progress);
}

void Segmenter::SegmentInPool(const Cloud& cloud, std::vector<Eigen::Vector3f>* consumable, SegmentResult* result,
                              const Progress& progress) {
  // The pool serves the internal arrays of this call only (all of them are gone when Run returns);
  // a Segmenter used from a progress callback has its own scope, and this one's resumes after it.
  if (!pool_) pool_ = std::make_unique<internal::BlockPool>();  // a moved-from Segmenter
  struct Scope {
    internal::BlockPool* pool;
    internal::BlockPool* outer;
    explicit Scope(internal::BlockPool* p) : pool(p), outer(internal::BlockPool::Active()) { pool->Activate(); }
    ~Scope() {
      pool->Deactivate();
      internal::BlockPool::Active() = outer;
    }
  } scope(pool_.get());
  Run(cloud, consumable, config_, progress, result);
}

std::size_t Segmenter::RetainedBytes() const { return pool_ ? pool_->KeptBytes() : 0; }
void Segmenter::ReleaseMemory() {
  if (pool_) pool_->Release();
}

namespace {

// One call: the large arrays come from the heap and go back to it as soon as they are freed (a
// pool would keep the freed ones resident for a next call that does not come, while the result's
// own arrays grow at the end).
SegmentResult SegmentOnce(const Cloud& cloud, std::vector<Eigen::Vector3f>* consumable, const PerceptionConfig& c,
                          const Progress& progress) {
  ValidatePerceptionConfig(c);
  struct NoPool {
    internal::BlockPool* outer{internal::BlockPool::Active()};
    NoPool() { internal::BlockPool::Active() = nullptr; }
    ~NoPool() { internal::BlockPool::Active() = outer; }
  } scope;
  SegmentResult out;
  Run(cloud, consumable, c, progress, &out);
  return out;
}

}  // namespace

SegmentResult SegmentCloud(const Cloud& cloud, const PerceptionConfig& c, const Progress& progress) {
  return SegmentOnce(cloud, nullptr, c, progress);
}

SegmentResult SegmentCloud(Cloud&& cloud, const PerceptionConfig& c, const Progress& progress) {
  return SegmentOnce(cloud, &cloud.points, c, progress);
}

namespace {

using Report = std::function<void(std::string_view, double)>;

// Every field anew; the per-point vectors keep their capacity (a stream's next result reuses it).
void ResetResult(SegmentResult* out) {
  std::vector<std::int32_t> point_surface = std::move(out->point_surface);
  std::vector<Eigen::Vector3f> points_world = std::move(out->points_world);
  std::vector<Eigen::Vector3d> occupied_W = std::move(out->occupancy.occupied_W);
  maps::TerrainMap map = std::move(out->map);
  map.Clear();  // keeps its index's memory
  *out = SegmentResult{};
  out->map = std::move(map);
  out->point_surface = std::move(point_surface);
  out->points_world = std::move(points_world);
  out->occupancy.occupied_W = std::move(occupied_W);
  out->point_surface.clear();
  out->points_world.clear();
  out->occupancy.occupied_W.clear();
}

// Gravity: the up direction in the cloud's frame and the rotation that levels the cloud.
void FindUp(const Cloud& cloud, const Gravity& gravity, int threads, Eigen::Vector3d* up, Eigen::Matrix3d* R) {
  *up = Eigen::Vector3d::UnitZ();
  *R = Eigen::Matrix3d::Identity();
  switch (gravity.mode) {
    case Gravity::Mode::kNone: break;
    case Gravity::Mode::kUp:
      *up = gravity.up.normalized();
      *R = Eigen::Quaterniond::FromTwoVectors(*up, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      break;
    case Gravity::Mode::kRotation:
      *R = gravity.rotation.normalized().toRotationMatrix();
      *up = R->transpose() * Eigen::Vector3d::UnitZ();
      break;
    case Gravity::Mode::kAuto:
      *up = internal::EstimateUp(cloud.points, gravity.up, gravity.auto_max_tilt_rad, threads);
      *R = Eigen::Quaterniond::FromTwoVectors(*up, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      break;
  }
}

// "spans 12.0 x 8.5 x 1.2 m (x -6.0 .. 6.0, ...), 10000 points about 0.10 m apart": what a user
// needs to see that the cloud is not what the configuration expects (units, a crop, a sparse scan).
// `voxel`: per point, its voxel or −1 (cropped); nullptr: every point.
std::string DescribePoints(const std::vector<Eigen::Vector3f>& points, const internal::BigVector<std::int32_t>* voxel) {
  Eigen::AlignedBox3d box;
  std::size_t n = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!voxel || (*voxel)[i] >= 0) {
      box.extend(points[i].cast<double>());
      ++n;
    }
  if (n == 0) return "no points";
  const Eigen::Vector3d e = box.sizes();
  char text[320];
  std::snprintf(text, sizeof text,
                "spans %.3g x %.3g x %.3g m (x %.6g .. %.6g, y %.6g .. %.6g, z %.6g .. %.6g), %zu points about %.2g m "
                "apart",
                e.x(), e.y(), e.z(), box.min().x(), box.max().x(), box.min().y(), box.max().y(), box.min().z(),
                box.max().z(), n, std::sqrt(std::max(e.x() * e.y(), 1e-12) / static_cast<double>(n)));
  std::string out = text;
  const double side = e.head<2>().maxCoeff();
  if (side > internal::kMillimetreCloudSpan_m && side < 1000.0 * internal::kMillimetreCloudSpan_m)
    out += " (in millimetres? give the units: --units mm)";
  return out;
}

std::string FormatCropMiss(const PerceptionConfig& c, const std::string& cloud) {
  char box[240];
  std::snprintf(box, sizeof box, "the crop box x %.6g .. %.6g, y %.6g .. %.6g, z %.6g .. %.6g m and the range %.6g m",
                c.crop_min.x(), c.crop_max.x(), c.crop_min.y(), c.crop_max.y(), c.crop_min.z(), c.crop_max.z(),
                c.max_range_m);
  return "every point lies outside " + std::string(box) + " (crop_min, crop_max, max_range_m); the levelled cloud " +
         cloud;
}

// Levels the points into out->points_world and marks those inside the crop box and range.
// `consumable` (cloud.points, or nullptr): the buffer the levelled points take over, rotated in place.
void LevelAndCrop(const Cloud& cloud, std::vector<Eigen::Vector3f>* consumable, const PerceptionConfig& c,
                  SegmentResult* out, internal::BigVector<char>* keep) {
  Eigen::Vector3d up;
  Eigen::Matrix3d R;
  FindUp(cloud, c.gravity, c.threads, &up, &R);
  out->R_world_cloud = R;
  out->up_in_cloud = up;
  const Eigen::Matrix3f Rf = R.cast<float>();
  const std::size_t n = cloud.points.size();
  std::vector<Eigen::Vector3f>& world = out->points_world;
  if (consumable) {
    world = std::move(*consumable);
  } else {
    internal::ReserveOnHugePages(&world, n);
    world.assign(cloud.points.begin(), cloud.points.end());
  }
  const double r2 = c.max_range_m * c.max_range_m;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f q = world[i];  // as read
    world[i] = Rf * q;
    const Eigen::Vector3d p = world[i].cast<double>();
    (*keep)[i] = (p.array() >= c.crop_min.array()).all() && (p.array() <= c.crop_max.array()).all() &&
                 q.cast<double>().squaredNorm() <= r2;
    if (!(*keep)[i]) ++out->cropped_points;
  }
  if (out->cropped_points == static_cast<std::int64_t>(n))
    throw InputError(FormatCropMiss(c, DescribePoints(out->points_world, nullptr)));
}

// Where the sensor stood, in the levelled frame.
Eigen::Vector2d SensorXY(const SegmentResult& out, const Cloud& cloud) {
  return (out.R_world_cloud * cloud.sensor_m).head<2>();
}

// Each voxel's plane fit on the grid's own neighbourhood, before a single scan's ring gaps are
// bridged: the normal of every voxel whose list the bridging leaves as it is (its outlier test
// too), and, per voxel, whether the neighbourhood is line-like (2) or not (1), which the bridging
// asks of the voxels at the ends of its steps (0: an outlier, not fitted).
void FitsBeforeRingGaps(const internal::VoxelGrid& g, const PerceptionConfig& cc, internal::Regions* rg,
                        std::vector<char>* line_like) {
  const std::size_t n = g.Size();
  rg->voxel_fit.assign(n, internal::VoxelNormal{});
  line_like->assign(n, 0);
  internal::ForEachVoxel(n, cc.threads, [&](std::int32_t v) {
    if (internal::IsOutlierVoxel(g.nb_start[v + 1] - g.nb_start[v], g.Points(v), cc.outlier_min_neighbours,
                                 cc.min_points_per_voxel))
      return;
    const internal::Moments m = internal::NeighbourhoodMoments(g, v);
    const internal::PlaneFit f = internal::FitPlane(m);
    rg->voxel_fit[v] = internal::NormalOf(f);
    (*line_like)[v] = internal::LineLike(g, m, f) ? 2 : 1;
  });
}

// Voxels and their neighbourhoods, searched once, and the normals. A sparse cloud (a spinning
// LiDAR's rings far from the sensor) leaves most voxels without neighbours: then the voxel and the
// neighbourhood are doubled, up to voxel.max_size_m, and the whole pipeline runs at that scale
// (the configuration it runs with goes to *cc). Whether a scale is too sparse is judged on the
// grid's own neighbourhoods, before a single scan's ring gaps are bridged: bridging serves the
// scale kept, and since it only adds neighbours, that scale's outliers stay within the fraction.
void VoxelsAndNormals(const Cloud& cloud, const internal::BigVector<char>& keep, const Report& report,
                      PerceptionConfig* cc, internal::VoxelGrid* g, internal::Regions* rg, internal::RingMarch* march,
                      SegmentResult* out) {
  for (;;) {
    const auto t = Clock::now();
    report("voxel grid", 0.1);
    internal::BuildVoxelGrid(out->points_world, keep, cloud.mu_s, cc->voxel_m, g, internal::kSlabPoints, cc->threads);
    out->voxels = static_cast<std::int64_t>(g->Size());
    // Too sparse once more than the fraction of its voxels are outliers (a count above
    // ⌊fraction · voxels⌋): the lists stop there.
    const double most = std::floor(std::clamp(cc->coarsen_outlier_fraction, 0.0, 1.0) * static_cast<double>(g->Size()));
    internal::SparseStop sparse{cc->outlier_min_neighbours, cc->min_points_per_voxel, static_cast<std::size_t>(most)};
    if (!internal::BuildNeighbours(cc->neighbour_radius_m, cc->threads, g, CanCoarsen(*cc) ? &sparse : nullptr)) {
      out->times.voxelize += Since(t);
      *cc = CoarsenedOnce(*cc);
      continue;
    }
    out->times.voxelize += Since(t);
    auto t_normals = Clock::now();
    report("normals", 0.3);  // at the scale the pipeline runs at only
    std::vector<char> line_like, gained;
    FitsBeforeRingGaps(*g, *cc, rg, &line_like);
    out->times.normals += Since(t_normals);
    const auto t_rings = Clock::now();
    internal::AddRingNeighbours(*cc, SensorXY(*out, cloud), g, &line_like, &gained, march);  // a single scan's rings, across their gaps
    out->times.voxelize += Since(t_rings);
    t_normals = Clock::now();
    out->outlier_voxels = static_cast<std::int64_t>(internal::MarkOutliers(*g, *cc, rg));
    internal::ComputeNormals(*g, *cc, rg, &gained);  // the voxels whose lists grew
    out->times.normals += Since(t_normals);
    break;
  }
  out->voxel_m = cc->voxel_m;
}

// Growing, then refits from each surface's unambiguous core, merging, absorption, the thin
// obstacle faces and vertical snapping (docs/perception.md, stages 5–7).
void GrowAndRefine(const internal::VoxelGrid& g, const PerceptionConfig& cc, const Report& report, internal::Regions* rg,
                   SegmentResult* out) {
  auto t = Clock::now();
  report("region growing", 0.45);
  internal::GrowRegions(g, cc, rg);
  decltype(rg->voxel_fit)().swap(rg->voxel_fit);  // the voxels' normals serve the growing only
  out->times.grow = Since(t);
  t = Clock::now();
  report("refits and merging", 0.6);
  internal::RefineRegions(g, cc, rg);
  internal::MergeRegions(g, cc, rg);
  internal::AbsorbRegions(g, cc, rg);
  internal::MergeRegions(g, cc, rg);  // renumbers without the dissolved regions
  // The thin obstacle faces are searched among the voxels no region took by one thread while the
  // others refit the cores: the search reads the labels only, the refits write planes and moments
  // only, and the faces are labelled once both are done.
  internal::UnlabelledSets left_whole;
  internal::ThinObstacles faces;
  internal::RefitCores(g, cc, rg, [&] { faces = internal::FindThinObstacleSets(g, cc, *rg, &left_whole); });
  internal::AddThinObstacles(faces, rg);
  internal::FindRoughGround(g, cc, rg, &left_whole);
  internal::SnapVerticalObstacles(cc, rg);
  out->times.refine = Since(t);
}

// The parts of region k: the boundary polygon of each connected set of its voxels' cells (with
// the ring gaps bridged), traced in XY, or in its own plane for a vertical region; and, per member
// voxel, its part (−1: none). A region is one plane but may hold several parts (ring arcs of one
// road whose gaps were not bridged, ground on both sides of an obstacle): each is a surface.
struct RegionParts {
  std::vector<std::vector<Eigen::Vector3d>> boundaries_W;
  std::vector<int> member_part;
};
RegionParts RegionBoundaries(const internal::VoxelGrid& g, const PerceptionConfig& cc, const internal::PlaneFit& f,
                             const std::vector<std::int32_t>& members, const std::vector<Eigen::Vector2i>& gap_cells,
                             const maps::PlanarSurface& plane) {
  const bool vertical = f.n.z() < kVerticalNz;
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX(), e2 = Eigen::Vector3d::UnitY();
  if (vertical) {
    e1 = Eigen::Vector3d::UnitZ().cross(f.n).normalized();
    e2 = f.n.cross(e1);
  }
  std::vector<Eigen::Vector2i> cells;
  cells.reserve(members.size() + gap_cells.size());
  for (const std::int32_t v : members) {
    if (!vertical) {
      cells.emplace_back(g.ijk[v].x(), g.ijk[v].y());
    } else {
      const Eigen::Vector3d m = g.Mean(v);
      cells.emplace_back(static_cast<int>(std::floor(m.dot(e1) / g.size)), static_cast<int>(std::floor(m.dot(e2) / g.size)));
    }
  }
  if (!vertical) cells.insert(cells.end(), gap_cells.begin(), gap_cells.end());  // ring gaps bridged
  // Parts below the minimum area are not traced (the largest always is: its area decides).
  const auto min_cells = static_cast<std::size_t>(std::ceil(cc.min_area_m2 / (g.size * g.size)));
  internal::Contours contours =
      internal::OuterContours(cells, cc.boundary_close_cells, cc.boundary_simplify_m / g.size, min_cells);
  RegionParts parts;
  parts.member_part.assign(contours.cell_component.begin(), contours.cell_component.begin() + members.size());
  for (const auto& contour : contours.outer) {
    std::vector<Eigen::Vector3d>& boundary_W = parts.boundaries_W.emplace_back();
    if (contour.size() < 3) continue;
    for (const auto& q : contour) {
      if (!vertical) {
        const double x = g.origin.x() + q.x() * g.size, y = g.origin.y() + q.y() * g.size;
        boundary_W.emplace_back(x, y, plane.HeightAt(x, y));
      } else {
        const Eigen::Vector3d p_grid = q.x() * g.size * e1 + q.y() * g.size * e2 - f.d * f.n;
        boundary_W.push_back(g.origin + p_grid);
      }
    }
  }
  return parts;
}

// A plane fitted to the moments m, its fit statistics, traversability and friction, as a surface
// without a boundary.
maps::PlanarSurface RegionSurface(const internal::VoxelGrid& g, const internal::PlaneFit& f, const internal::Moments& m,
                                  const PerceptionConfig& c) {
  maps::PlanarSurface s;
  s.n_W = f.n;
  s.offset_m = f.d - f.n.dot(g.origin);
  s.inlier_count = static_cast<std::int64_t>(m.n);
  s.fit_rms_m = std::sqrt(f.lambda(0) / m.n);
  // Cov(n) ≈ σ² Σ_{i=1,2} e_i e_iᵀ / s_i, with σ² = s_0 / (N − 3) and s_i the scatter's eigenvalues.
  const double sigma2 = m.n > 3 ? f.lambda(0) / (m.n - 3.0) : 0.0;
  for (int i = 1; i <= 2; ++i)
    if (f.lambda(i) > 0) s.normal_covariance += sigma2 * f.eigvec.col(i) * f.eigvec.col(i).transpose() / f.lambda(i);
  s.traversable = f.n.z() >= std::cos(c.obstacle_slope_rad);
  s.mu_s = m.mu_n > 0 ? m.mu_sum / m.mu_n : c.default_mu_s;
  const Eigen::Vector3d centroid = g.origin + f.centroid;
  for (const auto& region : c.friction_regions) {
    std::vector<Eigen::Vector3d> poly;
    for (const auto& q : region.polygon_xy) poly.emplace_back(q.x(), q.y(), 0.0);
    if (poly.size() >= 3 && maps::ContainsXY(poly, centroid.x(), centroid.y())) s.mu_s = region.mu_s;
  }
  if (!(s.mu_s > 0.0) || !std::isfinite(s.mu_s)) s.mu_s = c.default_mu_s;
  return s;
}

// The surface of one part of a region: the region's plane and statistics, the part's boundary;
// false (nothing appended) where the part is below the minimum area.
bool AddPartSurface(const maps::PlanarSurface& region, std::vector<Eigen::Vector3d>* boundary_W, double min_area_m2,
                    std::vector<maps::PlanarSurface>* surfaces) {
  const double area_m2 = internal::PolygonArea3D(*boundary_W);
  if (!(area_m2 >= min_area_m2)) return false;
  maps::PlanarSurface& s = surfaces->emplace_back(region);
  s.boundary_W = std::move(*boundary_W);
  s.area_m2 = area_m2;
  return true;
}

// The ramps across ring gaps (scan_gaps.h), one surface per part of at least the minimum area:
// the plane through the rings' ends, its RMS the roughness, no returns of its own (inlier_count
// 0), the friction of the two rings' points.
void RampSurfaces(const internal::VoxelGrid& g, const internal::Regions& rg, const internal::GapFill& fill,
                  const PerceptionConfig& c, const PerceptionConfig& cc, std::vector<maps::PlanarSurface>* surfaces) {
  for (const internal::GapFill::Ramp& ramp : fill.ramps) {
    internal::Moments m = ramp.ends;
    m.mu_sum = rg.moments[ramp.inner].mu_sum + rg.moments[ramp.outer].mu_sum;
    m.mu_n = rg.moments[ramp.inner].mu_n + rg.moments[ramp.outer].mu_n;
    maps::PlanarSurface s = RegionSurface(g, ramp.plane, m, c);
    s.inlier_count = 0;
    RegionParts parts = RegionBoundaries(g, cc, ramp.plane, {}, ramp.cells, s);
    for (auto& boundary_W : parts.boundaries_W)
      if (!boundary_W.empty()) AddPartSurface(s, &boundary_W, c.min_area_m2, surfaces);
  }
}

// The surfaces of the regions, one per part of at least the minimum area, and each voxel's surface
// (−1: none) into *voxel_surface. A part's surface has its region's plane and statistics, and the
// points of its own voxels as its inliers.
std::vector<maps::PlanarSurface> BuildSurfaces(const internal::VoxelGrid& g, const internal::Regions& rg,
                                               const internal::GapFill& fill, const PerceptionConfig& c,
                                               const PerceptionConfig& cc,
                                               internal::BigVector<std::int32_t>* voxel_surface) {
  const std::size_t nr = rg.plane.size();
  std::vector<std::vector<std::int32_t>> members(nr);
  for (std::size_t v = 0; v < g.Size(); ++v)
    if (rg.label[v] >= 0) members[rg.label[v]].push_back(static_cast<std::int32_t>(v));
  // Each region's surface and boundaries on threads (its own slots), the surfaces in region order.
  std::vector<maps::PlanarSurface> regions(nr);
  std::vector<RegionParts> region_parts(nr);
  ParallelFor(static_cast<std::int64_t>(nr), ThreadCount(cc.threads), [&](std::int64_t k, int) {
    if (!rg.plane[k].valid || members[k].size() < 3) return;
    regions[k] = RegionSurface(g, rg.plane[k], rg.moments[k], c);
    region_parts[k] = RegionBoundaries(g, cc, rg.plane[k], members[k], fill.cells[k], regions[k]);
  });
  std::vector<maps::PlanarSurface> surfaces;
  for (std::size_t k = 0; k < nr; ++k) {
    if (!rg.plane[k].valid || members[k].size() < 3) continue;
    const maps::PlanarSurface& region = regions[k];
    RegionParts& parts = region_parts[k];
    std::vector<std::int32_t> part_surface(parts.boundaries_W.size(), -1);
    std::vector<double> part_points(parts.boundaries_W.size(), 0.0);
    for (std::size_t i = 0; i < members[k].size(); ++i)
      if (parts.member_part[i] >= 0) part_points[parts.member_part[i]] += g.Points(members[k][i]);
    for (std::size_t p = 0; p < parts.boundaries_W.size(); ++p) {
      if (parts.boundaries_W[p].empty()) continue;
      const auto id = static_cast<std::int32_t>(surfaces.size());
      if (!AddPartSurface(region, &parts.boundaries_W[p], c.min_area_m2, &surfaces)) continue;
      if (parts.boundaries_W.size() > 1) surfaces.back().inlier_count = static_cast<std::int64_t>(part_points[p]);
      part_surface[p] = id;
    }
    // The voxels of parts too small for a surface stay on the region's largest (ground, not
    // occupied space).
    for (std::size_t i = 0; i < members[k].size(); ++i) {
      const int p = parts.member_part[i];
      const std::int32_t own = p >= 0 ? part_surface[p] : -1;
      (*voxel_surface)[members[k][i]] = own >= 0 ? own : part_surface.empty() ? -1 : part_surface[0];
    }
  }
  RampSurfaces(g, rg, fill, c, cc, &surfaces);
  if (surfaces.empty()) throw InputError("no planar surface found (the cloud is too sparse, too noisy, or too small)");
  return surfaces;
}

// The border samples of the voxel columns, and one where two planes meet inside a ring gap (no
// columns touch there): the meeting point, and the second surface's voxel beyond it.
internal::EdgeBorders SampleBordersAndCreases(const internal::VoxelGrid& g, const internal::BigVector<std::int32_t>& voxel_surface,
                                              const PerceptionConfig& cc, const std::vector<maps::PlanarSurface>& surfaces,
                                              const std::vector<internal::GapFill::Crease>& creases) {
  internal::EdgeBorders borders = internal::SampleBorders(g, voxel_surface, cc, surfaces);
  for (const auto& k : creases) {
    const std::int32_t sa = voxel_surface[k.a], sb = voxel_surface[k.b];
    if (sa < 0 || sb < 0 || sa == sb || !surfaces[sa].traversable || !surfaces[sb].traversable) continue;
    internal::Border& br = borders.borders[{std::min(sa, sb), std::max(sa, sb)}];
    br.mid.push_back(g.origin.head<2>() + k.at);
    br.side_b.push_back(g.WorldCentroid(sa < sb ? k.b : k.a).head<2>());
  }
  return borders;
}

// Per traversable surface, its voxels' centroids in world XY, sorted by x (the ground snapping
// must keep; only traversable surfaces have edges), each surface's sorted on threads.
std::vector<std::vector<Eigen::Vector2d>> MemberCentroidsXY(const internal::VoxelGrid& g,
                                                            const internal::BigVector<std::int32_t>& voxel_surface,
                                                            const std::vector<maps::PlanarSurface>& surfaces,
                                                            int threads) {
  std::vector<std::vector<Eigen::Vector2d>> xy(surfaces.size());
  for (std::size_t v = 0; v < g.Size(); ++v)
    if (voxel_surface[v] >= 0 && surfaces[voxel_surface[v]].traversable)
      xy[voxel_surface[v]].push_back(g.WorldCentroid(v).head<2>());
  ParallelFor(static_cast<std::int64_t>(xy.size()), ThreadCount(threads), [&](std::int64_t k, int) {
    std::sort(xy[k].begin(), xy[k].end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
    });
  });
  return xy;
}

// Edges snap the boundaries onto the edge lines, keeping each surface's own voxels inside; a
// surface that the lines would cut below the minimum area (its voxels or not) is a sliver between
// two others: drop it and build the edges again — until no snapping leaves one (the new edges snap
// differently; each round drops at least one surface).
void EdgesWithoutSlivers(const internal::VoxelGrid& g, const PerceptionConfig& c, const PerceptionConfig& cc,
                         const std::vector<internal::GapFill::Crease>& creases,
                         std::vector<maps::PlanarSurface>* surfaces, internal::BigVector<std::int32_t>* voxel_surface,
                         std::vector<maps::Edge>* edges, std::vector<maps::SurfacePair>* pairs) {
  internal::EdgeBorders borders = SampleBordersAndCreases(g, *voxel_surface, cc, *surfaces, creases);
  std::vector<std::vector<Eigen::Vector2d>> members_xy = MemberCentroidsXY(g, *voxel_surface, *surfaces, cc.threads);
  // What each round found serves the next: only the pairs and surfaces that lost a sliver change.
  internal::EdgeMemo memo;
  for (;;) {
    std::vector<maps::PlanarSurface> snapped = *surfaces;
    edges->clear();
    pairs->clear();
    std::vector<double> cut_area_m2;
    internal::EdgesFromBorders(borders, g, cc, members_xy, &snapped, edges, pairs, &cut_area_m2, &memo);
    std::vector<std::int32_t> remap(surfaces->size(), -1);
    std::vector<maps::PlanarSurface> kept;
    for (std::size_t i = 0; i < snapped.size(); ++i) {
      if (!(cut_area_m2[i] >= c.min_area_m2)) continue;
      remap[i] = static_cast<std::int32_t>(kept.size());
      kept.push_back((*surfaces)[i]);
    }
    if (kept.size() == surfaces->size()) {
      *surfaces = std::move(snapped);
      return;
    }
    if (kept.empty()) throw InputError("no planar surface found above the minimum area");
    internal::RemapEdgeMemo(remap, *surfaces, &memo);
    for (auto& v : *voxel_surface)
      if (v >= 0) v = remap[v];
    *surfaces = std::move(kept);
    std::vector<std::vector<Eigen::Vector2d>> kept_xy(surfaces->size());
    for (std::size_t i = 0; i < remap.size(); ++i)
      if (remap[i] >= 0) kept_xy[remap[i]] = std::move(members_xy[i]);
    members_xy = std::move(kept_xy);
    // The samples of the first sweep serve again without the slivers (the sweep over every
    // column is most of the cost), unless a sliver shared a column with two other surfaces.
    if (!internal::RemapBorders(remap, &borders))
      borders = SampleBordersAndCreases(g, *voxel_surface, cc, *surfaces, creases);
  }
}

// The 2.5D index's settings: the configured resolution, coarsened so that a wide outdoor scan
// keeps the index within about 4 M cells.
maps::IndexOptions IndexFor(const std::vector<maps::PlanarSurface>& surfaces, const PerceptionConfig& c) {
  maps::IndexOptions index;
  index.resolution_m = c.index_resolution_m;
  Eigen::Vector2d lo = surfaces.front().boundary_W.front().head<2>(), hi = lo;
  for (const auto& s : surfaces)
    for (const auto& q : s.boundary_W) {
      lo = lo.cwiseMin(q.head<2>());
      hi = hi.cwiseMax(q.head<2>());
    }
  const Eigen::Vector2d ext = hi - lo;
  index.resolution_m = std::max(index.resolution_m, std::sqrt(ext.x() * ext.y() / 4.0e6));
  index.min_normal_z = std::cos(c.obstacle_slope_rad);
  return index;
}

// Per-point labels, and the occupied space: voxels off the traversable ground, farther from the
// ground surface at their XY than octomap.min_height_m.
void LabelsAndOccupancy(const Cloud& cloud, const internal::VoxelGrid& g, const internal::Regions& rg,
                        const internal::BigVector<std::int32_t>& voxel_surface, const PerceptionConfig& c,
                        SegmentResult* out) {
  out->occupancy.resolution_m = c.octomap_resolution_m;
  out->occupancy.frame_origin_m = cloud.origin_m;
  // Both on threads: the points' labels in place, and a flag per occupied voxel, then the occupied
  // voxels taken in voxel order.
  out->point_surface.resize(out->points_world.size());
  internal::ForEachPoint(out->points_world.size(), c.threads, [&](std::int32_t i) {
    const std::int32_t v = g.point_voxel[i];
    out->point_surface[i] = v >= 0 && !rg.outlier[v] ? voxel_surface[v] : -1;
  });
  internal::BigVector<char> occupied(g.Size(), 0);
  internal::ForEachVoxel(g.Size(), c.threads, [&](std::int32_t v) {
    if (rg.outlier[v]) return;
    const std::int32_t s = voxel_surface[v];
    if (s >= 0 && out->map.surfaces()[s].traversable) return;
    const Eigen::Vector3d p = g.WorldCentroid(v);
    const auto h = out->map.HeightAt(p.x(), p.y());
    // Within the height of the surface there: ground. Below it by more (the walls of a box, under
    // its top's boundary) is an obstacle as much as above it.
    occupied[v] = !(h && std::abs(p.z() - *h) < c.octomap_min_height_m);
  });
  std::size_t n_occupied = 0;
  for (std::size_t v = 0; v < g.Size(); ++v) n_occupied += occupied[v] != 0;
  out->occupancy.occupied_W.reserve(n_occupied);
  for (std::size_t v = 0; v < g.Size(); ++v)
    if (occupied[v]) out->occupancy.occupied_W.push_back(g.WorldCentroid(static_cast<std::int32_t>(v)));
}

void Run(const Cloud& cloud, std::vector<Eigen::Vector3f>* consumable, const PerceptionConfig& c,
         const Progress& progress, SegmentResult* result) {
  const Report report = [&](std::string_view stage, double f) {
    if (progress) progress(stage, f);
  };
  const auto t_all = Clock::now();
  SegmentResult& out = *result;
  ResetResult(&out);
  if (cloud.points.empty()) throw InputError("the cloud has no points");

  auto t = Clock::now();
  report("levelling", 0.0);
  internal::BigVector<char> keep(cloud.points.size(), 0);
  LevelAndCrop(cloud, consumable, c, &out, &keep);
  out.times.level = Since(t);

  PerceptionConfig cc = c;
  internal::VoxelGrid g;
  internal::Regions rg;
  internal::RingMarch march;  // the march along the rays, for the bridging too
  VoxelsAndNormals(cloud, keep, report, &cc, &g, &rg, &march, &out);
  internal::BigVector<char>().swap(keep);  // the cropped points have no voxel (point_voxel −1)
  GrowAndRefine(g, cc, report, &rg, &out);
  // The neighbour lists serve the growing and the refits only: they are the largest array after
  // the moments, and the edges' columns come next.
  internal::BigVector<std::int32_t>().swap(g.nb);
  internal::BigVector<std::int32_t>().swap(g.nb_start);
  const internal::GapFill fill = internal::BridgeScanGaps(g, cc, SensorXY(out, cloud), &rg, &march);
  march = internal::RingMarch{};

  t = Clock::now();
  report("boundaries", 0.75);
  internal::BigVector<std::int32_t> voxel_surface(g.Size(), -1);
  std::vector<maps::PlanarSurface> surfaces;
  std::vector<maps::Edge> edges;
  std::vector<maps::SurfacePair> pairs;
  try {
    surfaces = BuildSurfaces(g, rg, fill, c, cc, &voxel_surface);
    out.times.boundaries = Since(t);
    t = Clock::now();
    report("edges", 0.85);
    EdgesWithoutSlivers(g, c, cc, fill.creases, &surfaces, &voxel_surface, &edges, &pairs);
  } catch (const InputError& e) {  // no surface: say what the cloud is like
    throw InputError(std::string(e.what()) + "; the levelled cloud inside the crop box " +
                     DescribePoints(out.points_world, &g.point_voxel));
  }
  const maps::IndexOptions index = IndexFor(surfaces, c);
  out.map.Assign(std::move(surfaces), std::move(edges), std::move(pairs), index, cloud.origin_m, cc.threads);
  out.times.edges = Since(t);

  report("occupancy", 0.95);
  LabelsAndOccupancy(cloud, g, rg, voxel_surface, c, &out);
  out.times.total = Since(t_all);
  report("done", 1.0);
}

}  // namespace

}  // namespace slipnav::perception
