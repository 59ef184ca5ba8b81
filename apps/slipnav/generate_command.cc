// slipnav generate: an analytic scene sampled as a LiDAR sees it → PCD + ground truth.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "slipnav/maps/io/terrain_json.h"
#include "slipnav/maps/sim/lidar_sim.h"
#include "slipnav/perception/cloud.h"

namespace slipnav::app {

int RunGenerate(const GenerateOptions& o) {
  try {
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
  return {cmd, [opt] { return RunGenerate(*opt); }};
}

}  // namespace slipnav::app
