#pragma once
/// @file
/// One planning query over a terrain map: OMPL SE(2) set-up, a planner chosen by name, the dense
/// re-check of the returned path, and a plain-data report.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "slipnav/traversability/pose_model.h"
#include "slipnav/common/angles.h"

namespace slipnav::planner {

using traversability::PoseModel;
using traversability::PoseVerdict;

struct Pose2 {
  double x{0.0}, y{0.0}, yaw_rad{0.0};
};

struct PlanRequest {
  Pose2 start, goal;
  std::string planner{"RRTConnect"};  ///< RRTConnect, RRTstar, PRMstar, BITstar, LazyPRMstar, InformedRRTstar, TRRT
  double time_s{2.0};
  std::optional<unsigned> seed{};
  double risk_weight{1.0};            ///< weight of the slip risk against path length (optimising planners)
  /// Motion checking: at most this far apart in position and in heading. The defaults equal the
  /// dense re-check's, so that a motion the planner accepted is not refused by the re-check.
  double position_step_m{0.01};
  double heading_step_rad{DegToRad(1.0)};
  double recheck_position_m{0.01};    ///< the dense re-check of the returned path (≤ 1 cm, ≤ 1°)
  double recheck_heading_rad{DegToRad(1.0)};
  double goal_tolerance{0.05};
  bool simplify{true};                ///< shortcut the planner's path (OMPL PathSimplifier) before the re-check
  std::map<std::string, std::string> planner_params;  ///< set through OMPL's ParamSet (e.g. "range" = "0.5")
};

struct PathState {
  Pose2 pose;
  PoseVerdict verdict;
  double distance_m{0.0};  ///< along the path
};

enum class PlanStatus { kFound, kNoPath, kStartInvalid, kGoalInvalid, kRecheckFailed, kBadRequest };
std::string_view ToString(PlanStatus s);

struct PlanReport {
  PlanStatus status{PlanStatus::kNoPath};
  std::string message;
  std::vector<PathState> path;                 ///< the densely re-checked path (when found)
  double length_m{0.0};
  std::optional<double> min_isg{};
  std::optional<size_t> min_isg_index{};
  double planning_time_s{0.0};
  /// Whether the path returned is the simplified one: false when simplification was off, or when the
  /// simplified path failed the dense re-check and the planner's own path (which passes it) is
  /// returned, its vertices joined where a checked motion allows.
  bool simplified{false};
  std::map<std::string, std::int64_t> rejected;       ///< states rejected during planning, by reason
  PoseVerdict start_verdict, goal_verdict;
};

/// Plans over the model's bounds. Never reports a path that fails the dense re-check as found.
PlanReport Plan(std::shared_ptr<const PoseModel> model, const PlanRequest& request);

/// The planner names accepted by PlanRequest::planner.
std::vector<std::string> PlannerNames();

}  // namespace slipnav::planner
