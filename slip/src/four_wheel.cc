// Four wheels on two surfaces: slip-model.md §7 (paper eqs 23–36).

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include <Eigen/Geometry>

#include "delta_rules.h"
#include "model_internal.h"
#include "tolerances.h"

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


// The external load and the moment about the S1 pair's contact line (§7.1, §7.2, eqs 29–30, 36),
// with the pair geometry the mechanics model needs (wheels at c ± half·axis in C).
struct Loads {
  Eigen::Matrix3d Q1, Q2;  // surface → C (eq 7)
  Eigen::Vector3d F5_c;    // the end-effector force in C (eqs 11–13)
  double m{}, n{}, o{}, p{}, q{};
  Eigen::Vector3d c_s1{Eigen::Vector3d::Zero()}, c_s2{Eigen::Vector3d::Zero()}, axis{Eigen::Vector3d::UnitY()};
  double half_s1{}, half_s2{};
};

Loads ComputeLoads(const SlipInput& base, const std::array<SlipEvaluator::SurfaceCache, 2>& cache,
                   const RobotState& rs, double F5, FourWheelDiagnostics* dg) {
  const RobotModel& robot = base.robot;
  const double Wx = rs.W_c.x(), Wy = rs.W_c.y(), Wz = rs.W_c.z();
  const double xg = rs.cog_C.x(), yg = rs.cog_C.y(), zg = rs.cog_C.z();
  const double xe = rs.ee_C.x(), ye = rs.ee_C.y(), ze = rs.ee_C.z();
  Loads L;
  // eq 7: Qs = Rcᵀ·Rs, surface s → robot frame.
  L.Q1 = rs.R_WC.transpose() * cache[0].R_WS;
  L.Q2 = rs.R_WC.transpose() * cache[1].R_WS;
  // eqs 11–13: F5_c = F5·Qe·e_z, normal to the end-effector surface.
  L.F5_c = F5 * (base.ee.surface == 2 ? L.Q2 : L.Q1).col(2);
  // eq 29–30: external load (m, n, o) = G_c + F5_c; m reconstructed as Wx + F5x (§7.3).
  L.m = base.options.literal_signs ? Wx - L.F5_c.x() : Wx + L.F5_c.x();
  L.n = L.F5_c.y() - Wy;
  L.o = L.F5_c.z() - Wz;
  L.half_s1 = L.half_s2 = 0.5 * robot.track_m;
  const ContactCase cc = base.contact_case;
  if (cc == ContactCase::kFront || cc == ContactCase::kRear) {
    // §3.2 contact shifts: Δx = r_w·sin(φc − φs) with the pitch of the surface under the pair.
    const double dx2 = internal::ContactShift(robot, rs, cache[1].sin_pitch, cache[1].cos_pitch);
    const double dx1 = internal::ContactShift(robot, rs, cache[0].sin_pitch, cache[0].cos_pitch);
    if (dg) {
      dg->dx_s2_pair = dx2;
      dg->dx_s1_pair = dx1;
    }
    const bool front = cc == ContactCase::kFront;
    const double xA = front ? robot.x_front_m + dx2 : -robot.x_rear_m + dx2;  // S2 pair
    const double xB = front ? -robot.x_rear_m + dx1 : robot.x_front_m + dx1;  // S1 pair
    L.p = xA - xB;
    L.c_s2.x() = xA;
    L.c_s1.x() = xB;
    // Generic form of eq 30 (front: p = x_t − Δx_r + Δx_f).
    L.q = (xe - xB) * L.F5_c.z() - ze * L.F5_c.x() - (xg - xB) * Wz - zg * Wx;
  } else {
    const double half = 0.5 * robot.track_m;
    const bool right = cc == ContactCase::kRight;
    const double yA = right ? -half : half;  // S2 pair
    const double yB = right ? half : -half;  // S1 pair
    L.p = yA - yB;  // eq 36: p = −y_t for the right pair on S2 (§7.3)
    L.axis = Eigen::Vector3d::UnitX();
    L.c_s2 = {0.5 * (robot.x_front_m - robot.x_rear_m), yA, 0.0};
    L.c_s1 = {0.5 * (robot.x_front_m - robot.x_rear_m), yB, 0.0};
    L.half_s1 = L.half_s2 = 0.5 * robot.wheelbase_m();
    L.q = (ye - yB) * L.F5_c.z() - ze * L.F5_c.y() - (yg - yB) * Wz + zg * Wy;
  }
  if (dg) {
    dg->p = L.p; dg->q = L.q; dg->m = L.m; dg->n = L.n; dg->o = L.o;
  }
  return L;
}

