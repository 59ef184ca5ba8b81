// planner: one planning query over an evaluator, as `slipnav plan` runs it.

#include "bindings.h"
#include "slipnav/planner/planning.h"
#include "slipnav/traversability/pose_evaluator.h"

namespace slipnav::python {
namespace {

planner::Pose2 PoseOf(const std::tuple<double, double, double>& t) {
  return {std::get<0>(t), std::get<1>(t), std::get<2>(t)};
}

py::dict Plan(std::shared_ptr<const traversability::PoseEvaluator> evaluator, const std::tuple<double, double, double>& start,
              const std::tuple<double, double, double>& goal, const std::string& planner_name, double time_s,
              std::optional<unsigned> seed, double risk_weight, bool simplify, double goal_tolerance,
              const std::map<std::string, std::string>& params) {
  if (!evaluator) throw py::value_error("evaluator: None");
  planner::PlanRequest req;
  req.start = PoseOf(start);
  req.goal = PoseOf(goal);
  req.planner = planner_name;
  req.time_s = time_s;
  req.seed = seed;
  req.risk_weight = risk_weight;
  req.simplify = simplify;
  req.goal_tolerance = goal_tolerance;
  req.planner_params = params;
  planner::PlanReport r;
  {
    py::gil_scoped_release release;
    r = planner::Plan(evaluator, req);
  }
  const py::ssize_t n = static_cast<py::ssize_t>(r.path.size());
  py::array_t<double> path({n, static_cast<py::ssize_t>(3)}), isg(n), distance(n);
  auto p = path.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const planner::PathState& s = r.path[static_cast<size_t>(i)];
    p(i, 0) = s.pose.x, p(i, 1) = s.pose.y, p(i, 2) = s.pose.yaw_rad;
    isg.mutable_data()[i] = s.verdict.isg;
    distance.mutable_data()[i] = s.distance_m;
  }
  py::dict d;
  d["status"] = std::string(planner::ToString(r.status));
  d["message"] = r.message;
  d["path"] = path;
  d["isg"] = isg;
  d["distance_m"] = distance;
  d["length_m"] = r.length_m;
  d["min_isg"] = r.min_isg ? py::cast(*r.min_isg) : py::none();
  d["planning_time_s"] = r.planning_time_s;
  d["simplified"] = r.simplified;
  d["rejected"] = r.rejected;
  d["start_verdict"] = r.start_verdict;
  d["goal_verdict"] = r.goal_verdict;
  return d;
}

}  // namespace

void BindPlanner(py::module_& m) {
  m.def("planner_names", &planner::PlannerNames);
  m.def("plan", &Plan, py::arg("evaluator"), py::arg("start"), py::arg("goal"), py::kw_only(),
        py::arg("planner") = "RRTConnect", py::arg("time_s") = 2.0, py::arg("seed") = py::none(),
        py::arg("risk_weight") = 1.0, py::arg("simplify") = true, py::arg("goal_tolerance") = 0.05,
        py::arg("params") = std::map<std::string, std::string>{},
        "Plans from start to goal, each (x, y, yaw_rad), as `slipnav plan` does: dict of status "
        "(found, no_path, …), message, path (N, 3) densely re-checked, isg and distance_m per state, "
        "length_m, min_isg, planning_time_s, simplified (false where the simplified path failed the "
        "re-check and the planner's own path, its vertices joined, is returned), rejected (states by reason), start_verdict, goal_verdict");
}

}  // namespace slipnav::python
