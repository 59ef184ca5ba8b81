#pragma once
/// @file
/// From a planning state (x, y, yaw) over a terrain map to a slip evaluation: wheel contact points,
/// the surfaces under them, the settled chassis, the slip core's case, and Isg. No OMPL here.
/// Frames and angles: slip/conventions.h; the heading frame H is W turned by yaw about Zw.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>

#include "slipnav/maps/terrain_map.h"
#include "slipnav/planner/body_collision.h"
#include "slipnav/slip/contact_margin.h"
#include "slipnav/slip/slip_index.h"

namespace slipnav::planner {

/// Why a state is rejected. Everything the paper's model does not cover is unsafe, never safe.
enum class Rejection : std::uint8_t {
  kNone = 0,          ///< accepted: Isg ≥ threshold
  kOffMap,            ///< a wheel is outside the map
  kWheelOverGap,      ///< a wheel has no surface under it inside the map
  kObstacleSurface,   ///< a wheel is on a surface marked non-traversable
  kUnsupportedSplit,  ///< a diagonal split, or three or more surfaces under the wheels
  kLiftedWheel,       ///< the four contacts are not coplanar within the compliance tolerance
  kModelFailure,      ///< the slip model has no index for this state (any status but ok)
  kBelowThreshold,    ///< Isg < threshold
  kCollision,         ///< the body box overlaps the occupied space (checked last: the costliest test)
  kCount
};
std::string_view ToString(Rejection r);

struct PoseEvaluatorOptions {
  double isg_threshold{0.2};          ///< the paper's threshold (spec §12.2)
  double compliance_tol_m{0.01};      ///< max distance of a contact from the support plane [m]
  /// A wheel within this distance of another surface may count as standing on it [m]: the contact
  /// patch of a real wheel, and what lets a robot cross an edge that is not exactly square to its
  /// heading (two wheels of a pair reach the edge y_t·tan(angle) apart). 0 disables it.
  double edge_snap_m{0.05};
  slip::SlipOptions slip{};           ///< options of the slip core (default: the paper's)
  /// Baseline for comparisons (and the validity-check benchmark): the same lookups and settled pose,
  /// but instead of the slip core only each surface's inclination is tested, against the slope at
  /// which a single plane has Isg = threshold (tan θ = (1 − threshold)·μs, spec I4).
  bool slope_only{false};
  /// Body collision against the terrain's occupied space; null: none. Checked only for states that
  /// pass every other test, so that its cost is paid where it can matter.
  std::shared_ptr<const BodyCollision> collision;
  /// The two-wheels-plus-end-effector case (spec §8): with an arm state here (and a robot with an
  /// arm), a pose whose four contacts are not coplanar, or whose lowered end effector would be in
  /// the ground with the chassis on the four wheels, is settled on one pair and the end effector —
  /// the chassis turned about that pair's contact line until the end effector, at the arm's
  /// (θ1, d2), touches the surface under it, the other pair clear of the ground — and evaluated
  /// with the two-wheel model; where no pair can carry it, rejected as lifted_wheel. Empty: the
  /// arm is stowed, and poses with non-coplanar contacts are rejected as lifted_wheel.
  std::optional<slip::ArmState> arm_support;
  /// Evaluate the states the paper's cases do not cover — a diagonal split, three or more surfaces
  /// under the wheels, a lifted wheel (the rigid chassis on three) — with the general contact-set
  /// margin (slip/contact_margin.h, docs/contact-margin.md) instead of rejecting them. Where the
  /// chassis could rest on either of two wheel triples, the lower margin counts. With arm_support,
  /// the two-wheel settling is tried first. Off by default: the paper's model alone.
  bool contact_set{false};
};

/// Result of evaluating one pose.
struct PoseVerdict {
  Rejection rejection{Rejection::kNone};
  slip::ContactCase contact_case{slip::ContactCase::kFront};
  bool single_surface{false};
  std::array<maps::SurfaceId, 4> wheel_surface{};  ///< FL, FR, RL, RR
  slip::Attitude robot{};                          ///< settled roll and pitch in the heading frame
  slip::SlipResult slip{};                         ///< filled when the paper's (or the mechanics) model was run
  std::optional<slip::ContactMarginResult> contact_set{};  ///< filled when the contact-set margin was run
  std::array<bool, 4> wheel_touching{true, true, true, true};  ///< false: lifted (contact-set states)
  double isg{0.0};                                 ///< SafeIsg(): 0 wherever the model could not evaluate
  bool valid() const { return rejection == Rejection::kNone; }
};

/// Evaluates poses over a terrain map. Immutable after construction, so thread safe.
class PoseEvaluator {
 public:
  PoseEvaluator(std::shared_ptr<const maps::TerrainMap> map, slip::RobotModel robot, PoseEvaluatorOptions options = {});

  PoseVerdict Evaluate(double x, double y, double yaw) const;

  const maps::TerrainMap& map() const { return *map_; }
  const slip::RobotModel& robot() const { return robot_; }
  const PoseEvaluatorOptions& options() const { return options_; }
  /// Contact points of the wheels in the robot's XY frame: FL, FR, RL, RR [m].
  const std::array<Eigen::Vector2d, 4>& contacts_C() const { return contacts_C_; }

 private:
  void CheckCollision(const Eigen::Vector3d& contacts_centroid_W, const Eigen::Vector3d& n_W, double yaw,
                      PoseVerdict* v) const;
  /// The two-wheel settling of a pose with a lifted wheel; false when no pair and end effector
  /// can carry the robot there.
  bool SettleOnArm(double yaw, const std::array<Eigen::Vector2d, 4>& q_W, const std::array<maps::SurfaceId, 4>& under,
                   PoseVerdict* v) const;
  /// The contact-set margin of a pose with every wheel on the surface under it (options_.contact_set).
  void EvaluateContactSet(double yaw, const std::array<Eigen::Vector2d, 4>& q_W,
                          const std::array<maps::SurfaceId, 4>& under, PoseVerdict* v) const;

  std::shared_ptr<const maps::TerrainMap> map_;
  slip::RobotModel robot_;
  PoseEvaluatorOptions options_;
  std::array<Eigen::Vector2d, 4> contacts_C_;
};

}  // namespace slipnav::planner