// §7.6, eq 35 and numerics 1–3: the real roots of A·μ2² + B·μ2 + C = 0 into *qd; kOk, or the
// failure (degenerate, no real root).
SlipStatus SolveQuadratic(const ProcessVariables& pv, double mu_s1, double mu_s2, double W, double p,
                          QuadraticDiagnostics* qd) {
  qd->A = pv.s * mu_s1;
  qd->B = pv.r * mu_s1 + pv.t * mu_s2;
  qd->C = pv.v * mu_s2;
  const double scale = std::max({std::abs(qd->A), std::abs(qd->B), std::abs(qd->C)});
  const double ref = W * std::abs(p) * std::max({mu_s1, mu_s2, 1.0});
  if (scale <= tol::kDegenerateQuadratic * ref) {  // numerics 1
    qd->kind = QuadraticDiagnostics::Kind::kDegenerate;
    return SlipStatus::kDegenerate;
  }
  const double a_ = qd->A / scale, b_ = qd->B / scale, c_ = qd->C / scale;
  if (std::abs(a_) <= tol::kNormalisedZero) {  // numerics 2: linear
    if (std::abs(b_) <= tol::kNormalisedZero) {
      qd->kind = QuadraticDiagnostics::Kind::kDegenerate;
      return SlipStatus::kDegenerate;
    }
    qd->kind = QuadraticDiagnostics::Kind::kLinear;
    qd->root_count = 1;
    qd->roots[0] = -c_ / b_;
    return SlipStatus::kOk;
  }
  // numerics 3: cancellation-free roots
  double D = b_ * b_ - 4.0 * a_ * c_;
  if (D < -tol::kNormalisedZero * (b_ * b_ + std::abs(4.0 * a_ * c_))) {
    qd->kind = QuadraticDiagnostics::Kind::kComplex;
    return SlipStatus::kNoRealRoot;
  }
  if (D < 0.0) D = 0.0;
  const double sqrtD = std::sqrt(D);
  const double xi = (b_ == 0.0) ? -0.5 * sqrtD : -0.5 * (b_ + std::copysign(sqrtD, b_));
  qd->kind = QuadraticDiagnostics::Kind::kQuadratic;
  qd->root_count = 2;
  if (xi == 0.0) {
    qd->roots = {0.0, 0.0};
  } else {
    qd->roots = {c_ / xi, xi / a_};
  }
  return SlipStatus::kOk;
}

// §7.6: the admissible roots (positive normal sums) into *qd, and of them the physical one — the
// smallest |μ2|, a tie within kRootTie relative taking the larger root, then the zero rule.
// Empty when no root is admissible.
std::optional<double> ChoosePhysicalRoot(const ProcessVariables& pv, double kappa, QuadraticDiagnostics* qd) {
  for (int r = 0; r < qd->root_count; ++r) {
    const double mu2 = qd->roots[r];
    if (mu2 * pv.e + pv.f > tol::kMinDenominator && kappa * mu2 * pv.k + pv.l > tol::kMinDenominator)
      qd->admissible[qd->admissible_count++] = mu2;
  }
  if (qd->admissible_count == 0) return std::nullopt;
  double mu2 = qd->admissible[0];
  if (qd->admissible_count == 2) {
    const double r0 = qd->admissible[0], r1 = qd->admissible[1];
    const double m0 = std::abs(r0), m1 = std::abs(r1);
    if (std::abs(m0 - m1) <= tol::kRootTie * std::max(m0, m1)) {
      mu2 = std::max(r0, r1);
    } else {
      mu2 = (m0 < m1) ? r0 : r1;
    }
  }
  if (std::abs(mu2) <= tol::kZeroRoot) mu2 = 0.0;  // zero rule
  qd->chosen = mu2;
  return mu2;
}

