// Four wheels on two surfaces: spec §7 (paper eqs 23–36).

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "delta_rules.h"
#include "model_internal.h"

namespace slipnav::slip {
namespace {

using internal::RobotState;

// Process variables of §4.2 for given δ: (a, c, e) = Q2·(cδ2, sδ2, 0), (b, d, f) = Q2·e_z,
// (g, i, k) = Q1·(cδ1, sδ1, 0), (h, j, l) = Q1·e_z. These equal the expanded eqs 25 and 28 (I1).
// (c1, s1) and (c2, s2) are the cosine and sine of δ1 and δ2.
void FillProcess(const Eigen::Matrix3d& Q1, const Eigen::Matrix3d& Q2, double c1, double s1, double c2, double s2,
                 ProcessVariables* pv) {
  const Eigen::Vector3d t2 = c2 * Q2.col(0) + s2 * Q2.col(1);
  const Eigen::Vector3d t1 = c1 * Q1.col(0) + s1 * Q1.col(1);
  pv->a = t2.x(); pv->c = t2.y(); pv->e = t2.z();
  pv->b = Q2(0, 2); pv->d = Q2(1, 2); pv->f = Q2(2, 2);
  pv->g = t1.x(); pv->i = t1.y(); pv->k = t1.z();
  pv->h = Q1(0, 2); pv->j = Q1(1, 2); pv->l = Q1(2, 2);
}

// Coefficients r, s, t, v of eq 33 (eq 34, general weights of §7.5).
void FillQuadraticCoefficients(double p, double q, double m, double n, double o, double wx, double wy,
                               ProcessVariables* pv) {
  const double Aw = wx * pv->a + wy * pv->c, Bw = wx * pv->b + wy * pv->d;
  const double Gw = wx * pv->g + wy * pv->i, Hw = wx * pv->h + wy * pv->j;
  const double Mw = wx * m + wy * n;
  const double qop = q - o * p;
  const double e = pv->e, f = pv->f, k = pv->k, l = pv->l;
  pv->r = -q * k * Bw + f * qop * Gw + p * f * k * Mw;
  pv->s = -q * k * Aw + e * qop * Gw + p * e * k * Mw;
  pv->t = -q * l * Aw + e * qop * Hw + p * e * l * Mw;
  pv->v = -q * l * Bw + f * qop * Hw + p * f * l * Mw;
}

}  // namespace

void SlipEvaluator::EvaluateFourWheel(const SlipState& state, SlipResult* out) const {
  const RobotModel& robot = base_.robot;
  const SlipOptions& opt = base_.options;
  const double W = robot.weight_N;
  const double mu_s1 = base_.surfaces[0].mu_s, mu_s2 = base_.surfaces[1].mu_s;
  const RobotState rs = internal::MakeRobotState(robot, state.robot_attitude, state.arm, ArmTrig(state));

  // Diagnostics (§9.3) only when asked for: a planner reads the indices alone.
  FourWheelDiagnostics* dg = diagnostics_ ? &out->four_wheel.emplace() : nullptr;
  if (dg) {
    dg->W_c = rs.W_c;
    dg->cog_C = rs.cog_C;
    dg->ee_C = rs.ee_C;
  }
  const double Wx = rs.W_c.x(), Wy = rs.W_c.y(), Wz = rs.W_c.z();
  const double xg = rs.cog_C.x(), yg = rs.cog_C.y(), zg = rs.cog_C.z();
  const double xe = rs.ee_C.x(), ye = rs.ee_C.y(), ze = rs.ee_C.z();

  // eq 7: Qs = Rcᵀ·Rs, surface s → robot frame.
  const Eigen::Matrix3d Q1 = rs.R_WC.transpose() * cache_[0].R_WS;
  const Eigen::Matrix3d Q2 = rs.R_WC.transpose() * cache_[1].R_WS;

  // eqs 11–13: F5_c = F5·Qe·e_z, normal to the end-effector surface.
  const double F5 = state.ee_force_N;
  const Eigen::Vector3d F5_c = F5 * (base_.ee.surface == 2 ? Q2 : Q1).col(2);
  out->F5_N = F5;
  out->F5_C = F5_c;

  // eq 29–30: external load (m, n, o) = G_c + F5_c; m reconstructed as Wx + F5x (§7.3).
  const double m = opt.literal_signs ? Wx - F5_c.x() : Wx + F5_c.x();
  const double n = F5_c.y() - Wy;
  const double o = F5_c.z() - Wz;

  // §7.2: p and q from the moment about the contact line of the S1 pair.
  double p = 0.0, q = 0.0;
  const ContactCase cc = base_.contact_case;
  // Pair geometry for the mechanics model (wheels at c ± a·d in C).
  Eigen::Vector3d c_s1 = Eigen::Vector3d::Zero(), c_s2 = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitY();
  double half_s1 = 0.5 * robot.track_m, half_s2 = 0.5 * robot.track_m;
  if (cc == ContactCase::kFront || cc == ContactCase::kRear) {
    // §3.2 contact shifts: Δx = r_w·sin(φc − φs) with the pitch of the surface under the pair.
    const double dx2 = internal::ContactShift(robot, rs, cache_[1].sin_pitch, cache_[1].cos_pitch);
    const double dx1 = internal::ContactShift(robot, rs, cache_[0].sin_pitch, cache_[0].cos_pitch);
    if (dg) {
      dg->dx_s2_pair = dx2;
      dg->dx_s1_pair = dx1;
    }
    const bool front = cc == ContactCase::kFront;
    const double xA = front ? robot.x_front_m + dx2 : -robot.x_rear_m + dx2;  // S2 pair
    const double xB = front ? -robot.x_rear_m + dx1 : robot.x_front_m + dx1;  // S1 pair
    p = xA - xB;
    c_s2.x() = xA;
    c_s1.x() = xB;
    // Generic form of eq 30 (front: p = x_t − Δx_r + Δx_f).
    q = (xe - xB) * F5_c.z() - ze * F5_c.x() - (xg - xB) * Wz - zg * Wx;
  } else {
    const double half = 0.5 * robot.track_m;
    const bool right = cc == ContactCase::kRight;
    const double yA = right ? -half : half;  // S2 pair
    const double yB = right ? half : -half;  // S1 pair
    p = yA - yB;  // eq 36: p = −y_t for the right pair on S2 (§7.3)
    axis = Eigen::Vector3d::UnitX();
    c_s2 = {0.5 * (robot.x_front_m - robot.x_rear_m), yA, 0.0};
    c_s1 = {0.5 * (robot.x_front_m - robot.x_rear_m), yB, 0.0};
    half_s1 = half_s2 = 0.5 * robot.wheelbase_m();
    q = (ye - yB) * F5_c.z() - ze * F5_c.y() - (yg - yB) * Wz + zg * Wy;
  }
  if (dg) {
    dg->p = p; dg->q = q; dg->m = m; dg->n = n; dg->o = o;
  }

  // The mechanics model takes δ from the static balance instead (mechanics.cc); it needs the loads
  // first (and is not told the printed signs: it uses the load as mechanics gives it).
  const bool mechanics = opt.delta_model == DeltaModel::kMechanics && !opt.delta_override_rad;

  // Step 2: δ1, δ2 from the rules (§6) or the override (§6.4).
  double delta1 = 0.0, delta2 = 0.0, c1 = 1.0, s1 = 0.0, c2 = 1.0, s2 = 0.0;
  if (opt.delta_override_rad) {
    delta1 = Wrap((*opt.delta_override_rad)[0]);
    delta2 = Wrap((*opt.delta_override_rad)[1]);
    c1 = std::cos(delta1); s1 = std::sin(delta1);
    c2 = std::cos(delta2); s2 = std::sin(delta2);
    out->delta_rule = DeltaRule::kOverride;
  } else if (!mechanics) {
    const internal::DeltaChoice ch = internal::SelectDeltas(cache_, state.robot_attitude, rs, cc, opt,
                                                            dg ? &dg->delta.emplace() : nullptr);
    delta1 = ch.delta1;
    delta2 = ch.delta2;
    c1 = ch.c1; s1 = ch.s1; c2 = ch.c2; s2 = ch.s2;
    out->delta_rule = ch.rule;
  }
  if (mechanics) {
    out->delta_rule = DeltaRule::kMechanics;
  } else {
    out->delta1_rad = delta1;
    out->delta2_rad = delta2;
  }

  // Step 3: loads (§7.4, eqs 31–32 numerators). A zero lever arm p (a wheel radius comparable to
  // the wheelbase) leaves the loads undefined: reported as degenerate (policy of this library).
  if (!(std::abs(p) > 1e-9 * std::max(robot.wheelbase_m(), robot.track_m))) {
    out->status = SlipStatus::kDegenerate;
    return;
  }
  const double L2 = -q / p;
  const double L1 = (q - o * p) / p;
  if (dg) {
    dg->load_z_s2 = L2;
    dg->load_z_s1 = L1;
  }
  if (L2 <= 1e-9 * W || L1 <= 1e-9 * W) {
    if (dg) {
      dg->lift_s2_pair = L2 <= 1e-9 * W;
      dg->lift_s1_pair = L1 <= 1e-9 * W;
    }
    out->status = SlipStatus::kLiftOff;
    return;
  }
  if (mechanics) {
    const Eigen::Vector3d G_C(Wx, -Wy, -Wz);  // gravity in C (I2)
    FourWheelSetup setup{rs, Q1, Q2, G_C + F5_c, rs.cog_C.cross(G_C) + rs.ee_C.cross(F5_c), L1, L2,
                         c_s1, c_s2, axis, half_s1, half_s2, dg};
    EvaluateFourWheelMechanics(setup, out);
    return;
  }

  // §7.5: weights of the combined x/y equation; the paper adds them (sum).
  double wx = 1.0, wy = 1.0;
  if (opt.combine == CombineMode::kLoad) {
    const double mn = std::hypot(m, n);
    if (mn > 1e-12 * W) { wx = m / mn; wy = n / mn; }
  }
  ProcessVariables pv;
  FillProcess(Q1, Q2, c1, s1, c2, s2, &pv);
  FillQuadraticCoefficients(p, q, m, n, o, wx, wy, &pv);
  QuadraticDiagnostics qd;
  // Hands the process variables and the quadratic to the diagnostics, at every exit from here on.
  auto record = [&](const ProcessVariables& reported) {
    if (!dg) return;
    dg->combine_weights = std::array<double, 2>{wx, wy};
    dg->process = reported;
    dg->quadratic = qd;
  };

  // §7.6, eq 35: A·μ2² + B·μ2 + C = 0 after μ1 = κ·μ2 (eq 14), multiplied by μs2.
  qd.A = pv.s * mu_s1;
  qd.B = pv.r * mu_s1 + pv.t * mu_s2;
  qd.C = pv.v * mu_s2;
  const double scale = std::max({std::abs(qd.A), std::abs(qd.B), std::abs(qd.C)});
  const double ref = W * std::abs(p) * std::max({mu_s1, mu_s2, 1.0});
  if (scale <= 1e-13 * ref) {  // numerics 1
    qd.kind = QuadraticDiagnostics::Kind::kDegenerate;
    out->status = SlipStatus::kDegenerate;
    record(pv);
    return;
  }
  const double a_ = qd.A / scale, b_ = qd.B / scale, c_ = qd.C / scale;
  if (std::abs(a_) <= 1e-12) {  // numerics 2: linear
    if (std::abs(b_) <= 1e-12) {
      qd.kind = QuadraticDiagnostics::Kind::kDegenerate;
      out->status = SlipStatus::kDegenerate;
      record(pv);
      return;
    }
    qd.kind = QuadraticDiagnostics::Kind::kLinear;
    qd.root_count = 1;
    qd.roots[0] = -c_ / b_;
  } else {  // numerics 3: cancellation-free roots
    double D = b_ * b_ - 4.0 * a_ * c_;
    if (D < -1e-12 * (b_ * b_ + std::abs(4.0 * a_ * c_))) {
      qd.kind = QuadraticDiagnostics::Kind::kComplex;
      out->status = SlipStatus::kNoRealRoot;
      record(pv);
      return;
    }
    if (D < 0.0) D = 0.0;
    const double sqrtD = std::sqrt(D);
    const double xi = (b_ == 0.0) ? -0.5 * sqrtD : -0.5 * (b_ + std::copysign(sqrtD, b_));
    qd.kind = QuadraticDiagnostics::Kind::kQuadratic;
    qd.root_count = 2;
    if (xi == 0.0) {
      qd.roots = {0.0, 0.0};
    } else {
      qd.roots = {c_ / xi, xi / a_};
    }
  }

  // Admissible roots: positive normal sums, μ2·e + f > 1e−12 and κ·μ2·k + l > 1e−12.
  const double kappa = mu_s1 / mu_s2;
  for (int r = 0; r < qd.root_count; ++r) {
    const double mu2 = qd.roots[r];
    if (mu2 * pv.e + pv.f > 1e-12 && kappa * mu2 * pv.k + pv.l > 1e-12)
      qd.admissible[qd.admissible_count++] = mu2;
  }
  if (qd.admissible_count == 0) {
    out->status = SlipStatus::kNoAdmissibleRoot;
    record(pv);
    return;
  }
  // Physical root: the smallest |μ2|; a tie within 1e−12 relative takes the larger root.
  double mu2 = qd.admissible[0];
  if (qd.admissible_count == 2) {
    const double r0 = qd.admissible[0], r1 = qd.admissible[1];
    const double m0 = std::abs(r0), m1 = std::abs(r1);
    if (std::abs(m0 - m1) <= 1e-12 * std::max(m0, m1)) {
      mu2 = std::max(r0, r1);
    } else {
      mu2 = (m0 < m1) ? r0 : r1;
    }
  }
  if (std::abs(mu2) <= 1e-12) mu2 = 0.0;  // zero rule
  qd.chosen = mu2;

  // Friction reversal: (μ, δ) and (−μ, δ + π) are the same force.
  double fdelta1 = delta1, fdelta2 = delta2;
  bool reversed = false;
  if (mu2 < 0.0) {
    reversed = true;
    mu2 = -mu2;
    fdelta1 = Wrap(delta1 + kPi);
    fdelta2 = Wrap(delta2 + kPi);
  }
  const double mu1 = kappa * mu2;  // eq 14

  // §7.7 limit denominators with the final δ. δ + π turns both friction directions:
  // (a, c, e, g, i, k) change sign, and with them r and t (eq 34: linear in the friction terms).
  ProcessVariables fpv = pv;
  if (reversed) {
    fpv.a = -pv.a; fpv.c = -pv.c; fpv.e = -pv.e;
    fpv.g = -pv.g; fpv.i = -pv.i; fpv.k = -pv.k;
    fpv.r = -pv.r; fpv.t = -pv.t;
  }
  const double den2 = mu_s2 * fpv.e + fpv.f;
  const double den1 = mu_s1 * fpv.k + fpv.l;
  if (dg) dg->limit_den = std::array<double, 2>{den1, den2};
  if (den2 <= 1e-12 || den1 <= 1e-12) {
    out->status = SlipStatus::kLimitInvalid;
    record(pv);  // a failure reports the rule δ's process variables
    return;
  }

  // Step 9: normal sums (eqs 31, 32), limit normals and indices (eq 17, 18).
  const double N2 = L2 / (mu2 * fpv.e + fpv.f);
  const double N1 = L1 / (mu1 * fpv.k + fpv.l);
  const double N2lim = L2 / den2;
  const double N1lim = L1 / den1;
  const double Is2_raw = (mu_s2 * N2lim - mu2 * N2) / (mu_s2 * N2lim);
  const double Is1_raw = (mu_s1 * N1lim - mu1 * N1) / (mu_s1 * N1lim);

  // Values that overflowed (e.g. a weight near the double range) are not reported (policy):
  // x·0 is 0 for every finite x and NaN otherwise.
  if ((N1 * 0.0 + N2 * 0.0 + N1lim * 0.0 + N2lim * 0.0 + Is1_raw * 0.0 + Is2_raw * 0.0 + mu2 * 0.0) != 0.0) {
    out->status = SlipStatus::kDegenerate;
    record(pv);
    return;
  }
  const double Is1 = std::clamp(Is1_raw, 0.0, 1.0);
  const double Is2 = std::clamp(Is2_raw, 0.0, 1.0);
  out->status = SlipStatus::kOk;
  out->friction_reversed = reversed;
  out->beyond_limit = Is1_raw < 0.0 || Is2_raw < 0.0;
  out->delta1_rad = fdelta1;
  out->delta2_rad = fdelta2;
  out->mu1 = mu1; out->mu2 = mu2;
  out->N_s1 = N1; out->N_s2 = N2;
  out->N_s1_lim = N1lim; out->N_s2_lim = N2lim;
  out->Is1_raw = Is1_raw; out->Is2_raw = Is2_raw;
  out->Is1 = Is1; out->Is2 = Is2;
  out->Isg = std::min(Is1, Is2);
  if (dg) {
    record(fpv);  // the record reports the process variables of the final δ
    // §7.8 residuals of the four separate equations of eq 29.
    dg->residuals = std::array<double, 4>{
        N2 * (mu2 * fpv.a + fpv.b) + N1 * (mu1 * fpv.g + fpv.h) + m,
        N2 * (mu2 * fpv.c + fpv.d) + N1 * (mu1 * fpv.i + fpv.j) + n,
        N2 * (mu2 * fpv.e + fpv.f) + N1 * (mu1 * fpv.k + fpv.l) + o,
        p * N2 * (mu2 * fpv.e + fpv.f) + q};
  }
}

}  // namespace slipnav::slip
