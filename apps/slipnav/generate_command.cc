// slipnav generate: an analytic scene sampled as a LiDAR sees it → PCD + ground truth.

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "slipnav/maps/io/terrain_json.h"
#include "slipnav/maps/lidar_sim.h"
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

}  // namespace slipnav::app
