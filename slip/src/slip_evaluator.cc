// Entry points, input validation (slip-model.md §9.1) and dispatch to the four- and two-wheel models.

#include <algorithm>
#include <cmath>
#include <sstream>

#include "delta_rules.h"
#include "model_internal.h"
#include "slipnav/slip/slip_index.h"
#include "tolerances.h"

namespace slipnav::slip {
namespace {

std::string Num(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}

void RequireFinite(std::vector<std::string>* pr, const char* field, double x) {
  if (!std::isfinite(x)) pr->push_back(std::string(field) + " = " + Num(x) + ": must be finite");
}
void RequirePositive(std::vector<std::string>* pr, const char* field, double x) {
  if (!(std::isfinite(x) && x > 0.0)) pr->push_back(std::string(field) + " = " + Num(x) + ": must be > 0");
}
void RequireNonNegative(std::vector<std::string>* pr, const char* field, double x) {
  if (!(std::isfinite(x) && x >= 0.0)) pr->push_back(std::string(field) + " = " + Num(x) + ": must be >= 0");
}
void RequireAngle(std::vector<std::string>* pr, const char* field, double x) {
  if (!(std::isfinite(x) && std::abs(x) < kPi / 2.0))
    pr->push_back(std::string(field) + " = " + Num(x) + " rad: |angle| must be < 90 deg");
}
void RequireSurfaceIndex(std::vector<std::string>* pr, const char* field, int s) {
  if (s != 1 && s != 2) pr->push_back(std::string(field) + " = " + std::to_string(s) + ": must be 1 or 2");
}

// Fixed part: robot, surfaces, case, ee surface, two-wheel support, options.
std::vector<std::string> ValidateFixed(const SlipInput& in) {
  std::vector<std::string> pr;
  const RobotModel& r = in.robot;
  RequirePositive(&pr, "robot.weight_N", r.weight_N);
  RequirePositive(&pr, "robot.x_front_m", r.x_front_m);
  RequirePositive(&pr, "robot.x_rear_m", r.x_rear_m);
  RequirePositive(&pr, "robot.track_m", r.track_m);
  RequireNonNegative(&pr, "robot.wheel_radius_m", r.wheel_radius_m);
  if (r.has_arm) RequirePositive(&pr, "robot.arm_a1_m", r.arm_a1_m);
  RequireFinite(&pr, "robot.arm_d2c_m", r.arm_d2c_m);
  RequireFinite(&pr, "robot.cog.ka_m", r.cog.ka_m);
  RequireFinite(&pr, "robot.cog.kb_m", r.cog.kb_m);
  RequireFinite(&pr, "robot.cog.kc", r.cog.kc);
  RequireFinite(&pr, "robot.cog.kd_m", r.cog.kd_m);
  RequireFinite(&pr, "robot.cog.kr_m", r.cog.kr_m);
  static constexpr const char* kRoll[2] = {"s1.roll_rad", "s2.roll_rad"};
  static constexpr const char* kPitch[2] = {"s1.pitch_rad", "s2.pitch_rad"};
  static constexpr const char* kMu[2] = {"s1.mu_s", "s2.mu_s"};
  for (int s = 0; s < 2; ++s) {
    RequireAngle(&pr, kRoll[s], in.surfaces[s].attitude.roll_rad);
    RequireAngle(&pr, kPitch[s], in.surfaces[s].attitude.pitch_rad);
    RequirePositive(&pr, kMu[s], in.surfaces[s].mu_s);
  }
  RequireSurfaceIndex(&pr, "ee.surface", in.ee.surface);
  if (in.contact_case == ContactCase::kTwoWheel) {
    RequireSurfaceIndex(&pr, "two_wheel.surface", in.two_wheel.surface);
    if (!r.has_arm) pr.emplace_back("case = two_wheel: the robot has no arm (robot.has_arm = false)");
  }
  RequireNonNegative(&pr, "options.horizontal_tol_rad", in.options.horizontal_tol_rad);
  if (in.options.delta_override_rad) {
    RequireFinite(&pr, "options.delta_override[0]", (*in.options.delta_override_rad)[0]);
    RequireFinite(&pr, "options.delta_override[1]", (*in.options.delta_override_rad)[1]);
  }
  return pr;
}

void ValidateState(const RobotModel& robot, const SlipState& st, std::vector<std::string>* pr) {
  // Fast path for the planner's hot loop: one test, messages only when something is wrong.
  const double half_pi = kPi / 2.0;
  if (std::abs(st.robot_attitude.roll_rad) < half_pi && std::abs(st.robot_attitude.pitch_rad) < half_pi &&
      std::isfinite(st.arm.theta1_rad) && (!st.arm.d2_m || std::isfinite(*st.arm.d2_m)) &&
      st.ee_force_N >= 0.0 && std::isfinite(st.ee_force_N) && (robot.has_arm || st.ee_force_N == 0.0))
    return;
  RequireAngle(pr, "robot_pose.roll_rad", st.robot_attitude.roll_rad);
  RequireAngle(pr, "robot_pose.pitch_rad", st.robot_attitude.pitch_rad);
  RequireFinite(pr, "arm.theta1_rad", st.arm.theta1_rad);
  if (st.arm.d2_m) RequireFinite(pr, "arm.d2_m", *st.arm.d2_m);
  RequireNonNegative(pr, "ee.force_N", st.ee_force_N);
  if (!robot.has_arm && st.ee_force_N != 0.0)
    pr->push_back("ee.force_N = " + Num(st.ee_force_N) + ": the robot has no arm, F5 must be 0");
}

}  // namespace

std::vector<std::string> ValidateInput(const SlipInput& input) {
  std::vector<std::string> pr = ValidateFixed(input);
  ValidateState(input.robot, SlipState{input.robot_attitude, input.arm, input.ee.force_N}, &pr);
  return pr;
}

SlipEvaluator::SlipEvaluator(const SlipInput& base, bool diagnostics)
    : base_(base), fixed_problems_(ValidateFixed(base)), diagnostics_(diagnostics) {
  for (int s = 0; s < 2; ++s) {
    const Attitude& att = base_.surfaces[s].attitude;
    SurfaceCache& c = cache_[s];
    if (s == 1 && att.roll_rad == base_.surfaces[0].attitude.roll_rad &&
        att.pitch_rad == base_.surfaces[0].attitude.pitch_rad) {
      c = cache_[0];  // both pairs on one plane (or two of the same attitude)
      continue;
    }
    // The sines and cosines of αs and φs once; the same expressions as AttitudeMatrix(),
    // Inclination(), FallLine() and RiseLine().
    const double sa = std::sin(att.roll_rad), ca = std::cos(att.roll_rad);
    const double sp = std::sin(att.pitch_rad), cp = std::cos(att.pitch_rad);
    // clang-format off
    c.R_WS <<  cp,  sp * sa,  sp * ca,
              0.0,       ca,      -sa,
              -sp,  cp * sa,  cp * ca;
    // clang-format on
    c.n_W = c.R_WS.col(2);
    c.theta_rad = std::acos(std::clamp(ca * cp, -1.0, 1.0));
    c.beta_rad = std::atan2(-sa * cp, sp);                // eq 19
    c.eps_rad = std::atan2(sa * (1.0 - sp * sp), -cp * sp);  // eq 20
    c.cos_eps = std::cos(c.eps_rad);
    c.sin_eps = std::sin(c.eps_rad);
    c.sin_roll = sa;
    c.cos_roll = ca;
    c.sin_pitch = sp;
    c.cos_pitch = cp;
    c.level = c.theta_rad <= tol::kLevel;                               // §6.2
    c.horizontal = c.theta_rad <= base_.options.horizontal_tol_rad;
  }
  base_arm_trig_[0] = std::sin(base_.arm.theta1_rad);
  base_arm_trig_[1] = std::cos(base_.arm.theta1_rad);
  // Surface indices outside {1, 2} are reported as invalid input; clamp them so that a cache
  // lookup can never go out of range.
  if (base_.ee.surface != 1 && base_.ee.surface != 2) base_.ee.surface = 1;
  if (base_.two_wheel.surface != 1 && base_.two_wheel.surface != 2) base_.two_wheel.surface = 1;
}

void SlipEvaluator::Evaluate(const SlipState& state, SlipResult* out) const {
  out->contact_case = base_.contact_case;
  out->status = SlipStatus::kInvalidInput;
  out->friction_reversed = false;
  out->beyond_limit = false;
  out->problems.clear();
  out->delta_rule.reset();
  out->delta1_rad.reset(); out->delta2_rad.reset();
  out->F5_N.reset(); out->F5_C.reset();
  out->mu1.reset(); out->mu2.reset();
  out->N_s1.reset(); out->N_s2.reset(); out->N_s1_lim.reset(); out->N_s2_lim.reset();
  out->Is1_raw.reset(); out->Is2_raw.reset(); out->Is1.reset(); out->Is2.reset(); out->Isg.reset();
  out->four_wheel.reset();
  out->two_wheel.reset();

  // Step 1 of §7.9 / §8.4: input validation.
  if (!fixed_problems_.empty()) out->problems = fixed_problems_;
  ValidateState(base_.robot, state, &out->problems);
  if (!out->problems.empty()) return;

  // §7.9 / §8.4: the index fields, the flags and the two-wheel δ are written only on the way to
  // status ok, so every failure leaves them undefined (reset above).
  if (base_.contact_case == ContactCase::kTwoWheel) {
    EvaluateTwoWheel(state, out);
  } else {
    EvaluateFourWheel(state, out);
  }
}

SlipResult EvaluateSlip(const SlipInput& input) {
  const SlipEvaluator evaluator(input);
  return evaluator.Evaluate(SlipState{input.robot_attitude, input.arm, input.ee.force_N});
}

std::string_view ToString(ContactCase c) {
  switch (c) {
    case ContactCase::kFront: return "front";
    case ContactCase::kRight: return "lateral";
    case ContactCase::kRear: return "rear";
    case ContactCase::kLeft: return "left";
    case ContactCase::kTwoWheel: return "two_wheel";
  }
  return "?";
}
std::string_view ToString(SupportPair p) {
  switch (p) {
    case SupportPair::kRear: return "rear";
    case SupportPair::kFront: return "front";
    case SupportPair::kRight: return "right";
    case SupportPair::kLeft: return "left";
  }
  return "?";
}
std::string_view ToString(SlipStatus s) {
  switch (s) {
    case SlipStatus::kOk: return "ok";
    case SlipStatus::kInvalidInput: return "invalid_input";
    case SlipStatus::kLiftOff: return "lift_off";
    case SlipStatus::kDegenerate: return "degenerate";
    case SlipStatus::kNoRealRoot: return "no_real_root";
    case SlipStatus::kNoAdmissibleRoot: return "no_admissible_root";
    case SlipStatus::kLimitInvalid: return "limit_invalid";
    case SlipStatus::kEeTension: return "ee_tension";
  }
  return "?";
}
std::string_view ToString(DeltaRule r) {
  switch (r) {
    case DeltaRule::kBothLevel: return "both_level";
    case DeltaRule::kAllLevel: return "all_level";
    case DeltaRule::kS1Horizontal: return "s1_horizontal";
    case DeltaRule::kS2Horizontal: return "s2_horizontal";
    case DeltaRule::kSimilar: return "similar";
    case DeltaRule::kOpposedRobot: return "opposed_robot";
    case DeltaRule::kOpposedFallback: return "opposed_fallback";
    case DeltaRule::kOverride: return "override";
    case DeltaRule::kMechanics: return "mechanics";
  }
  return "?";
}

}  // namespace slipnav::slip
