// slipnav costmap: Isg over the map per heading bin and in the worst case, as map_server maps.

#include <cstdio>
#include <iostream>

#include "commands.h"
#include "costmap_files.h"
#include "segment_support.h"
#include "slipnav/maps/io/terrain_json.h"
#include "slipnav/planner/costmap.h"
#include "slipnav/slip/io/robot_yaml.h"

namespace slipnav::app {

int RunCostmap(const CostmapCommandOptions& o) {
  try {
    if (!o.cloud_path.empty() && !o.map_path.empty()) {
      std::cerr << "slipnav costmap: give --cloud or --map, not both\n";
      return kExitUsage;
    }
    if (!(o.threshold >= 0.0 && o.threshold <= 1.0)) {
      std::cerr << "slipnav costmap: --threshold " << o.threshold << ": must be in [0, 1]\n";
      return kExitUsage;
    }
    std::shared_ptr<const maps::TerrainMap> map;
    planner::PoseEvaluatorOptions eo;
    eo.isg_threshold = o.threshold;
    eo.slip.delta_model = DeltaModelFromName(o.delta);
    eo.contact_set = o.contact_set;
    const slip::RobotModel robot = o.robot_path.empty() ? slip::LazaroRobot() : slip::io::LoadRobotYaml(o.robot_path);
    const std::string cloud = o.cloud_path.empty() && o.map_path.empty() ? DefaultScenePath("two-ramp.pcd") : o.cloud_path;
    if (!cloud.empty()) {
      SegmentOptions so;
      so.up = o.up;
      so.topic = o.topic;
      perception::ReadReport rr;
      perception::PerceptionConfig pc;
      const perception::SegmentResult seg = SegmentForCommand(cloud, so, &rr, &pc);
      map = std::make_shared<const maps::TerrainMap>(seg.map);
      eo.collision = CloudCollision(seg, pc, robot);
    } else {
      map = std::make_shared<const maps::TerrainMap>(maps::io::LoadTerrainMap(o.map_path));
    }
    const planner::PoseEvaluator ev(map, robot, eo);
    planner::CostmapOptions co;
    co.resolution_m = o.resolution_m;
    co.headings = o.headings;
    std::fprintf(stderr, "slipnav costmap: %d headings over the map at %.3f m\n", o.headings, o.resolution_m);
    const planner::Costmap cm = planner::ComputeCostmap(ev, co);
    WriteCostmapFiles(cm, o.threshold, o.output_dir);
    int lethal = 0, unknown = 0;
    for (float v : cm.worst) {
      unknown += !std::isfinite(v);
      lethal += std::isfinite(v) && v < o.threshold;
    }
    std::printf("%d x %d cells of %.3f m, %d headings: %d unknown (no ground), %d lethal in the worst case "
                "(Isg < %.2f)\nwrote %s/worst.{pgm,yaml}, heading_00..%02d.{pgm,yaml}, layers.{f32,json}\n",
                cm.width, cm.height, cm.resolution_m, cm.headings, unknown, lethal, o.threshold, o.output_dir.c_str(),
                cm.headings - 1);
    // Every evaluated state (cell with ground × heading) by verdict: what the slip model (--delta)
    // accepted, and why the rest was rejected.
    std::printf("states by verdict (slip model: %s%s):", o.delta.c_str(), o.contact_set ? " + contact sets" : "");
    for (size_t r = 0; r < cm.verdicts.size(); ++r)
      if (cm.verdicts[r] > 0)
        std::printf(" %s %ld;", r == 0 ? "accepted" : std::string(planner::ToString(static_cast<planner::Rejection>(r))).c_str(),
                    cm.verdicts[r]);
    std::printf("\n");
    return kExitOk;
  } catch (const std::exception& e) {
    std::cerr << "slipnav costmap: " << e.what() << "\n";
    return kExitUsage;
  }
}

}  // namespace slipnav::app
