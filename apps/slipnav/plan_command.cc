// `slipnav plan`: slip-aware planning over a terrain map (the main job).

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "pose_arg.h"
#include "render_png.h"
#include "scene.h"
#include "slipnav/planner/planning.h"

namespace slipnav::app {
namespace {

using planner::PlanStatus;

std::string Num(double v, int digits = 6) {
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}

std::string CaseName(const traversability::PoseVerdict& v) {
  return v.single_surface ? "single" : std::string(slip::ToString(v.contact_case));
}

// The tip-over margin of a verdict (empty where no slip model ran).
std::string TipMargin(const traversability::PoseVerdict& v, const char* none = "") {
  return v.tip && v.tip->result.ok() ? Num(v.tip->margin, 9) : std::string(none);
}

// The path in the terrain map's frame; frame_origin_m is where that frame's origin lies in the
// recording's (georeferenced) frame.
void WriteOutputs(const planner::PlanReport& rep, const planner::PlanRequest& req, const Eigen::Vector3d& frame_origin_m,
                  const std::string& prefix) {
  std::ofstream csv(prefix + ".csv");
  csv << "distance_m,x_m,y_m,yaw_deg,robot_roll_deg,robot_pitch_deg,case,surface_fl,surface_fr,surface_rl,surface_rr,"
         "Is1,Is2,Isg,tip_margin,bound,status\n";
  auto opt = [](const std::optional<double>& x) { return x ? Num(*x, 9) : std::string(); };
  for (const auto& s : rep.path) {
    const auto& v = s.verdict;
    csv << Num(s.distance_m, 9) << "," << Num(s.pose.x, 9) << "," << Num(s.pose.y, 9) << ","
        << Num(slip::RadToDeg(s.pose.yaw_rad), 9) << "," << Num(slip::RadToDeg(v.robot.roll_rad), 9) << ","
        << Num(slip::RadToDeg(v.robot.pitch_rad), 9) << "," << CaseName(v) << "," << v.wheel_surface[0] << ","
        << v.wheel_surface[1] << "," << v.wheel_surface[2] << "," << v.wheel_surface[3] << "," << opt(v.slip.Is1) << ","
        << opt(v.slip.Is2) << "," << Num(v.isg, 9) << "," << TipMargin(v) << "," << traversability::ToString(v.bound) << ","
        << traversability::ToString(v.rejection) << "\n";
  }
  std::ofstream js(prefix + ".json");
  js << "{\n  \"format\": \"slipnav-plan/1\",\n  \"status\": \"" << planner::ToString(rep.status) << "\",\n"
     << "  \"planner\": \"" << req.planner << "\",\n"
     << "  \"frame_origin_m\": [" << Num(frame_origin_m.x(), 15) << ", " << Num(frame_origin_m.y(), 15) << ", "
     << Num(frame_origin_m.z(), 15) << "],\n  \"length_m\": " << Num(rep.length_m, 9) << ",\n"
     << "  \"min_isg\": " << (rep.min_isg ? Num(*rep.min_isg, 9) : "null") << ",\n"
     << "  \"planning_time_s\": " << Num(rep.planning_time_s, 6) << ",\n"
     << "  \"simplified\": " << (rep.simplified ? "true" : "false") << ",\n  \"rejected\": {";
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
       << "\", \"Isg\": " << Num(s.verdict.isg, 9) << ", \"tip_margin\": " << TipMargin(s.verdict, "null")
       << ", \"bound\": \"" << traversability::ToString(s.verdict.bound) << "\"}" << (i + 1 < rep.path.size() ? "," : "") << "\n";
  }
  js << "  ]\n}\n";
}

// The request: start and goal (the embedded scene has its own), time, seed, planner parameters.
planner::PlanRequest MakeRequest(const PlanOptions& opt, bool embedded) {
  planner::PlanRequest req;
  std::string why;
  if (embedded && opt.start.empty()) req.start = {-2.0, -1.5, 0.0};
  else if (!ParsePose(opt.start, &req.start, &why)) throw std::invalid_argument("--start " + why);
  // The embedded scene's goal: beyond the plateau, 1.5 m past the gentle ramp's 0.5 m rise at 8°.
  const double Lg = 0.5 / std::tan(slip::DegToRad(8.0));
  if (embedded && opt.goal.empty()) req.goal = {Lg + 1.5, -1.5, 0.0};
  else if (!ParsePose(opt.goal, &req.goal, &why)) throw std::invalid_argument("--goal " + why);
  if (!(opt.time_s > 0.0)) throw std::invalid_argument("--time " + Num(opt.time_s) + ": must be > 0");
  req.planner = opt.planner;
  req.time_s = opt.time_s;
  if (opt.seed) req.seed = static_cast<unsigned>(*opt.seed);
  for (const std::string& kv : opt.params) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--param '" + kv + "': expected name=value");
    req.planner_params[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  return req;
}

// The evaluator's options: threshold, slip model, arm support and body collision.
traversability::PoseEvaluatorOptions MakeEvaluatorOptions(const PlanOptions& opt, const slip::RobotModel& robot,
                                                          const Scene& scene) {
  if (!(opt.threshold >= 0.0 && opt.threshold <= 1.0))
    throw std::invalid_argument("--threshold " + Num(opt.threshold) + ": must be in [0, 1]");
  traversability::PoseEvaluatorOptions eo;
  eo.isg_threshold = opt.threshold;
  ApplyModelOptions(opt.model, &eo);
  if (!opt.arm.empty()) {
    double theta1_deg = 0.0, d2 = 0.0;
    char tail = 0;
    if (std::sscanf(opt.arm.c_str(), "%lf,%lf%c", &theta1_deg, &d2, &tail) != 2 || !std::isfinite(theta1_deg) ||
        !std::isfinite(d2))
      throw std::invalid_argument("--arm '" + opt.arm + "': expected theta1_deg,d2_m (e.g. 0,-0.33)");
    if (!robot.has_arm) throw std::invalid_argument("--arm: robot '" + robot.name + "' has no arm");
    eo.arm_support = slip::ArmState{slip::DegToRad(theta1_deg), d2};
  }
  eo.collision = scene.collision;
  return eo;
}

void PrintSetup(const PlanOptions& opt, const Scene& scene, const slip::RobotModel& robot,
                const traversability::PoseEvaluatorOptions& eo, const planner::PlanRequest& req) {
  std::printf("slipnav plan — %s, robot '%s', planner %s, Isg threshold %.2f\n",
              scene.embedded ? "default scene: a LiDAR cloud of a gentle ramp (8 deg) beside a steep one (26 deg), mu_s 0.6"
                             : scene.source.c_str(),
              robot.name.c_str(), req.planner.c_str(), opt.threshold);
  if (eo.model == traversability::Model::kMechanics)
    std::printf("slip model: mechanics (friction directions from the static balance, docs/mechanics-model.md)\n");
  if (eo.model == traversability::Model::kContactSet)
    std::printf("slip model: contact-set (every state by the general margin, docs/contact-margin.md)\n");
  if (eo.collision)
    std::printf("body collision: a %.2f x %.2f x %.2f m box against %zu occupied cells\n", eo.collision->box().length_m,
                eo.collision->box().width_m, eo.collision->box().height_m, eo.collision->occupied_cells());
  else
    std::printf("body collision: off (%s)\n",
                opt.scene.no_collision ? "--no-collision" : "no occupancy: give --octomap with --map");
  std::printf("start (%.2f, %.2f, %.1f deg)  goal (%.2f, %.2f, %.1f deg)\n", req.start.x, req.start.y,
              slip::RadToDeg(req.start.yaw_rad), req.goal.x, req.goal.y, slip::RadToDeg(req.goal.yaw_rad));
}

void PrintResult(const planner::PlanReport& rep) {
  std::printf("result: %s%s%s\n", std::string(planner::ToString(rep.status)).c_str(), rep.message.empty() ? "" : " — ",
              rep.message.c_str());
  if (rep.status == PlanStatus::kFound) {
    const auto& w = rep.path[*rep.min_isg_index];
    std::printf("length %.2f m, %zu states checked densely (<= 1 cm, <= 1 deg), planning time %.3f s\n", rep.length_m,
                rep.path.size(), rep.planning_time_s);
    std::printf("minimum Isg %.3f at (%.2f, %.2f, %.1f deg), case %s\n", *rep.min_isg, w.pose.x, w.pose.y,
                slip::RadToDeg(w.pose.yaw_rad), CaseName(w.verdict).c_str());
    const planner::PathState* tip = nullptr;
    for (const auto& s : rep.path)
      if (s.verdict.tip && s.verdict.tip->result.ok() && (!tip || s.verdict.tip->margin < tip->verdict.tip->margin))
        tip = &s;
    if (tip)
      std::printf("minimum tip-over margin %.3f at (%.2f, %.2f, %.1f deg)\n", tip->verdict.tip->margin, tip->pose.x,
                  tip->pose.y, slip::RadToDeg(tip->pose.yaw_rad));
  }
  std::printf("states rejected while planning:");
  if (rep.rejected.empty()) std::printf(" none");
  for (const auto& [k, n] : rep.rejected) std::printf(" %s %ld;", k.c_str(), n);
  std::printf("\n");
}

void WritePicture(const std::string& png_path, const maps::TerrainMap& map, const planner::PlanReport& rep,
                  const planner::PlanRequest& req, double threshold) {
  PictureOptions po;
  char title[256];
  std::snprintf(title, sizeof title, "slipnav plan: %s, %s%s", req.planner.c_str(),
                std::string(planner::ToString(rep.status)).c_str(),
                rep.min_isg ? (", minimum Isg " + std::to_string(*rep.min_isg).substr(0, 5)).c_str() : "");
  po.title = title;
  po.path = &rep.path;
  po.start = &req.start;
  po.goal = &req.goal;
  po.threshold = threshold;
  WriteTerrainPng(png_path, map, po);
  std::printf("wrote %s\n", png_path.c_str());
}

int ExitCode(PlanStatus status) {
  switch (status) {
    case PlanStatus::kFound: return kExitOk;
    case PlanStatus::kNoPath: return kExitNoPath;
    case PlanStatus::kStartInvalid: return kExitStartInvalid;
    case PlanStatus::kGoalInvalid: return kExitGoalInvalid;
    case PlanStatus::kRecheckFailed: return kExitNoPath;
    case PlanStatus::kBadRequest: return kExitUsage;
  }
  return kExitUsage;
}

}  // namespace

int RunPlan(const PlanOptions& opt) {
  try {
    const slip::RobotModel robot = LoadRobot(opt.robot_path);
    const Scene scene = LoadScene(opt.scene, robot, /*embedded_default=*/true, "plan");
    const planner::PlanRequest req = MakeRequest(opt, scene.embedded);
    const traversability::PoseEvaluatorOptions eo = MakeEvaluatorOptions(opt, robot, scene);
    auto evaluator = std::make_shared<const traversability::PoseEvaluator>(scene.map, robot, eo);
    PrintSetup(opt, scene, robot, eo, req);
    const planner::PlanReport rep = planner::Plan(evaluator, req);
    if (rep.status == PlanStatus::kBadRequest) throw std::invalid_argument(rep.message);
    PrintResult(rep);
    if (!opt.output_prefix.empty()) {
      WriteOutputs(rep, req, scene.map->frame_origin_m(), opt.output_prefix);
      std::printf("wrote %s.json and %s.csv\n", opt.output_prefix.c_str(), opt.output_prefix.c_str());
    }
    if (!opt.png_path.empty()) WritePicture(opt.png_path, *scene.map, rep, req, opt.threshold);
    return ExitCode(rep.status);
  } catch (const std::exception& e) {
    std::cerr << "slipnav plan: " << e.what() << "\n";
    return kExitUsage;
  }
}

Command AddPlan(CLI::App& app) {
  auto opt = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand("plan", kPlanSummary);
  AddSceneOptions(cmd, &opt->scene, "default: the embedded two-ramp scene");
  AddModelOptions(cmd, &opt->model);
  cmd->add_option("--arm", opt->arm,
                  "theta1_deg,d2_m: plan with the arm at this pose, so that poses on two wheels plus the end "
                  "effector are evaluated (docs/slip-model.md §8) instead of rejected");
  cmd->add_option("--png", opt->png_path, "write a picture: the terrain by slope, edges, the path by Isg, Isg along it");
  cmd->add_option("--start", opt->start, "start pose x,y,yaw_deg (m, m, degrees)");
  cmd->add_option("--goal", opt->goal, "goal pose x,y,yaw_deg");
  std::string planners;
  for (const auto& n : planner::PlannerNames()) planners += (planners.empty() ? "" : ", ") + n;
  cmd->add_option("--planner", opt->planner, "OMPL planner: " + planners)->capture_default_str();
  cmd->add_option("--time", opt->time_s, "planning time [s]")->capture_default_str();
  cmd->add_option("--robot", opt->robot_path, "robot description (YAML, SI units)")->check(CLI::ExistingFile);
  cmd->add_option("--threshold", opt->threshold, "minimum Isg along the path")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "random seed (reproducible plans)");
  cmd->add_option("--param", opt->params, "planner parameter name=value (repeatable), e.g. range=0.5");
  cmd->add_option("-o,--output", opt->output_prefix, "write PREFIX.json and PREFIX.csv (path with Isg per state)")
      ->capture_default_str();
  cmd->footer("EXIT STATUS: 0 path found; 3 no path within the time; 4 start invalid; 5 goal invalid; 1 usage or file error.");
  return {cmd, [opt] { return RunPlan(*opt); }};
}

}  // namespace slipnav::app
