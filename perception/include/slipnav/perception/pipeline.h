#pragma once
/// @file
/// The perception pipeline: a recorded cloud → the terrain map (planar surfaces, edges, surface
/// pairs) and the occupied cells for body collision. Stages (docs/perception.md):
///   gravity (levelling) → crop → voxel grid → outlier removal → normals → region growing →
///   least-squares refits and reassignment → merging of near-coplanar neighbours → boundaries →
///   adjacency, edges and pairs → friction → occupancy.
/// All neighbourhoods come from one voxel grid, searched once and shared by every stage (no k-NN).
/// Every parameter lives in PerceptionConfig, read from one YAML file (data/perception.yaml lists
/// the defaults with their documentation).

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "slipnav/maps/occupancy.h"
#include "slipnav/maps/terrain_map.h"
#include "slipnav/perception/cloud.h"
#include "slipnav/common/angles.h"

namespace slipnav::perception {

/// Where "up" is in the cloud's frame.
struct Gravity {
  enum class Mode { kNone, kUp, kRotation, kAuto };
  Mode mode{Mode::kNone};               ///< kNone: the cloud is already levelled (Z up)
  Eigen::Vector3d up{Eigen::Vector3d::UnitZ()};  ///< kUp: the up direction in the cloud's frame
  Eigen::Quaterniond rotation{Eigen::Quaterniond::Identity()};  ///< kRotation: cloud → world
  double auto_max_tilt_rad{DegToRad(45.0)};  ///< kAuto: the floor's normal within 45° of `up`
};

/// Parses "none", "auto", "x,y,z" (an up vector), "rpy:r,p,y" (degrees: cloud → world rotation
/// Rz(y)·Ry(p)·Rx(r)) or "quat:w,x,y,z". @throws std::invalid_argument naming the value.
Gravity ParseGravity(std::string_view text);

struct PerceptionConfig {
  Gravity gravity{};
  // crop (in the levelled frame) [m]
  Eigen::Vector3d crop_min{-1e4, -1e4, -1e4}, crop_max{1e4, 1e4, 1e4};
  double max_range_m{1e4};           ///< from the cloud frame's origin (the sensor)
  // voxel grid
  double voxel_m{0.05};
  double max_voxel_m{0.2};               ///< coarsest voxel of the automatic coarsening
  double coarsen_outlier_fraction{0.3};  ///< coarsen while more voxels than this are outliers (ring gaps not bridged)
  // neighbourhood shared by outlier removal, normals and growing
  double neighbour_radius_m{0.11};
  int outlier_min_neighbours{4};     ///< voxels with fewer occupied neighbours are outliers
  int min_points_per_voxel{1};
  // region growing
  double grow_angle_rad{DegToRad(5.0)};  ///< voxel normal vs the region's plane
  double grow_distance_m{0.025};     ///< voxel centroid to the region's plane
  double seed_max_curvature{0.02};   ///< λ0 / (λ0 + λ1 + λ2) of a seed voxel
  double grow_max_curvature{0.05};   ///< voxels above it join a region but do not grow it
  int refine_iterations{2};          ///< reassignment of voxels to the best-fitting plane, then refit
  double assign_rms_m{0.025};        ///< a voxel joins a plane when its points' RMS distance is below
  // merging and filtering
  double merge_angle_rad{DegToRad(2.0)};
  double merge_distance_m{0.03};
  double min_area_m2{0.1};
  double obstacle_slope_rad{1.0471975511965976};  ///< 60°: steeper surfaces are obstacles
  /// Voxels left over by growing that form a steep plane of at least this many voxels are an
  /// obstacle face too thin for the neighbourhood normals (a 0.1 m riser); 0 disables the pass.
  int thin_obstacle_min_voxels{12};
  /// Rough ground (grass, gravel, a broken verge): voxels left over by growing whose 26-connected
  /// set (at least rough_min_voxels) fits one plane no steeper than obstacle_slope within this RMS
  /// become a surface with that plane, its RMS its roughness (PlanarSurface::fit_rms_m), which
  /// traversability weighs (PoseEvaluatorOptions::max_roughness_m); 0 disables the pass [m].
  double rough_max_rms_m{0.08};
  int rough_min_voxels{20};
  /// Faces within this of vertical are reported vertical (walls, risers, kerbs); 0 disables it.
  double vertical_snap_rad{DegToRad(10.0)};
  // single scans: ring gaps (docs/perception.md, "Single scans")
  /// Two ground voxels consecutive along a ray from the sensor (Cloud::sensor_m), farther apart
  /// than this fraction of their range, are not neighbours across a ring gap; 0 disables bridging.
  double scan_gap_per_range{0.3};
  double scan_gap_max_m{4.0};                      ///< the widest ring gap bridged [m]
  /// A ring gap between two ground planes this close in tilt that meet inside it is ground, each
  /// plane's up to where they meet (a road's crown, a change of slope), and a point of the edge
  /// between them; 0 disables it.
  double scan_gap_crease_max_rad{DegToRad(10.0)};
  /// A ring gap between two ground planes that meet nowhere inside it, along this many rays or
  /// more, is a ramp where the facing ends of both rings lie on one plane (within assign_rms_m,
  /// each within step_min_height_m) tilted at most scan_gap_ramp_max from each ring's; 0 disables it.
  double scan_gap_ramp_max_rad{DegToRad(10.0)};
  int scan_gap_ramp_min_rays{3};
  // boundaries and edges
  double boundary_simplify_m{0.04};  ///< Douglas–Peucker tolerance
  int boundary_close_cells{2};       ///< morphological closing (bridges ring gaps) [cells]
  int min_edge_support{4};           ///< adjacent cell pairs needed for an edge
  double step_min_height_m{0.04};    ///< a height jump above this across an edge makes it a step
  double min_edge_length_m{0.25};    ///< shorter edges (where surfaces touch at a corner) are dropped
  // friction
  double default_mu_s{0.6};          ///< μs of a surface without a per-point field or a region
  /// Surfaces whose centroid lies inside a region get its μs (later regions win), per-point μs
  /// fields notwithstanding. A slipnav-friction/1 file: maps::io::LoadFrictionLabels().
  std::vector<maps::FrictionRegion> friction_regions;
  // occupancy (OctoMap)
  double octomap_resolution_m{0.05};
  double octomap_min_height_m{0.05};  ///< points closer than this above the ground under them are ground
  // 2.5D index of the map
  double index_resolution_m{0.05};
  /// Threads of the per-voxel stages (the ring march, the normals), 0: one per core. Every count
  /// gives the same terrain map, bit for bit: each voxel's result is computed by one thread, whole.
  int threads{0};
};

/// Reads a perception YAML (every key optional; unknown keys are errors). @throws std::runtime_error
/// naming the file and the key.
PerceptionConfig LoadPerceptionConfig(const std::string& path);
PerceptionConfig PerceptionConfigFromYaml(std::string_view yaml, std::string_view source = "<perception config>");
/// The YAML of a configuration (every key, with the values in it; degrees as `_deg`).
std::string PerceptionConfigToYaml(const PerceptionConfig& config);
/// Checks ranges. @throws std::invalid_argument naming the field and the value.
void ValidatePerceptionConfig(const PerceptionConfig& config);

/// Whether `config`'s voxel can double once more within max_voxel_m: the rule at which both the
/// pipeline's coarsening and CoarsenedTo() stop.
bool CanCoarsen(const PerceptionConfig& config);
/// `config` one coarsening further: the voxel and the neighbourhood radius doubled, as the pipeline
/// does while too many voxels are outliers (docs/perception.md, stage 5).
PerceptionConfig CoarsenedOnce(const PerceptionConfig& config);
/// `config` as the pipeline runs it once its voxel has grown to `voxel_m` (config.voxel_m doubled
/// zero or more times, at most max_voxel_m). Segmenting with it gives the same map, bit for bit, as
/// `config` for every cloud that `config` coarsens to `voxel_m` (SegmentResult::voxel_m), without the
/// passes at the finer voxels: a stream of scans from one sparse sensor can start where its first
/// scan ended. @throws std::invalid_argument when no coarsening of `config` reaches `voxel_m`.
PerceptionConfig CoarsenedTo(const PerceptionConfig& config, double voxel_m);

/// Seconds per stage.
struct StageTimes {
  double level{0}, voxelize{0}, normals{0}, grow{0}, refine{0}, boundaries{0}, edges{0}, total{0};
};

struct SegmentResult {
  maps::TerrainMap map;
  Eigen::Matrix3d R_world_cloud{Eigen::Matrix3d::Identity()};  ///< the levelling rotation applied
  Eigen::Vector3d up_in_cloud{Eigen::Vector3d::UnitZ()};        ///< the up axis used, in the cloud's frame
  std::vector<std::int32_t> point_surface;       ///< per input point: surface id, −1 none (cropped, outlier, unsegmented)
  std::vector<Eigen::Vector3f> points_world;     ///< the input points, levelled
  /// The occupied voxels off the traversable surfaces (their points' centroids), at the config's
  /// octomap_resolution_m: what body collision tests the chassis against.
  maps::OccupancyMap occupancy;
  std::int64_t voxels{0}, outlier_voxels{0}, cropped_points{0};
  double voxel_m{0.0};  ///< the voxel size the pipeline ran at (after any coarsening)
  StageTimes times;
};

/// Progress: stage name and fraction done in [0, 1].
using Progress = std::function<void(std::string_view stage, double fraction)>;

namespace internal {
class BlockPool;
}

/// The pipeline for a stream of clouds: it keeps its large working arrays between calls, so that
/// each call after the first reuses them instead of asking the kernel for fresh pages (which must
/// be faulted in and zeroed: on the benchmark VM a quarter of a one-shot run; README "Speed").
/// It holds the most working memory it ever used at once — about 65 B per point of its largest
/// cloud — until ReleaseMemory() or its destruction (a one-shot SegmentCloud() gives it back as it
/// goes). One Segmenter per thread; results do not depend on what it segmented before.
class Segmenter {
 public:
  /// @throws std::invalid_argument for a bad configuration
  explicit Segmenter(PerceptionConfig config = {});
  ~Segmenter();
  Segmenter(Segmenter&&) noexcept;
  Segmenter& operator=(Segmenter&&) noexcept;

