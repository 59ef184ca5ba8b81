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

#include <Eigen/Core>

#include "slipnav/maps/terrain_map.h"
#include "slipnav/slip/slip_index.h"
#include "slipnav/traversability/body_collision.h"
#include "slipnav/traversability/pose_model.h"

namespace slipnav::traversability {

/// The model a state is evaluated with: one switch (`--model` of the command line).
enum class Model : std::uint8_t {
  kPaper = 0,   ///< the paper's index with its δ rules; states its cases do not cover are rejected
  kMechanics,   ///< the paper's cases with δ from the static balance (docs/mechanics-model.md)
  /// Every state by the general contact-set margin (slip/contact_margin.h, docs/contact-margin.md),
  /// four coplanar wheels included, and the states the paper's cases do not cover — a diagonal
  /// split, three or more surfaces under the wheels, a chassis on three wheels — too. Which wheels
  /// carry load is decided by the statics of compliant contacts (contact_deflection_m); where the
  /// chassis could take more than one rest (within height_uncertainty_m, or on a ground far from
  /// coplanar), the lowest margin counts. With arm_support,
  /// the two-wheel settling onto the end effector is the paper's (§8).
  kContactSet,
};
std::string_view ToString(Model m);
/// "paper", "mechanics" or "contact-set"; empty for anything else.
std::optional<Model> ModelFromString(std::string_view name);

struct PoseEvaluatorOptions {
  /// The slip model; it also sets slip.delta_model (mechanics for kMechanics, the rules otherwise).
  Model model{Model::kPaper};
  double isg_threshold{0.2};          ///< the paper's threshold (slip-model.md §12.2)
  double compliance_tol_m{0.01};      ///< max distance of a contact from the support plane [m]
  /// With the contact-set model, which wheels carry load is decided by the statics of the chassis on
  /// compliant contacts (slip/wheel_loads.h, docs/contact-margin.md G9): a contact's deflection
  /// under a quarter of the load [m] ...
  double contact_deflection_m{0.002};
  /// ... and how far the map's ground under a wheel may be from the truth [m]: every wheel set the
  /// chassis takes within it is a rest, and the lowest margin counts.
  double height_uncertainty_m{0.001};
  /// A wheel within this distance of another surface may count as standing on it [m]: the contact
  /// patch of a real wheel, and what lets a robot cross an edge that is not exactly square to its
  /// heading (two wheels of a pair reach the edge y_t·tan(angle) apart). 0 disables it.
  double edge_snap_m{0.05};
  /// A wheel over a gap narrower than this between two parts of one plane (one surface, or two
  /// within 2° and 1 cm of each other under the wheel) stands on that plane: the unobserved ground
  /// between a single scan's rings, the few centimetres between two blocks [m]. A hole with ground
  /// seen in it is no gap (the surface there is under the wheel); 0 disables bridging.
  double bridge_gap_m{0.1};
  /// Ground rougher than this under a wheel — a surface whose points' RMS about its plane is above
  /// it, such as the rough ground perception keeps (grass, gravel) — rejects the pose as
  /// rough_ground: its plane alone does not say where the wheel rests [m].
  double max_roughness_m{0.05};
  /// A state whose tip-over margin (slip/tip_over.h: θ / θ_level, 1 on level ground, 0 at the
  /// onset) is below this is rejected as tip_over, whatever its slip margin. Negative: tip-over is
  /// still reported but never rejects.
  double tip_threshold{0.2};
  slip::SlipOptions slip{};           ///< options of the slip core (default: the paper's)
  /// Baseline for comparisons (and the validity-check benchmark): the same lookups and settled pose,
  /// but instead of the slip core only each surface's inclination is tested, against the slope at
  /// which a single plane has Isg = threshold (tan θ = (1 − threshold)·μs, slip-model.md I4).
  bool slope_only{false};
  /// Body collision against the terrain's occupied space; null: none. Checked only for states that
  /// pass every other test, so that its cost is paid where it can matter.
  std::shared_ptr<const BodyCollision> collision;
  /// The two-wheels-plus-end-effector case (slip-model.md §8): with an arm state here (and a robot with an
  /// arm), a pose whose four contacts are not coplanar, or whose lowered end effector would be in
  /// the ground with the chassis on the four wheels, is settled on one pair and the end effector —
  /// the chassis turned about that pair's contact line until the end effector, at the arm's
  /// (θ1, d2), touches the surface under it, the other pair clear of the ground — and evaluated
  /// with the two-wheel model; where no pair can carry it, rejected as lifted_wheel. Empty: the
  /// arm is stowed, and poses with non-coplanar contacts are rejected as lifted_wheel.
  std::optional<slip::ArmState> arm_support;
  /// The XY extent of the whole map where `map` is one tile of it (maps::CropTerrainMap): a wheel
  /// outside it is off the map, one inside it but over no surface of the tile is over a gap, as on
  /// the whole map. Empty: the map's own bounds.
  std::optional<Eigen::AlignedBox2d> map_bounds_xy;
};

/// Evaluates poses over a terrain map. Immutable after construction, so thread safe.
class PoseEvaluator final : public PoseModel {
 public:
  PoseEvaluator(std::shared_ptr<const maps::TerrainMap> map, slip::RobotModel robot, PoseEvaluatorOptions options = {});

