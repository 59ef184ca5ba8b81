#pragma once
// Sub-commands of the slipnav command-line tool.

#include <optional>
#include <string>
#include <vector>

#include "slipnav/slip/slip_index.h"

namespace slipnav::app {

struct DemoOptions {
  std::string robot_path;  // empty: the built-in Lazaro robot
};
int RunDemo(const DemoOptions& options);

struct ScoreOptions {
  std::string input{"-"};  // file or "-" for stdin
  bool batch{false};
  bool pretty{false};
  bool allow_unknown_keys{false};
  std::string robot_path;
};
int RunScore(const ScoreOptions& options);

struct MarginOptions {
  std::string input{"-"};  // slipnav-contacts/1 JSON file or "-" for stdin
  bool pretty{false};
};
int RunMargin(const MarginOptions& options);

struct PlanOptions {
  std::string map_path, cloud_path, robot_path, start, goal, output_prefix{"slipnav_plan"};
  std::string planner{"RRTConnect"};
  double time_s{2.0};
  double threshold{0.2};
  std::optional<long> seed{};
  std::vector<std::string> params;  // name=value, passed to the planner
  std::string perception_config, up, topic;  // with --cloud
  std::string octomap_path;                  // with --map: body collision against it
  std::string png_path;                      // a picture of the terrain and the path
  std::string arm;                           // "theta1_deg,d2_m": the arm lowered for support
  std::string delta{"rules"};                // the slip model's δ: rules (the paper) or mechanics
  bool contact_set{false};                   // --contact-set: evaluate the states the paper's cases do not cover
  bool no_collision{false};
};
int RunPlan(const PlanOptions& options);

struct BenchmarkOptions {
  std::string map_path, cloud_path, up, topic, start, goal, output_dir{"slipnav_benchmark"};
  std::vector<std::string> planners;
  double time_s{1.0};
  unsigned runs{10};
  std::string delta{"rules"};
  bool contact_set{false};
};
int RunBenchmarkCommand(const BenchmarkOptions& options);

struct SegmentOptions {
  std::string cloud, config_path, up, topic, format, friction_labels, output{"slipnav_terrain.json"};
  std::string png_path;  // a top view of the terrain
  long long max_points{60'000'000};
  int max_messages{0};
  bool print_config{false};
};
int RunSegment(const SegmentOptions& options);

struct GenerateOptions {
  std::string scene, output_dir{"."}, encoding{"binary_compressed"};
  unsigned long long seed{1};
  bool list{false};
};
int RunGenerate(const GenerateOptions& options);

struct CostmapCommandOptions {
  std::string cloud_path, map_path, up, topic, robot_path, output_dir{"slipnav_costmap"};
  double resolution_m{0.05};
  int headings{16};
  double threshold{0.2};
  std::string delta{"rules"};
  bool contact_set{false};
};
int RunCostmap(const CostmapCommandOptions& options);

/// The slip model named by --delta: "rules" (the paper's, default) or "mechanics" (docs/mechanics-model.md).
inline slip::DeltaModel DeltaModelFromName(const std::string& name) {
  return name == "mechanics" ? slip::DeltaModel::kMechanics : slip::DeltaModel::kRules;
}

/// A shipped sample scene file (maps/data/scenes), from the source tree or the installed data.
std::string DefaultScenePath(const std::string& name);

// Exit codes shared by the sub-commands.
inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 1;         // bad command line, unreadable file, bad robot file
inline constexpr int kExitInvalidInput = 2;  // a configuration was invalid_input
inline constexpr int kExitNoPath = 3;        // plan: no path within the time (or it failed the dense re-check)
inline constexpr int kExitStartInvalid = 4;  // plan: the start state is invalid (the reason is printed)
inline constexpr int kExitGoalInvalid = 5;   // plan: the goal state is invalid

}  // namespace slipnav::app
