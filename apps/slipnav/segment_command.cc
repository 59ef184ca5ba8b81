// slipnav segment: a recorded cloud → terrain map (JSON), a PLY coloured by surface, the OctoMap,
// and a table of the surfaces and edges.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "commands.h"
#include "pose_arg.h"
#include "render_png.h"
#include "segment_support.h"
#include "slipnav/maps/io/occupancy.h"
#include "slipnav/maps/io/terrain_json.h"
#include "slipnav/perception/pipeline.h"
#include "slipnav/slip/conventions.h"
#include "slipnav/traversability/surface_attitude.h"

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

void AddCloudFrameOptions(CLI::App* cmd, CloudFrameOptions* o, bool window_as_start_end) {
  auto* units = cmd->add_option("--units", o->units, "the cloud file's length unit: m (default), cm or mm")
                    ->check(CLI::IsMember({"m", "cm", "mm"}));
  cmd->add_option("--scale", o->scale, "metres per unit of the cloud file's coordinates (instead of --units)")
      ->check(CLI::PositiveNumber)
      ->excludes(units);
  cmd->add_option("--origin", o->origin,
                  "subtracted from every point before it becomes float: auto (a round kilometre near the data, when "
                  "a coordinate is beyond 10 km: georeferenced clouds), none, or x,y,z [m]")
      ->capture_default_str();
  auto* fixed = cmd->add_option("--fixed-frame", o->fixed_frame,
                                "a bag with /tf: bring each cloud into this frame at its stamp (default: the root "
                                "of the TF tree)");
  cmd->add_flag("--no-tf", o->no_tf, "a bag with /tf: read the clouds as recorded, each in its own frame")
      ->excludes(fixed);
  cmd->add_option("--transform", o->transform,
                  "a bag: the pose of its clouds in the map's frame, x,y,z,roll_deg,pitch_deg,yaw_deg (m, degrees; "
                  "R = Rz(yaw) Ry(pitch) Rx(roll)), for bags without /tf; applied after the TF where there is one");
  // --start and --end name the start and goal poses of plan and benchmark: there the window is
  // --bag-start and --bag-end only.
  cmd->add_option(window_as_start_end ? "--start,--bag-start" : "--bag-start", o->start_s,
                  "a bag: read the messages recorded from this many seconds after its first [s]");
  cmd->add_option(window_as_start_end ? "--end,--bag-end" : "--bag-end", o->end_s,
                  "a bag: ... up to this many seconds after its first (default: to its end) [s]");
  cmd->add_option("--sensor", o->sensor,
                  "x,y,z: where a single scan's sensor stood, in the cloud's frame [m]; its rays start there to "
                  "bridge the gaps between its rings (default: a file's origin, a bag's last cloud's TF)");
}

