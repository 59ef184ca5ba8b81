// The scene and model options shared by plan, benchmark and costmap.

#include "scene.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "segment_support.h"
#include "slipnav/maps/io/occupancy.h"
#include "slipnav/maps/io/terrain_json.h"
#include "slipnav/slip/io/robot_yaml.h"

namespace slipnav::app {

void AddSceneOptions(CLI::App* cmd, SceneOptions* o, const std::string& default_text) {
  cmd->add_option("--map", o->map_path, "terrain map (slipnav-terrain JSON); " + default_text)
      ->check(CLI::ExistingFile);
  cmd->add_option("--cloud", o->cloud_path,
                  "recorded point cloud (PCD, PLY, text, ROS 1 bag, ROS 2 bag: .mcap, .db3 or its folder), segmented "
                  "into a terrain map first")
      ->check(CLI::ExistingPath);
  cmd->add_option("--config", o->perception_config, "with --cloud: perception parameters (YAML)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--up", o->up, "with --cloud: gravity (none, auto, x,y,z, rpy:r,p,y deg, quat:w,x,y,z)");
  cmd->add_option("--topic", o->topic, "with a bag: the sensor_msgs/PointCloud2 topic");
  AddCloudFrameOptions(cmd, &o->frame, /*window_as_start_end=*/false);
  cmd->add_option("--octomap", o->octomap_path, "the occupied space (OctoMap .bt) for body collision")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--no-collision", o->no_collision, "no body collision");
}

void AddModelOptions(CLI::App* cmd, ModelOptions* o) {
  auto* model = cmd->add_option("--model", o->model,
                                "the slip model: paper (the paper's index and δ rules, default), mechanics (δ from "
                                "the static balance, docs/mechanics-model.md) or contact-set (every state by the "
                                "general contact-set margin, docs/contact-margin.md: also the diagonal splits, three "
                                "surfaces and three-wheel rests the paper's cases do not cover)")
                    ->check(CLI::IsMember({"paper", "mechanics", "contact-set"}));
  cmd->add_option("--delta", o->delta, "alias: rules is --model paper, mechanics --model mechanics")
      ->check(CLI::IsMember({"rules", "mechanics"}))
      ->excludes(model);
  cmd->add_flag("--contact-set", o->contact_set, "alias of --model contact-set")->excludes(model);
  cmd->add_option("--tip-threshold", o->tip_threshold,
                  "reject states whose tip-over margin (the force angle over its level-ground value: 1 level, 0 at "
                  "the onset of tipping; docs/tip-over.md) is below this; negative: report it, never reject")
      ->check(CLI::Range(-1.0, 1.0))
      ->capture_default_str();
}

Scene LoadScene(const SceneOptions& o, const slip::RobotModel& robot, bool embedded_default,
                const std::string& command) {
  if (!o.cloud_path.empty() && !o.map_path.empty()) throw std::invalid_argument("give --cloud or --map, not both");
  Scene scene;
  // With neither, the embedded scene: the two-ramp scene as a LiDAR saw it (maps/data/scenes), so
  // that the default jobs run the whole chain, cloud → terrain map → plan or costmap.
  std::string cloud = o.cloud_path;
  if (cloud.empty() && o.map_path.empty() && embedded_default) cloud = DefaultScenePath("two-ramp.pcd");
  scene.embedded = o.map_path.empty() && !cloud.empty() && std::filesystem::path(cloud).stem() == "two-ramp";
  perception::SegmentResult segmented;
  perception::PerceptionConfig config;
  if (!cloud.empty()) {
    SegmentOptions so;
    so.config_path = o.perception_config;
    so.up = o.up;
    so.topic = o.topic;
    so.frame = o.frame;
    perception::ReadReport report;
    segmented = SegmentForCommand(cloud, so, &report, &config);
    std::fprintf(stderr, "slipnav %s: %zu surfaces, %zu edges from %s (%.2f s)\n", command.c_str(),
                 segmented.map.surfaces().size(), segmented.map.edges().size(), cloud.c_str(), segmented.times.total);
    scene.map = std::make_shared<const maps::TerrainMap>(segmented.map);
    scene.source = cloud;
  } else if (!o.map_path.empty()) {
    scene.map = std::make_shared<const maps::TerrainMap>(maps::io::LoadTerrainMap(o.map_path));
    scene.source = o.map_path;
  }
  if (o.no_collision) return scene;
  const traversability::BodyBox box = traversability::BodyBoxFor(robot);
  if (!o.octomap_path.empty())
    scene.collision = std::make_shared<const traversability::BodyCollision>(maps::io::ReadOccupancyBt(o.octomap_path), box);
  else if (!segmented.occupancy.occupied_W.empty())
    scene.collision = std::make_shared<const traversability::BodyCollision>(segmented.occupancy, box);
  return scene;
}

traversability::Model ModelOf(const ModelOptions& o) {
  if (!o.model.empty()) return *traversability::ModelFromString(o.model);
  if (o.contact_set) {
    if (o.delta == "mechanics") throw std::invalid_argument("--contact-set and --delta mechanics: give one --model");
    return traversability::Model::kContactSet;
  }
  return o.delta == "mechanics" ? traversability::Model::kMechanics : traversability::Model::kPaper;
}

void ApplyModelOptions(const ModelOptions& o, traversability::PoseEvaluatorOptions* eo) {
  eo->model = ModelOf(o);
  eo->tip_threshold = o.tip_threshold;
}

slip::RobotModel LoadRobot(const std::string& path) {
  return path.empty() ? slip::LazaroRobot() : slip::io::LoadRobotYaml(path);
}

}  // namespace slipnav::app
