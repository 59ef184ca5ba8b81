#pragma once
/// @file
/// The slip index Is of Garcia & Duarte (2025), as docs/slip-model.md describes it.
/// Equation numbers "eq N" are the paper's; "§n" are sections of docs/slip-model.md. SI units, radians;
/// frames and angle conventions in conventions.h.
///
/// Plain data in, plain result out: no I/O, no globals, no hidden state. Two entry points:
///  - EvaluateSlip(input): one configuration, everything computed from scratch;
///  - SlipEvaluator: robot, surfaces, case and options fixed (validated and precomputed once),
///    robot attitude, arm state and end-effector force varying — the planner's hot path.
/// A state the model cannot evaluate returns a failure status with the Is fields empty
/// (std::nullopt): callers that plan must treat it as unsafe (SlipResult::SafeIsg()).

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "slipnav/slip/conventions.h"
#include "slipnav/slip/robot_model.h"

namespace slipnav::slip {

/// Which wheels stand on which surface (slip-model.md §7, §8).
enum class ContactCase {
  kFront,     ///< front pair on S2, rear pair on S1 (paper eqs 23–35).
  kRight,     ///< right pair on S2, left on S1: the paper's lateral crossing (eq 36). JSON "lateral" or "right".
  kRear,      ///< rear pair on S2, front on S1 (extension).
  kLeft,      ///< left pair on S2, right on S1 (extension).
  kTwoWheel,  ///< one pair plus the end effector, the other pair lifted (eqs 37–45).
};

/// The wheel pair that stays on the ground in the two-wheel case (slip-model.md §8).
enum class SupportPair { kRear, kFront, kRight, kLeft };

/// A planar surface: its attitude (conventions.h) and static friction coefficient μs (> 0).
struct Surface {
  Attitude attitude{};
  double mu_s{0.5};
};

/// Arm state: revolute joint θ1 about Zc (0 = along +Xc) and prismatic joint d2 (slip-model.md §3.3, §3.4).
struct ArmState {
  double theta1_rad{0.0};
  std::optional<double> d2_m{};  ///< [m]; empty = d2c (end effector in the contact plane).
};

/// End-effector contact (slip-model.md §4.3). In the four-wheel cases force_N is the measured F5;
/// in the two-wheel case it is ignored (F5 is computed) and only surface is used.
struct EndEffectorContact {
  double force_N{0.0};  ///< F5 ≥ 0 [N].
  int surface{1};       ///< surface touched by the end effector, s_e ∈ {1, 2}.
};

/// Two-wheel case: the support pair and the surface it stands on, s_p ∈ {1, 2} (slip-model.md §8).
struct TwoWheelSupport {
  SupportPair pair{SupportPair::kRear};
  int surface{1};
};

enum class Rule4Mode { kConditional, kAlways };  ///< slip-model.md §6.3
/// Where δ1, δ2 come from in the four-wheel cases (docs/mechanics-model.md).
///  - kRules: the paper's selection rules (slip-model.md §6, heuristic H3) and the x + y sum (H4). Default:
///    it reproduces the paper.
///  - kMechanics: the full static balance (three force and three moment equations, wheel by wheel)
///    closed by the smallest common fraction of the friction cones; no rules, no sum.
enum class DeltaModel { kRules, kMechanics };
enum class CombineMode { kSum, kLoad };          ///< slip-model.md §7.5: kSum is the paper's x + y.

/// Options of slip-model.md §13.1.
struct SlipOptions {
  double horizontal_tol_rad{DegToRad(1.0)};  ///< tol_h ≥ 0 (§6.2).
  Rule4Mode rule4{Rule4Mode::kConditional};
  CombineMode combine{CombineMode::kSum};
  /// Fixed δ1, δ2 in place of the rules (§6.4), each in its own surface's frame [rad]; wrapped.
  std::optional<std::array<double, 2>> delta_override_rad{};
  /// δ from the rules (the paper, default) or from mechanics (four-wheel cases; ignored by the
  /// two-wheel case, whose δ follows from statics already, eq 45). delta_override_rad, when set,
  /// takes precedence over both. The mechanics model ignores literal_signs.
  DeltaModel delta_model{DeltaModel::kRules};
  /// Reproduce the printed (unphysical) signs of eq 30's m and of eq 37, for study only (§7.3, §8.2).
  bool literal_signs{false};
};

/// One complete configuration.
struct SlipInput {
  ContactCase contact_case{ContactCase::kFront};
  RobotModel robot{};
  std::array<Surface, 2> surfaces{};  ///< [0] = S1, [1] = S2.
  Attitude robot_attitude{};          ///< αc, φc (IMU).
  ArmState arm{};
  EndEffectorContact ee{};
  TwoWheelSupport two_wheel{};        ///< used only for ContactCase::kTwoWheel.
  SlipOptions options{};
};

/// Outcome of one evaluation (slip-model.md §7.9, §8.4, §9.1).
enum class SlipStatus {
  kOk,
  kInvalidInput,      ///< §9.1; `problems` says which field and value.
  kLiftOff,           ///< a pair would need a pulling contact.
  kDegenerate,        ///< all quadratic coefficients ≈ 0 (e.g. the blind direction I12), or 2-wheel 0/0.
  kNoRealRoot,        ///< the summed x/y equation has no real solution for the rule δ.
  kNoAdmissibleRoot,  ///< every real root gives a non-positive normal sum.
  kLimitInvalid,      ///< a limit-normal denominator is ≤ 1e−12 (§7.7).
  kEeTension,         ///< two-wheel: the end effector would have to pull (F5 < 0).
};

/// Which friction-direction rule of §6.2 gave δ1, δ2.
enum class DeltaRule {
  kBothLevel, kAllLevel, kS1Horizontal, kS2Horizontal, kSimilar, kOpposedRobot, kOpposedFallback,
  kOverride,
  kMechanics,  ///< DeltaModel::kMechanics: δ from the static balance
};

/// Diagnostics of the δ selection (slip-model.md §9.3 `delta_diag`); angles in radians, as atan2 returns them.
struct DeltaDiagnostics {
  double theta1_rad{}, theta2_rad{};     ///< inclinations θ1, θ2
  double beta1_rad{}, beta2_rad{};       ///< fall lines, eq 19
  double eps1_rad{}, eps2_rad{};         ///< rise lines, eq 20
  std::optional<double> dbeta_rad{};     ///< Δβ, once rules 3/4 are reached
  std::optional<double> concavity{};     ///< Δσ = σ2 − σ1 (§6.3)
  std::optional<int> slides_toward{};    ///< 1 or 2
  std::optional<bool> concave{};         ///< shape: true = concave, false = convex
};

/// The quadratic of eq 35 as solved, with the rule δ (slip-model.md §9.3 `quadratic`).
struct QuadraticDiagnostics {
  enum class Kind { kQuadratic, kLinear, kDegenerate, kComplex };
  double A{}, B{}, C{};                  ///< [N·m]
  Kind kind{Kind::kDegenerate};
  int root_count{0};
  std::array<double, 2> roots{};         ///< order c'/ξ, ξ/a' (one root if linear)
  int admissible_count{0};
  std::array<double, 2> admissible{};
  std::optional<double> chosen{};        ///< signed, after the zero rule, before the reversal
};

/// Process variables of §4.2 and eq 34 (a..f for S2, g..l for S1; r, s, t, v in [N·m]).
struct ProcessVariables {
  double a{}, b{}, c{}, d{}, e{}, f{}, g{}, h{}, i{}, j{}, k{}, l{};
  double r{}, s{}, t{}, v{};
};

/// The mechanics model's solution (DeltaModel::kMechanics; docs/mechanics-model.md), in the robot
/// frame C [N]. Wheels in the order S2 pair (+side, −side), S1 pair (+side, −side), where +side is
/// +Yc for the front and rear crossings and +Xc for the lateral ones.
struct MechanicsDiagnostics {
  double rho{};                                  ///< ρ*, the smallest common fraction of the surfaces' cones
  std::array<double, 2> rho_surface{};           ///< fraction used on S1, S2 (both ρ* unless ρ* = 0)
  Eigen::Vector3d F_s1_C{Eigen::Vector3d::Zero()}, F_s2_C{Eigen::Vector3d::Zero()};  ///< pair resultants
  std::array<Eigen::Vector3d, 4> wheel_force_C{};  ///< each wheel's force (M4 of the doc)
  std::array<double, 4> wheel_normal_N{};        ///< each wheel's normal force (> 0 unless kLiftOff)
  std::array<double, 4> wheel_fraction{};        ///< each wheel's own fraction of its cone (diagnostic)
  std::array<double, 6> residuals{};             ///< force [N] and moment [N·m] balance, wheel by wheel
  int iterations{0};                             ///< Newton steps (0: closed form; −1: fallback search)
};

/// Four-wheel diagnostics (slip-model.md §9.3). Lengths in m, moments in N·m.
struct FourWheelDiagnostics {
  Eigen::Vector3d W_c{Eigen::Vector3d::Zero()};     ///< (Wx, Wy, Wz) of eq 3 (not the gravity force)
  Eigen::Vector3d cog_C{Eigen::Vector3d::Zero()};   ///< (xg, yg, zg), eq 4 [m]
  Eigen::Vector3d ee_C{Eigen::Vector3d::Zero()};    ///< (x_e, y_e, z_e), §3.3 [m]
  double p{}, q{}, m{}, n{}, o{};                   ///< eq 29–30, 36 [m], [N·m], [N]
  double load_z_s2{}, load_z_s1{};                  ///< L2, L1 (§7.4) [N]
  std::optional<double> dx_s2_pair{}, dx_s1_pair{}; ///< Δx (§3.2) [m], longitudinal cases only
  std::optional<DeltaDiagnostics> delta{};          ///< empty with the override
  bool lift_s2_pair{false}, lift_s1_pair{false};    ///< which pairs lift (status kLiftOff)
  std::optional<std::array<double, 2>> combine_weights{};  ///< (w_x, w_y), absent for kLiftOff
  std::optional<ProcessVariables> process{};        ///< absent for kLiftOff
  std::optional<QuadraticDiagnostics> quadratic{};  ///< absent for kLiftOff
  std::optional<std::array<double, 2>> limit_den{}; ///< {μs1·k + l, μs2·e + f}: kOk, kLimitInvalid
  std::optional<std::array<double, 4>> residuals{}; ///< res_x, res_y, res_z [N], res_M [N·m]: kOk only
  std::optional<MechanicsDiagnostics> mechanics{};  ///< DeltaModel::kMechanics only
};

/// Two-wheel diagnostics (slip-model.md §9.3).
struct TwoWheelDiagnostics {
  SupportPair support{SupportPair::kRear};
  int support_surface{1};
  Eigen::Vector3d W_c{Eigen::Vector3d::Zero()};
  Eigen::Vector3d cog_C{Eigen::Vector3d::Zero()};
  Eigen::Vector3d ee_C{Eigen::Vector3d::Zero()};
  std::optional<double> dx_pair{};                  ///< [m], rear and front support only
  double F5_num{}, F5_den{};                        ///< §8.1 [N·m], [m]
  std::optional<Eigen::Vector3d> F_pair_C{}, F_pair_S{};  ///< eq 41, eq 43 [N]: kLiftOff, kOk
};

/// Result of one evaluation (slip-model.md §9.3). Never holds NaN or inf. Fields that a status leaves
/// undefined are std::nullopt; Is values, where defined, are in [0, 1].
struct SlipResult {
  ContactCase contact_case{ContactCase::kFront};
  SlipStatus status{SlipStatus::kInvalidInput};
  bool friction_reversed{false};  ///< flag: the chosen root was negative, δ turned by π (§7.6)
  bool beyond_limit{false};       ///< flag: some Is_raw < 0, slip predicted (§5)
  std::vector<std::string> problems;  ///< §9.1 messages; non-empty exactly for kInvalidInput
  std::optional<DeltaRule> delta_rule{};
  std::optional<double> delta1_rad{}, delta2_rad{};  ///< wrapped to (−π, π]
  std::optional<double> F5_N{};
  std::optional<Eigen::Vector3d> F5_C{};             ///< (F5x, F5y, F5z), eqs 11–13 [N]
  std::optional<double> mu1{}, mu2{};
  std::optional<double> N_s1{}, N_s2{}, N_s1_lim{}, N_s2_lim{};  ///< [N]
  std::optional<double> Is1_raw{}, Is2_raw{}, Is1{}, Is2{}, Isg{};
  std::optional<FourWheelDiagnostics> four_wheel{};
  std::optional<TwoWheelDiagnostics> two_wheel{};

