// slipnav segment: a recorded cloud → terrain map (JSON), a PLY coloured by surface, the OctoMap,
// and a table of the surfaces and edges.

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "render_png.h"
#include "segment_support.h"
#include "slipnav/maps/io/occupancy.h"
#include "slipnav/maps/io/terrain_json.h"
#include "slipnav/perception/pipeline.h"
#include "slipnav/slip/conventions.h"

namespace slipnav::app {
namespace {

const char* ShapeName(maps::EdgeShape s) {
  switch (s) {
    case maps::EdgeShape::kConvex: return "convex";
    case maps::EdgeShape::kConcave: return "concave";
    case maps::EdgeShape::kStep: return "step";
  }
  return "?";
}

}  // namespace

std::string DefaultScenePath(const std::string& name) {
  for (const char* dir : {SLIPNAV_SCENE_DIR, SLIPNAV_INSTALLED_SCENE_DIR}) {
    const std::string p = std::string(dir) + "/" + name;
    if (std::filesystem::exists(p)) return p;
  }
  return std::string(SLIPNAV_SCENE_DIR) + "/" + name;
}

perception::SegmentResult SegmentForCommand(const std::string& cloud_path, const SegmentOptions& o,
                                            perception::ReadReport* read_report,
                                            perception::PerceptionConfig* config_used) {
  perception::PerceptionConfig config;
  if (!o.config_path.empty()) config = perception::LoadPerceptionConfig(o.config_path);
  if (!o.up.empty()) {
    const double tilt = config.gravity.auto_max_tilt_rad;
    config.gravity = perception::ParseGravity(o.up);
    config.gravity.auto_max_tilt_rad = tilt;
  }
  if (!o.friction_labels.empty()) config.friction_labels = o.friction_labels;
  perception::ReadOptions ro;
  ro.topic = o.topic;
  ro.format = o.format;
  ro.max_messages = o.max_messages;
  ro.max_points = o.max_points;
  std::fprintf(stderr, "slipnav: reading %s\n", cloud_path.c_str());
  const perception::Cloud cloud = perception::ReadCloud(cloud_path, ro, read_report);
  std::fprintf(stderr, "slipnav: %zu points (%lld in the file; dropped %lld non-finite, %lld at (0,0,0))\n",
               cloud.points.size(), static_cast<long long>(read_report->points_in_file),
               static_cast<long long>(read_report->dropped_non_finite), static_cast<long long>(read_report->dropped_zero));
  auto progress = [](std::string_view stage, double f) {
    std::fprintf(stderr, "slipnav: [%3.0f%%] %.*s\n", 100.0 * f, static_cast<int>(stage.size()), stage.data());
  };
  if (config_used) *config_used = config;
  return perception::SegmentCloud(cloud, config, progress);
}

std::shared_ptr<const planner::BodyCollision> CloudCollision(const perception::SegmentResult& segment,
                                                            const perception::PerceptionConfig& config,
                                                            const slip::RobotModel& robot) {
  if (segment.occupied_world.empty()) return nullptr;
  return std::make_shared<const planner::BodyCollision>(segment.occupied_world, config.octomap_resolution_m,
                                                        planner::BodyBoxFor(robot));
}

int RunSegment(const SegmentOptions& o) {
  try {
    if (o.print_config) {
      std::cout << perception::PerceptionConfigToYaml(perception::PerceptionConfig{});
      return kExitOk;
    }
    const std::string cloud_path = o.cloud.empty() ? DefaultScenePath("two-ramp.pcd") : o.cloud;
    perception::ReadReport rr;
    perception::PerceptionConfig config;
    const perception::SegmentResult r = SegmentForCommand(cloud_path, o, &rr, &config);
    const std::filesystem::path out(o.output);
    const std::string stem = (out.parent_path() / out.stem()).string();
    maps::io::SaveTerrainMap(r.map, o.output);
    perception::WriteLabelledPly(stem + ".ply", r.points_world, r.point_surface);
    maps::io::WriteOccupancyBt(stem + ".bt", r.occupied_world, config.octomap_resolution_m);
    if (!o.png_path.empty()) {
      PictureOptions po;
      po.title = "slipnav segment: " + cloud_path + " (" + std::to_string(r.map.surfaces().size()) + " surfaces, " +
                 std::to_string(r.map.edges().size()) + " edges)";
      WriteTerrainPng(o.png_path, r.map, po);
      std::printf("wrote %s\n", o.png_path.c_str());
    }

    const auto& up = r.up_in_cloud;
    std::printf("up axis used (cloud frame): %.4f %.4f %.4f\n", up.x(), up.y(), up.z());
    std::printf("voxel %.3f m: %lld voxels, %lld outliers, %lld points cropped; %.3f s (voxels %.3f, normals %.3f, growing %.3f, "
                "refits %.3f, boundaries %.3f, edges %.3f)\n",
                r.voxel_m, static_cast<long long>(r.voxels), static_cast<long long>(r.outlier_voxels),
                static_cast<long long>(r.cropped_points), r.times.total, r.times.voxelize, r.times.normals,
                r.times.grow, r.times.refine, r.times.boundaries, r.times.edges);
    std::printf("\n%-4s %-9s %8s %8s %9s %9s %6s %8s %8s\n", "id", "kind", "area_m2", "slope_d", "roll0_deg",
                "pitch0_deg", "mu_s", "points", "rms_mm");
    const auto& S = r.map.surfaces();
    for (std::size_t i = 0; i < S.size(); ++i) {
      const auto att = maps::SurfaceAttitudeForHeading(S[i].n_W, 0.0);
      std::printf("%-4zu %-9s %8.2f %8.2f %9.2f %9.2f %6.2f %8lld %8.1f\n", i, S[i].traversable ? "ground" : "obstacle",
                  S[i].area_m2, slip::RadToDeg(S[i].InclinationRad()), slip::RadToDeg(att.roll_rad),
                  slip::RadToDeg(att.pitch_rad), S[i].mu_s, static_cast<long long>(S[i].inlier_count),
                  1000.0 * S[i].fit_rms_m);
    }
    std::printf("(roll0/pitch0: the surface as seen by a robot heading +X)\n\n%-4s %-5s %-8s %9s %8s %8s\n", "edge",
                "pair", "shape", "dihedral", "step_m", "len_m");
    const auto& E = r.map.edges();
    for (std::size_t i = 0; i < E.size(); ++i)
      std::printf("%-4zu %2d-%-2d %-8s %9.2f %8.3f %8.2f\n", i, E[i].surface1, E[i].surface2, ShapeName(E[i].shape),
                  slip::RadToDeg(E[i].dihedral_rad), E[i].step_height_m, (E[i].b_W - E[i].a_W).norm());
    std::printf("\nwrote %s, %s.ply, %s.bt (%zu occupied cells)\n", o.output.c_str(), stem.c_str(), stem.c_str(),
                r.occupied_world.size());
    return kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slipnav segment: %s\n", e.what());
    return kExitUsage;
  }
}

}  // namespace slipnav::app
