// The mechanics model of the four-wheel cases (DeltaModel::kMechanics; docs/mechanics-model.md):
// δ1, δ2 and the pair loads from the full static balance, closed by the smallest common fraction
// ρ of the two surfaces' friction cones, in place of the paper's rules (slip-model.md §6, H3) and x + y sum
// (§7.5, H4).
//
// Robot frame C throughout. The pair resultants F1, F2 balance the external load E (gravity and
// F5): F1 + F2 = −E. The moment about the S1 pair's contact line (the paper's eq 29, 4th row)
// fixes F2·Zc = L2 and with it F1·Zc = L1 (§7.4), so F2 = (x, y, L2) with x, y free. With
//     r_s(F) = |F − (n_s·F) n_s| / (μs_s · n_s·F)      (the fraction of cone s that F uses)
// the model solves  min over (x, y) of max(r1(F1), r2(F2))  (M1 in the doc). Each r_s has convex
// sublevel sets on the plane, so every local minimum is the global one; at it r1 = r2 = ρ* and
// ∇r1 ∥ −∇r2 (M3), which Newton's method solves from a start between the two minimisers. The two
// moment equations the pair resultants leave open are then met wheel by wheel by the least-norm
// split of each pair (M4); a wheel that would have to pull makes the state a lift-off.

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "model_internal.h"
#include "tolerances.h"

