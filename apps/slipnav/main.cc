// slipnav — slip-aware planning for wheeled robots. Command-line entry point.

#include <CLI/CLI.hpp>

#include <iostream>

#include "commands.h"
#include "slipnav/planner/planning.h"
#include "slipnav/slip/io/score_json.h"

int main(int argc, char** argv) {
  using namespace slipnav::app;
  CLI::App app{
      "slipnav: slip index of a wheeled robot crossing inclined surfaces (Garcia & Duarte 2025).\n"
      "Run without arguments for the default job (the paper's Tab. 4 obstacles and a roll sweep)."};
  app.set_version_flag("--version", std::string("slipnav 0.1.0"));
  app.require_subcommand(0, 1);

  DemoOptions demo;
  CLI::App* demo_cmd = app.add_subcommand(
      "demo", "Score the paper's Tab. 4 obstacles A, B, C and a roll sweep on one surface (the default job)");
  demo_cmd->add_option("--robot", demo.robot_path, "robot description (YAML, SI units)")->check(CLI::ExistingFile);

  ScoreOptions score;
  CLI::App* score_cmd = app.add_subcommand(
      "score", "Evaluate configurations in the JSON of slip-model.md §13.1; one JSON result per line");
  score_cmd->add_option("input", score.input, "configuration file, or - for standard input")
      ->capture_default_str();
  score_cmd->add_flag("--batch", score.batch,
                      "one configuration per line; an invalid line gets an invalid_input result and the rest go on");
  score_cmd->add_flag("--pretty", score.pretty, "indent the JSON result (single configuration)");
  score_cmd->add_flag("--allow-unknown-keys", score.allow_unknown_keys,
                      "ignore unknown keys, as slip-model.md §9.1 does (default: reject them)");
  score_cmd->add_option("--robot", score.robot_path,
                        "robot description (YAML, SI units) giving the defaults of the robot block");
  score_cmd->footer(std::string(slipnav::slip::io::ConfigFieldHelp()) +
                    "\nEXIT STATUS: 0 every configuration valid (whatever its status); 1 usage or file error;\n"
                    "2 some configuration invalid_input (the result says which field and why).\n");

  MarginOptions margin;
  CLI::App* margin_cmd = app.add_subcommand(
      "margin", "The general slip margin of any contact set (slipnav-contacts/1 JSON; docs/contact-margin.md)");
  margin_cmd->add_option("input", margin.input, "contact-set file, or - for standard input")->capture_default_str();
  margin_cmd->add_flag("--pretty", margin.pretty, "indent the JSON result");
  margin_cmd->footer(
      "INPUT: {\"contacts\": [{\"point_m\": [x,y,z], \"normal\": [x,y,z], \"mu_s\": 0.6, \"surface\": 1}, ...],\n"
      "        \"force_N\": [x,y,z], \"moment_Nm\": [x,y,z], \"options\": {\"rho_tolerance\", \"rho_max\", \"normal_cap\"}}\n"
      "       one frame for every vector, SI units; mu_s 0 = frictionless; the load is the weight and any applied force.\n"
      "OUTPUT: {\"status\": ok|no_equilibrium|invalid_input, \"rho\", \"margin\" = clamp(1 - rho, 0, 1), \"forces_N\", ...}\n"
      "EXIT STATUS: 0 evaluated (ok or no_equilibrium); 1 usage or file error; 2 invalid input (the message names it).\n");

  PlanOptions plan;
  CLI::App* plan_cmd = app.add_subcommand(
      "plan", "Plan a path on which the robot never risks total slip (Isg >= threshold) over a terrain map");
  plan_cmd->add_option("--map", plan.map_path, "terrain map (slipnav-terrain/1 JSON); default: the embedded two-ramp scene")
      ->check(CLI::ExistingFile);
  plan_cmd->add_option("--cloud", plan.cloud_path,
                       "recorded point cloud (PCD, PLY, text, ROS bag), segmented into a terrain map first")
      ->check(CLI::ExistingFile);
  plan_cmd->add_option("--config", plan.perception_config, "with --cloud: perception parameters (YAML)")
      ->check(CLI::ExistingFile);
  plan_cmd->add_option("--up", plan.up, "with --cloud: gravity (none, auto, x,y,z, rpy:r,p,y deg, quat:w,x,y,z)");
  plan_cmd->add_option("--topic", plan.topic, "with a bag: the sensor_msgs/PointCloud2 topic");
  plan_cmd->add_option("--octomap", plan.octomap_path, "with --map: the occupied space (OctoMap .bt) for body collision")
      ->check(CLI::ExistingFile);
  plan_cmd->add_flag("--no-collision", plan.no_collision, "plan without body collision");
  plan_cmd->add_option("--delta", plan.delta, "the slip model's friction directions: rules (the paper's, default) or mechanics (the static balance, docs/mechanics-model.md)")
      ->check(CLI::IsMember({"rules", "mechanics"}))->capture_default_str();
  plan_cmd->add_flag("--contact-set", plan.contact_set, "evaluate the states the paper's cases do not cover (a diagonal split, three or more surfaces, a lifted wheel) with the general contact-set margin (docs/contact-margin.md) instead of rejecting them");
  plan_cmd->add_option("--arm", plan.arm,
                       "theta1_deg,d2_m: plan with the arm at this pose, so that poses on two wheels plus the end "
                       "effector are evaluated (spec section 8) instead of rejected");
  plan_cmd->add_option("--png", plan.png_path, "write a picture: the terrain by slope, edges, the path by Isg, Isg along it");
  plan_cmd->add_option("--start", plan.start, "start pose x,y,yaw_deg (m, m, degrees)");
  plan_cmd->add_option("--goal", plan.goal, "goal pose x,y,yaw_deg");
  std::string planners;
  for (const auto& n : slipnav::planner::PlannerNames()) planners += (planners.empty() ? "" : ", ") + n;
  plan_cmd->add_option("--planner", plan.planner, "OMPL planner: " + planners)->capture_default_str();
  plan_cmd->add_option("--time", plan.time_s, "planning time [s]")->capture_default_str();
  plan_cmd->add_option("--robot", plan.robot_path, "robot description (YAML, SI units)")->check(CLI::ExistingFile);
  plan_cmd->add_option("--threshold", plan.threshold, "minimum Isg along the path")->capture_default_str();
  plan_cmd->add_option("--seed", plan.seed, "random seed (reproducible plans)");
  plan_cmd->add_option("--param", plan.params, "planner parameter name=value (repeatable), e.g. range=0.5");
  plan_cmd->add_option("-o,--output", plan.output_prefix, "write PREFIX.json and PREFIX.csv (path with Isg per state)")
      ->capture_default_str();
  plan_cmd->footer("EXIT STATUS: 0 path found; 3 no path within the time; 4 start invalid; 5 goal invalid; 1 usage or file error.");

  BenchmarkOptions bench;
  CLI::App* bench_cmd = app.add_subcommand(
      "benchmark", "Compare OMPL planners on slip-aware problems; writes OMPL benchmark logs (one per scene)");
  bench_cmd->add_option("--map", bench.map_path, "terrain map; default: three embedded scenes")->check(CLI::ExistingFile);
  bench_cmd->add_option("--cloud", bench.cloud_path, "recorded point cloud, segmented first (body collision included)")
      ->check(CLI::ExistingFile);
  bench_cmd->add_option("--up", bench.up, "with --cloud: gravity (none, auto, x,y,z, rpy:r,p,y deg, quat:w,x,y,z)");
  bench_cmd->add_option("--topic", bench.topic, "with a bag: the sensor_msgs/PointCloud2 topic");
  bench_cmd->add_option("--start", bench.start, "start pose x,y,yaw_deg (with --map or --cloud)");
  bench_cmd->add_option("--goal", bench.goal, "goal pose x,y,yaw_deg (with --map or --cloud)");
  bench_cmd->add_option("--planners", bench.planners, "planners (default RRTConnect RRTstar PRMstar LazyPRMstar)");
  bench_cmd->add_option("--time", bench.time_s, "time per run [s]")->capture_default_str();
  bench_cmd->add_option("--runs", bench.runs, "runs per planner")->capture_default_str();
  bench_cmd->add_option("--delta", bench.delta, "the slip model's friction directions: rules (the paper's, default) or mechanics (the static balance, docs/mechanics-model.md)")
      ->check(CLI::IsMember({"rules", "mechanics"}))->capture_default_str();
  bench_cmd->add_flag("--contact-set", bench.contact_set, "evaluate the states the paper's cases do not cover (a diagonal split, three or more surfaces, a lifted wheel) with the general contact-set margin (docs/contact-margin.md) instead of rejecting them");
  bench_cmd->add_option("-o,--output", bench.output_dir, "folder for the logs")->capture_default_str();

  SegmentOptions seg;
  CLI::App* seg_cmd = app.add_subcommand(
      "segment", "Recorded cloud (PCD, PLY, text, ROS bag) -> terrain map JSON, PLY coloured by surface, OctoMap .bt");
  seg_cmd->add_option("cloud", seg.cloud, "the cloud; default: the embedded two-ramp scene (maps/data/scenes)");
  seg_cmd->add_option("--config", seg.config_path, "perception parameters (YAML; see --print-config)");
  seg_cmd->add_option("--up", seg.up,
                      "gravity: none (levelled), auto, x,y,z (up in the cloud frame), rpy:r,p,y (deg) or quat:w,x,y,z");
  seg_cmd->add_option("--topic", seg.topic, "bag: the sensor_msgs/PointCloud2 topic");
  seg_cmd->add_option("--max-messages", seg.max_messages, "bag: read at most this many messages (0: all)");
  seg_cmd->add_option("--format", seg.format, "pcd, ply, text or bag (default: from the extension)");
  seg_cmd->add_option("--friction", seg.friction_labels, "friction labels (slipnav-friction/1 JSON)");
  seg_cmd->add_option("-o,--output", seg.output, "terrain map; the PLY and .bt go beside it")->capture_default_str();
  seg_cmd->add_flag("--print-config", seg.print_config, "print the default perception configuration (YAML) and exit");
  seg_cmd->add_option("--max-points", seg.max_points, "refuse clouds with more points (about 120 B each at the peak)")
      ->capture_default_str();
  seg_cmd->add_option("--png", seg.png_path, "write a top view of the terrain map (surfaces by slope, edges)");
  seg_cmd->footer("EXIT STATUS: 0 terrain map written; 1 bad input (the message names the file and the problem).");

  GenerateOptions gen;
  CLI::App* gen_cmd = app.add_subcommand(
      "generate", "Sample an analytic scene as a LiDAR sees it: SCENE.pcd and its ground truth SCENE.truth.json");
  gen_cmd->add_option("scene", gen.scene, "scene name (--list)");
  gen_cmd->add_option("--seed", gen.seed, "noise seed (the same seed gives the same file, bit for bit)")->capture_default_str();
  gen_cmd->add_option("-o,--output", gen.output_dir, "output folder")->capture_default_str();
  gen_cmd->add_option("--encoding", gen.encoding, "PCD encoding: binary_compressed, binary or ascii")->capture_default_str();
  gen_cmd->add_flag("--list", gen.list, "list the scenes");

  CostmapCommandOptions cmo;
  CLI::App* cm_cmd = app.add_subcommand(
      "costmap", "Isg over the map per heading bin and in the worst case: map_server maps (PGM + YAML) and raw layers");
  cm_cmd->add_option("--cloud", cmo.cloud_path, "recorded point cloud (default: the embedded scene)")->check(CLI::ExistingFile);
  cm_cmd->add_option("--map", cmo.map_path, "terrain map (slipnav-terrain/1)")->check(CLI::ExistingFile);
  cm_cmd->add_option("--up", cmo.up, "with --cloud: gravity");
  cm_cmd->add_option("--delta", cmo.delta, "the slip model's friction directions: rules (the paper's, default) or mechanics (the static balance, docs/mechanics-model.md)")
      ->check(CLI::IsMember({"rules", "mechanics"}))->capture_default_str();
  cm_cmd->add_flag("--contact-set", cmo.contact_set, "evaluate the states the paper's cases do not cover (a diagonal split, three or more surfaces, a lifted wheel) with the general contact-set margin (docs/contact-margin.md) instead of rejecting them");
  cm_cmd->add_option("--topic", cmo.topic, "with a bag: the PointCloud2 topic");
  cm_cmd->add_option("--robot", cmo.robot_path, "robot description (YAML)")->check(CLI::ExistingFile);
  cm_cmd->add_option("--resolution", cmo.resolution_m, "cell size [m]")->capture_default_str();
  cm_cmd->add_option("--headings", cmo.headings, "heading bins over 360 deg")->capture_default_str();
  cm_cmd->add_option("--threshold", cmo.threshold, "Isg below this is lethal")->capture_default_str();
  cm_cmd->add_option("-o,--output", cmo.output_dir, "output folder")->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitUsage;
  }
  if (*score_cmd) return RunScore(score);
  if (*margin_cmd) return RunMargin(margin);
  if (*plan_cmd) return RunPlan(plan);
  if (*bench_cmd) return RunBenchmarkCommand(bench);
  if (*seg_cmd) return RunSegment(seg);
  if (*gen_cmd) return RunGenerate(gen);
  if (*cm_cmd) return RunCostmap(cmo);
  return RunDemo(demo);
}
