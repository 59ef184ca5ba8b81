// `slipnav benchmark`: compare OMPL planners on slip-aware planning problems; writes OMPL logs.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "commands.h"
#include "pose_arg.h"
#include "scene.h"
#include "slipnav/maps/sim/scenes.h"
#include "slipnav/planner/benchmarking.h"

namespace slipnav::app {
namespace {

// The scenes: the given map or cloud with its start and goal, or the three analytic scenes.
std::vector<planner::BenchmarkScene> MakeScenes(const BenchmarkOptions& opt) {
  std::vector<planner::BenchmarkScene> scenes;
  const slip::RobotModel robot = slip::LazaroRobot();
  auto add = [&](const std::string& name, std::shared_ptr<const maps::TerrainMap> map, planner::Pose2 start,
                 planner::Pose2 goal, std::shared_ptr<const traversability::BodyCollision> collision) {
    traversability::PoseEvaluatorOptions eo;
    eo.collision = std::move(collision);
    ApplyModelOptions(opt.model, &eo);
    scenes.push_back({name, std::make_shared<const traversability::PoseEvaluator>(std::move(map), robot, eo), start, goal});
  };
  const Scene scene = LoadScene(opt.scene, robot, /*embedded_default=*/false, "benchmark");
  if (scene.map) {
    planner::Pose2 s, g;
    std::string why;
    if (!ParsePose(opt.start, &s, &why) || !ParsePose(opt.goal, &g, &why))
      throw std::invalid_argument((opt.scene.map_path.empty() ? "--cloud" : "--map") +
                                  std::string(" needs --start and --goal: ") + why);
    add(std::filesystem::path(scene.source).stem().string(), scene.map, s, g, scene.collision);
    return scenes;
  }
  auto analytic = [](maps::TerrainMap map) { return std::make_shared<const maps::TerrainMap>(std::move(map)); };
  const std::vector<std::string> known{"two_ramps", "tab4_A_mu1", "ramp_12deg"};
  for (const std::string& name : opt.scenes)
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw std::invalid_argument("--scenes: unknown scene '" + name + "' (known: two_ramps, tab4_A_mu1, ramp_12deg)");
  auto wanted = [&](const std::string& name) {
    return opt.scenes.empty() || std::find(opt.scenes.begin(), opt.scenes.end(), name) != opt.scenes.end();
  };
  const double Lg = 0.5 / std::tan(slip::DegToRad(8.0));  // the gentle ramp's run to its 0.5 m plateau
  if (wanted("two_ramps"))
    add("two_ramps", analytic(maps::MakeTwoRampScene()), {-2.0, -1.5, 0.0}, {Lg + 1.5, -1.5, 0.0}, nullptr);
  maps::TwoPlaneScene a = maps::Tab4Scene('A');
  a.mu_s2 = 1.0;
  if (wanted("tab4_A_mu1"))
    add("tab4_A_mu1", analytic(maps::MakeTwoPlaneScene(a)), {-1.5, 0.0, 0.0}, {1.5, 0.0, 0.0}, nullptr);
  if (wanted("ramp_12deg"))
    add("ramp_12deg", analytic(maps::MakeRampScene(slip::DegToRad(12.0), 2.0)), {-2.0, 0.5, 0.0}, {4.0, -0.5, 0.0},
        nullptr);
  return scenes;
}

}  // namespace

int RunBenchmarkCommand(const BenchmarkOptions& opt) {
  try {
    const std::vector<planner::BenchmarkScene> scenes = MakeScenes(opt);
    std::filesystem::create_directories(opt.output_dir);
    planner::BenchmarkRequest req;
    if (!opt.planners.empty()) req.planners = opt.planners;
    req.time_s = opt.time_s;
    req.runs = opt.runs;
    req.seed = opt.seed;
    for (const auto& sc : scenes) {
      const std::string log = (std::filesystem::path(opt.output_dir) / (sc.name + ".log")).string();
      std::fprintf(stderr, "benchmark %s: %zu planners x %u runs, %.1f s each\n", sc.name.c_str(), req.planners.size(),
                   req.runs, req.time_s);
      planner::RunBenchmark(sc, req, log);
      std::printf("wrote %s\n", log.c_str());
    }
  } catch (const std::exception& e) {
    std::cerr << "slipnav benchmark: " << e.what() << "\n";
    return kExitUsage;
  }
  std::printf("read the logs with: ompl_benchmark_statistics %s/*.log -d benchmark.db (Debian package ompl-demos)\n",
              opt.output_dir.c_str());
  return kExitOk;
}

Command AddBenchmark(CLI::App& app) {
  auto opt = std::make_shared<BenchmarkOptions>();
  CLI::App* cmd = app.add_subcommand("benchmark", kBenchmarkSummary);
  AddSceneOptions(cmd, &opt->scene, "default: three embedded scenes");
  AddModelOptions(cmd, &opt->model);
  cmd->add_option("--start", opt->start, "start pose x,y,yaw_deg (with --map or --cloud)");
  cmd->add_option("--goal", opt->goal, "goal pose x,y,yaw_deg (with --map or --cloud)");
  cmd->add_option("--planners", opt->planners, "planners (default RRTConnect RRTstar PRMstar LazyPRMstar)");
  cmd->add_option("--time", opt->time_s, "time per run [s]")->capture_default_str();
  cmd->add_option("--runs", opt->runs, "runs per planner")->capture_default_str();
  cmd->add_option("--scenes", opt->scenes, "embedded scenes to run (two_ramps tab4_A_mu1 ramp_12deg; default all)");
  cmd->add_option("--seed", opt->seed, "OMPL's random seed for the runs");
  cmd->add_option("-o,--output", opt->output_dir, "folder for the logs")->capture_default_str();
  return {cmd, [opt] { return RunBenchmarkCommand(*opt); }};
}

}  // namespace slipnav::app
