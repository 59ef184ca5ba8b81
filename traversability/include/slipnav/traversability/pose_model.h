#pragma once
/// @file
/// What happens to a robot standing at (x, y, yaw) on a terrain map: the verdict (why a pose is
/// rejected, or its Isg), and PoseModel, the interface every model of it implements — PoseEvaluator
/// over a terrain map, or a fake in a test. The planner's OMPL adapters take a PoseModel.
/// Frames and angles: slip/conventions.h; the heading frame H is W turned by yaw about Zw.

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "slipnav/maps/terrain_map.h"
#include "slipnav/slip/contact_margin.h"
#include "slipnav/slip/slip_index.h"
#include "slipnav/slip/tip_over.h"

namespace slipnav::traversability {

/// Why a state is rejected. Everything the paper's model does not cover is unsafe, never safe.
enum class Rejection : std::uint8_t {
  kNone = 0,          ///< accepted: Isg ≥ threshold
  kOffMap,            ///< a wheel is outside the map
  kWheelOverGap,      ///< a wheel has no surface under it inside the map
  kObstacleSurface,   ///< a wheel is on a surface marked non-traversable
  kUnsupportedSplit,  ///< a diagonal split, or three or more surfaces under the wheels
  kLiftedWheel,       ///< the four contacts are not coplanar within the compliance tolerance
  kRoughGround,       ///< a wheel on ground rougher than the evaluator's max_roughness_m
  kModelFailure,      ///< the slip model has no index for this state (any status but ok)
  kBelowThreshold,    ///< Isg < threshold
  kCollision,         ///< the body box overlaps the occupied space (checked last: the costliest test)
  kTipOver,           ///< the tip-over margin is below its threshold (slip/tip_over.h): it would tip before it slides
  kCount
};
std::string_view ToString(Rejection r);

/// Which margin bounds a state: the one closer to (or further below) its threshold.
enum class Bound : std::uint8_t { kSlip = 0, kTipOver };
std::string_view ToString(Bound b);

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
  /// Every rest's margin where the contact-set margin was run (the chosen one is `contact_set`):
  /// where a neighbouring state's solves start (PoseModel::EvaluateNear).
  struct RestMargin {
    std::array<bool, 4> touching{};
    slip::ContactMarginResult margin;
  };
  std::vector<RestMargin> rest_margins;
  double isg{0.0};                                 ///< SafeIsg(): 0 wherever the model could not evaluate
  /// The roughest ground under a wheel: the largest RMS of the points of the wheels' surfaces about
  /// their planes (PlanarSurface::fit_rms_m; 0 for analytic maps) [m].
  double roughness_m{0.0};
  /// The force-angle tip-over margin of the settled state (slip/tip_over.h): filled wherever a slip
  /// model was run; its `margin` is 1 on level ground and 0 at the onset of tipping.
  std::optional<slip::RobotTipOver> tip{};
  Bound bound{Bound::kSlip};                       ///< which margin is nearer its threshold
  bool valid() const { return rejection == Rejection::kNone; }
};

/// A model of the robot standing on the ground: one verdict per pose. Implementations are
/// immutable after construction and thread safe (the planner evaluates from several threads).
class PoseModel {
 public:
  virtual ~PoseModel() = default;
  /// The verdict for the robot's origin at (x_m, y_m) in W, heading yaw_rad about Zw.
  virtual PoseVerdict Evaluate(double x_m, double y_m, double yaw_rad) const = 0;
  /// The same verdict, where the model may start from `near`, the verdict of a neighbouring state
  /// (the previous state along a motion, the cell to the left in a costmap): the contact-set
  /// margin's solver starts from its optimum there. Equal to Evaluate's to the solver's precision
  /// (≤ 1e-8 in Isg), not always to the last bit. By default, Evaluate.
  virtual PoseVerdict EvaluateNear(double x_m, double y_m, double yaw_rad, const PoseVerdict& near) const {
    (void)near;
    return Evaluate(x_m, y_m, yaw_rad);
  }
  /// The verdict's rejection alone: Evaluate(x_m, y_m, yaw_rad).rejection, always, where the model
  /// may leave out what cannot change it (the margins' values). What a validity check asks.
  virtual Rejection Check(double x_m, double y_m, double yaw_rad) const { return Evaluate(x_m, y_m, yaw_rad).rejection; }
  /// Whether EvaluateNear starts from its neighbour (else it is Evaluate, and Check answers for it).
  virtual bool StartsFromNear() const { return false; }
  /// The Isg below which a pose is rejected (kBelowThreshold).
  virtual double isg_threshold() const = 0;
  /// Where poses can lie: the XY box the planner samples [m].
  virtual Eigen::AlignedBox2d bounds_xy() const = 0;
};

}  // namespace slipnav::traversability
