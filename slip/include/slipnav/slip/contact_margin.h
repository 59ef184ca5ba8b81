#pragma once
/// @file
/// One slip margin for any set of point contacts (docs/contact-margin.md): four wheels in any split,
/// three wheels (one lifted), two wheels plus the end effector, any number of planar surfaces.
///
/// The robot is one rigid body in static equilibrium under an external wrench (its weight, a
/// pressing end effector) and the contact forces f_i, each inside the friction cone of its surface
/// scaled by a common fraction ρ:
///
///     Σ f_i = −F_ext,   Σ p_i × f_i = −M_ext,   |f_i − (n_i·f_i) n_i| ≤ ρ·μs_i·(n_i·f_i)      (G1)
///
/// ρ* is the smallest ρ for which such forces exist (the closure of docs/mechanics-model.md M1,
/// contact by contact) and the margin is `clamp(1 − ρ*, 0, 1)`: Isg's scale (1 = no friction
/// needed, 0 = the whole cone of at least one contact). No forces with non-negative normals (each
/// at most `normal_cap` times the load) at all: kNoEquilibrium (the robot tips over or hangs on a pulling contact) — unsafe, no margin.
///
/// For each ρ, G1 is a second-order-cone feasibility problem (convex). Its phase-I problem is solved
/// by a log-barrier interior-point method on the equilibrium's null space (a certificate either
/// way), and ρ* by the generalised Dinkelbach iteration of fractional programming on it (typically
/// 4–6 solves, ~0.1–0.4 ms for four wheels). Tested against CVXOPT
/// (tests/slip/contact_margin_reference.py).
/// Any frame will do, as long as every vector of one input is in it; SI units.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "slipnav/slip/slip_index.h"

namespace slipnav::slip {

/// A point contact on a planar surface.
struct PointContact {
  Eigen::Vector3d point_m{Eigen::Vector3d::Zero()};   ///< contact point p_i [m]
  Eigen::Vector3d normal{Eigen::Vector3d::UnitZ()};   ///< unit normal n_i of the surface, into the robot
  double mu_s{0.5};   ///< static friction μs_i ≥ 0; 0 = a frictionless contact (force along n_i only)
  int surface{0};     ///< the caller's surface id, reported back
};

struct ContactMarginInput {
  std::vector<PointContact> contacts;
  Eigen::Vector3d force_N{Eigen::Vector3d::Zero()};    ///< F_ext: weight and applied forces [N]
  Eigen::Vector3d moment_Nm{Eigen::Vector3d::Zero()};  ///< M_ext about the frame's origin [N·m]
};

struct ContactMarginOptions {
  double rho_tolerance{1e-9};  ///< the iteration stops when an update lowers ρ by less than this
  double rho_max{100.0};       ///< above this fraction of the cones the state counts as no equilibrium
  /// Cap on each contact's normal force, in units of the external load |F_ext| (G3): contacts on
  /// surfaces that are not parallel could otherwise balance any load with unbounded internal forces.
  double normal_cap{5.0};
  /// Finish with the KKT polish (docs/contact-margin.md G4): Newton's method on the optimality
  /// conditions of the cones at the largest fraction, from an interior-point iterate near ρ* or
  /// from a neighbouring state's forces. Off: the interior-point iteration alone (the reference).
  bool polish{true};
  /// Above this fraction ρ* is not needed (≥ 1: a rest that cannot hold is all a caller must know):
  /// once a solve certifies ρ* > rho_limit it stops, with `limit_only` set, `rho` = rho_limit (a
  /// lower bound) and no forces. Infinite: ρ* always.
  double rho_limit{std::numeric_limits<double>::infinity()};
};

enum class ContactMarginStatus {
  kOk,
  kInvalidInput,   ///< non-finite values, a zero normal, μs < 0, no contacts; `message` says which
  kNoEquilibrium,  ///< no contact forces balance the wrench (even with ρ = rho_max)
};

struct ContactMarginResult {
  ContactMarginStatus status{ContactMarginStatus::kInvalidInput};
  std::string message;              ///< what failed (kInvalidInput, kNoEquilibrium)
  std::optional<double> rho{};      ///< ρ*: > 1 means slip (beyond_limit)
  std::optional<double> margin{};   ///< clamp(1 − ρ*, 0, 1)
  bool beyond_limit{false};         ///< ρ* > 1
  std::vector<Eigen::Vector3d> force_N;  ///< one balancing set of contact forces at ρ* (not unique in general)
  std::vector<double> fraction;          ///< each contact's fraction of its cone in that set (0 if frictionless)
  double residual_N{0.0};           ///< |force balance| + |moment balance| / characteristic length, of force_N
  int newton_steps{0};              ///< total interior-point Newton steps (cost)
  int outer_steps{0};               ///< phase-I solves of the Dinkelbach iteration
  bool polished{false};             ///< the KKT polish gave ρ* (G4)
  bool single_plane{false};         ///< ρ* in closed form: one plane, one μs, a load that is one force (G2b)
  bool limit_only{false};           ///< ρ* > ContactMarginOptions::rho_limit, certified; `rho` is that bound

