// One planning query: set-up, solve, dense re-check, report.

#include "slipnav/planner/planning.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "setup.h"
#include "slipnav/planner/ompl_adapters.h"

namespace slipnav::planner {
namespace ob = ompl::base;
namespace og = ompl::geometric;

std::string_view ToString(PlanStatus s) {
  switch (s) {
    case PlanStatus::kFound: return "found";
    case PlanStatus::kNoPath: return "no_path";
    case PlanStatus::kStartInvalid: return "start_invalid";
    case PlanStatus::kGoalInvalid: return "goal_invalid";
    case PlanStatus::kRecheckFailed: return "recheck_failed";
    case PlanStatus::kBadRequest: return "bad_request";
  }
  return "?";
}

std::vector<std::string> PlannerNames() {
  return {"RRTConnect", "RRTstar", "PRMstar", "BITstar", "LazyPRMstar", "InformedRRTstar", "TRRT"};
}

namespace internal {

ob::PlannerPtr MakePlanner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "RRTConnect") return std::make_shared<og::RRTConnect>(si);
  if (name == "RRTstar") return std::make_shared<og::RRTstar>(si);
  if (name == "PRMstar") return std::make_shared<og::PRMstar>(si);
  if (name == "BITstar") return std::make_shared<og::BITstar>(si);
  if (name == "LazyPRMstar") return std::make_shared<og::LazyPRMstar>(si);
  if (name == "InformedRRTstar") return std::make_shared<og::InformedRRTstar>(si);
  if (name == "TRRT") return std::make_shared<og::TRRT>(si);
  return nullptr;
}

}  // namespace internal

namespace {

// The verdict's reason, and for an index below the threshold its value.
std::string WhyInvalid(const PoseVerdict& v, double threshold) {
  std::string m(traversability::ToString(v.rejection));
  if (v.rejection == traversability::Rejection::kBelowThreshold) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " (Isg %.3f < %.3f)", v.isg, threshold);
    m += buf;
  }
  return m;
}

// Evaluates the start and the goal; false, with the report's status and message, if either is invalid.
bool CheckEnds(const PoseModel& model, const PlanRequest& req, PlanReport* rep) {
  rep->start_verdict = model.Evaluate(req.start.x, req.start.y, req.start.yaw_rad);
  rep->goal_verdict = model.Evaluate(req.goal.x, req.goal.y, req.goal.yaw_rad);
  if (!rep->start_verdict.valid()) {
    rep->status = PlanStatus::kStartInvalid;
    rep->message = "start invalid: " + WhyInvalid(rep->start_verdict, model.isg_threshold());
    return false;
  }
  if (!rep->goal_verdict.valid()) {
    rep->status = PlanStatus::kGoalInvalid;
    rep->message = "goal invalid: " + WhyInvalid(rep->goal_verdict, model.isg_threshold());
    return false;
  }
  return true;
}

// Start, goal and the objective: path length plus the slip risk, weighted by the request.
ob::ProblemDefinitionPtr MakeProblem(const ob::SpaceInformationPtr& si, const ob::StateSpacePtr& space,
                                     std::shared_ptr<const PoseModel> model, const PlanRequest& req) {
  ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
  start->setXY(req.start.x, req.start.y);
  start->setYaw(req.start.yaw_rad);
  goal->setXY(req.goal.x, req.goal.y);
  goal->setYaw(req.goal.yaw_rad);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal, req.goal_tolerance);
  auto multi = std::make_shared<ob::MultiOptimizationObjective>(si);
  multi->addObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si), 1.0);
  multi->addObjective(std::make_shared<SlipRiskObjective>(si, std::move(model), req.risk_weight), 1.0);
  multi->lock();
  pdef->setOptimizationObjective(multi);
  return pdef;
}

// The planner by name with the request's parameters set through OMPL's ParamSet; null, with why in
// *why, for an unknown planner or a parameter it refuses.
ob::PlannerPtr MakeConfiguredPlanner(const PlanRequest& req, const ob::SpaceInformationPtr& si, std::string* why) {
  ob::PlannerPtr planner = internal::MakePlanner(req.planner, si);
  if (!planner) {
    *why = "unknown planner '" + req.planner + "'";
    return nullptr;
  }
  for (const auto& [name, value] : req.planner_params) {
    if (!planner->params().hasParam(name)) {
      std::vector<std::string> names;
      planner->params().getParamNames(names);
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      *why = req.planner + " has no parameter '" + name + "' (it has: " + known + ")";
      return nullptr;
    }
    if (!planner->params().setParam(name, value)) {
      *why = req.planner + ": parameter " + name + " = '" + value + "' was refused";
      return nullptr;
    }
  }
  return planner;
}

void RecordRejections(const RejectionCounts& counts, PlanReport* rep) {
  for (int r = 1; r < static_cast<int>(Rejection::kCount); ++r)
    if (counts.Get(static_cast<Rejection>(r)) > 0)
      rep->rejected[std::string(traversability::ToString(static_cast<Rejection>(r)))] =
          counts.Get(static_cast<Rejection>(r));
}

}  // namespace

