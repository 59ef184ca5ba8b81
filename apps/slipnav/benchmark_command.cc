// `slipnav benchmark`: compare OMPL planners on slip-aware planning problems; writes OMPL logs.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "pose_arg.h"
#include "segment_support.h"
#include "slipnav/maps/io/terrain_json.h"
#include "slipnav/maps/scenes.h"
#include "slipnav/planner/benchmarking.h"

namespace slipnav::app {

int RunBenchmarkCommand(const BenchmarkOptions& opt) {
  std::vector<planner::BenchmarkScene> scenes;
  const slip::RobotModel robot = slip::LazaroRobot();
  auto add = [&](const std::string& name, maps::TerrainMap map, planner::Pose2 start, planner::Pose2 goal,
                 std::shared_ptr<const planner::BodyCollision> collision = nullptr) {
    planner::PoseEvaluatorOptions eo;
    eo.collision = std::move(collision);
    eo.slip.delta_model = DeltaModelFromName(opt.delta);
    eo.contact_set = opt.contact_set;
    auto ev = std::make_shared<const planner::PoseEvaluator>(std::make_shared<const maps::TerrainMap>(std::move(map)),
                                                             robot, eo);
    scenes.push_back({name, ev, start, goal});
  };
  try {
    if (!opt.cloud_path.empty() && !opt.map_path.empty()) {
      std::cerr << "slipnav benchmark: give --cloud or --map, not both\n";
      return kExitUsage;
    }
    if (!opt.cloud_path.empty()) {
      // The same scene input as `slipnav plan --cloud`: segmented first, body collision included.
      planner::Pose2 s, g;
      std::string why;
      if (!ParsePose(opt.start, &s, &why) || !ParsePose(opt.goal, &g, &why)) {
        std::cerr << "slipnav benchmark: --cloud needs --start and --goal: " << why << "\n";
        return kExitUsage;
      }
      SegmentOptions so;
      so.up = opt.up;
      so.topic = opt.topic;
      perception::ReadReport rr;
      perception::PerceptionConfig pc;
      const perception::SegmentResult seg = SegmentForCommand(opt.cloud_path, so, &rr, &pc);
      add(std::filesystem::path(opt.cloud_path).stem().string(), seg.map, s, g, CloudCollision(seg, pc, robot));
    } else if (!opt.map_path.empty()) {
      planner::Pose2 s, g;
      std::string why;
      if (!ParsePose(opt.start, &s, &why) || !ParsePose(opt.goal, &g, &why)) {
        std::cerr << "slipnav benchmark: --map needs --start and --goal: " << why << "\n";
        return kExitUsage;
      }
      add(std::filesystem::path(opt.map_path).stem().string(), maps::io::LoadTerrainMap(opt.map_path), s, g);
    } else {
      const double Lg = 0.5 / std::tan(slip::DegToRad(8.0));
      add("two_ramps", maps::MakeTwoRampScene(), {-2.0, -1.5, 0.0}, {Lg + 1.5, -1.5, 0.0});
      maps::TwoPlaneScene a = maps::Tab4Scene('A');
      a.mu_s2 = 1.0;
      add("tab4_A_mu1", maps::MakeTwoPlaneScene(a), {-1.5, 0.0, 0.0}, {1.5, 0.0, 0.0});
      add("ramp_12deg", maps::MakeRampScene(slip::DegToRad(12.0), 2.0), {-2.0, 0.5, 0.0}, {4.0, -0.5, 0.0});
    }
    std::filesystem::create_directories(opt.output_dir);
    planner::BenchmarkRequest req;
    if (!opt.planners.empty()) req.planners = opt.planners;
    req.time_s = opt.time_s;
    req.runs = opt.runs;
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

}  // namespace slipnav::app
