// The perception pipeline: SegmentCloud().

#include <chrono>
#include <cmath>

#include <Eigen/Geometry>

#include "big_vector.h"
#include "boundary.h"
#include "edges.h"
#include "level.h"
#include "regions.h"
#include "slipnav/maps/io/terrain_json.h"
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
void Run(const Cloud& cloud, const PerceptionConfig& c, const Progress& progress, SegmentResult* result);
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
  Run(cloud, config_, progress, result);
}

std::size_t Segmenter::RetainedBytes() const { return pool_ ? pool_->KeptBytes() : 0; }
void Segmenter::ReleaseMemory() {
  if (pool_) pool_->Release();
}

SegmentResult SegmentCloud(const Cloud& cloud, const PerceptionConfig& c, const Progress& progress) {
  return Segmenter(c).Segment(cloud, progress);
}

namespace {

void Run(const Cloud& cloud, const PerceptionConfig& c, const Progress& progress, SegmentResult* result) {
  auto report = [&](std::string_view stage, double f) {
    if (progress) progress(stage, f);
  };
  const auto t_all = Clock::now();
  // Every field anew; the per-point vectors keep their capacity (a stream's next result reuses it).
  SegmentResult& out = *result;
  {
    std::vector<std::int32_t> point_surface = std::move(out.point_surface);
    std::vector<Eigen::Vector3f> points_world = std::move(out.points_world);
    std::vector<Eigen::Vector3d> occupied_world = std::move(out.occupied_world);
    out = SegmentResult{};
    out.point_surface = std::move(point_surface);
    out.points_world = std::move(points_world);
    out.occupied_world = std::move(occupied_world);
    out.point_surface.clear();
    out.points_world.clear();
    out.occupied_world.clear();
  }
  if (cloud.points.empty()) throw InputError("the cloud has no points");

  // Gravity.
  auto t = Clock::now();
  report("levelling", 0.0);
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  switch (c.gravity.mode) {
    case Gravity::Mode::kNone: break;
    case Gravity::Mode::kUp:
      up = c.gravity.up.normalized();
      R = Eigen::Quaterniond::FromTwoVectors(up, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      break;
    case Gravity::Mode::kRotation:
      R = c.gravity.rotation.normalized().toRotationMatrix();
      up = R.transpose() * Eigen::Vector3d::UnitZ();
      break;
    case Gravity::Mode::kAuto:
      up = internal::EstimateUp(cloud.points, c.gravity.up, c.gravity.auto_max_tilt_rad);
      R = Eigen::Quaterniond::FromTwoVectors(up, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      break;
  }
  out.R_world_cloud = R;
  out.up_in_cloud = up;
  const Eigen::Matrix3f Rf = R.cast<float>();
  internal::ReserveOnHugePages(&out.points_world, cloud.points.size());
  out.points_world.resize(cloud.points.size());
  internal::BigVector<char> keep(cloud.points.size(), 0);
  const double r2 = c.max_range_m * c.max_range_m;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    out.points_world[i] = Rf * cloud.points[i];
    const Eigen::Vector3d p = out.points_world[i].cast<double>();
    keep[i] = (p.array() >= c.crop_min.array()).all() && (p.array() <= c.crop_max.array()).all() &&
              cloud.points[i].cast<double>().squaredNorm() <= r2;
    if (!keep[i]) ++out.cropped_points;
  }
  if (out.cropped_points == static_cast<std::int64_t>(cloud.points.size()))
    throw InputError("every one of the " + std::to_string(cloud.points.size()) + " points lies outside the crop box / range");
  out.times.level = Since(t);

  // Voxels and their neighbourhoods, searched once. A sparse cloud (a spinning LiDAR's rings far
  // from the sensor) leaves most voxels without neighbours: then the voxel and the neighbourhood
  // are doubled, up to voxel.max_size_m, and the whole pipeline runs at that scale.
  PerceptionConfig cc = c;
  internal::VoxelGrid g;
  internal::Regions rg;
  for (;;) {
    t = Clock::now();
    report("voxel grid", 0.1);
    internal::BuildVoxelGrid(out.points_world, keep, cloud.mu_s, cc.voxel_m, &g);
    internal::BuildNeighbours(cc.neighbour_radius_m, &g);
    out.voxels = static_cast<std::int64_t>(g.Size());
    out.times.voxelize += Since(t);
    t = Clock::now();
    report("normals", 0.3);
    internal::ComputeNormals(g, cc, &rg);
    out.outlier_voxels = 0;
    for (char o : rg.outlier) out.outlier_voxels += o;
    out.times.normals += Since(t);
    const double fraction = static_cast<double>(out.outlier_voxels) / static_cast<double>(std::max<std::int64_t>(1, out.voxels));
    if (fraction <= cc.coarsen_outlier_fraction || 2.0 * cc.voxel_m > cc.max_voxel_m + 1e-12) break;
    cc.voxel_m *= 2.0;
    cc.neighbour_radius_m *= 2.0;
    cc.boundary_simplify_m *= 2.0;
  }
  out.voxel_m = cc.voxel_m;

  t = Clock::now();
  report("region growing", 0.45);
  internal::GrowRegions(g, cc, &rg);
  out.times.grow = Since(t);

  t = Clock::now();
  report("refits and merging", 0.6);
  internal::RefineRegions(g, cc, &rg);
  internal::MergeRegions(g, cc, &rg);
  internal::AbsorbRegions(g, cc, &rg);
  internal::MergeRegions(g, cc, &rg);  // renumbers without the dissolved regions
  internal::RefitCores(g, cc, &rg);
  internal::FindThinObstacles(g, cc, &rg);
  internal::SnapVerticalObstacles(cc, &rg);
  out.times.refine = Since(t);

  // Surfaces and their boundaries.
  t = Clock::now();
  report("boundaries", 0.75);
  const std::size_t nr = rg.plane.size();
  std::vector<std::vector<std::int32_t>> members(nr);
  for (std::size_t v = 0; v < g.Size(); ++v)
    if (rg.label[v] >= 0) members[rg.label[v]].push_back(static_cast<std::int32_t>(v));
  std::vector<maps::PlanarSurface> surfaces;
  std::vector<std::int32_t> region_surface(nr, -1);
  const double cos_obstacle = std::cos(c.obstacle_slope_rad);
  const maps::io::FrictionLabels labels =
      c.friction_labels.empty() ? maps::io::FrictionLabels{c.default_mu_s, {}} : maps::io::LoadFrictionLabels(c.friction_labels);
  for (std::size_t k = 0; k < nr; ++k) {
    const internal::PlaneFit& f = rg.plane[k];
    if (!f.valid || members[k].size() < 3) continue;
    maps::PlanarSurface s;
    s.n_W = f.n;
    s.offset_m = f.d - f.n.dot(g.origin);
    const bool vertical = f.n.z() < kVerticalNz;
    Eigen::Vector3d e1 = Eigen::Vector3d::UnitX(), e2 = Eigen::Vector3d::UnitY();
    if (vertical) {
      e1 = Eigen::Vector3d::UnitZ().cross(f.n).normalized();
      e2 = f.n.cross(e1);
    }
    std::vector<Eigen::Vector2i> cells;
    cells.reserve(members[k].size());
    for (const std::int32_t v : members[k]) {
      if (!vertical) {
        cells.emplace_back(g.ijk[v].x(), g.ijk[v].y());
      } else {
        const Eigen::Vector3d m = g.moments[v].Mean();
        cells.emplace_back(static_cast<int>(std::floor(m.dot(e1) / g.size)), static_cast<int>(std::floor(m.dot(e2) / g.size)));
      }
    }
    const auto contour = internal::OuterContour(cells, cc.boundary_close_cells, cc.boundary_simplify_m / g.size);
    if (contour.size() < 3) continue;
    for (const auto& q : contour) {
      if (!vertical) {
        const double x = g.origin.x() + q.x() * g.size, y = g.origin.y() + q.y() * g.size;
        s.boundary_W.emplace_back(x, y, s.HeightAt(x, y));
      } else {
        const Eigen::Vector3d p_grid = q.x() * g.size * e1 + q.y() * g.size * e2 - f.d * f.n;
        s.boundary_W.push_back(g.origin + p_grid);
      }
    }
    s.area_m2 = internal::PolygonArea3D(s.boundary_W);
    if (s.area_m2 < c.min_area_m2) continue;
    const internal::Moments& m = rg.moments[k];
    s.inlier_count = static_cast<std::int64_t>(m.n);
    s.fit_rms_m = std::sqrt(f.lambda(0) / m.n);
    // Cov(n) ≈ σ² Σ_{i=1,2} e_i e_iᵀ / s_i, with σ² = s_0 / (N − 3) and s_i the scatter's eigenvalues.
    const double sigma2 = m.n > 3 ? f.lambda(0) / (m.n - 3.0) : 0.0;
    for (int i = 1; i <= 2; ++i)
      if (f.lambda(i) > 0) s.normal_covariance += sigma2 * f.eigvec.col(i) * f.eigvec.col(i).transpose() / f.lambda(i);
    s.traversable = f.n.z() >= cos_obstacle;
    s.mu_s = m.mu_n > 0 ? m.mu_sum / m.mu_n : labels.default_mu_s;
    const Eigen::Vector3d centroid = g.origin + f.centroid;
    for (const auto& region : labels.regions) {
      std::vector<Eigen::Vector3d> poly;
      for (const auto& q : region.polygon_xy) poly.emplace_back(q.x(), q.y(), 0.0);
      if (poly.size() >= 3 && maps::ContainsXY(poly, centroid.x(), centroid.y())) s.mu_s = region.mu_s;
    }
    if (!(s.mu_s > 0.0) || !std::isfinite(s.mu_s)) s.mu_s = labels.default_mu_s;
    region_surface[k] = static_cast<std::int32_t>(surfaces.size());
    surfaces.push_back(std::move(s));
  }
  if (surfaces.empty()) throw InputError("no planar surface found (the cloud is too sparse, too noisy, or too small)");
  internal::BigVector<std::int32_t> voxel_surface(g.Size(), -1);
  for (std::size_t v = 0; v < g.Size(); ++v)
    if (rg.label[v] >= 0) voxel_surface[v] = region_surface[rg.label[v]];
  out.times.boundaries = Since(t);

  t = Clock::now();
  report("edges", 0.85);
  std::vector<maps::Edge> edges;
  std::vector<maps::SurfacePair> pairs;
  {
    // Edges snap the boundaries onto the edge lines; a surface that snapping leaves below the
    // minimum area was a sliver between two others: drop it and build the edges again — until no
    // snapping leaves one (the new edges snap differently; each round drops at least one surface).
    internal::EdgeBorders borders = internal::SampleBorders(g, voxel_surface, cc, surfaces);
    for (;;) {
      std::vector<maps::PlanarSurface> snapped = surfaces;
      edges.clear();
      pairs.clear();
      internal::EdgesFromBorders(borders, g, cc, &snapped, &edges, &pairs);
      std::vector<std::int32_t> remap(surfaces.size(), -1);
      std::vector<maps::PlanarSurface> kept;
      for (std::size_t i = 0; i < snapped.size(); ++i) {
        if (!(snapped[i].area_m2 >= c.min_area_m2)) continue;
        remap[i] = static_cast<std::int32_t>(kept.size());
        kept.push_back(surfaces[i]);
      }
      if (kept.size() == surfaces.size()) {
        surfaces = std::move(snapped);
        break;
      }
      if (kept.empty()) throw InputError("no planar surface found above the minimum area");
      for (auto& v : voxel_surface)
        if (v >= 0) v = remap[v];
      surfaces = std::move(kept);
      // The samples of the first sweep serve again without the slivers (the sweep over every
      // column is most of the cost), unless a sliver shared a column with two other surfaces.
      if (!internal::RemapBorders(remap, &borders)) borders = internal::SampleBorders(g, voxel_surface, cc, surfaces);
    }
  }
  maps::IndexOptions index;
  index.resolution_m = c.index_resolution_m;
  {
    // A wide outdoor scan would need a huge fine index: keep it within about 4 M cells.
    Eigen::Vector2d lo = surfaces.front().boundary_W.front().head<2>(), hi = lo;
    for (const auto& s : surfaces)
      for (const auto& q : s.boundary_W) {
        lo = lo.cwiseMin(q.head<2>());
        hi = hi.cwiseMax(q.head<2>());
      }
    const Eigen::Vector2d ext = hi - lo;
    index.resolution_m = std::max(index.resolution_m, std::sqrt(ext.x() * ext.y() / 4.0e6));
  }
  index.min_normal_z = cos_obstacle;
  out.map = maps::TerrainMap(std::move(surfaces), std::move(edges), std::move(pairs), index);
  out.times.edges = Since(t);

  // Per-point labels and the occupied space off the traversable ground.
  report("occupancy", 0.95);
  out.point_surface.assign(cloud.points.size(), -1);
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const std::int32_t v = g.point_voxel[i];
    if (v >= 0 && !rg.outlier[v]) out.point_surface[i] = voxel_surface[v];
  }
  for (std::size_t v = 0; v < g.Size(); ++v) {
    if (rg.outlier[v]) continue;
    const std::int32_t s = voxel_surface[v];
    if (s >= 0 && out.map.surfaces()[s].traversable) continue;
    const Eigen::Vector3d p = g.WorldCentroid(static_cast<std::int32_t>(v));
    const auto h = out.map.HeightAt(p.x(), p.y());
    if (h && p.z() - *h < c.octomap_min_height_m) continue;
    out.occupied_world.push_back(p);
  }
  out.times.total = Since(t_all);
  report("done", 1.0);
}

}  // namespace

}  // namespace slipnav::perception