  bool ok() const { return status == SlipStatus::kOk; }
  /// Isg where the model evaluated the state, 0 (unsafe) wherever it could not.
  double SafeIsg() const { return (ok() && Isg) ? *Isg : 0.0; }
};

/// Checks the hard limits of slip-model.md §9.1 on a configuration; returns one message per problem
/// (empty when valid). Messages name the field and its value.
std::vector<std::string> ValidateInput(const SlipInput& input);

/// Evaluates one configuration from scratch (slip-model.md §7 or §8, with §9.1 validation first).
SlipResult EvaluateSlip(const SlipInput& input);

/// Varying part of a configuration for SlipEvaluator.
struct SlipState {
  Attitude robot_attitude{};
  ArmState arm{};
  double ee_force_N{0.0};  ///< measured F5 (four-wheel cases); ignored by the two-wheel case
};

/// Evaluator with the robot, the surfaces, the case and the options fixed: the per-surface work
/// (rotations, normals, fall and rise lines, inclinations and the surface-only part of the δ rules)
/// is done once in the constructor, and so are sin θ1 and cos θ1 of the base's arm angle (reused
/// by every state with that angle). Immutable after construction, so thread safe.
class SlipEvaluator {
 public:
  /// @param base everything but the varying state (its robot_attitude, arm and ee.force_N are not
  ///        used). Invalid fixed fields are reported by every Evaluate() call (status
  ///        kInvalidInput), never thrown.
  /// @param diagnostics fill SlipResult::four_wheel / two_wheel. A planner that reads only the
  ///        indices passes false (about a quarter faster); every other field is the same.
  explicit SlipEvaluator(const SlipInput& base, bool diagnostics = true);

