#pragma once
// What plan, benchmark and costmap share: the scene options and their one loader, the model
// options, and the robot.

#include <memory>
#include <string>

#include "commands.h"
#include "slipnav/maps/terrain_map.h"
#include "slipnav/slip/robot_model.h"
#include "slipnav/traversability/body_collision.h"
#include "slipnav/traversability/pose_evaluator.h"

namespace slipnav::app {

/// A terrain map and what body collision tests the chassis against.
struct Scene {
  std::shared_ptr<const maps::TerrainMap> map;  ///< null: neither --map nor --cloud and no embedded default
  std::shared_ptr<const traversability::BodyCollision> collision;  ///< null: no occupancy, or --no-collision
  std::string source;     ///< the file the map came from
  bool embedded{false};   ///< the embedded two-ramp cloud (maps/data/scenes/two-ramp.pcd)
};

/// --map, --cloud, --config, --up, --topic, --octomap, --no-collision.
void AddSceneOptions(CLI::App* command, SceneOptions* options, const std::string& default_text);
/// --model, and its aliases --delta and --contact-set; --tip-threshold.
void AddModelOptions(CLI::App* command, ModelOptions* options);

/// Loads the scene: the terrain map of --map, or --cloud segmented (progress on stderr), or with
/// neither and `embedded_default` the embedded cloud; body collision from --octomap, else from the
/// cloud's occupied cells, unless --no-collision. `command` names the command in messages.
/// @throws std::exception with a message naming the option or the file.
Scene LoadScene(const SceneOptions& options, const slip::RobotModel& robot, bool embedded_default,
                const std::string& command);

/// The model of --model (or of its aliases). @throws std::invalid_argument on aliases that disagree.
traversability::Model ModelOf(const ModelOptions& options);
/// Sets the slip model of --model and the tip-over threshold.
void ApplyModelOptions(const ModelOptions& options, traversability::PoseEvaluatorOptions* evaluator);

/// The robot of --robot, or Lázaro when `path` is empty. @throws naming the file.
slip::RobotModel LoadRobot(const std::string& path);

}  // namespace slipnav::app