// δ + π turns both friction directions: (a, c, e, g, i, k) change sign, and with them r and t
// (eq 34 is linear in the friction terms).
ProcessVariables Reversed(const ProcessVariables& pv) {
  ProcessVariables f = pv;
  f.a = -pv.a; f.c = -pv.c; f.e = -pv.e;
  f.g = -pv.g; f.i = -pv.i; f.k = -pv.k;
  f.r = -pv.r; f.t = -pv.t;
  return f;
}

// The friction directions of step 2 (§6, or the override of §6.4) and their cosines and sines.
struct Deltas {
  double delta1{0.0}, delta2{0.0}, c1{1.0}, s1{0.0}, c2{1.0}, s2{0.0};
};

// Steps 4–9 of §7.9 with δ from the rules or the override: the combined equation (§7.5), its
// physical root (§7.6), the reversal, the limit normals and the indices (§7.7).
void SolveWithRuleDeltas(const SlipInput& base, const Loads& L, double L1, double L2, const Deltas& dl,
                         FourWheelDiagnostics* dg, SlipResult* out) {
  const SlipOptions& opt = base.options;
  const double W = base.robot.weight_N;
  const double mu_s1 = base.surfaces[0].mu_s, mu_s2 = base.surfaces[1].mu_s;
  const double delta1 = dl.delta1, delta2 = dl.delta2;
  // §7.5: weights of the combined x/y equation; the paper adds them (sum).
  double wx = 1.0, wy = 1.0;
  if (opt.combine == CombineMode::kLoad) {
    const double mn = std::hypot(L.m, L.n);
    if (mn > tol::kZeroTangentialLoad * W) { wx = L.m / mn; wy = L.n / mn; }
  }
  ProcessVariables pv;
  FillProcess(L.Q1, L.Q2, dl.c1, dl.s1, dl.c2, dl.s2, &pv);
  FillQuadraticCoefficients(L.p, L.q, L.m, L.n, L.o, wx, wy, &pv);
  QuadraticDiagnostics qd;
  // Hands the process variables and the quadratic to the diagnostics, at every exit from here on.
  auto record = [&](const ProcessVariables& reported) {
    if (!dg) return;
    dg->combine_weights = std::array<double, 2>{wx, wy};
    dg->process = reported;
    dg->quadratic = qd;
  };
  // §7.6, eq 35: A·μ2² + B·μ2 + C = 0 after μ1 = κ·μ2 (eq 14), multiplied by μs2.
  const SlipStatus solved = SolveQuadratic(pv, mu_s1, mu_s2, W, L.p, &qd);
  const double kappa = mu_s1 / mu_s2;
  const std::optional<double> root = solved == SlipStatus::kOk ? ChoosePhysicalRoot(pv, kappa, &qd) : std::nullopt;
  if (!root) {
    out->status = solved == SlipStatus::kOk ? SlipStatus::kNoAdmissibleRoot : solved;
    record(pv);
    return;
  }
  // Friction reversal: (μ, δ) and (−μ, δ + π) are the same force.
  double mu2 = *root, fdelta1 = delta1, fdelta2 = delta2;
  const bool reversed = mu2 < 0.0;
  if (reversed) {
    mu2 = -mu2;
    fdelta1 = Wrap(delta1 + kPi);
    fdelta2 = Wrap(delta2 + kPi);
  }
  const double mu1 = kappa * mu2;  // eq 14
  // §7.7 limit denominators with the final δ.
  const ProcessVariables fpv = reversed ? Reversed(pv) : pv;
  const double den2 = mu_s2 * fpv.e + fpv.f;
  const double den1 = mu_s1 * fpv.k + fpv.l;
  if (dg) dg->limit_den = std::array<double, 2>{den1, den2};
  if (den2 <= tol::kMinDenominator || den1 <= tol::kMinDenominator) {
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
  // Values that overflowed (e.g. a weight near the double range) are not reported (policy).
  for (const double x : {N1, N2, N1lim, N2lim, Is1_raw, Is2_raw, mu2})
    if (!std::isfinite(x)) {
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
        N2 * (mu2 * fpv.a + fpv.b) + N1 * (mu1 * fpv.g + fpv.h) + L.m,
        N2 * (mu2 * fpv.c + fpv.d) + N1 * (mu1 * fpv.i + fpv.j) + L.n,
        N2 * (mu2 * fpv.e + fpv.f) + N1 * (mu1 * fpv.k + fpv.l) + L.o,
        L.p * N2 * (mu2 * fpv.e + fpv.f) + L.q};
  }
}

}  // namespace

