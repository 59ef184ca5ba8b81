#pragma once
/// @file
/// Planner comparison with ompl::tools::Benchmark: OMPL's benchmark log (readable by
/// `ompl_benchmark_statistics` and Planner Arena) with slip-specific properties per run.

#include <string>
#include <vector>

#include "slipnav/planner/planning.h"

namespace slipnav::planner {

struct BenchmarkScene {
  std::string name;
  std::shared_ptr<const PoseModel> model;
  Pose2 start, goal;
};

struct BenchmarkRequest {
  std::vector<std::string> planners{"RRTConnect", "RRTstar", "PRMstar", "LazyPRMstar"};
  double time_s{1.0};
  unsigned runs{10};
  bool progress{true};  ///< OMPL's progress display on stdout
  /// OMPL's random seed for the runs (it is process-wide and takes effect only before OMPL's first
  /// random draw: one seeded benchmark per process). Empty: OMPL's own.
  std::optional<unsigned> seed{};
};

/// Runs every planner `runs` times on the scene and writes OMPL's log to `log_path`. Each run also
/// records "min isg REAL" (over the densely re-checked solution, or −1 without one), "recheck passed
/// BOOLEAN" (every state of the solution valid at 1 cm / 1°, as `slipnav plan` requires) and the number of
/// states rejected by each reason ("rejected <reason> INTEGER"). @throws std::invalid_argument for
/// an unknown planner, for BITstar (OMPL 1.5's benchmark reads BIT*'s progress properties from a
/// second thread while it plans; here that crashed in its nearest-neighbour structure), or for an
/// invalid start or goal.
void RunBenchmark(const BenchmarkScene& scene, const BenchmarkRequest& request, const std::string& log_path);

}  // namespace slipnav::planner
