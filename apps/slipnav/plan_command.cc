// `slipnav plan`: slip-aware planning over a terrain map (the main job).

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "render_png.h"
#include "segment_support.h"
#include "pose_arg.h"
#include "slipnav/maps/io/terrain_json.h"
#include "slipnav/maps/scenes.h"
#include "slipnav/planner/planning.h"
#include "slipnav/slip/io/robot_yaml.h"

namespace slipnav::app {
namespace {

using planner::PlanStatus;

std::string Num(double v, int digits = 6) {
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}

std::string CaseName(const planner::PoseVerdict& v) {
  return v.single_surface ? "single" : std::string(slip::ToString(v.contact_case));
}

void WriteOutputs(const planner::PlanReport& rep, const planner::PlanRequest& req, const std::string& prefix) {
  std::ofstream csv(prefix + ".csv");
  csv << "distance_m,x_m,y_m,yaw_deg,robot_roll_deg,robot_pitch_deg,case,surface_fl,surface_fr,surface_rl,surface_rr,"
         "Is1,Is2,Isg,status\n";
  auto opt = [](const std::optional<double>& x) { return x ? Num(*x, 9) : std::string(); };
  for (const auto& s : rep.path) {
    const auto& v = s.verdict;
    csv << Num(s.distance_m, 9) << "," << Num(s.pose.x, 9) << "," << Num(s.pose.y, 9) << ","
        << Num(slip::RadToDeg(s.pose.yaw_rad), 9) << "," << Num(slip::RadToDeg(v.robot.roll_rad), 9) << ","
        << Num(slip::RadToDeg(v.robot.pitch_rad), 9) << "," << CaseName(v) << "," << v.wheel_surface[0] << ","
        << v.wheel_surface[1] << "," << v.wheel_surface[2] << "," << v.wheel_surface[3] << "," << opt(v.slip.Is1) << ","
        << opt(v.slip.Is2) << "," << Num(v.isg, 9) << "," << planner::ToString(v.rejection) << "\n";
  }
  std::ofstream js(prefix + ".json");
  js << "{\n  \"format\": \"slipnav-plan/1\",\n  \"status\": \"" << planner::ToString(rep.status) << "\",\n"
     << "  \"planner\": \"" << req.planner << "\",\n  \"length_m\": " << Num(rep.length_m, 9) << ",\n"
     << "  \"min_isg\": " << (rep.min_isg ? Num(*rep.min_isg, 9) : "null") << ",\n"
     << "  \"planning_time_s\": " << Num(rep.planning_time_s, 6) << ",\n  \"rejected\": {";
  bool first = true;
  for (const auto& [k, n] : rep.rejected) {
    js << (first ? "" : ", ") << "\"" << k << "\": " << n;
    first = false;
  }
  js << "},\n  \"path\": [\n";
  for (size_t i = 0; i < rep.path.size(); ++i) {
    const auto& s = rep.path[i];
    js << "    {\"x_m\": " << Num(s.pose.x, 9) << ", \"y_m\": " << Num(s.pose.y, 9)
       << ", \"yaw_deg\": " << Num(slip::RadToDeg(s.pose.yaw_rad), 9) << ", \"case\": \"" << CaseName(s.verdict)
       << "\", \"Isg\": " << Num(s.verdict.isg, 9) << "}" << (i + 1 < rep.path.size() ? "," : "") << "\n";
  }
  js << "  ]\n}\n";
}

}  // namespace

int RunPlan(const PlanOptions& opt) {
  std::shared_ptr<const maps::TerrainMap> map;
  planner::PlanRequest req;
  perception::SegmentResult seg;  // with a cloud: its occupied cells give the body collision
  perception::PerceptionConfig seg_config;
  if (!opt.cloud_path.empty() && !opt.map_path.empty()) {
    std::cerr << "slipnav plan: give --cloud or --map, not both\n";
    return kExitUsage;
  }
  // With neither, the embedded scene: the two-ramp scene as a LiDAR saw it (maps/data/scenes), so
  // that the default job runs the whole chain, cloud → terrain map → plan. The default poses belong
  // to that scene.
  const std::string cloud_path =
      opt.cloud_path.empty() && opt.map_path.empty() ? DefaultScenePath("two-ramp.pcd") : opt.cloud_path;
  const bool default_scene = opt.map_path.empty() && std::filesystem::path(cloud_path).stem() == "two-ramp";
  try {
    if (!cloud_path.empty()) {
      SegmentOptions so;
      so.config_path = opt.perception_config;
      so.up = opt.up;
      so.topic = opt.topic;
      perception::ReadReport rr;
      seg = SegmentForCommand(cloud_path, so, &rr, &seg_config);
      std::fprintf(stderr, "slipnav plan: %zu surfaces, %zu edges from %s (%.2f s)\n", seg.map.surfaces().size(),
                   seg.map.edges().size(), cloud_path.c_str(), seg.times.total);
      map = std::make_shared<const maps::TerrainMap>(seg.map);
    } else {
      map = std::make_shared<const maps::TerrainMap>(maps::io::LoadTerrainMap(opt.map_path));
    }
  } catch (const std::exception& e) {
    std::cerr << "slipnav plan: " << e.what() << "\n";
    return kExitUsage;
  }
  std::string why;
  if (default_scene && opt.start.empty()) req.start = {-2.0, -1.5, 0.0};
  else if (!ParsePose(opt.start, &req.start, &why)) {
    std::cerr << "slipnav plan: --start " << why << "\n";
    return kExitUsage;
  }
  const double Lg = 0.5 / std::tan(slip::DegToRad(8.0));
  if (default_scene && opt.goal.empty()) req.goal = {Lg + 1.5, -1.5, 0.0};
  else if (!ParsePose(opt.goal, &req.goal, &why)) {
    std::cerr << "slipnav plan: --goal " << why << "\n";
    return kExitUsage;
  }
  slip::RobotModel robot = slip::LazaroRobot();
  if (!opt.robot_path.empty()) {
    try {
      robot = slip::io::LoadRobotYaml(opt.robot_path);
    } catch (const std::exception& e) {
      std::cerr << "slipnav plan: " << e.what() << "\n";
      return kExitUsage;
    }
  }
  if (!(opt.threshold >= 0.0 && opt.threshold <= 1.0)) {
    std::cerr << "slipnav plan: --threshold " << opt.threshold << ": must be in [0, 1]\n";
    return kExitUsage;
  }
  if (!(opt.time_s > 0.0)) {
    std::cerr << "slipnav plan: --time " << opt.time_s << ": must be > 0\n";
    return kExitUsage;
  }
  planner::PoseEvaluatorOptions eo;
  eo.isg_threshold = opt.threshold;
  eo.slip.delta_model = DeltaModelFromName(opt.delta);
  eo.contact_set = opt.contact_set;
  if (!opt.arm.empty()) {
    double theta1_deg = 0.0, d2 = 0.0;
    char tail = 0;
    if (std::sscanf(opt.arm.c_str(), "%lf,%lf%c", &theta1_deg, &d2, &tail) != 2 || !std::isfinite(theta1_deg) ||
        !std::isfinite(d2)) {
      std::cerr << "slipnav plan: --arm '" << opt.arm << "': expected theta1_deg,d2_m (e.g. 0,-0.33)\n";
      return kExitUsage;
    }
    if (!robot.has_arm) {
      std::cerr << "slipnav plan: --arm: robot '" << robot.name << "' has no arm\n";
      return kExitUsage;
    }
    eo.arm_support = slip::ArmState{slip::DegToRad(theta1_deg), d2};
  }
  // Body collision: the cloud's occupied cells, or an OctoMap given with --map.
  try {
    if (!opt.no_collision && !opt.octomap_path.empty())
      eo.collision = planner::BodyCollision::FromBt(opt.octomap_path, planner::BodyBoxFor(robot));
    else if (!opt.no_collision)
      eo.collision = CloudCollision(seg, seg_config, robot);
  } catch (const std::exception& e) {
    std::cerr << "slipnav plan: " << e.what() << "\n";
    return kExitUsage;
  }
  auto evaluator = std::make_shared<const planner::PoseEvaluator>(map, robot, eo);
  req.planner = opt.planner;
  req.time_s = opt.time_s;
  if (opt.seed) req.seed = static_cast<unsigned>(*opt.seed);
  for (const std::string& kv : opt.params) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::cerr << "slipnav plan: --param '" << kv << "': expected name=value\n";
      return kExitUsage;
    }
    req.planner_params[kv.substr(0, eq)] = kv.substr(eq + 1);
  }

  std::printf("slipnav plan — %s, robot '%s', planner %s, Isg threshold %.2f\n",
              default_scene ? "default scene: a LiDAR cloud of a gentle ramp (8 deg) beside a steep one (26 deg), mu_s 0.6"
              : !cloud_path.empty() ? cloud_path.c_str()
                                    : opt.map_path.c_str(),
              robot.name.c_str(), req.planner.c_str(), opt.threshold);
  if (eo.slip.delta_model == slip::DeltaModel::kMechanics)
    std::printf("slip model: mechanics (friction directions from the static balance, docs/mechanics-model.md)\n");
  if (eo.contact_set)
    std::printf("contact sets the paper does not cover (diagonal splits, three surfaces, a lifted wheel): the general "
                "margin (docs/contact-margin.md)\n");
  if (eo.collision)
    std::printf("body collision: a %.2f x %.2f x %.2f m box against %zu occupied cells\n", eo.collision->box().length_m,
                eo.collision->box().width_m, eo.collision->box().height_m, eo.collision->occupied_cells());
  else
    std::printf("body collision: off (%s)\n", opt.no_collision ? "--no-collision" : "no occupancy: give --octomap with --map");
  std::printf("start (%.2f, %.2f, %.1f deg)  goal (%.2f, %.2f, %.1f deg)\n", req.start.x, req.start.y,
              slip::RadToDeg(req.start.yaw_rad), req.goal.x, req.goal.y, slip::RadToDeg(req.goal.yaw_rad));
  const planner::PlanReport rep = planner::Plan(evaluator, req);
  if (rep.status == PlanStatus::kBadRequest) {
    std::cerr << "slipnav plan: " << rep.message << "\n";
    return kExitUsage;
  }
  std::printf("result: %s%s%s\n", std::string(planner::ToString(rep.status)).c_str(), rep.message.empty() ? "" : " — ",
              rep.message.c_str());
  if (rep.status == PlanStatus::kFound) {
    const auto& w = rep.path[*rep.min_isg_index];
    std::printf("length %.2f m, %zu states checked densely (<= 1 cm, <= 1 deg), planning time %.3f s\n", rep.length_m,
                rep.path.size(), rep.planning_time_s);
    std::printf("minimum Isg %.3f at (%.2f, %.2f, %.1f deg), case %s\n", *rep.min_isg, w.pose.x, w.pose.y,
                slip::RadToDeg(w.pose.yaw_rad), CaseName(w.verdict).c_str());
  }
  std::printf("states rejected while planning:");
  if (rep.rejected.empty()) std::printf(" none");
  for (const auto& [k, n] : rep.rejected) std::printf(" %s %ld;", k.c_str(), n);
  std::printf("\n");
  if (!opt.output_prefix.empty()) {
    WriteOutputs(rep, req, opt.output_prefix);
    std::printf("wrote %s.json and %s.csv\n", opt.output_prefix.c_str(), opt.output_prefix.c_str());
  }
  if (!opt.png_path.empty()) {
    PictureOptions po;
    char title[256];
    std::snprintf(title, sizeof title, "slipnav plan: %s, %s%s", req.planner.c_str(),
                  std::string(planner::ToString(rep.status)).c_str(),
                  rep.min_isg ? (", minimum Isg " + std::to_string(*rep.min_isg).substr(0, 5)).c_str() : "");
    po.title = title;
    po.path = &rep.path;
    po.start = &req.start;
    po.goal = &req.goal;
    po.threshold = opt.threshold;
    try {
      WriteTerrainPng(opt.png_path, *map, po);
      std::printf("wrote %s\n", opt.png_path.c_str());
    } catch (const std::exception& e) {
      std::cerr << "slipnav plan: " << e.what() << "\n";
      return kExitUsage;
    }
  }
  switch (rep.status) {
    case PlanStatus::kFound: return kExitOk;
    case PlanStatus::kNoPath: return kExitNoPath;
    case PlanStatus::kStartInvalid: return kExitStartInvalid;
    case PlanStatus::kGoalInvalid: return kExitGoalInvalid;
    case PlanStatus::kRecheckFailed: return kExitNoPath;
    case PlanStatus::kBadRequest: return kExitUsage;
  }
  return kExitUsage;
}

}  // namespace slipnav::app
