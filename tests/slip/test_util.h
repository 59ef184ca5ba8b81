#pragma once
// Test helpers for slip/: an independent statics check in the world frame (Eigen AngleAxis and
// cross products, no process variables), and the random configurations of slip-model.md §11 / §13.3.

#include <cmath>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "slipnav/slip/io/score_json.h"
#include "slipnav/slip/slip_index.h"

namespace slipnav::slip::testing {

inline double Deg(double d) { return d * std::numbers::pi / 180.0; }

// R(α, φ) built independently of the library: a rotation of φ about Y after α about X.
inline Eigen::Matrix3d RotationAA(const Attitude& a) {
  return (Eigen::AngleAxisd(a.pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(a.roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// CoG (eq 4) and end-effector point (§3.3) in the robot frame, written from slip-model.md.
inline Eigen::Vector3d CogC(const SlipInput& in) {
  const double d2 = in.arm.d2_m.value_or(in.robot.arm_d2c_m);
  const auto& k = in.robot.cog;
  return {k.ka_m + k.kr_m * std::cos(in.arm.theta1_rad), k.kb_m + k.kr_m * std::sin(in.arm.theta1_rad),
          k.kc * d2 + k.kd_m};
}
inline Eigen::Vector3d EeC(const SlipInput& in) {
  const double d2 = in.arm.d2_m.value_or(in.robot.arm_d2c_m);
  return {in.robot.arm_a1_m * std::cos(in.arm.theta1_rad), in.robot.arm_a1_m * std::sin(in.arm.theta1_rad),
          d2 - in.robot.arm_d2c_m};
}

// Residuals of the rigid body's statics in the world frame for a four-wheel result.
struct WorldBalance {
  Eigen::Vector3d force_W;     // Σ F [N]
  double force_along_Zc;       // the z equation of eq 29 [N]
  double moment_about_S1_line; // the M equation of eq 29 [N·m]
  Eigen::Vector3d moment_W;    // Σ M about Oc [N·m] (only zero when δ is exact and the pair forces split evenly)
};

inline WorldBalance FourWheelWorldBalance(const SlipInput& in, const SlipResult& r) {
  const Eigen::Matrix3d Rc = RotationAA(in.robot_attitude);
  const Eigen::Matrix3d R1 = RotationAA(in.surfaces[0].attitude);
  const Eigen::Matrix3d R2 = RotationAA(in.surfaces[1].attitude);
  const double W = in.robot.weight_N;
  const double phic = in.robot_attitude.pitch_rad;
  const double rw = in.robot.wheel_radius_m;
  // Contact lines of the pairs (§3.2): the S2 pair at A, the S1 pair at B, in the robot frame.
  Eigen::Vector3d A_C, B_C, axis_C;
  switch (in.contact_case) {
    case ContactCase::kFront:
      A_C = {in.robot.x_front_m + rw * std::sin(phic - in.surfaces[1].attitude.pitch_rad), 0, 0};
      B_C = {-in.robot.x_rear_m + rw * std::sin(phic - in.surfaces[0].attitude.pitch_rad), 0, 0};
      axis_C = Eigen::Vector3d::UnitY();
      break;
    case ContactCase::kRear:
      A_C = {-in.robot.x_rear_m + rw * std::sin(phic - in.surfaces[1].attitude.pitch_rad), 0, 0};
      B_C = {in.robot.x_front_m + rw * std::sin(phic - in.surfaces[0].attitude.pitch_rad), 0, 0};
      axis_C = Eigen::Vector3d::UnitY();
      break;
    case ContactCase::kRight:
      A_C = {0, -in.robot.track_m / 2, 0};
      B_C = {0, in.robot.track_m / 2, 0};
      axis_C = Eigen::Vector3d::UnitX();
      break;
    default:
      A_C = {0, in.robot.track_m / 2, 0};
      B_C = {0, -in.robot.track_m / 2, 0};
      axis_C = Eigen::Vector3d::UnitX();
      break;
  }
  auto pair_force = [](const Eigen::Matrix3d& Rs, double N, double mu, double delta) {
    return Eigen::Vector3d(Rs * (N * Eigen::Vector3d(mu * std::cos(delta), mu * std::sin(delta), 1.0)));
  };
  const Eigen::Vector3d F2 = pair_force(R2, *r.N_s2, *r.mu2, *r.delta2_rad);
  const Eigen::Vector3d F1 = pair_force(R1, *r.N_s1, *r.mu1, *r.delta1_rad);
  const Eigen::Vector3d G(0, 0, -W);
  const Eigen::Matrix3d Re = in.ee.surface == 2 ? R2 : R1;
  const Eigen::Vector3d F5 = in.ee.force_N * (Re * Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d cog_W = Rc * CogC(in), ee_W = Rc * EeC(in), A_W = Rc * A_C, B_W = Rc * B_C;
  WorldBalance b;
  b.force_W = F1 + F2 + G + F5;
  b.force_along_Zc = (Rc.transpose() * b.force_W).z();
  const Eigen::Vector3d M_B = (A_W - B_W).cross(F2) + (cog_W - B_W).cross(G) + (ee_W - B_W).cross(F5);
  b.moment_about_S1_line = M_B.dot(Rc * axis_C);
  b.moment_W = A_W.cross(F2) + B_W.cross(F1) + cog_W.cross(G) + ee_W.cross(F5);
  return b;
}

// Draws a surface attitude: the robot tilted by tilt_axle about `axle_C` and tilt_other about
// the other in-plane axis, then expressed by its normal (slip-model.md §2.3).
inline Attitude TiltedFrom(const Attitude& robot, const Eigen::Vector3d& axle_C, const Eigen::Vector3d& other_C,
                           double tilt_axle, double tilt_other) {
  const Eigen::Matrix3d Rc = RotationAA(robot);
  const Eigen::Vector3d n_W =
      Rc * (Eigen::AngleAxisd(tilt_axle, axle_C) * Eigen::AngleAxisd(tilt_other, other_C) * Eigen::Vector3d::UnitZ());
  return AttitudeFromNormal(n_W);
}

// A "plausible random" configuration of slip-model.md §11 for a four-wheel case.
inline SlipInput PlausibleRandom(std::mt19937_64& rng, ContactCase cc, bool with_f5 = true, bool random_kb = false) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  SlipInput in;
  in.contact_case = cc;
  in.robot_attitude = {Deg(20.0 * u(rng)), Deg(20.0 * u(rng))};
  const bool longitudinal = cc == ContactCase::kFront || cc == ContactCase::kRear;
  const Eigen::Vector3d axle = longitudinal ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d other = longitudinal ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  for (int s = 0; s < 2; ++s)
    in.surfaces[s].attitude = TiltedFrom(in.robot_attitude, axle, other, Deg(15.0 * u(rng)), Deg(2.0 * u(rng)));
  const double mu = 0.3 + 0.7 * u01(rng);
  in.surfaces[0].mu_s = mu;
  in.surfaces[1].mu_s = (u01(rng) < 0.3) ? 0.3 + 0.7 * u01(rng) : mu;
  in.ee.force_N = with_f5 ? 60.0 * u01(rng) : 0.0;
  in.ee.surface = u01(rng) < 0.5 ? 1 : 2;
  in.arm.theta1_rad = Deg(180.0 * u(rng));
  in.arm.d2_m = in.robot.arm_d2c_m - 0.06 * u01(rng);
  if (random_kb) in.robot.cog.kb_m = 0.015 * u(rng);
  return in;
}

// Mirror image y → −y (slip-model.md I13): rolls negated, θ1 → −θ1, kb → −kb, lateral side swapped.
inline SlipInput Mirror(SlipInput in) {
  for (auto& s : in.surfaces) s.attitude.roll_rad = -s.attitude.roll_rad;
  in.robot_attitude.roll_rad = -in.robot_attitude.roll_rad;
  in.arm.theta1_rad = -in.arm.theta1_rad;
  in.robot.cog.kb_m = -in.robot.cog.kb_m;
  if (in.contact_case == ContactCase::kRight) in.contact_case = ContactCase::kLeft;
  else if (in.contact_case == ContactCase::kLeft) in.contact_case = ContactCase::kRight;
  if (in.two_wheel.pair == SupportPair::kRight) in.two_wheel.pair = SupportPair::kLeft;
  else if (in.two_wheel.pair == SupportPair::kLeft) in.two_wheel.pair = SupportPair::kRight;
  return in;
}

// For failure messages: the configuration as `slipnav score` reads it.
inline std::string Replay(const SlipInput& in) {
  return "replay with: echo '" + io::ConfigToJson(in) + "' | slipnav score -";
}

inline double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
inline double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace slipnav::slip::testing