  PoseVerdict Evaluate(double x_m, double y_m, double yaw_rad) const override;
  PoseVerdict EvaluateNear(double x_m, double y_m, double yaw_rad, const PoseVerdict& near) const override;
  /// Evaluate's rejection. On one plane (four wheels on one surface, the paper's model) it decides
  /// the slip index by I4's closed form where that clears the threshold by more than the model's
  /// rounding, and the tip-over margin by its bound 1 − θ/θ_level (docs/tip-over.md, T4) where
  /// that clears its threshold; every other state is evaluated in full.
  Rejection Check(double x_m, double y_m, double yaw_rad) const override;
  bool StartsFromNear() const override { return UsesContactSet(); }
  /// The contact-set margin evaluates the states (Model::kContactSet, not slope_only): only then
  /// does EvaluateNear start from its neighbour.
  bool UsesContactSet() const { return options_.model == Model::kContactSet && !options_.slope_only; }
  double isg_threshold() const override { return options_.isg_threshold; }
  /// The terrain map's XY bounds (PoseEvaluatorOptions::map_bounds_xy where set).
  Eigen::AlignedBox2d bounds_xy() const override { return bounds_; }
  /// How far from the robot's origin (x, y) an evaluation can look at the map, in XY [m]: the
  /// wheels with the edge snap, the end effector, the body box. A tile of the map that holds every
  /// surface within this of its cells gives each cell the verdicts of the whole map.
  double reach_xy_m() const;

  const maps::TerrainMap& map() const { return *map_; }
  const slip::RobotModel& robot() const { return robot_; }
  const PoseEvaluatorOptions& options() const { return options_; }

 private:
  /// The chassis turned about a support pair's contact line until the end effector touches the
  /// surface under it (slip-model.md §8): the frame resting on the pair's surface, the turn, and
  /// the surfaces of the pair and of the end effector.
  struct ArmRest {
    Eigen::Matrix3d R_ref, Rot;  ///< chassis frame on S_p (columns in W); the turn about the pair's line
    Eigen::Vector3d m_W, m_C;    ///< the pair's midpoint in W and in the robot frame
    maps::SurfaceId support{maps::kNoSurface}, end_effector{maps::kNoSurface};
  };