namespace slipnav::slip {
namespace {

struct Ratio {
  double r{std::numeric_limits<double>::infinity()};
  Eigen::Vector3d g{Eigen::Vector3d::Zero()};  // ∂r/∂F
  Eigen::Matrix3d H{Eigen::Matrix3d::Zero()};  // ∂²r/∂F²
  bool ok{false};                              // n·F > 0
  bool smooth{false};                          // |F_t| > 0: g and H defined
};

// r = t / (μ a) with a = n·F, T = F − a n, t = |T|; derivatives from ∇t = T/t,
// ∇²t = (P − T Tᵀ/t²)/t (P = I − n nᵀ).
Ratio EvalRatio(const Eigen::Vector3d& F, const Eigen::Vector3d& n, double mu, bool derivatives) {
  Ratio out;
  const double a = n.dot(F);
  if (!(a > 0.0)) return out;
  const Eigen::Vector3d T = F - a * n;
  const double t = T.norm();
  out.ok = true;
  out.r = t / (mu * a);
  if (!derivatives || !(t > 1e-300)) return out;
  out.smooth = true;
  const Eigen::Vector3d dt = T / t;
  const double ma = mu * a;
  out.g = dt / ma - (t / (ma * a)) * n;
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
  const Eigen::Matrix3d d2t = (P - dt * dt.transpose()) / t;
  out.H = d2t / ma - (dt * n.transpose() + n * dt.transpose()) / (ma * a) + (2.0 * t / (ma * a * a)) * (n * n.transpose());
  return out;
}

// The problem in x = (F2x, F2y).
struct PairProblem {
  Eigen::Vector3d n1, n2, E;
  double L1, L2, mu1, mu2;
  Eigen::Vector3d F2(const Eigen::Vector2d& x) const { return {x.x(), x.y(), L2}; }
  Eigen::Vector3d F1(const Eigen::Vector2d& x) const { return -E - F2(x); }
  double R1(const Eigen::Vector2d& x) const { return EvalRatio(F1(x), n1, mu1, false).r; }
  double R2(const Eigen::Vector2d& x) const { return EvalRatio(F2(x), n2, mu2, false).r; }
  double Max(const Eigen::Vector2d& x) const { return std::max(R1(x), R2(x)); }
};

// Newton's method on G(x) = (r1 − r2, ∇r1 × ∇r2) = 0 (M3), damped so that the residual falls.
// Returns false if it does not converge to a point with antiparallel gradients.
bool Newton(const PairProblem& P, Eigen::Vector2d* x, int* iterations) {
  auto residual = [&](const Eigen::Vector2d& y, Eigen::Vector2d* G, Eigen::Matrix2d* J, bool* ok) {
    const Ratio q1 = EvalRatio(P.F1(y), P.n1, P.mu1, true), q2 = EvalRatio(P.F2(y), P.n2, P.mu2, true);
    *ok = q1.ok && q2.ok && q1.smooth && q2.smooth;
    if (!*ok) return;
    const Eigen::Vector2d g1 = -q1.g.head<2>(), g2 = q2.g.head<2>();  // ∂F1/∂x = −I, ∂F2/∂x = I
    const Eigen::Matrix2d H1 = q1.H.topLeftCorner<2, 2>(), H2 = q2.H.topLeftCorner<2, 2>();
    // Scale the cross product by the gradients' sizes: the sine of the angle between them.
    const double s = g1.norm() * g2.norm();
    Eigen::Matrix2d R;
    R << 0.0, 1.0, -1.0, 0.0;
    (*G)(0) = q1.r - q2.r;
    (*G)(1) = g1.dot(R * g2) / s;
    if (J) {
      J->row(0) = (g1 - g2).transpose();
      J->row(1) = ((R * g2).transpose() * H1 + g1.transpose() * R * H2) / s;  // s held fixed: same root
    }
    *ok = *ok && g1.dot(g2) < 0.0;  // antiparallel near the solution; parallel is the wrong branch
  };
  Eigen::Vector2d G;
  Eigen::Matrix2d J;
  bool ok = false;
  residual(*x, &G, &J, &ok);
  for (int it = 0; it < 30; ++it) {
    if (!ok) return false;
    const double scale = 1.0 + std::abs(P.R2(*x));
    if (std::abs(G(0)) <= 1e-14 * scale && std::abs(G(1)) <= 1e-12) {
      *iterations = it;
      return true;
    }
    const double det = J.determinant();
    if (!(std::abs(det) > 0.0) || !std::isfinite(det)) return false;
    const Eigen::Vector2d step = -Eigen::Vector2d(J(1, 1) * G(0) - J(0, 1) * G(1), J(0, 0) * G(1) - J(1, 0) * G(0)) / det;
    double lambda = 1.0;
    bool accepted = false;
    for (int k = 0; k < 30; ++k, lambda *= 0.5) {
      const Eigen::Vector2d y = *x + lambda * step;
      Eigen::Vector2d Gy;
      Eigen::Matrix2d Jy;
      bool oky = false;
      residual(y, &Gy, &Jy, &oky);
      if (oky && Gy.cwiseAbs().maxCoeff() < G.cwiseAbs().maxCoeff() * (1.0 - 1e-4 * lambda)) {
        *x = y;
        G = Gy;
        J = Jy;
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      // No decrease: accept a converged point, refuse anything else.
      const double sc = 1.0 + std::abs(P.R2(*x));
      if (std::abs(G(0)) <= 1e-11 * sc && std::abs(G(1)) <= 1e-9) {
        *iterations = it + 1;
        return true;
      }
      return false;
    }
  }
  return false;
}

// Golden-section search of a unimodal function on [lo, hi].
template <class F>
double Golden(F f, double lo, double hi, int steps) {
  constexpr double g = 0.6180339887498949;
  double a = lo, b = hi, c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  for (int i = 0; i < steps; ++i) {
    if (fc < fd) {
      b = d; d = c; fd = fc; c = b - g * (b - a); fc = f(c);
    } else {
      a = c; c = d; fc = fd; d = a + g * (b - a); fd = f(d);
    }
  }
  return 0.5 * (a + b);
}

// The safe, slow way to the same minimum: max(r1, r2) is quasiconvex, so along every ray from x2*
// it is unimodal, and the best value per ray direction is unimodal near the optimum's direction.
Eigen::Vector2d Fallback(const PairProblem& P, const Eigen::Vector2d& x1s, const Eigen::Vector2d& x2s) {
  const Eigen::Vector2d d = x1s - x2s;
  const double len = d.norm(), phi0 = std::atan2(d.y(), d.x());
  auto along = [&](double phi, double* t_best) {
    const Eigen::Vector2d u(std::cos(phi), std::sin(phi));
    const double t = Golden([&](double s) { return P.Max(x2s + s * u); }, 0.0, 4.0 * len, 80);
    if (t_best) *t_best = t;
    return P.Max(x2s + t * u);
  };
  const double phi = Golden([&](double f) { return along(f, nullptr); }, phi0 - 0.5 * kPi, phi0 + 0.5 * kPi, 80);
  double t = 0.0;
  along(phi, &t);
  return x2s + t * Eigen::Vector2d(std::cos(phi), std::sin(phi));
}

// The closure (M1–M3): the point x of the pair-resultant plane where the larger of the two cone
// fractions is smallest — a bisection to the r1 = r2 line, then Newton, then the derivative-free
// fallback where Newton does not converge. `iterations` is Newton's count, −1 for the fallback.
Eigen::Vector2d SolveClosure(const PairProblem& P, double W, const Eigen::Vector3d& E_C, int* iterations) {
  // Where each cone alone would need no friction (r_s = 0): F_s along n_s.
  const Eigen::Vector2d x2s = (P.L2 / P.n2.z() * P.n2).head<2>();
  const Eigen::Vector2d x1s = (-E_C - P.L1 / P.n1.z() * P.n1).head<2>();
  Eigen::Vector2d x = x2s;
  *iterations = 0;
  const double gap = (x1s - x2s).norm();
  if (!(gap > 1e-12 * W)) return x;
  // Start where r1 = r2 on the segment between the two minimisers (r1 − r2 rises along it).
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 24; ++k) {
    const double mid = 0.5 * (lo + hi);
    const Eigen::Vector2d y = x1s + mid * (x2s - x1s);
    (P.R1(y) < P.R2(y) ? lo : hi) = mid;
  }
  x = x1s + 0.5 * (lo + hi) * (x2s - x1s);
  if (!Newton(P, &x, iterations)) {
    x = Fallback(P, x1s, x2s);
    *iterations = -1;
    int polish = 0;
    Eigen::Vector2d y = x;
    if (Newton(P, &y, &polish) && P.Max(y) <= P.Max(x)) x = y;
  }
  return x;
}

// A pair resultant in its surface's frame: δ, μ and the normal sum (eq 5 summed over the pair).
void InSurface(const Eigen::Matrix3d& Q, const Eigen::Vector3d& F, double* delta, double* mu, double* N) {
  const Eigen::Vector3d f = Q.transpose() * F;
  *N = f.z();
  const double ft = std::hypot(f.x(), f.y());
  *mu = ft / f.z();
  *delta = ft > 0.0 ? std::atan2(f.y(), f.x()) : 0.0;  // no friction: any δ; reported as 0
}

// The pairs' wheels (FL/FR or the S2 pair first) at c ± a·d, and the moment of the load about Oc.
struct PairGeometry {
  Eigen::Vector3d M_ext_C, c1, c2, d;
  double a1, a2;
};

// Wheel by wheel (M4): the pair resultants leave the moment components normal to the pair axis d
// open; each pair's two wheels carry F_s/2 ± g_s, and (g1, g2) is the least-norm pair that closes
// them (equal, isotropic compliance of the wheels): 2·a1·d × g1 + 2·a2·d × g2 = u⊥ with g ⊥ d
// gives g_s = a_s·(u⊥ × d) / (2·(a1² + a2²)). The remaining force and moment are the residuals.
struct WheelForces {
  std::array<Eigen::Vector3d, 4> force;
  std::array<double, 4> normal{};
  Eigen::Vector3d residual_force, residual_moment;
};

WheelForces SplitOverWheels(const PairGeometry& G, const PairProblem& P, const Eigen::Vector3d& E_C,
                            const Eigen::Vector3d& F1, const Eigen::Vector3d& F2) {
  const Eigen::Vector3d u = -(G.M_ext_C + G.c1.cross(F1) + G.c2.cross(F2));
  const Eigen::Vector3d u_perp = u - u.dot(G.d) * G.d;
  const Eigen::Vector3d w = u_perp.cross(G.d) / (2.0 * (G.a1 * G.a1 + G.a2 * G.a2));
  const Eigen::Vector3d g1 = G.a1 * w, g2 = G.a2 * w;
  WheelForces wf;
  wf.force = {0.5 * F2 + g2, 0.5 * F2 - g2, 0.5 * F1 + g1, 0.5 * F1 - g1};
  const std::array<Eigen::Vector3d, 4> p_w = {G.c2 + G.a2 * G.d, G.c2 - G.a2 * G.d, G.c1 + G.a1 * G.d,
                                              G.c1 - G.a1 * G.d};
  wf.residual_force = E_C;
  wf.residual_moment = G.M_ext_C;
  for (int k = 0; k < 4; ++k) {
    wf.residual_force += wf.force[k];
    wf.residual_moment += p_w[k].cross(wf.force[k]);
    wf.normal[k] = (k < 2 ? P.n2 : P.n1).dot(wf.force[k]);
  }
  return wf;
}

// The mechanics model's diagnostics: the fractions of the cones, the pair and wheel forces, the
// residuals of the six equations and the solver's iterations.
void RecordMechanics(const PairProblem& P, const Eigen::Vector3d& F1, const Eigen::Vector3d& F2, double mu1, double mu2,
                     const WheelForces& wf, int iterations, MechanicsDiagnostics* md) {
  const double mu_s1 = P.mu1, mu_s2 = P.mu2;
  md->rho = std::max(mu1 / mu_s1, mu2 / mu_s2);
  md->rho_surface = {mu1 / mu_s1, mu2 / mu_s2};
  md->F_s1_C = F1;
  md->F_s2_C = F2;
  md->wheel_force_C = wf.force;
  md->wheel_normal_N = wf.normal;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d& n = k < 2 ? P.n2 : P.n1;
    md->wheel_fraction[k] = EvalRatio(wf.force[k], n, k < 2 ? mu_s2 : mu_s1, false).r;
  }
  const Eigen::Vector3d& force = wf.residual_force;
  const Eigen::Vector3d& moment = wf.residual_moment;
  md->residuals = {force.x(), force.y(), force.z(), moment.x(), moment.y(), moment.z()};
  md->iterations = iterations;
}

}  // namespace

