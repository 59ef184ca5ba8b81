// Friction directions δ1, δ2: the angles of eqs 19–22 (slip-model.md §6.1) and the selection rules of
// slip-model.md §6.2 with the rule-4 condition of §6.3.

#include "delta_rules.h"
#include "tolerances.h"

#include <cmath>

namespace slipnav::slip {

double FallLine(const Attitude& s) {
  // eq 19: βs = atan2(−sαs·cφs, sφs)
  return std::atan2(-std::sin(s.roll_rad) * std::cos(s.pitch_rad), std::sin(s.pitch_rad));
}

double RiseLine(const Attitude& s) {
  // eq 20 (reconstructed, §6.1): εs = atan2(sαs·(1 − sφs²), −cφs·sφs)
  const double sps = std::sin(s.pitch_rad);
  return std::atan2(std::sin(s.roll_rad) * (1.0 - sps * sps), -std::cos(s.pitch_rad) * sps);
}

double RobotFallLineInSurface(const Attitude& s, const Attitude& c) {
  const double sas = std::sin(s.roll_rad), cas = std::cos(s.roll_rad);
  const double sps = std::sin(s.pitch_rad), cps = std::cos(s.pitch_rad);
  const double sac = std::sin(c.roll_rad), cac = std::cos(c.roll_rad), spc = std::sin(c.pitch_rad);
  // eq 21: ˢβc = atan2(sφs·sαs·sφc·cαc − cαs·sαc, cφs·sφc·cαc)
  return std::atan2(sps * sas * spc * cac - cas * sac, cps * spc * cac);
}

double RobotRiseLineInSurface(const Attitude& s, const Attitude& c) {
  const double sas = std::sin(s.roll_rad), cas = std::cos(s.roll_rad);
  const double sps = std::sin(s.pitch_rad), cps = std::cos(s.pitch_rad);
  const double sac = std::sin(c.roll_rad), cac = std::cos(c.roll_rad), spc = std::sin(c.pitch_rad);
  // eq 22 (sign of the first numerator term reconstructed, §6.1):
  // ˢεc = atan2(−sφs·sαs·sφc·cαc + cαs·sαc, −cφs·sφc·cαc)
  return std::atan2(-sps * sas * spc * cac + cas * sac, -cps * spc * cac);
}

namespace internal {
namespace {

// A direction in a surface's plane: its angle and the cosine and sine of that angle.
struct Dir {
  double angle, c, s;
};

// ˢεc from cached trigonometry (same expression as RobotRiseLineInSurface, eq 22). The cosine and
// sine come from the atan2 arguments themselves, which saves recomputing them.
Dir RobotRise(const SlipEvaluator::SurfaceCache& s, const RobotState& rs) {
  const double y = -s.sin_pitch * s.sin_roll * rs.sp * rs.ca + s.cos_roll * rs.sa;
  const double x = -s.cos_pitch * rs.sp * rs.ca;
  const double angle = std::atan2(y, x);
  const double r = std::sqrt(x * x + y * y);
  if (!(r > 1e-150)) return {angle, std::cos(angle), std::sin(angle)};
  return {angle, x / r, y / r};
}

Dir Rise(const SlipEvaluator::SurfaceCache& s) { return {s.eps_rad, s.cos_eps, s.sin_eps}; }

}  // namespace

DeltaChoice SelectDeltas(const std::array<SlipEvaluator::SurfaceCache, 2>& surf,
                         const Attitude& robot,
                         const RobotState& rs, ContactCase contact_case, const SlipOptions& options,
                         DeltaDiagnostics* dg) {
  const SlipEvaluator::SurfaceCache& s1 = surf[0];
  const SlipEvaluator::SurfaceCache& s2 = surf[1];
  DeltaChoice out;
  if (dg) {
    dg->theta1_rad = s1.theta_rad;
    dg->theta2_rad = s2.theta_rad;
    dg->beta1_rad = s1.beta_rad;
    dg->beta2_rad = s2.beta_rad;
    dg->eps1_rad = s1.eps_rad;
    dg->eps2_rad = s2.eps_rad;
  }

  auto set = [&out](const Dir& d1, const Dir& d2, DeltaRule rule) {
    out.delta1 = Wrap(d1.angle);
    out.delta2 = Wrap(d2.angle);
    out.c1 = d1.c; out.s1 = d1.s;
    out.c2 = d2.c; out.s2 = d2.s;
    out.rule = rule;
    return out;
  };

  // Rules 0 and 0′: both surfaces level (θs ≤ 1e−12).
  if (s1.level && s2.level) {
    const double theta_c = Inclination(robot);
    if (theta_c > tol::kLevel) return set(RobotRise(s1, rs), RobotRise(s2, rs), DeltaRule::kBothLevel);
    return set({0.0, 1.0, 0.0}, {0.0, 1.0, 0.0}, DeltaRule::kAllLevel);
  }
  // Rule 2a: S1 horizontal and S2 not, or S1 level and S2 within tol_h: δ1 = δ2 = ε2 (copy, §6.2).
  if ((s1.horizontal && !s2.horizontal) || (s1.level && s2.horizontal))
    return set(Rise(s2), Rise(s2), DeltaRule::kS1Horizontal);
  // Rule 2b: the mirror of 2a: δ1 = δ2 = ε1.
  if ((s2.horizontal && !s1.horizontal) || (s2.level && s1.horizontal))
    return set(Rise(s1), Rise(s1), DeltaRule::kS2Horizontal);

  // Rules 1 and 3: similar fall lines, Δβ = |wrap(β1 − β2)| ≤ 90°.
  const double dbeta = std::abs(Wrap(s1.beta_rad - s2.beta_rad));
  if (dg) dg->dbeta_rad = dbeta;
  if (dbeta <= kPi / 2.0) return set(Rise(s1), Rise(s2), DeltaRule::kSimilar);

  // Rule 4 (Δβ > 90°), §6.3. Item 6: the robot must have a sliding direction.
  const double hx = rs.sp * rs.ca, hy = -rs.sa;  // h_c = horizontal part of Zc in W, |h_c| = sin θc
  const double h_norm = std::sqrt(hx * hx + hy * hy);
  if (h_norm < tol::kNoDirection) return set(Rise(s1), Rise(s2), DeltaRule::kOpposedFallback);
  if (options.rule4 == Rule4Mode::kAlways)
    return set(RobotRise(s1, rs), RobotRise(s2, rs), DeltaRule::kOpposedRobot);

  // Item 1: crossing direction u, the horizontal part of Rc·u_c, from the S1 pair to the S2 pair.
  double ux = 0.0, uy = 0.0;
  switch (contact_case) {
    case ContactCase::kFront: ux = rs.cp; uy = 0.0; break;                 // u_c = +Xc
    case ContactCase::kRear: ux = -rs.cp; uy = 0.0; break;                 // u_c = −Xc
    case ContactCase::kRight: ux = -rs.sp * rs.sa; uy = -rs.ca; break;     // u_c = −Yc
    case ContactCase::kLeft: ux = rs.sp * rs.sa; uy = rs.ca; break;        // u_c = +Yc
    case ContactCase::kTwoWheel: break;                                    // not reached
  }
  const double u_norm = std::sqrt(ux * ux + uy * uy);
  if (u_norm < tol::kNoDirection) return set(Rise(s1), Rise(s2), DeltaRule::kOpposedFallback);
  ux /= u_norm;
  uy /= u_norm;
  // Item 2: directional slopes σi = −(n_ix·u_x + n_iy·u_y)/n_iz and the concavity Δσ = σ2 − σ1.
  const double sigma1 = -(s1.n_W.x() * ux + s1.n_W.y() * uy) / s1.n_W.z();
  const double sigma2 = -(s2.n_W.x() * ux + s2.n_W.y() * uy) / s2.n_W.z();
  const double dsigma = sigma2 - sigma1;
  // Item 3: the robot slides toward S2 if h_c·u > 0, otherwise toward S1.
  const int slides_toward = (hx * ux + hy * uy > 0.0) ? 2 : 1;
  if (dg) {
    dg->concavity = dsigma;
    dg->slides_toward = slides_toward;
  }
  if (std::abs(dsigma) < tol::kNoShape || std::abs(s1.theta_rad - s2.theta_rad) < tol::kNoShape)
    return set(Rise(s1), Rise(s2), DeltaRule::kOpposedFallback);
  const bool concave = dsigma > 0.0;
  if (dg) dg->concave = concave;
  // Items 4–5: HIS = the steeper surface; the rule applies on a concave obstacle when the robot
  // slides toward the HIS, on a convex one when it slides toward the gentler surface (LIS).
  const int his = (s1.theta_rad > s2.theta_rad) ? 1 : 2;
  const bool holds = concave ? (slides_toward == his) : (slides_toward != his);
  if (holds) return set(RobotRise(s1, rs), RobotRise(s2, rs), DeltaRule::kOpposedRobot);
  return set(Rise(s1), Rise(s2), DeltaRule::kOpposedFallback);
}

}  // namespace internal
}  // namespace slipnav::slip
