// slipnav generate: an analytic scene sampled as a LiDAR sees it → PCD + ground truth.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "slipnav/maps/io/terrain_json.h"
#include "slipnav/maps/sim/lidar_sim.h"
#include "slipnav/perception/cloud.h"

namespace slipnav::app {

namespace {

// The perception benchmark's terrain field (maps::MakeTerrainField: level ground, ramps, ridges,
// valleys and steps along +x, a sensor pose every 2.5 m), long enough for the points asked for
// (about 22 k a metre) and cut at that count: field.pcd and field.truth.json.
int GenerateField(const GenerateOptions& o) {
  const double length_m = std::max(5.0, static_cast<double>(o.field_points) / 22000.0);
  const maps::GeneratedScene scene = maps::MakeTerrainField(length_m);
  perception::Cloud cloud;
  cloud.points = maps::SampleLidar(scene.truth, scene.sensors, scene.lidar, o.seed).points_W;
  cloud.points.resize(std::min<std::size_t>(cloud.points.size(), static_cast<std::size_t>(o.field_points)));
  std::filesystem::create_directories(o.output_dir);
  const std::string stem = (std::filesystem::path(o.output_dir) / "field").string();
  perception::WritePcd(stem + ".pcd", cloud, o.encoding);
  maps::io::SaveTerrainMap(scene.truth, stem + ".truth.json");
  std::printf("field: %zu points from %zu sensor poses, %.0f m long (seed %llu) -> %s.pcd, %s.truth.json\n",
              cloud.points.size(), scene.sensors.size(), length_m,
              static_cast<unsigned long long>(o.seed), stem.c_str(), stem.c_str());
  return kExitOk;
}

}  // namespace

int RunGenerate(const GenerateOptions& o) {
  try {
    if (o.field_points > 0) return GenerateField(o);
    if (o.list || o.scene.empty()) {
      for (const auto& [name, what] : maps::GeneratedSceneCatalogue()) std::printf("%-14s %s\n", name.c_str(), what.c_str());
      return o.list ? kExitOk : kExitUsage;
    }
    const maps::GeneratedScene scene = maps::MakeGeneratedScene(o.scene);
    const maps::SampledCloud sampled = maps::SampleLidar(scene.truth, scene.sensors, scene.lidar, o.seed);
    std::filesystem::create_directories(o.output_dir);
    const std::string stem = (std::filesystem::path(o.output_dir) / o.scene).string();
    perception::Cloud cloud;
    cloud.points = sampled.points_W;
    perception::WritePcd(stem + ".pcd", cloud, o.encoding);
    maps::io::SaveTerrainMap(scene.truth, stem + ".truth.json");
    std::printf("%s: %zu points from %zu sensor poses (seed %llu) -> %s.pcd, %s.truth.json\n", o.scene.c_str(),
                sampled.points_W.size(), scene.sensors.size(), static_cast<unsigned long long>(o.seed), stem.c_str(),
                stem.c_str());
    return kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slipnav generate: %s\n", e.what());
    return kExitUsage;
  }
}

Command AddGenerate(CLI::App& app) {
  auto opt = std::make_shared<GenerateOptions>();
  CLI::App* cmd = app.add_subcommand("generate", kGenerateSummary);
  cmd->add_option("scene", opt->scene, "scene name (--list)");
  cmd->add_option("--seed", opt->seed, "noise seed (the same seed gives the same file, bit for bit)")->capture_default_str();
  cmd->add_option("-o,--output", opt->output_dir, "output folder")->capture_default_str();
  cmd->add_option("--encoding", opt->encoding, "PCD encoding: binary_compressed, binary or ascii")->capture_default_str();
  cmd->add_flag("--list", opt->list, "list the scenes");
  cmd->add_option("--field-points", opt->field_points,
                  "instead of a scene: the perception benchmark's terrain field with this many points (field.pcd)")
      ->check(CLI::PositiveNumber);
  return {cmd, [opt] { return RunGenerate(*opt); }};
}

}  // namespace slipnav::app
