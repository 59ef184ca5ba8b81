#pragma once
// Private helpers shared by the four-wheel and two-wheel evaluations. Not installed.

#include <array>
#include <cmath>
#include <cstddef>

#include <Eigen/Core>

#include "slipnav/slip/contact_margin.h"
#include "slipnav/slip/slip_index.h"

namespace slipnav::slip::internal {

// Quantities of the robot that depend on its attitude and arm state only.
struct RobotState {
  double sa, ca, sp, cp;       // sin/cos of αc, φc
  Eigen::Matrix3d R_WC;        // Rc = R(αc, φc)
  Eigen::Vector3d W_c;         // (Wx, Wy, Wz), eq 3 — NOT the gravity force, which is (Wx, −Wy, −Wz)
  Eigen::Vector3d cog_C;       // (xg, yg, zg), eq 4
  Eigen::Vector3d ee_C;        // (x_e, y_e, z_e), §3.3
};

// `arm_trig` holds sin θ1 and cos θ1 when the caller already has them (the evaluator's base arm).
inline RobotState MakeRobotState(const RobotModel& robot, const Attitude& att, const ArmState& arm,
                                 const double* arm_trig = nullptr) {
  RobotState s;
  s.sa = std::sin(att.roll_rad);
  s.ca = std::cos(att.roll_rad);
  s.sp = std::sin(att.pitch_rad);
  s.cp = std::cos(att.pitch_rad);
  // clang-format off
  s.R_WC <<  s.cp,  s.sp * s.sa,  s.sp * s.ca,
              0.0,         s.ca,        -s.sa,
            -s.sp,  s.cp * s.sa,  s.cp * s.ca;
  // clang-format on
  const double W = robot.weight_N;
  s.W_c = {W * s.sp, W * s.cp * s.sa, W * s.cp * s.ca};  // eq 3
  const double st1 = arm_trig ? arm_trig[0] : std::sin(arm.theta1_rad);
  const double ct1 = arm_trig ? arm_trig[1] : std::cos(arm.theta1_rad);
  const double d2 = arm.d2_m.value_or(robot.arm_d2c_m);
  const CogConstants& k = robot.cog;
  s.cog_C = {k.ka_m + k.kr_m * ct1, k.kb_m + k.kr_m * st1, k.kc * d2 + k.kd_m};      // eq 4
  s.ee_C = {robot.arm_a1_m * ct1, robot.arm_a1_m * st1, d2 - robot.arm_d2c_m};       // §3.3
  return s;
}

// Contact shift of a pair on a surface of pitch φs, §3.2: Δx = r_w·sin(φc − φs),
// with sin(φc − φs) = sφc·cφs − cφc·sφs from the cached sines and cosines.
inline double ContactShift(const RobotModel& robot, const RobotState& rs, double sin_pitch_s, double cos_pitch_s) {
  return robot.wheel_radius_m * (rs.sp * cos_pitch_s - rs.cp * sin_pitch_s);
}

// What the contact set of a robot state (RobotContacts) and its force angle share, in C: the
// touching wheels' contact points (FL to RR, the §3.2 shift of each one's surface), then the end
// effector's where it is a contact; the load — gravity at the CoG (eq 3, I2), plus F5 (eqs 11–13)
// where the end effector presses — and its moment about Oc.
struct RobotLoad {
  std::array<Eigen::Vector3d, 5> point;
  std::array<int, 5> wheel;  // WheelId of each point; -1: the end effector
  std::size_t n{0};
  Eigen::Vector3d force, moment;
};
RobotLoad RobotLoadOf(const RobotContactState& st, const RobotState& rs);

}  // namespace slipnav::slip::internal

namespace slipnav::slip {

// What EvaluateFourWheel has computed before δ, handed to the mechanics model (mechanics.cc).
// Robot frame C; the S2 pair's wheels are at c2 ± a2·d, the S1 pair's at c1 ± a1·d (z = 0).
struct SlipEvaluator::FourWheelSetup {
  internal::RobotState rs;
  Eigen::Matrix3d Q1, Q2;     // surface → C (eq 7)
  Eigen::Vector3d E_C;        // external load (m, n, o) = gravity + F5 in C: contact forces sum to −E
  Eigen::Vector3d M_ext_C;    // moment of gravity and F5 about Oc
  double L1{}, L2{};          // Zc components of the pair resultants (§7.4)
  Eigen::Vector3d c1, c2, d;  // pair midpoints and the common pair axis
  double a1{}, a2{};          // half the pair lengths
  FourWheelDiagnostics* dg{nullptr};
};

}  // namespace slipnav::slip
