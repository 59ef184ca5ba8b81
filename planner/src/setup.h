#pragma once
// Private: the SE(2) space, validity checker and motion validator shared by Plan() and the benchmark.

#include <memory>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>

#include "slipnav/planner/ompl_adapters.h"
#include "slipnav/planner/planning.h"

namespace slipnav::planner::internal {

inline std::shared_ptr<ompl::base::SE2StateSpace> MakeSpace(const PoseModel& model) {
  auto space = std::make_shared<ompl::base::SE2StateSpace>();
  ompl::base::RealVectorBounds bounds(2);
  const Eigen::AlignedBox2d box = model.bounds_xy();
  bounds.setLow(0, box.min().x());
  bounds.setLow(1, box.min().y());
  bounds.setHigh(0, box.max().x());
  bounds.setHigh(1, box.max().y());
  space->setBounds(bounds);
  return space;
}

inline void Configure(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const PoseModel> model,
                      const PlanRequest& req, std::shared_ptr<RejectionCounts> counts) {
  si->setStateValidityChecker(std::make_shared<SlipValidityChecker>(si, std::move(model), std::move(counts)));
  si->setMotionValidator(std::make_shared<SlipMotionValidator>(si, req.position_step_m, req.heading_step_rad));
  si->setup();
}

/// The dense re-check of a path: every state at most `step_m` and `step_rad` apart along each
/// segment (both ends included), evaluated; its length and minimum Isg. Shared by Plan() and the
/// benchmark, so that both judge a path the same way.
struct Recheck {
  std::vector<PathState> states;
  double length_m{0.0};
  bool all_valid{true};
  std::optional<double> min_isg;
  std::size_t min_isg_index{0};
};
Recheck DenseRecheck(const PoseModel& model, const ompl::base::SpaceInformationPtr& si,
                     const ompl::geometric::PathGeometric& path, double step_m, double step_rad);

ompl::base::PlannerPtr MakePlanner(const std::string& name, const ompl::base::SpaceInformationPtr& si);

}  // namespace slipnav::planner::internal
