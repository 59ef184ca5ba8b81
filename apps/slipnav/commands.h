#pragma once
// Sub-commands of the slipnav command-line tool. Each command registers its own options on the
// CLI11 application (Add<Name>) and returns what runs it; main() only parses and dispatches.

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "slipnav/slip/slip_index.h"

namespace CLI {
class App;
}  // namespace CLI

namespace slipnav::app {

/// What `slipnav --help` says of the tool and of the commands that run in the commands module
/// (both the tool and the module register them).
inline constexpr const char* kVersion = SLIPNAV_VERSION;  // the project's, from CMake
inline constexpr const char* kToolSummary =
    "slipnav: slip index of a wheeled robot crossing inclined surfaces (Garcia & Duarte 2025).\n"
    "Run without arguments for the default job (the paper's Tab. 4 obstacles and a roll sweep).";
inline constexpr const char* kPlanSummary =
    "Plan a path on which the robot never risks total slip (Isg >= threshold) over a terrain map";
inline constexpr const char* kBenchmarkSummary =
    "Compare OMPL planners on slip-aware problems; writes OMPL benchmark logs (one per scene)";
inline constexpr const char* kSegmentSummary =
    "Recorded cloud (PCD, PLY, text, ROS 1 bag, ROS 2 bag in MCAP or sqlite3) -> terrain map JSON, PLY coloured by surface, OctoMap .bt";
inline constexpr const char* kGenerateSummary =
    "Sample an analytic scene as a LiDAR sees it: SCENE.pcd and its ground truth SCENE.truth.json";
inline constexpr const char* kCostmapSummary =
    "Isg over the map per heading bin and in the worst case: map_server maps (PGM + YAML) and raw layers";

/// The whole command line, every command registered: what the commands module runs (full_app.cc).
int RunCommandLine(int argc, char** argv);

/// A registered sub-command: its CLI11 sub-application and what runs it after parsing.
struct Command {
  CLI::App* app{nullptr};
  std::function<int()> run;
};
Command AddDemo(CLI::App& app);
Command AddScore(CLI::App& app);
Command AddMargin(CLI::App& app);
Command AddPlan(CLI::App& app);
Command AddBenchmark(CLI::App& app);
Command AddSegment(CLI::App& app);
Command AddGenerate(CLI::App& app);
Command AddCostmap(CLI::App& app);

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
  int threads{0};  // --batch: threads scoring the lines, 0: one per core
  std::string model;  // paper, mechanics or contact-set; empty: each configuration's options.delta
};
int RunScore(const ScoreOptions& options);

struct MarginOptions {
  std::string input{"-"};  // slipnav-contacts/1 JSON file or "-" for stdin
  bool pretty{false};
};
int RunMargin(const MarginOptions& options);

/// Where the terrain comes from (plan, benchmark, costmap): a terrain map (--map, with --octomap for
/// body collision) or a recorded cloud segmented first (--cloud; its occupied cells give body
/// collision), or neither (the command's default).
/// How a cloud file's coordinates become the map's metres (segment, and --cloud of plan, benchmark,
/// costmap): --units or --scale, and --origin.
struct CloudFrameOptions {
  std::string units;      // m, cm or mm (default m)
  double scale{0.0};      // metres per file unit (instead of --units); 0: not given
  std::string origin{"auto"};  // auto, none or x,y,z (metres, in the file's frame after the units)
  std::string fixed_frame;     // a bag with /tf: the frame its clouds are brought into (default: the root)
  bool no_tf{false};           // a bag's clouds as recorded, ignoring its /tf
  std::string transform;       // a bag: x,y,z,roll_deg,pitch_deg,yaw_deg of its clouds in the fixed frame
  double start_s{0.0};         // a bag: the window of recording time read, from its first message [s]
  double end_s{std::numeric_limits<double>::infinity()};
  std::string sensor;          // x,y,z: where a single scan's sensor stood (metres, the file's frame after the units)
};

struct SceneOptions {
  CloudFrameOptions frame;
  std::string map_path, cloud_path;
  std::string perception_config, up, topic;  // with --cloud
  std::string octomap_path;                  // body collision against an OctoMap
  bool no_collision{false};
};

/// The model a pose is evaluated with (plan, benchmark, costmap).
struct ModelOptions {
  std::string model;           // paper, mechanics or contact-set; empty: from the aliases below (paper)
  std::string delta;           // alias: rules (--model paper) or mechanics (--model mechanics)
  bool contact_set{false};     // alias of --model contact-set
  double tip_threshold{0.2};   // tip-over margin (1 level, 0 at the onset) below which a state is rejected
};

struct PlanOptions {
  SceneOptions scene;
  ModelOptions model;
  std::string robot_path, start, goal, output_prefix{"slipnav_plan"};
  std::string planner{"RRTConnect"};
  double time_s{2.0};
  double threshold{0.2};
  std::optional<long> seed{};
  std::vector<std::string> params;  // name=value, passed to the planner
  std::string png_path;             // a picture of the terrain and the path
  std::string arm;                  // "theta1_deg,d2_m": the arm lowered for support
};
int RunPlan(const PlanOptions& options);

struct BenchmarkOptions {
  SceneOptions scene;
  ModelOptions model;
  std::string start, goal, output_dir{"slipnav_benchmark"};
  std::vector<std::string> planners;
  std::vector<std::string> scenes;  // of the embedded ones; empty: all
  double time_s{1.0};
  unsigned runs{10};
  std::optional<unsigned> seed;
};
int RunBenchmarkCommand(const BenchmarkOptions& options);

struct SegmentOptions {
  CloudFrameOptions frame;
  std::string cloud, config_path, up, topic, format, friction_labels, output{"slipnav_terrain.json"};
  std::string png_path;  // a top view of the terrain
  long long max_points{60'000'000};
  int threads{-1};  // of the per-voxel stages; -1: the configuration's (compute.threads)
  int max_messages{0};
  bool print_config{false};
};
int RunSegment(const SegmentOptions& options);

struct GenerateOptions {
  std::string scene, output_dir{"."}, encoding{"binary_compressed"};
  unsigned long long seed{1};
  long long field_points{0};  // > 0: the benchmarks' terrain field of this many points instead of a scene
  bool list{false};
};
int RunGenerate(const GenerateOptions& options);

struct CostmapCommandOptions {
  SceneOptions scene;
  ModelOptions model;
  std::string robot_path, output_dir{"slipnav_costmap"};
  double resolution_m{0.05};
  int headings{16};
  int threads{0};  // 0: one per core
  double threshold{0.2};
};
int RunCostmap(const CostmapCommandOptions& options);

// Exit codes shared by the sub-commands.
inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 1;         // bad command line, unreadable file, bad robot file
inline constexpr int kExitInvalidInput = 2;  // a configuration was invalid_input
inline constexpr int kExitNoPath = 3;        // plan: no path within the time (or it failed the dense re-check)
inline constexpr int kExitStartInvalid = 4;  // plan: the start state is invalid (the reason is printed)
inline constexpr int kExitGoalInvalid = 5;   // plan: the goal state is invalid

}  // namespace slipnav::app
