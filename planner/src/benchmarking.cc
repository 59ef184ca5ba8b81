// ompl::tools::Benchmark over slip-aware planning.

#include "slipnav/planner/benchmarking.h"

#include <cmath>
#include <stdexcept>

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "setup.h"

namespace slipnav::planner {
namespace ob = ompl::base;
namespace og = ompl::geometric;

void RunBenchmark(const BenchmarkScene& scene, const BenchmarkRequest& breq, const std::string& log_path) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  if (breq.seed) ompl::RNG::setSeed(*breq.seed);
  const PoseModel& model = *scene.model;
  for (const Pose2* p : {&scene.start, &scene.goal}) {
    const PoseVerdict v = model.Evaluate(p->x, p->y, p->yaw_rad);
    if (!v.valid())
      throw std::invalid_argument(scene.name + ": " + (p == &scene.start ? "start" : "goal") +
                                  " invalid: " + std::string(traversability::ToString(v.rejection)));
  }
  PlanRequest req;  // resolutions as for `slipnav plan`
  auto space = internal::MakeSpace(model);
  og::SimpleSetup ss(space);
  auto counts = std::make_shared<RejectionCounts>();
  internal::Configure(ss.getSpaceInformation(), scene.model, req, counts);
  ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
  start->setXY(scene.start.x, scene.start.y);
  start->setYaw(scene.start.yaw_rad);
  goal->setXY(scene.goal.x, scene.goal.y);
  goal->setYaw(scene.goal.yaw_rad);
  ss.setStartAndGoalStates(start, goal, req.goal_tolerance);
  ss.setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(ss.getSpaceInformation()));

  ompl::tools::Benchmark bench(ss, "slipnav " + scene.name);
  bench.addExperimentParameter("scene", "STRING", scene.name);
  bench.addExperimentParameter("isg_threshold", "REAL", std::to_string(model.isg_threshold()));
  for (const std::string& name : breq.planners) {
    if (name == "BITstar")
      throw std::invalid_argument(
          "BITstar cannot be benchmarked with OMPL 1.5's Benchmark (its progress properties are read from another "
          "thread while it plans, which crashed); use it with `slipnav plan --planner BITstar`");
    ob::PlannerPtr p = internal::MakePlanner(name, ss.getSpaceInformation());
    if (!p) throw std::invalid_argument("unknown planner '" + name + "'");
    bench.addPlanner(p);
  }
  // Per-run slip properties: reset the counts before a run, read them and the path after it.
  std::array<std::int64_t, static_cast<size_t>(Rejection::kCount)> before{};
  bench.setPreRunEvent([&](const ob::PlannerPtr&) {
    for (size_t r = 0; r < before.size(); ++r) before[r] = counts->Get(static_cast<Rejection>(r));
  });
  bench.setPostRunEvent([&](const ob::PlannerPtr&, ompl::tools::Benchmark::RunProperties& run) {
    // Over the exact solution, at the states the motion validator checked (the re-check of Plan());
    // −1 where the run has no exact solution.
    double min_isg = -1.0, min_tip = -1.0;
    bool recheck_passed = false;
    if (ss.haveExactSolutionPath()) {
      const internal::Recheck rc = internal::DenseRecheck(model, ss.getSpaceInformation(), ss.getSolutionPath(),
                                                          req.recheck_position_m, req.recheck_heading_rad);
      recheck_passed = rc.all_valid;
      min_isg = rc.min_isg.value_or(-1.0);
      for (const PathState& s : rc.states)
        if (s.verdict.tip && s.verdict.tip->result.ok() && (min_tip < 0.0 || s.verdict.tip->margin < min_tip))
          min_tip = s.verdict.tip->margin;
    }
    run["min isg REAL"] = std::to_string(min_isg);
    run["min tip margin REAL"] = std::to_string(min_tip);  // −1: no exact solution, or no slip model ran
    // As `slipnav plan` would: a path with any state that fails the re-check is not a valid path.
    run["recheck passed BOOLEAN"] = recheck_passed ? "1" : "0";
    for (size_t r = 1; r < before.size(); ++r) {
      std::string key = "rejected ";
      key += traversability::ToString(static_cast<Rejection>(r));
      key += " INTEGER";
      run[key] = std::to_string(counts->Get(static_cast<Rejection>(r)) - before[r]);
    }
  });
  ompl::tools::Benchmark::Request request;
  request.maxTime = breq.time_s;
  request.runCount = breq.runs;
  request.displayProgress = breq.progress;
  request.simplify = true;
  bench.benchmark(request);
  if (!bench.saveResultsToFile(log_path.c_str())) throw std::runtime_error(log_path + ": cannot write the log");
}

}  // namespace slipnav::planner