void SlipEvaluator::EvaluateFourWheelMechanics(const FourWheelSetup& S, SlipResult* out) const {
  const double W = base_.robot.weight_N;
  const double mu_s1 = base_.surfaces[0].mu_s, mu_s2 = base_.surfaces[1].mu_s;
  PairProblem P{S.Q1.col(2), S.Q2.col(2), S.E_C, S.L1, S.L2, mu_s1, mu_s2};
  if (!(P.n1.z() > tol::kMinNormalZ) || !(P.n2.z() > tol::kMinNormalZ)) {  // a surface at 90° or more to the robot's plane
    out->status = SlipStatus::kDegenerate;
    return;
  }
  int iterations = 0;
  const Eigen::Vector2d x = SolveClosure(P, W, S.E_C, &iterations);
  const Eigen::Vector3d F2 = P.F2(x), F1 = P.F1(x);
  double delta1, mu1, N1, delta2, mu2, N2;
  InSurface(S.Q1, F1, &delta1, &mu1, &N1);
  InSurface(S.Q2, F2, &delta2, &mu2, &N2);
  if (!(N1 > tol::kLiftOffLoad * W) || !(N2 > tol::kLiftOffLoad * W) || !std::isfinite(mu1) || !std::isfinite(mu2)) {
    out->status = SlipStatus::kDegenerate;
    return;
  }
  const WheelForces wf = SplitOverWheels({S.M_ext_C, S.c1, S.c2, S.d, S.a1, S.a2}, P, S.E_C, F1, F2);
  const Eigen::Vector3d& force = wf.residual_force;
  const Eigen::Vector3d& moment = wf.residual_moment;
  const std::array<double, 4>& normal = wf.normal;
  const double res_scale = W * std::max(base_.robot.wheelbase_m(), base_.robot.track_m);
  const bool balanced = force.norm() <= tol::kBalanced * W && moment.norm() <= tol::kBalanced * res_scale;

  FourWheelDiagnostics* dg = S.dg;
  if (dg) RecordMechanics(P, F1, F2, mu1, mu2, wf, iterations, &dg->mechanics.emplace());
  out->delta_rule = DeltaRule::kMechanics;
  out->delta1_rad = Wrap(delta1);
  out->delta2_rad = Wrap(delta2);
  // A wheel would have to pull to carry its pair's share of the open moments: it lifts.
  const bool lift2 = normal[0] <= tol::kLiftOffLoad * W || normal[1] <= tol::kLiftOffLoad * W;
  const bool lift1 = normal[2] <= tol::kLiftOffLoad * W || normal[3] <= tol::kLiftOffLoad * W;
  if (!balanced || lift1 || lift2) {
    if (dg) {
      dg->lift_s1_pair = lift1;
      dg->lift_s2_pair = lift2;
    }
    out->status = balanced ? SlipStatus::kLiftOff : SlipStatus::kDegenerate;
    return;
  }

  // The paper's index (eq 17) of this solution: N^lim recomputed with μ = μs along the same δ.
  const Eigen::Vector3d t1 = S.Q1 * Eigen::Vector3d(std::cos(delta1), std::sin(delta1), 0.0);
  const Eigen::Vector3d t2 = S.Q2 * Eigen::Vector3d(std::cos(delta2), std::sin(delta2), 0.0);
  const double e = t2.z(), f = S.Q2(2, 2), k = t1.z(), l = S.Q1(2, 2);
  const double den2 = mu_s2 * e + f, den1 = mu_s1 * k + l;
  if (dg) dg->limit_den = std::array<double, 2>{den1, den2};
  if (den2 <= tol::kMinDenominator || den1 <= tol::kMinDenominator) {
    out->status = SlipStatus::kLimitInvalid;
    return;
  }
  const double N2lim = S.L2 / den2, N1lim = S.L1 / den1;
  const double Is2_raw = (mu_s2 * N2lim - mu2 * N2) / (mu_s2 * N2lim);
  const double Is1_raw = (mu_s1 * N1lim - mu1 * N1) / (mu_s1 * N1lim);
  if (!std::isfinite(Is1_raw) || !std::isfinite(Is2_raw)) {
    out->status = SlipStatus::kDegenerate;
    return;
  }
  if (dg) {
    // The paper's four residuals with the pair resultants: zero by construction.
    const Eigen::Vector3d sum = F1 + F2 + S.E_C;
    dg->residuals = std::array<double, 4>{sum.x(), sum.y(), sum.z(), 0.0};
  }
  out->status = SlipStatus::kOk;
  out->friction_reversed = false;
  out->beyond_limit = Is1_raw < 0.0 || Is2_raw < 0.0;
  out->mu1 = mu1;
  out->mu2 = mu2;
  out->N_s1 = N1;
  out->N_s2 = N2;
  out->N_s1_lim = N1lim;
  out->N_s2_lim = N2lim;
  out->Is1_raw = Is1_raw;
  out->Is2_raw = Is2_raw;
  out->Is1 = std::clamp(Is1_raw, 0.0, 1.0);
  out->Is2 = std::clamp(Is2_raw, 0.0, 1.0);
  out->Isg = std::min(*out->Is1, *out->Is2);
}

}  // namespace slipnav::slip