PlanReport Plan(std::shared_ptr<const PoseModel> model, const PlanRequest& req) {
  PlanReport rep;
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  if (req.seed) ompl::RNG::setSeed(*req.seed);
  if (!CheckEnds(*model, req, &rep)) return rep;

  auto space = internal::MakeSpace(*model);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  auto counts = std::make_shared<RejectionCounts>();
  internal::Configure(si, model, req, counts);
  const ob::ProblemDefinitionPtr pdef = MakeProblem(si, space, model, req);
  const ob::PlannerPtr planner = MakeConfiguredPlanner(req, si, &rep.message);
  if (!planner) {
    rep.status = PlanStatus::kBadRequest;
    return rep;
  }
  planner->setProblemDefinition(pdef);
  planner->setup();
  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus solved = planner->solve(ob::timedPlannerTerminationCondition(req.time_s));
  rep.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RecordRejections(*counts, &rep);
  if (solved != ob::PlannerStatus::EXACT_SOLUTION) {
    rep.status = PlanStatus::kNoPath;
    rep.message = "no path within " + std::to_string(req.time_s) + " s (" + solved.asString() + ")";
    return rep;
  }
  auto path = pdef->getSolutionPath()->as<og::PathGeometric>();
  // The planner's own path: every motion of it went through the motion validator at the re-check's
  // steps, so it passes the re-check. Shortcutting and smoothing insert states between validated
  // check points, whose new check points can fall in a window narrower than a step (an edge crossed
  // just off square, a wheel just lifting): a simplified path that fails the re-check gives way to it.
  const og::PathGeometric planned(*path);
  if (req.simplify) {
    og::PathSimplifier simplifier(si, pdef->getGoal(), pdef->getOptimizationObjective());
    // Within its time: OMPL's default runs each of its passes at least once, whatever they cost
    // (with the contact-set margin, seconds).
    simplifier.simplify(*path, ob::timedPlannerTerminationCondition(std::max(0.05, 0.25 * req.time_s)),
                        /*atLeastOnce=*/false);
  }
  // Dense re-check: every ≤ recheck_position_m and ≤ recheck_heading_rad along the path.
  internal::Recheck rc = internal::DenseRecheck(*model, si, *path, req.recheck_position_m, req.recheck_heading_rad);
  if (!rc.all_valid && req.simplify) {
    // The planner's path with only its vertices joined where a checked motion allows: each new
    // motion is checked at the re-check's own points, so it passes (or, failing that, the path as
    // planned).
    og::PathGeometric reduced(planned);
    og::PathSimplifier(si, pdef->getGoal(), pdef->getOptimizationObjective()).reduceVertices(reduced);
    rc = internal::DenseRecheck(*model, si, reduced, req.recheck_position_m, req.recheck_heading_rad);
    if (!rc.all_valid) rc = internal::DenseRecheck(*model, si, planned, req.recheck_position_m, req.recheck_heading_rad);
    rep.simplified = false;
  } else {
    rep.simplified = req.simplify;
  }
  rep.path = std::move(rc.states);
  rep.length_m = rc.length_m;
  rep.min_isg = rc.min_isg;
  rep.min_isg_index = rc.min_isg_index;
  if (!rc.all_valid) {
    rep.status = PlanStatus::kRecheckFailed;
    rep.message = "the path failed the dense re-check (<= 1 cm, <= 1 deg): not reported as valid";
    return rep;
  }
  if (req.simplify && !rep.simplified)
    rep.message = "the simplified path failed the dense re-check; the planner's own path is returned, its vertices joined where a checked motion allows";
  rep.status = PlanStatus::kFound;
  return rep;
}

namespace internal {

Recheck DenseRecheck(const PoseModel& model, const ob::SpaceInformationPtr& si, const og::PathGeometric& path,
                     double step_m, double step_rad) {
  Recheck rc;
  const ob::StateSpacePtr& space = si->getStateSpace();
  ob::State* tmp = si->allocState();
  for (size_t i = 0; i + 1 < path.getStateCount(); ++i) {
    const auto* a = path.getState(static_cast<unsigned>(i))->as<ob::SE2StateSpace::StateType>();
    const auto* b = path.getState(static_cast<unsigned>(i + 1))->as<ob::SE2StateSpace::StateType>();
    const double seg = std::hypot(b->getX() - a->getX(), b->getY() - a->getY());
    const double dyaw = std::abs(std::remainder(b->getYaw() - a->getYaw(), 2.0 * M_PI));
    const unsigned n = std::max(1u, static_cast<unsigned>(std::ceil(std::max(seg / step_m, dyaw / step_rad))));
    // Each segment's states from its start; the last segment also its end.
    for (unsigned k = 0; k < n || (i + 2 == path.getStateCount() && k == n); ++k) {
      space->interpolate(a, b, static_cast<double>(k) / n, tmp);
      const auto* t = tmp->as<ob::SE2StateSpace::StateType>();
      PathState ps;
      ps.pose = {t->getX(), t->getY(), t->getYaw()};
      // Each state from the one before (the contact-set margin's warm start).
      ps.verdict = rc.states.empty() ? model.Evaluate(ps.pose.x, ps.pose.y, ps.pose.yaw_rad)
                                     : model.EvaluateNear(ps.pose.x, ps.pose.y, ps.pose.yaw_rad, rc.states.back().verdict);
      ps.distance_m = rc.length_m + seg * static_cast<double>(k) / n;
      rc.all_valid = rc.all_valid && ps.verdict.valid();
      if (!rc.min_isg || ps.verdict.isg < *rc.min_isg) {
        rc.min_isg = ps.verdict.isg;
        rc.min_isg_index = rc.states.size();
      }
      rc.states.push_back(ps);
    }
    rc.length_m += seg;
  }
  si->freeState(tmp);
  return rc;
}

}  // namespace internal

}  // namespace slipnav::planner
