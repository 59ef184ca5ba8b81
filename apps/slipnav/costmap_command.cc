// slipnav costmap: Isg over the map per heading bin and in the worst case, as map_server maps.

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "commands.h"
#include "scene.h"
#include "slipnav/traversability/costmap.h"
#include "slipnav/traversability/costmap_files.h"

namespace slipnav::app {
namespace {

void PrintSummary(const traversability::Costmap& cm, const CostmapCommandOptions& o) {
  int lethal = 0, unknown = 0;
  for (float v : cm.worst) {
    unknown += !std::isfinite(v);
    lethal += std::isfinite(v) && v < o.threshold;
  }
  std::printf("%d x %d cells of %.3f m, %d headings: %d unknown (no ground), %d lethal in the worst case "
              "(Isg < %.2f)\nwrote %s/worst.{pgm,yaml}, worst_trinary.{pgm,yaml}, heading_00..%02d.{pgm,yaml}, "
              "layers.{f32,json}\n",
              cm.width, cm.height, cm.resolution_m, cm.headings, unknown, lethal, o.threshold, o.output_dir.c_str(),
              cm.headings - 1);
  // Every evaluated state (cell with ground × heading) by verdict: what the slip model (--model)
  // accepted, and why the rest was rejected.
  std::printf("states by verdict (slip model: %s):", std::string(traversability::ToString(ModelOf(o.model))).c_str());
  for (size_t r = 0; r < cm.verdicts.size(); ++r)
    if (cm.verdicts[r] > 0)
      std::printf(" %s %ld;",
                  r == 0 ? "accepted" : std::string(traversability::ToString(static_cast<traversability::Rejection>(r))).c_str(),
                  cm.verdicts[r]);
  std::printf("\n");
}

}  // namespace

int RunCostmap(const CostmapCommandOptions& o) {
  try {
    if (!(o.threshold >= 0.0 && o.threshold <= 1.0))
      throw std::invalid_argument((std::ostringstream() << "--threshold " << o.threshold << ": must be in [0, 1]").str());
    const slip::RobotModel robot = LoadRobot(o.robot_path);
    const Scene scene = LoadScene(o.scene, robot, /*embedded_default=*/true, "costmap");
    traversability::PoseEvaluatorOptions eo;
    eo.isg_threshold = o.threshold;
    ApplyModelOptions(o.model, &eo);
    eo.collision = scene.collision;
    const traversability::PoseEvaluator ev(scene.map, robot, eo);
    traversability::CostmapOptions co;
    co.resolution_m = o.resolution_m;
    co.headings = o.headings;
    co.threads = o.threads;
    std::fprintf(stderr, "slipnav costmap: %d headings over the map at %.3f m\n", o.headings, o.resolution_m);
    const traversability::Costmap cm = traversability::ComputeCostmap(ev, co);
    traversability::WriteCostmapFiles(cm, o.threshold, o.output_dir);
    PrintSummary(cm, o);
    return kExitOk;
  } catch (const std::exception& e) {
    std::cerr << "slipnav costmap: " << e.what() << "\n";
    return kExitUsage;
  }
}

Command AddCostmap(CLI::App& app) {
  auto opt = std::make_shared<CostmapCommandOptions>();
  CLI::App* cmd = app.add_subcommand("costmap", kCostmapSummary);
  AddSceneOptions(cmd, &opt->scene, "default: the embedded two-ramp scene");
  AddModelOptions(cmd, &opt->model);
  cmd->add_option("--robot", opt->robot_path, "robot description (YAML)")->check(CLI::ExistingFile);
  cmd->add_option("--resolution", opt->resolution_m, "cell size [m]")->capture_default_str();
  cmd->add_option("--headings", opt->headings, "heading bins over 360 deg")->capture_default_str();
  cmd->add_option("--threads", opt->threads, "threads evaluating the cells, 0: one per core (the same costmap for any)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--threshold", opt->threshold, "Isg below this is lethal")->capture_default_str();
  cmd->add_option("-o,--output", opt->output_dir, "output folder")->capture_default_str();
  return {cmd, [opt] { return RunCostmap(*opt); }};
}

}  // namespace slipnav::app