  /// Evaluates the state; writes every field of *out (it can be reused between calls).
  void Evaluate(const SlipState& state, SlipResult* out) const;
  SlipResult Evaluate(const SlipState& state) const {
    SlipResult r;
    Evaluate(state, &r);
    return r;
  }
  const SlipInput& base() const { return base_; }

  /// Surface quantities computed once (public for diagnostics and tests).
  struct SurfaceCache {
    Eigen::Matrix3d R_WS;   ///< R(αs, φs)
    Eigen::Vector3d n_W;    ///< unit normal in W
    double theta_rad, beta_rad, eps_rad;  ///< θs, βs (eq 19), εs (eq 20)
    double cos_eps, sin_eps;              ///< of εs, for the friction directions of §4.2
    double sin_roll, cos_roll, sin_pitch, cos_pitch;
    bool level, horizontal;
  };
  const SurfaceCache& surface(int index_1_based) const { return cache_[index_1_based - 1]; }

 private:
  void EvaluateFourWheel(const SlipState& state, SlipResult* out) const;
  struct FourWheelSetup;  // what the four-wheel evaluation has computed before δ (four_wheel.cc)
  void EvaluateFourWheelMechanics(const FourWheelSetup& setup, SlipResult* out) const;
  void EvaluateTwoWheel(const SlipState& state, SlipResult* out) const;