  bool ok() const { return status == ContactMarginStatus::kOk; }
};

/// Solves G1 for ρ* (see the file comment). Never throws; never returns NaN.
ContactMarginResult EvaluateContactMargin(const ContactMarginInput& input, const ContactMarginOptions& options = {});

/// The same, started from `near`: the result of a neighbouring state with the same contacts in the
/// same order (the next state along a motion, the next heading of a costmap cell). Its forces,
/// projected on this state's equilibrium, start the KKT polish; where that does not verify, the
/// interior-point iteration runs as without it. ρ* agrees with the cold solve to the solvers'
/// precision (≤ 1e-9), not to the last bit. Null: a cold solve.
ContactMarginResult EvaluateContactMargin(const ContactMarginInput& input, const ContactMarginOptions& options,
                                          const ContactMarginResult* near);

/// The robot's wheels, in the order of this enum: front left, front right, rear left, rear right.
enum class WheelId { kFrontLeft = 0, kFrontRight = 1, kRearLeft = 2, kRearRight = 3 };

/// A robot state as a contact set, for EvaluateContactMargin: which wheel stands on which surface
/// (or none: lifted), and what the end effector does.
struct RobotContactState {
  RobotModel robot{};
  Attitude robot_attitude{};                       ///< αc, φc
  ArmState arm{};
  std::array<std::optional<Surface>, 4> wheel_surface{};  ///< per WheelId; empty = lifted
  std::array<int, 4> wheel_surface_id{0, 0, 0, 0};        ///< reported back as PointContact::surface
  enum class EndEffector { kNone, kPressing, kContact };
  /// kPressing: a known force F5 normal to ee_surface (the four-wheel cases, eqs 11–13);
  /// kContact: a frictionless contact on ee_surface with unknown force (the two-wheel case, §8).
  EndEffector ee{EndEffector::kNone};
  Surface ee_surface{};
  int ee_surface_id{1};
  double ee_force_N{0.0};
};

/// The contact set of a robot state in the robot frame C (conventions.h): wheel contacts at
/// (x_f + Δx, ±y_t/2, 0) and (−x_r + Δx, ±y_t/2, 0) with the §3.2 shift of each wheel's surface,
/// gravity (eq 3, I2) at the CoG (eq 4), the end effector at §3.3. Contacts in WheelId order
/// (lifted wheels left out), then the end effector if it is a contact.
ContactMarginInput RobotContacts(const RobotContactState& state);

/// The paper's cases as contact sets: the same robot, surfaces and end effector as `input`
/// (four wheels split by its contact case, or its two-wheel support plus the end effector).
RobotContactState ContactStateOf(const SlipInput& input);

/// A configuration of the paper's cases (`input`) evaluated by the contact-set margin, in the shape
/// of a SlipResult: Isg = the margin; Is1, Is2 = 1 − the largest fraction of a cone on S1, S2; the
/// surfaces' normal sums N_s1, N_s2 and μ1, μ2 from the resultant of each one's wheel forces. No
/// equilibrium is reported as kLiftOff, bad input as kDegenerate. `touching`: the wheels that carry
/// load (WheelId order; a lifted one is left out). What `slipnav score --model contact-set` gives.
SlipResult EvaluateSlipByContactSet(const SlipInput& input, const std::array<bool, 4>& touching = {true, true, true, true},
                                    const ContactMarginOptions& options = {});

std::string_view ToString(ContactMarginStatus status);

}  // namespace slipnav::slip
