#pragma once
/// @file
/// Tip-over beside slip: the force-angle stability margin of Papadopoulos & Rey (1996, "A new
/// measure of tipover stability margin for mobile manipulators"), the measure
/// hector_stability_metrics implements, for a rigid body on point supports (docs/tip-over.md).
///
/// The supports, seen along the net force, bound a convex polygon; each edge is an axis the body
/// can tip about. For the edge from p_i to p_{i+1} (â its unit direction), with the net force f and
/// moment n of everything but the supports reduced to the centre of gravity c:
///
///     l_i = (I − ââᵀ)(p_{i+1} − c)                 the axis normal, from c to the axis      (T1)
///     f_i = (I − ââᵀ) f + (l̂_i × (ââᵀ n)) / |l_i|  the force tipping about it (n as a couple) (T2)
///     θ_i = σ_i · angle(f_i, l_i),  σ_i = +1 where f_i points inside the axis, −1 outside       (T3)
///
/// θ = min θ_i is the angle the net force can still turn before the body tips about its critical
/// axis; θ ≤ 0: it tips. On a plane of slope α across an axis at distance t from the CoG's
/// footprint and height h, θ = atan(t/h) − α (I-T1 of docs/tip-over.md). The robot's margin is θ
/// over θ_level, its value with the same arm on level ground: 1 there, 0 at the onset, Isg's scale.
/// Any frame will do, as long as every vector of one input is in it; SI units.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "slipnav/slip/contact_margin.h"

namespace slipnav::slip {

struct TipOverInput {
  std::vector<Eigen::Vector3d> support_m;                  ///< support points (any order) [m]
  Eigen::Vector3d cog_m{Eigen::Vector3d::Zero()};          ///< centre of gravity c [m]
  Eigen::Vector3d force_N{Eigen::Vector3d::Zero()};        ///< net non-support force f (weight, applied) [N]
  Eigen::Vector3d moment_Nm{Eigen::Vector3d::Zero()};      ///< net non-support moment about c [N·m]
};

enum class TipOverStatus {
  kOk,
  kInvalidInput,  ///< non-finite values, fewer than two supports, no force; `message` says which
};

struct TipOverResult {
  TipOverStatus status{TipOverStatus::kInvalidInput};
  std::string message;
  double angle_rad{0.0};           ///< θ = min θ_i (T3); ≤ 0: the body tips
  /// β = θ_i·|d_i|·|f_i| of the critical axis, d_i the distance from c to the line of f_i through
  /// the axis (the measure's form that grows with the tipping force and the lever) [N·m].
  double beta_Nm{0.0};
  std::array<int, 2> axis{-1, -1};  ///< the supports (indices into support_m) of the critical axis
  std::vector<double> axis_angle_rad;  ///< θ_i of every edge of the support polygon, in its order
  bool ok() const { return status == TipOverStatus::kOk; }
};

/// The force-angle margin of T1–T3. Supports whose projections along the force coincide or lie
/// inside the polygon bound no axis. With two supports (or all in a line along the view) the
/// polygon is a segment with two opposite axes. Never throws; never returns NaN.
TipOverResult EvaluateTipOver(const TipOverInput& input);

/// The robot's tip-over margin: its supports — the contacts of `state` (RobotContacts), the end
/// effector among them where it is a contact — its CoG (eq 4) and its load (the weight, and a
/// pressing F5 as a force with its moment about the CoG), in the robot frame C.
struct RobotTipOver {
  TipOverResult result;
  double level_angle_rad{0.0};  ///< θ_level: four wheels on level ground, the same arm, no F5
  double margin{0.0};           ///< θ / θ_level (0 where the result is not ok)
};
RobotTipOver EvaluateRobotTipOver(const RobotContactState& state);
/// The same with θ_level given (LevelTipAngle of the state's robot and arm): what an evaluator of
/// many states of one robot computes once.
RobotTipOver EvaluateRobotTipOver(const RobotContactState& state, double level_angle_rad);
/// θ_level: the robot with `arm` on four wheels on level ground, no F5 (0 where it cannot stand).
double LevelTipAngle(const RobotModel& robot, const ArmState& arm);

std::string_view ToString(TipOverStatus status);

}  // namespace slipnav::slip
