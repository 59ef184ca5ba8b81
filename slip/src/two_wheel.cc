// Two wheels plus the end effector: slip-model.md §8 (paper eqs 37–45).

#include <algorithm>
#include <array>
#include <cmath>

#include "model_internal.h"
#include "tolerances.h"

namespace slipnav::slip {

namespace {

// §8.1: numerator and denominator of F5 from the moment about the support line (eqs 37–40, with
// the signs of §8.2); the support pair's shift Δx into the diagnostics for front and rear support.
std::array<double, 2> EndEffectorMoment(const SlipInput& base, const internal::RobotState& rs,
                                        const SlipEvaluator::SurfaceCache& sp, const Eigen::Vector3d& f_C,
                                        TwoWheelDiagnostics* dg) {
  const RobotModel& robot = base.robot;
  const double Wx = rs.W_c.x(), Wy = rs.W_c.y(), Wz = rs.W_c.z();
  const double xg = rs.cog_C.x(), yg = rs.cog_C.y(), zg = rs.cog_C.z();
  const double xe = rs.ee_C.x(), ye = rs.ee_C.y();  // a1·cθ1, a1·sθ1 (§3.3)
  const double ze = rs.ee_C.z();  // d2 − d2c
  const double half = 0.5 * robot.track_m;
  const double fx = f_C.x(), fy = f_C.y(), fz = f_C.z();
  double num = 0.0, den = 0.0;
  switch (base.two_wheel.pair) {
    case SupportPair::kRear: {  // eq 37 (front pair lifted)
      const double dx = internal::ContactShift(robot, rs, sp.sin_pitch, sp.cos_pitch);
      dg->dx_pair = dx;
      num = Wz * (robot.x_rear_m - dx + xg) + Wx * zg;
      const double ee_term = base.options.literal_signs ? +fx * ze : -fx * ze;
      den = (robot.x_rear_m - dx + xe) * fz + ee_term;
      break;
    }
    case SupportPair::kFront: {  // eq 38 (rear pair lifted)
      const double dx = internal::ContactShift(robot, rs, sp.sin_pitch, sp.cos_pitch);
      dg->dx_pair = dx;
      num = Wz * (robot.x_front_m + dx - xg) - Wx * zg;
      den = (robot.x_front_m + dx - xe) * fz + fx * ze;
      break;
    }
    case SupportPair::kRight:  // eq 39 (left pair lifted)
      num = Wz * (half + yg) - Wy * zg;
      den = (half + ye) * fz - fy * ze;
      break;
    case SupportPair::kLeft:  // eq 40 (right pair lifted)
      num = Wz * (half - yg) + Wy * zg;
      den = (half - ye) * fz + fy * ze;
      break;
  }
  return {num, den};
}

}  // namespace

void SlipEvaluator::EvaluateTwoWheel(const SlipState& state, SlipResult* out) const {
  const RobotModel& robot = base_.robot;
  const double W = robot.weight_N;
  const internal::RobotState rs = internal::MakeRobotState(robot, state.robot_attitude, state.arm, ArmTrig(state));
  const int sp_index = base_.two_wheel.surface;  // s_p
  const SurfaceCache& sp = cache_[sp_index - 1];
  const SurfaceCache& se = cache_[base_.ee.surface - 1];

  TwoWheelDiagnostics scratch;
  TwoWheelDiagnostics& dg = diagnostics_ ? out->two_wheel.emplace() : scratch;
  dg.support = base_.two_wheel.pair;
  dg.support_surface = sp_index;
  dg.W_c = rs.W_c;
  dg.cog_C = rs.cog_C;
  dg.ee_C = rs.ee_C;
  const double Wx = rs.W_c.x(), Wy = rs.W_c.y(), Wz = rs.W_c.z();
  // (f_x, f_y, f_z) = Qe·e_z: unit end-effector normal in the robot frame.
  const Eigen::Vector3d f_C = rs.R_WC.transpose() * se.n_W;
  const auto [num, den] = EndEffectorMoment(base_, rs, sp, f_C, &dg);
  dg.F5_num = num;
  dg.F5_den = den;
  if (std::abs(den) <= tol::kZeroLeverArm * std::max(robot.wheelbase_m(), robot.track_m)) {
    out->status = SlipStatus::kDegenerate;
    return;
  }
  const double F5 = num / den;
  const Eigen::Vector3d F5_c = F5 * f_C;
  if (!std::isfinite(F5) || !F5_c.allFinite()) {
    out->status = SlipStatus::kDegenerate;
    return;
  }
  out->F5_N = F5;
  out->F5_C = F5_c;
  if (F5 < 0.0) {
    out->status = SlipStatus::kEeTension;
    return;
  }

  // eqs 41–43: pair force in C, in W, and in the support surface's frame.
  const Eigen::Vector3d F_pair_C(-(Wx + F5_c.x()), Wy - F5_c.y(), Wz - F5_c.z());
  const Eigen::Vector3d F_pair_W = rs.R_WC * F_pair_C;
  const Eigen::Vector3d F_pair_S = sp.R_WS.transpose() * F_pair_W;
  dg.F_pair_C = F_pair_C;
  dg.F_pair_S = F_pair_S;
  if (F_pair_S.z() <= tol::kLiftOffLoad * W) {
    out->status = SlipStatus::kLiftOff;
    return;
  }
  // eq 44, 45; the normal force is fixed by statics, so N^lim = N (§8.3).
  const double mu = std::hypot(F_pair_S.x(), F_pair_S.y()) / F_pair_S.z();
  const double delta = Wrap(std::atan2(F_pair_S.y(), F_pair_S.x()));
  const double N = F_pair_S.z();
  const double mu_s = base_.surfaces[sp_index - 1].mu_s;
  const double Is_raw = 1.0 - mu / mu_s;
  if (!std::isfinite(mu) || !std::isfinite(N) || !std::isfinite(Is_raw)) {
    out->status = SlipStatus::kDegenerate;
    return;
  }
  const double Is = std::clamp(Is_raw, 0.0, 1.0);
  out->status = SlipStatus::kOk;
  out->beyond_limit = Is_raw < 0.0;
  out->Isg = Is;
  if (sp_index == 1) {
    out->delta1_rad = delta; out->mu1 = mu; out->N_s1 = N; out->N_s1_lim = N;
    out->Is1_raw = Is_raw; out->Is1 = Is;
  } else {
    out->delta2_rad = delta; out->mu2 = mu; out->N_s2 = N; out->N_s2_lim = N;
    out->Is2_raw = Is_raw; out->Is2 = Is;
  }
}

}  // namespace slipnav::slip
