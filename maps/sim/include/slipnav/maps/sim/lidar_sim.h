#pragma once
/// @file
/// A LiDAR simulator over analytic terrain, and the catalogue of generated scenes with their ground
/// truth. A scene is a TerrainMap whose surfaces are exact (including vertical risers, marked as
/// obstacles) and one or more sensor poses; SampleLidar() casts the sensor's rays against every
/// surface polygon, so occlusion, range-dependent density, range noise and outliers come out as a
/// real spinning LiDAR would produce them. Deterministic: the same scene, model and seed give the
/// same points, bit for bit (its own generator and normal deviates, no std:: distributions).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "slipnav/maps/terrain_map.h"
#include "slipnav/slip/conventions.h"

namespace slipnav::maps {

/// A spinning multi-beam LiDAR. Beams are spread evenly in elevation; each turns a full revolution
/// in steps of `azimuth_step_rad`.
struct LidarModel {
  int beams{128};
  double min_elevation_rad{-1.0471975511965976};  ///< −60°
  double max_elevation_rad{-0.17453292519943295}; ///< −10°
  double azimuth_step_rad{DegToRad(0.7)};
  double min_range_m{0.3}, max_range_m{25.0};
  double range_noise_m{0.01};     ///< σ of the Gaussian range noise [m]
  double outlier_fraction{0.002}; ///< returns replaced by a uniformly random range in [min, hit]
};

/// Spinning LiDARs as robots carry them, their beams spread evenly over the real sensors'
/// elevation ranges (a sensor's own spacing is not quite even; its spread and count are what set the
/// ring spacing on the ground): "vlp16" (16 beams, −15°…+15°, 0.2° steps, 100 m), "hdl32" (32,
/// −30.67°…+10.67°, 0.16°, 100 m), "os1-64" and "os1-128" (64 and 128, −22.5°…+22.5°, 0.35°,
/// 120 m). Range noise 2 cm (1σ), no outliers. @throws std::invalid_argument for another name.
LidarModel RealLidarModel(const std::string& name);

/// A sensor pose: position in W and heading about Zw (the beams' azimuth 0).
struct SensorPose {
  Eigen::Vector3d position_W{Eigen::Vector3d::Zero()};
  double yaw_rad{0.0};
};

/// The returns of one simulation, with the ground-truth surface of each (−1 for an outlier).
struct SampledCloud {
  std::vector<Eigen::Vector3f> points_W;
  std::vector<std::int32_t> truth_surface;
};

/// Casts every ray of every pose against the surfaces of `truth` (all of them, obstacles included).
SampledCloud SampleLidar(const TerrainMap& truth, const std::vector<SensorPose>& poses, const LidarModel& model,
                         std::uint64_t seed);

/// A generated scene: exact terrain and where the sensor stood.
struct GeneratedScene {
  std::string name;
  TerrainMap truth;
  std::vector<SensorPose> sensors;
  LidarModel lidar;
};

/// Names accepted by MakeGeneratedScene(), each with a one-line description.
std::vector<std::pair<std::string, std::string>> GeneratedSceneCatalogue();

/// Builds a scene of the catalogue: "tab4-a", "tab4-b", "tab4-c" (slip-model.md §12.3), "fig9-front",
/// "fig9-lateral", "fig9-oblique" (the paper's Fig. 9 hinge shapes, S2 at 15°), "ramp", "ridge",
/// "valley", "step", "two-ramp" (the planner's default scene). @throws std::invalid_argument for an
/// unknown name, listing the known ones.
GeneratedScene MakeGeneratedScene(const std::string& name);

/// A long field for benchmarks: level ground, ramps, ridges, valleys and steps repeating along +Xw
/// for `length_m` (width 12 m), with a sensor pose every 2.5 m along it, so that the number of
/// points grows with the length at a constant density.
GeneratedScene MakeTerrainField(double length_m);

}  // namespace slipnav::maps