  SlipInput base_;
  std::vector<std::string> fixed_problems_;
  bool diagnostics_{true};
  double base_arm_trig_[2]{};  // sin θ1, cos θ1 of base_.arm: reused when a state has the same arm angle
  const double* ArmTrig(const SlipState& state) const {
    return state.arm.theta1_rad == base_.arm.theta1_rad ? base_arm_trig_ : nullptr;
  }
  std::array<SurfaceCache, 2> cache_{};
};

/// Friction-direction angles of slip-model.md §6.1, in the plane of the surface with attitude `s`.
double FallLine(const Attitude& s);   ///< βs, eq 19: gravity projected onto the surface
double RiseLine(const Attitude& s);   ///< εs, eq 20: straight up the slope (βs + π)
/// ˢβc, eq 21: the robot's horizontal fall direction h_c expressed in the frame of surface s.
double RobotFallLineInSurface(const Attitude& s, const Attitude& robot);
/// ˢεc, eq 22: the opposite of ˢβc.
double RobotRiseLineInSurface(const Attitude& s, const Attitude& robot);

/// Names used by the JSON interface (slip-model.md §9.3, §13.1).
std::string_view ToString(ContactCase c);
std::string_view ToString(SupportPair p);
std::string_view ToString(SlipStatus s);
std::string_view ToString(DeltaRule r);

}  // namespace slipnav::slip

namespace slipnav::slip {

/// All four wheels on one surface (slip-model.md I4–I7): the front-crossing equations with S1 = S2 =
/// `surface` and the robot parallel to it (robot attitude = surface attitude). With the paper's
/// `combine = sum` the model is degenerate on the blind line of I12; `combine = load` is not.
inline SlipInput MakeSingleSurfaceInput(const Surface& surface, const RobotModel& robot = {},
                                        const SlipOptions& options = {}) {
  SlipInput in;
  in.contact_case = ContactCase::kFront;
  in.robot = robot;
  in.surfaces = {surface, surface};
  in.robot_attitude = surface.attitude;
  in.options = options;
  return in;
}

}  // namespace slipnav::slip