  /// A chassis rest for the contact-set margin: its plane, which wheels touch, and the robot state
  /// and contact set it gives.
  struct Rest {
    Eigen::Vector3d n, centroid;
    std::array<bool, 4> touching;
    slip::RobotContactState state;
    slip::ContactMarginInput contacts;
  };
  /// Four contacts not coplanar: the two-wheel settling, the contact-set margin, or lifted_wheel.
  void EvaluateLiftedWheel(double yaw, const std::array<Eigen::Vector2d, 4>& q_W,
                           const std::array<maps::SurfaceId, 4>& under, const PoseVerdict* near, PoseVerdict* v) const;
  /// With the chassis on the four contacts (support plane through `centroid` with normal `n`), the
  /// lowered end effector is below the ground under it.
  bool EndEffectorInGround(double yaw, const Eigen::Vector3d& centroid, const Eigen::Vector3d& n) const;
  /// The slope-only baseline: each surface's single-plane index (PoseEvaluatorOptions::slope_only).
  void EvaluateSlopeOnly(maps::SurfaceId s1, maps::SurfaceId s2, PoseVerdict* v) const;
  /// The paper's (or the mechanics) model for the case and surfaces chosen (slip-model.md §7), at the
  /// heading whose cosine and sine are given.
  void EvaluateTwoSurfaces(maps::SurfaceId s1, maps::SurfaceId s2, double cos_yaw, double sin_yaw, PoseVerdict* v) const;
  /// The two-wheel settling of a pose with a lifted wheel; false when no pair and end effector
  /// can carry the robot there.
  bool SettleOnArm(double yaw, const std::array<Eigen::Vector2d, 4>& q_W, const std::array<maps::SurfaceId, 4>& under,
                   PoseVerdict* v) const;
  std::optional<ArmRest> TurnOntoEndEffector(double yaw, const std::array<Eigen::Vector2d, 4>& q_W, int a, int b,
                                             maps::SurfaceId sp) const;
  /// The lifted pair is clear of the ground in the turned chassis.
  bool PairClear(const ArmRest& rest, int lifted1, int lifted2) const;
  void EvaluateOnArm(double yaw, const std::array<maps::SurfaceId, 4>& under, slip::SupportPair pair,
                     const ArmRest& rest, PoseVerdict* v) const;
  /// The robot state of a rest: the chassis on the plane n_W, the `touching` wheels on the surfaces
  /// under them.
  slip::RobotContactState RestState(double yaw, const Eigen::Vector3d& n_W, const std::array<bool, 4>& touching,
                                    const std::array<maps::SurfaceId, 4>& under) const;
  /// The rests the chassis can take over the ground points p_W (docs/contact-margin.md G9): the
  /// wheel sets the statics of compliant contacts puts it on, within height_uncertainty_m (the
  /// nominal one first, on its own plane; the band's on the nominal plane); and,
  /// where the four are not coplanar within compliance_tol_m, every wheel triple that can carry it
  /// with its fourth wheel's ground below.
  std::vector<Rest> ChassisRests(double yaw, const std::array<Eigen::Vector3d, 4>& p_W,
                                 const std::array<maps::SurfaceId, 4>& under) const;
  /// The contact-set margin of a pose with every wheel on the surface under it (Model::kContactSet);
  /// each rest starts from the margin of `near`'s rest on the same wheels, where it has one.
  void EvaluateContactSet(double yaw, const std::array<Eigen::Vector2d, 4>& q_W,
                          const std::array<maps::SurfaceId, 4>& under, const PoseVerdict* near, PoseVerdict* v) const;
  /// Four wheels on one surface, the model the paper's: whether I4's closed form and the tip-over
  /// bound (Check) clear both thresholds, so that the full evaluation would accept the state.
  bool OnePlaneClears(maps::SurfaceId s, double cos_yaw, double sin_yaw) const;
  /// Whether the paper's model on one plane is I4's closed form for this robot and these options,
  /// probed on planes of several slopes and headings (OnePlaneClears is used only then).
  bool ProbeOnePlane() const;
  /// Evaluate, from a neighbouring verdict where there is one (EvaluateNear); with verdict_only,
  /// the rejection alone is meant to be right (Check).
  PoseVerdict EvaluateFrom(double x_m, double y_m, double yaw_rad, const PoseVerdict* near,
                           bool verdict_only = false) const;
  /// The tip-over margin of the settled state `rest`, its lifted wheels counted as supports; rejects
  /// a verdict still valid below the threshold.
  void CheckTipOver(const slip::RobotContactState& rest, PoseVerdict* v) const;
  /// Body collision, for a verdict still valid: the box on the support plane through the contacts'
  /// centroid.
  void CheckCollision(const Eigen::Vector3d& contacts_centroid_W, const Eigen::Vector3d& n_W, double yaw,
                      PoseVerdict* v) const;

  std::shared_ptr<const maps::TerrainMap> map_;
  slip::RobotModel robot_;
  PoseEvaluatorOptions options_;
  std::array<Eigen::Vector2d, 4> contacts_C_;
  Eigen::AlignedBox2d bounds_;
  /// θ_level of the tip-over margin for the arm stowed and for options_.arm_support (the two arms
  /// a state is evaluated with), computed once.
  double level_tip_stowed_rad_{0.0};
  double level_tip_support_rad_{0.0};
  /// ProbeOnePlane(), computed once: Check may decide states on one plane by closed forms.
  bool one_plane_closed_form_{false};
  /// The least cos θ of a plane on which the tip-over bound 1 − θ/θ_level clears tip_threshold
  /// (arm stowed); +∞ where none does, −∞ where the threshold rejects nothing.
  double tip_min_cos_{0.0};
  /// Names this evaluator's robot and options in each thread's cache of hoisted slip evaluators
  /// (copies share it: they evaluate alike).
  std::uint64_t id_{0};
};

}  // namespace slipnav::traversability