void SlipEvaluator::EvaluateFourWheel(const SlipState& state, SlipResult* out) const {
  const RobotModel& robot = base_.robot;
  const SlipOptions& opt = base_.options;
  const double W = robot.weight_N;
  const RobotState rs = internal::MakeRobotState(robot, state.robot_attitude, state.arm, ArmTrig(state));
  // Diagnostics (§9.3) only when asked for: a planner reads the indices alone.
  FourWheelDiagnostics* dg = diagnostics_ ? &out->four_wheel.emplace() : nullptr;
  if (dg) {
    dg->W_c = rs.W_c;
    dg->cog_C = rs.cog_C;
    dg->ee_C = rs.ee_C;
  }
  const Loads L = ComputeLoads(base_, cache_, rs, state.ee_force_N, dg);
  out->F5_N = state.ee_force_N;
  out->F5_C = L.F5_c;
  // The mechanics model takes δ from the static balance instead (mechanics.cc); it needs the loads
  // first (and is not told the printed signs: it uses the load as mechanics gives it).
  const bool mechanics = opt.delta_model == DeltaModel::kMechanics && !opt.delta_override_rad;

  // Step 2: δ1, δ2 from the rules (§6) or the override (§6.4).
  Deltas dl;
  if (opt.delta_override_rad) {
    dl.delta1 = Wrap((*opt.delta_override_rad)[0]);
    dl.delta2 = Wrap((*opt.delta_override_rad)[1]);
    dl.c1 = std::cos(dl.delta1); dl.s1 = std::sin(dl.delta1);
    dl.c2 = std::cos(dl.delta2); dl.s2 = std::sin(dl.delta2);
    out->delta_rule = DeltaRule::kOverride;
  } else if (!mechanics) {
    const internal::DeltaChoice ch = internal::SelectDeltas(cache_, state.robot_attitude, rs, base_.contact_case, opt,
                                                            dg ? &dg->delta.emplace() : nullptr);
    dl = {ch.delta1, ch.delta2, ch.c1, ch.s1, ch.c2, ch.s2};
    out->delta_rule = ch.rule;
  }
  if (mechanics) {
    out->delta_rule = DeltaRule::kMechanics;
  } else {
    out->delta1_rad = dl.delta1;
    out->delta2_rad = dl.delta2;
  }

  // Step 3: loads (§7.4, eqs 31–32 numerators). A zero lever arm p (a wheel radius comparable to
  // the wheelbase) leaves the loads undefined: reported as degenerate (policy of this library).
  if (!(std::abs(L.p) > tol::kZeroLeverArm * std::max(robot.wheelbase_m(), robot.track_m))) {
    out->status = SlipStatus::kDegenerate;
    return;
  }
  const double L2 = -L.q / L.p;
  const double L1 = (L.q - L.o * L.p) / L.p;
  if (dg) {
    dg->load_z_s2 = L2;
    dg->load_z_s1 = L1;
  }
  if (L2 <= tol::kLiftOffLoad * W || L1 <= tol::kLiftOffLoad * W) {
    if (dg) {
      dg->lift_s2_pair = L2 <= tol::kLiftOffLoad * W;
      dg->lift_s1_pair = L1 <= tol::kLiftOffLoad * W;
    }
    out->status = SlipStatus::kLiftOff;
    return;
  }
  if (mechanics) {
    const Eigen::Vector3d G_C(rs.W_c.x(), -rs.W_c.y(), -rs.W_c.z());  // gravity in C (I2)
    FourWheelSetup setup{rs, L.Q1, L.Q2, G_C + L.F5_c, rs.cog_C.cross(G_C) + rs.ee_C.cross(L.F5_c), L1, L2,
                         L.c_s1, L.c_s2, L.axis, L.half_s1, L.half_s2, dg};
    EvaluateFourWheelMechanics(setup, out);
    return;
  }
  SolveWithRuleDeltas(base_, L, L1, L2, dl, dg, out);
}

}  // namespace slipnav::slip