namespace {

// --units/--scale/--origin into the reader's options. @throws std::invalid_argument on a bad --origin.
void ApplyCloudFrame(const CloudFrameOptions& o, perception::ReadOptions* ro) {
  ro->use_tf = !o.no_tf;
  ro->fixed_frame = o.fixed_frame;
  ro->start_s = o.start_s;
  ro->end_s = o.end_s;
  if (!o.transform.empty()) {
    double v[6];
    if (!ParseNumbers(o.transform, 6, v))
      throw std::invalid_argument("--transform '" + o.transform +
                                  "': expected x,y,z,roll_deg,pitch_deg,yaw_deg (metres, degrees)");
    ro->T_fixed = Eigen::Translation3d(v[0], v[1], v[2]) *
                  Eigen::AngleAxisd(slip::DegToRad(v[5]), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(slip::DegToRad(v[4]), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(slip::DegToRad(v[3]), Eigen::Vector3d::UnitX());
  }
  if (o.scale > 0.0) ro->metres_per_unit = o.scale;
  else if (o.units == "cm") ro->metres_per_unit = 0.01;
  else if (o.units == "mm") ro->metres_per_unit = 0.001;
  if (o.origin == "auto") {
    ro->origin = perception::OriginMode::kAuto;
  } else if (o.origin == "none") {
    ro->origin = perception::OriginMode::kNone;
  } else {
    double x, y, z;
    if (!ParseTriple(o.origin, &x, &y, &z))
      throw std::invalid_argument("--origin '" + o.origin + "': expected auto, none or x,y,z (metres)");
    ro->origin = perception::OriginMode::kGiven;
    ro->origin_m = {x, y, z};
  }
}

}  // namespace

perception::SegmentResult SegmentForCommand(const std::string& cloud_path, const SegmentOptions& o,
                                            perception::ReadReport* read_report,
                                            perception::PerceptionConfig* config_used) {
  perception::PerceptionConfig config;
  if (!o.config_path.empty()) config = perception::LoadPerceptionConfig(o.config_path);
  if (o.threads >= 0) config.threads = o.threads;
  if (!o.up.empty()) {
    const double tilt = config.gravity.auto_max_tilt_rad;
    config.gravity = perception::ParseGravity(o.up);
    config.gravity.auto_max_tilt_rad = tilt;
  }
  if (!o.friction_labels.empty()) {
    const maps::FrictionLabels labels = maps::io::LoadFrictionLabels(o.friction_labels);
    config.default_mu_s = labels.default_mu_s;
    config.friction_regions = labels.regions;
  }
  perception::ReadOptions ro;
  ro.topic = o.topic;
  ro.format = o.format;
  ro.max_messages = o.max_messages;
  ro.max_points = o.max_points;
  ApplyCloudFrame(o.frame, &ro);
  std::fprintf(stderr, "slipnav: reading %s\n", cloud_path.c_str());
  perception::Cloud cloud = perception::ReadCloud(cloud_path, ro, read_report);
  if (!o.frame.sensor.empty()) {
    double x, y, z;
    if (!ParseTriple(o.frame.sensor, &x, &y, &z))
      throw std::invalid_argument("--sensor '" + o.frame.sensor + "': expected x,y,z (metres)");
    cloud.sensor_m = Eigen::Vector3d(x, y, z) - read_report->origin_m;
  }
  const bool from_bag =
      read_report->format == "bag" || read_report->format == "mcap" || read_report->format == "sqlite3";
  if (!from_bag && !o.frame.transform.empty())
    throw std::invalid_argument("--transform applies to the clouds of a bag; " + cloud_path + " is a " +
                                read_report->format + " file");
  std::fprintf(stderr, "slipnav: %zu points (%lld in the %s; dropped %lld non-finite, %lld at (0,0,0))\n",
               cloud.points.size(), static_cast<long long>(read_report->points_in_file),
               from_bag ? "messages read" : "file",
               static_cast<long long>(read_report->dropped_non_finite), static_cast<long long>(read_report->dropped_zero));
  for (const std::string& w : read_report->warnings) std::fprintf(stderr, "slipnav: warning: %s\n", w.c_str());
  if (from_bag) {
    std::fprintf(stderr, "slipnav: %lld of the %lld messages on '%s'", static_cast<long long>(read_report->messages),
                 static_cast<long long>(read_report->messages_in_topic), ro.topic.c_str());
    if (!read_report->fixed_frame.empty())
      std::fprintf(stderr, ", brought into '%s' by the bag's /tf (%lld without a transform at their stamp, skipped)",
                   read_report->fixed_frame.c_str(), static_cast<long long>(read_report->skipped_no_transform));
    std::fprintf(stderr, "\n");
  }
  const Eigen::Vector3d& origin = read_report->origin_m;
  if (!origin.isZero())
    std::fprintf(stderr,
                 "slipnav: origin %.3f,%.3f,%.3f m subtracted from every point: the map's frame is the file's frame "
                 "shifted by it (--origin)\n",
                 origin.x(), origin.y(), origin.z());
  auto progress = [](std::string_view stage, double f) {
    std::fprintf(stderr, "slipnav: [%3.0f%%] %.*s\n", 100.0 * f, static_cast<int>(stage.size()), stage.data());
  };
  if (config_used) *config_used = config;
  try {
    return perception::SegmentCloud(std::move(cloud), config, progress);
  } catch (const perception::InputError& e) {
    throw perception::InputError(cloud_path + ": " + e.what());
  }
}

namespace {

// The terrain map, the PLY coloured by surface, the OctoMap, and the picture when asked for.
void WriteSegmentOutputs(const SegmentOptions& o, const std::string& cloud_path, const perception::SegmentResult& r,
                         const std::string& stem) {
  maps::io::SaveTerrainMap(r.map, o.output);
  perception::WriteLabelledPly(stem + ".ply", r.points_world, r.point_surface);
  maps::io::WriteOccupancyBt(stem + ".bt", r.occupancy);
  if (!o.png_path.empty()) {
    PictureOptions po;
    po.title = "slipnav segment: " + cloud_path + " (" + std::to_string(r.map.surfaces().size()) + " surfaces, " +
               std::to_string(r.map.edges().size()) + " edges)";
    WriteTerrainPng(o.png_path, r.map, po);
    std::printf("wrote %s\n", o.png_path.c_str());
  }
}

// The up axis, the voxel statistics and stage times, and the tables of surfaces and edges.
void PrintSegmentTables(const perception::SegmentResult& r) {
  const auto& up = r.up_in_cloud;
  std::printf("up axis used (cloud frame): %.4f %.4f %.4f\n", up.x(), up.y(), up.z());
  // Where the map lies in the levelled frame (the frame of --start and --goal; the sensor of a
  // single scan at its origin).
  const Eigen::Vector2d lo = r.map.min_xy(), hi = r.map.max_xy();
  std::printf("map extent (levelled frame): x %.2f .. %.2f m, y %.2f .. %.2f m\n", lo.x(), hi.x(), lo.y(), hi.y());
  std::printf("voxel %.3f m: %lld voxels, %lld outliers, %lld points cropped; %.3f s (voxels %.3f, normals %.3f, growing %.3f, "
              "refits %.3f, boundaries %.3f, edges %.3f)\n",
              r.voxel_m, static_cast<long long>(r.voxels), static_cast<long long>(r.outlier_voxels),
              static_cast<long long>(r.cropped_points), r.times.total, r.times.voxelize, r.times.normals,
              r.times.grow, r.times.refine, r.times.boundaries, r.times.edges);
  std::printf("\n%-4s %-9s %8s %8s %9s %9s %6s %8s %8s\n", "id", "kind", "area_m2", "slope_d", "roll0_deg",
              "pitch0_deg", "mu_s", "points", "rms_mm");
  const auto& S = r.map.surfaces();
  for (std::size_t i = 0; i < S.size(); ++i) {
    const auto att = traversability::SurfaceAttitudeForHeading(S[i].n_W, 0.0);
    // Ground with no return of its own: bridged across a single scan's ring gap (a ramp, or a part of
    // a region that only its gap cells make).
    const char* kind = !S[i].traversable ? "obstacle" : S[i].inlier_count == 0 ? "bridged" : "ground";
    std::printf("%-4zu %-9s %8.2f %8.2f %9.2f %9.2f %6.2f %8lld %8.1f\n", i, kind,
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
}

}  // namespace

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
    WriteSegmentOutputs(o, cloud_path, r, stem);
    PrintSegmentTables(r);
    std::printf("\nwrote %s, %s.ply, %s.bt (%zu occupied cells)\n", o.output.c_str(), stem.c_str(), stem.c_str(),
                r.occupancy.occupied_W.size());
    return kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slipnav segment: %s\n", e.what());
    return kExitUsage;
  }
}

Command AddSegment(CLI::App& app) {
  auto seg = std::make_shared<SegmentOptions>();
  CLI::App* cmd = app.add_subcommand("segment", kSegmentSummary);
  cmd->add_option("cloud", seg->cloud, "the cloud; default: the embedded two-ramp scene (maps/data/scenes)");
  cmd->add_option("--config", seg->config_path, "perception parameters (YAML; see --print-config)");
  cmd->add_option("--up", seg->up,
                  "gravity: none (levelled), auto, x,y,z (up in the cloud frame), rpy:r,p,y (deg) or quat:w,x,y,z");
  cmd->add_option("--topic", seg->topic, "bag: the sensor_msgs/PointCloud2 topic (without: the bag's topics are listed)");
  cmd->add_option("--max-messages", seg->max_messages, "bag: read at most this many messages (0: all)");
  cmd->add_option("--format", seg->format, "pcd, ply, text, bag, mcap or sqlite3 (default: from the extension)");
  cmd->add_option("--friction", seg->friction_labels, "friction labels (slipnav-friction/1 JSON)");
  cmd->add_option("-o,--output", seg->output, "terrain map; the PLY and .bt go beside it")->capture_default_str();
  cmd->add_flag("--print-config", seg->print_config, "print the default perception configuration (YAML) and exit");
  AddCloudFrameOptions(cmd, &seg->frame, /*window_as_start_end=*/true);
  cmd->add_option("--max-points", seg->max_points, "refuse clouds with more points (about 65 B each at the peak)")
      ->capture_default_str();
  cmd->add_option("--png", seg->png_path, "write a top view of the terrain map (surfaces by slope, edges)");
  cmd->add_option("--threads", seg->threads,
                  "threads of the per-voxel stages, 0: one per core (default: the configuration's compute.threads, "
                  "0; the same map for any count)")
      ->check(CLI::Range(0, 1024));
  cmd->footer("EXIT STATUS: 0 terrain map written; 1 bad input (the message names the file and the problem).");
  return {cmd, [seg] { return RunSegment(*seg); }};
}

}  // namespace slipnav::app
