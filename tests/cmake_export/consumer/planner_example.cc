// A navigation stack's slip-aware planner in a few lines, built against the installed package:
// the README's integration example, checked. A cloud (here simulated, in practice your recording)
// becomes a terrain map; an OMPL SpaceInformation the caller owns gets slipnav's validity checker,
// motion validator and slip-risk objective; a pose is queried directly.
#include <cstdio>
#include <memory>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include <slipnav/maps/sim/lidar_sim.h>
#include <slipnav/perception/pipeline.h>
#include <slipnav/planner/ompl_adapters.h>
#include <slipnav/traversability/pose_evaluator.h>

int main() {
  namespace ob = ompl::base;
  // --- the README example ---
  // 1. A terrain map from a cloud (perception::ReadCloud("scan.pcd") for a file).
  const slipnav::maps::GeneratedScene scene = slipnav::maps::MakeGeneratedScene("two-ramp");
  slipnav::perception::Cloud cloud;
  cloud.points = slipnav::maps::SampleLidar(scene.truth, scene.sensors, scene.lidar, /*seed=*/1).points_W;
  const slipnav::perception::SegmentResult seg = slipnav::perception::SegmentCloud(cloud, {});
  auto map = std::make_shared<const slipnav::maps::TerrainMap>(seg.map);

  // 2. The evaluator: robot, Isg threshold, body collision against the cloud's occupied cells.
  slipnav::traversability::PoseEvaluatorOptions options;
  options.isg_threshold = 0.2;
  options.collision = std::make_shared<const slipnav::traversability::BodyCollision>(
      seg.occupancy, slipnav::traversability::BodyBoxFor(slipnav::slip::LazaroRobot()));
  auto evaluator = std::make_shared<const slipnav::traversability::PoseEvaluator>(map, slipnav::slip::LazaroRobot(), options);

  // 3. Your OMPL problem: SE(2) over the map, slipnav's checker, motion validator and objective.
  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, map->min_xy().x());
  bounds.setLow(1, map->min_xy().y());
  bounds.setHigh(0, map->max_xy().x());
  bounds.setHigh(1, map->max_xy().y());
  space->setBounds(bounds);
  ompl::geometric::SimpleSetup ss(space);
  const ob::SpaceInformationPtr& si = ss.getSpaceInformation();
  ss.setStateValidityChecker(std::make_shared<slipnav::planner::SlipValidityChecker>(si, evaluator));
  si->setMotionValidator(std::make_shared<slipnav::planner::SlipMotionValidator>(si, 0.01, 0.0174533));
  ss.setOptimizationObjective(std::make_shared<slipnav::planner::SlipRiskObjective>(si, evaluator, 1.0));
  ss.setPlanner(std::make_shared<ompl::geometric::RRTConnect>(si));

  // 4. Isg of one pose, and a plan.
  const slipnav::traversability::PoseVerdict v = evaluator->Evaluate(-2.0, -1.5, 0.0);
  std::printf("Isg at the start: %.3f (%s)\n", v.isg, std::string(slipnav::traversability::ToString(v.rejection)).c_str());
  ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
  start->setXY(-2.0, -1.5);
  start->setYaw(0.0);
  goal->setXY(5.06, -1.5);
  goal->setYaw(0.0);
  ss.setStartAndGoalStates(start, goal, 0.05);
  const ob::PlannerStatus solved = ss.solve(5.0);
  // --- end of the example ---
  std::printf("%zu surfaces, plan %s\n", map->surfaces().size(), solved.asString().c_str());
  if (!v.valid() || v.isg < 0.99) return 1;  // level ground: full grip
  if (!(solved == ob::PlannerStatus::EXACT_SOLUTION)) return 1;
  // The steep ramp straight ahead (26°, μs 0.6): Isg < 0.2 there.
  return evaluator->Evaluate(2.9, -1.5, 0.0).rejection == slipnav::traversability::Rejection::kBelowThreshold ? 0 : 1;
}