  /// Runs the pipeline. @throws InputError when nothing usable is left (every point cropped, no
  /// surface found).
  SegmentResult Segment(const Cloud& cloud, const Progress& progress = {});
  /// The same into `result`, whose per-point vectors keep their capacity for the next call (on a
  /// throw `result` is left unspecified).
  void Segment(const Cloud& cloud, SegmentResult* result, const Progress& progress = {});
  /// The same, taking the cloud's points: they become the result's points_world, levelled in place,
  /// so that a large cloud is held once instead of twice (the result is the same). `cloud` is left
  /// with no points.
  void Segment(Cloud&& cloud, SegmentResult* result, const Progress& progress = {});
  const PerceptionConfig& config() const { return config_; }
  /// Bytes kept for the next call.
  std::size_t RetainedBytes() const;
  void ReleaseMemory();

 private:
  void SegmentInPool(const Cloud& cloud, std::vector<Eigen::Vector3f>* consumable, SegmentResult* result,
                     const Progress& progress);

  PerceptionConfig config_;
  std::unique_ptr<internal::BlockPool> pool_;
};

/// Runs the pipeline once, its working memory given back as it goes (a Segmenter keeps it for the
/// next call). @throws InputError when nothing usable is left
/// (every point cropped, no surface found) and std::invalid_argument for a bad configuration.
SegmentResult SegmentCloud(const Cloud& cloud, const PerceptionConfig& config, const Progress& progress = {});
/// The same, taking the cloud's points (Segmenter::Segment(Cloud&&, ...)): what a command that
/// reads a cloud only to segment it uses.
SegmentResult SegmentCloud(Cloud&& cloud, const PerceptionConfig& config, const Progress& progress = {});

}  // namespace slipnav::perception
