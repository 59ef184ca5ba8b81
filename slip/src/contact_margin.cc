// The general contact-set margin (contact_margin.h, docs/contact-margin.md G1–G5).
//
// Scaled problem: forces in units of |F_ext| (+ moments over a length), moments about the contacts'
// centroid. Unknowns x: three force components per frictional contact, one normal force per
// frictionless contact. Equilibrium A·x = b (6 rows) is eliminated once: x = x0 + Z·z (SVD).
// For a given ρ the feasibility of G1 is decided by the phase-I problem
//
//     minimise s over (z, s)   subject to   |T_i f_i| ≤ ρ·μs_i·(n_i·f_i + w_i·s)  (frictional)
//                                            n_i·f_i + w_i·s ≥ 0                    (frictionless)
//                                            n_i·f_i ≤ cap + s,   s ≥ −1                          (G3)
//
// (each contact's force shifted by w_i·s along its normal, w_i > 0; s* ≤ 0 iff G1 is feasible at
// ρ), solved by
// the log-barrier method (Boyd & Vandenberghe §11.3; barrier −log(u² − |v|²) for each cone,
// degree 2): Newton centring with a backtracking line search, t ← 50·t. Certificates: an iterate
// with s < 0 is a feasible point (its forces use less than ρ of every cone); a centred point with
// s − m/t > 0 proves s* > 0 (the barrier method's duality gap m/t). ρ* by the generalised
// Dinkelbach iteration: each optimal phase-I solution lowers ρ to the fraction its forces use.

#include "slipnav/slip/contact_margin.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>

#include "model_internal.h"
#include "tolerances.h"

namespace slipnav::slip {
namespace {

using Eigen::Vector3d;
// Small problems: at most kMaxContacts contacts, so every vector and matrix of the interior-point
// iteration lives on the stack (no allocation in the inner loop).
constexpr int kMaxContacts = 10;
constexpr int kMaxVars = 3 * kMaxContacts + 1;
// The polish takes as active the cones whose fraction is within this relative band of the largest.
constexpr double kPolishBand = 0.05;
// ... and as at its apex the cones whose force is at most this fraction of all the contacts'.
constexpr double kApexForce = 1e-5;
// The duality gap of the Dinkelbach steps before a polish.
constexpr double kLooseGap = 1e-5;
// Exact Dinkelbach steps after a failed polish before a slow iteration turns to bisection.
constexpr int kExactStepsBeforeBisection = 2;
// Below this fraction, bisection first tests ρ* against the tolerance.
constexpr double kSmallFraction = 1e-3;
// The barrier's first weight for a phase-I solve started from a previous step's point, near the
// boundary it left: the central path there, not the analytic centre (t = 1) [1].
constexpr double kWarmT0 = 2500.0;
using VectorXd = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxVars, 1>;
using MatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxVars, kMaxVars>;
using RowVec = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxVars>;
using Mat2X = Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, kMaxVars>;
using Mat3X = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxVars>;

struct Cone {          // a frictional contact: (u, v) = (ρμ(n·f + s), Bᵀf), affine in y = (z, s)
  int offset{};        // index of f in x
  Vector3d n;
  Eigen::Matrix<double, 3, 2> B;  // tangent basis
  double mu{};
};
struct Ray {           // a frictionless contact: a + s ≥ 0
  int offset{};
};
// Every contact's normal force is capped, a_i ≤ cap + s (G3): without a cap, contacts on surfaces
// that are not parallel can balance anything with unbounded internal forces in wide cones.


struct Linear {  // c(z) = row·z + c0 ≤ 0
  RowVec row;
  double c0{};
};

struct Problem {
  std::vector<Cone> cones;
  std::vector<Ray> rays;
  double cap{};  // normal-force cap (scaled units)
  VectorXd x0;   // a particular solution of A·x = b
  MatrixXd Z;    // null space of A (n × k)
  std::vector<Linear> linear;  // the polish's linear constraints in z (LinearConstraints)
  int k() const { return static_cast<int>(Z.cols()); }
  int degree() const { return 3 * static_cast<int>(cones.size()) + 2 * static_cast<int>(rays.size()) + 1; }
};

// Affine pieces per contact for the current ρ: u = Ju·y + u0, v = Jv·y + v0; rays ℓ = Jl·y + l0.
struct Affine {
  std::vector<RowVec> Ju;
  std::vector<double> u0;
  std::vector<Mat2X> Jv;
  std::vector<Eigen::Vector2d> v0;
  std::vector<RowVec> Jl;
  std::vector<double> l0;
};

// `w` weighs the shift s of each contact (cones first, then rays): the shift along contact i's
// normal is s·w_i (G3).
Affine MakeAffine(const Problem& P, double rho, const std::vector<double>& w) {
  const int k = P.k();
  Affine A;
  size_t wi = 0;
  for (const Cone& c : P.cones) {
    const auto Zi = P.Z.middleRows(c.offset, 3);
    const Vector3d f0 = P.x0.segment<3>(c.offset);
    RowVec ju(k + 1);
    ju.head(k) = rho * c.mu * (c.n.transpose() * Zi);
    ju(k) = rho * c.mu * w[wi++];
    A.Ju.push_back(ju);
    A.u0.push_back(rho * c.mu * c.n.dot(f0));
    Mat2X jv(2, k + 1);
    jv.leftCols(k) = c.B.transpose() * Zi;
    jv.col(k).setZero();
    A.Jv.push_back(jv);
    A.v0.push_back(c.B.transpose() * f0);
  }
  for (const Ray& r : P.rays) {
    RowVec jl(k + 1);
    jl.head(k) = P.Z.row(r.offset);
    jl(k) = w[wi++];
    A.Jl.push_back(jl);
    A.l0.push_back(P.x0(r.offset));
  }
  // The caps: cap − a_i + s ≥ 0.
  for (const Cone& c : P.cones) {
    RowVec jl(k + 1);
    jl.head(k) = -(c.n.transpose() * P.Z.middleRows(c.offset, 3));
    jl(k) = 1.0;
    A.Jl.push_back(jl);
    A.l0.push_back(P.cap - c.n.dot(P.x0.segment<3>(c.offset)));
  }
  for (const Ray& r : P.rays) {
    RowVec jl(k + 1);
    jl.head(k) = -P.Z.row(r.offset);
    jl(k) = 1.0;
    A.Jl.push_back(jl);
    A.l0.push_back(P.cap - P.x0(r.offset));
  }
  return A;
}

// Barrier value (∞ outside the interior), and optionally gradient and Hessian.
double Barrier(const Affine& A, const VectorXd& y, VectorXd* g, MatrixXd* H) {
  const int n = static_cast<int>(y.size());
  const double s = y(n - 1);
  if (!(s + 1.0 > 0.0)) return std::numeric_limits<double>::infinity();
  double phi = -std::log(s + 1.0);
  if (g) {
    g->setZero(n);
    H->setZero(n, n);
    (*g)(n - 1) = -1.0 / (s + 1.0);
    (*H)(n - 1, n - 1) = 1.0 / ((s + 1.0) * (s + 1.0));
  }
  for (size_t i = 0; i < A.Ju.size(); ++i) {
    const double u = A.Ju[i].dot(y) + A.u0[i];
    const Eigen::Vector2d v = A.Jv[i] * y + A.v0[i];
    const double D = u * u - v.squaredNorm();
    if (!(u > 0.0) || !(D > 0.0)) return std::numeric_limits<double>::infinity();
    phi -= std::log(D);
    if (!g) continue;
    // ψ = −log D: ∇ψ = −(2u, −2v)/D, ∇²ψ = diag(−2, 2, 2)/D + ∇D∇Dᵀ/D² (in (u, v)).
    Mat3X J(3, n);
    J.row(0) = A.Ju[i];
    J.bottomRows(2) = A.Jv[i];
    const Eigen::Vector3d dD(2.0 * u, -2.0 * v.x(), -2.0 * v.y());
    Eigen::Matrix3d h = (dD * dD.transpose()) / (D * D);
    h(0, 0) -= 2.0 / D;
    h(1, 1) += 2.0 / D;
    h(2, 2) += 2.0 / D;
    g->noalias() += J.transpose() * (-dD / D);
    H->noalias() += J.transpose() * h * J;
  }
  for (size_t i = 0; i < A.Jl.size(); ++i) {
    const double l = A.Jl[i].dot(y) + A.l0[i];
    if (!(l > 0.0)) return std::numeric_limits<double>::infinity();
    phi -= std::log(l);
    if (!g) continue;
    g->noalias() -= A.Jl[i].transpose() / l;
    H->noalias() += A.Jl[i].transpose() * A.Jl[i] / (l * l);
  }
  return phi;
}

enum class Verdict { kFeasible, kInfeasible, kBoundary };

struct PhaseOne {
  Verdict verdict{Verdict::kBoundary};
  VectorXd y;  // last iterate
  int steps{0};
};

// Solves the phase-I problem G3 at ρ from a start y (any z; s is raised until strictly inside).
// With stop_when_feasible, returns at the first iterate with s < 0; else runs to the duality gap
// `gap` (1e-10; looser before a polish).
PhaseOne Decide(const Problem& P, double rho, const std::vector<double>& w, VectorXd y, bool stop_when_feasible,
                double gap = 1e-10, double t0 = 1.0) {
  const int n = P.k() + 1;
  const Affine A = MakeAffine(P, rho, w);
  {
    double need = -1.0;  // s > −1, and every constraint strictly inside: s > −(value at s = 0)/(coefficient of s)
    for (size_t i = 0; i < A.Ju.size(); ++i) {
      const double u = A.Ju[i].head(n - 1).dot(y.head(n - 1)) + A.u0[i];
      const double v = (A.Jv[i] * y + A.v0[i]).norm();
      need = std::max(need, (v - u) / A.Ju[i](n - 1));
    }
    for (size_t i = 0; i < A.Jl.size(); ++i)
      need = std::max(need, -(A.Jl[i].head(n - 1).dot(y.head(n - 1)) + A.l0[i]) / A.Jl[i](n - 1));
    y(n - 1) = need + 0.1 + 0.1 * std::abs(need);
  }
  PhaseOne out;
  const double m = P.degree();
  VectorXd g(n), dy(n);
  MatrixXd H(n, n);
  for (double t = t0;; t *= 50.0) {
    for (int it = 0; it < 100; ++it) {  // centring
      if (stop_when_feasible && y(n - 1) < 0.0) {
        out.verdict = Verdict::kFeasible;
        out.y = y;
        return out;
      }
      const double phi = t * y(n - 1) + Barrier(A, y, &g, &H);
      g(n - 1) += t;
      dy = -H.ldlt().solve(g);
      const double lambda2 = -g.dot(dy);
      ++out.steps;
      if (!(lambda2 > 1e-14)) break;
      // Self-concordance: with λ < 1/4 the full Newton step stays inside and converges
      // quadratically (B&V §9.6), so it is taken as is; further out, backtracking (Armijo). Near the
      // optimum, φ's rounding (t·s is large) would defeat an Armijo test.
      double alpha = 1.0;
      bool moved = false;
      for (int ls = 0; ls < 60; ++ls, alpha *= 0.5) {
        const VectorXd trial = y + alpha * dy;
        const double f = t * trial(n - 1) + Barrier(A, trial, nullptr, nullptr);
        if (std::isfinite(f) && (lambda2 < 0.0625 || f <= phi - 0.01 * alpha * lambda2)) {
          y = trial;
          moved = true;
          break;
        }
      }
      if (!moved || lambda2 < 1e-8) break;
    }
    if (stop_when_feasible && y(n - 1) < 0.0) {
      out.verdict = Verdict::kFeasible;
      break;
    }
    if (y(n - 1) - 1.5 * m / t > 0.0) {  // the gap m/t bounds s − s* on the central path
      out.verdict = Verdict::kInfeasible;
      break;
    }
    if (m / t < gap) {  // optimal to within the gap
      out.verdict = y(n - 1) < 0.0 ? Verdict::kFeasible : Verdict::kBoundary;
      break;
    }
  }
  out.y = y;
  return out;
}

// Orthonormal tangent basis of a unit normal.
Eigen::Matrix<double, 3, 2> Tangents(const Vector3d& n) {
  const Vector3d a = std::abs(n.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  Eigen::Matrix<double, 3, 2> B;
  B.col(0) = n.cross(a).normalized();
  B.col(1) = n.cross(B.col(0));
  return B;
}

}  // namespace

std::string_view ToString(ContactMarginStatus s) {
  switch (s) {
    case ContactMarginStatus::kOk: return "ok";
    case ContactMarginStatus::kInvalidInput: return "invalid_input";
    case ContactMarginStatus::kNoEquilibrium: return "no_equilibrium";
  }
  return "?";
}

namespace {

// The input's problems, or an empty string: contact counts, finite and unit vectors, μs, options.
std::string InputProblem(const ContactMarginInput& in, const ContactMarginOptions& opt) {
  const auto finite = [](const Vector3d& v) { return v.allFinite(); };
  if (in.contacts.empty() || in.contacts.size() > static_cast<size_t>(kMaxContacts))
    return "contacts: need 1 to " + std::to_string(kMaxContacts) + ", got " + std::to_string(in.contacts.size());
  if (!finite(in.force_N) || !finite(in.moment_Nm)) return "external force or moment is not finite";
  if (!(opt.rho_tolerance > 0.0) || !(opt.rho_max > opt.rho_tolerance) || !std::isfinite(opt.rho_max) ||
      !(opt.normal_cap >= 1.0) || !std::isfinite(opt.normal_cap))
    return "options: need 0 < rho_tolerance < rho_max < inf and 1 <= normal_cap < inf";
  for (size_t i = 0; i < in.contacts.size(); ++i) {
    const PointContact& c = in.contacts[i];
    const std::string who = "contact " + std::to_string(i) + ": ";
    if (!finite(c.point_m)) return who + "point is not finite";
    if (!finite(c.normal) || std::abs(c.normal.norm() - 1.0) > tol::kUnitNormal) return who + "normal is not a unit vector";
    if (!std::isfinite(c.mu_s) || c.mu_s < 0.0 || c.mu_s > 1e3) return who + "mu_s must be in [0, 1000]";
  }
  return {};
}

// Scaling (G2): lengths by the contacts' extent L about their centroid, forces by the load.
struct LoadScale {
  Vector3d centroid{Vector3d::Zero()};
  double L{1.0};
  Vector3d M_c{Vector3d::Zero()};  // the moment about the centroid: Σ q×f = −M_c
  double scale{0.0};
};

LoadScale ScaleLoad(const ContactMarginInput& in) {
  LoadScale s;
  for (const PointContact& c : in.contacts) s.centroid += c.point_m;
  s.centroid /= static_cast<double>(in.contacts.size());
  double L = 0.0;
  for (const PointContact& c : in.contacts) L = std::max(L, (c.point_m - s.centroid).norm());
  s.L = L > 1e-9 ? L : 1.0;
  s.M_c = in.moment_Nm - s.centroid.cross(in.force_N);
  s.scale = in.force_N.norm() + s.M_c.norm() / s.L;
  return s;
}

// The cones and rays of the contacts, and the equilibrium's particular solution x0 and null space
// Z (G2). False when no contact forces at all balance the load (the equations are inconsistent).
bool BuildProblem(const ContactMarginInput& in, const ContactMarginOptions& opt, const LoadScale& ls, Problem* P) {
  P->cap = opt.normal_cap * std::max(in.force_N.norm(), ls.M_c.norm() / ls.L) / ls.scale;
  int nx = 0;
  for (const PointContact& c : in.contacts) {
    const Vector3d n = c.normal.normalized();
    if (c.mu_s > 0.0) {
      P->cones.push_back({nx, n, Tangents(n), c.mu_s});
      nx += 3;
    } else {
      P->rays.push_back({nx});
      nx += 1;
    }
  }
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxVars> Aeq = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxVars>::Zero(6, nx);
  Eigen::Matrix<double, 6, 1> b;
  b.head<3>() = -in.force_N / ls.scale;
  b.tail<3>() = -ls.M_c / (ls.scale * ls.L);
  int ic = 0, ir = 0;
  for (const PointContact& c : in.contacts) {
    const Vector3d q = (c.point_m - ls.centroid) / ls.L;
    Eigen::Matrix3d qx;
    qx << 0, -q.z(), q.y(), q.z(), 0, -q.x(), -q.y(), q.x(), 0;
    if (c.mu_s > 0.0) {
      const int o = P->cones[ic++].offset;
      Aeq.block<3, 3>(0, o).setIdentity();
      Aeq.block<3, 3>(3, o) = qx;
    } else {
      const int o = P->rays[ir++].offset;
      const Vector3d n = c.normal.normalized();
      Aeq.block<3, 1>(0, o) = n;
      Aeq.block<3, 1>(3, o) = q.cross(n);
    }
  }
  // Aeqᵀ·Π = Q·R (column-pivoted QR): Q's first `rank` columns span Aeq's rows, the others its null
  // space (orthonormal); the shortest solution of Aeq·x = b lies in the first.
  const Eigen::ColPivHouseholderQR<Eigen::Matrix<double, Eigen::Dynamic, 6, 0, kMaxVars, 6>> qr(Aeq.transpose());
  const auto& R = qr.matrixR();
  int rank = 0;
  for (int i = 0; i < 6 && i < nx; ++i)
    if (std::abs(R(i, i)) > tol::kRank * std::max(1.0, std::abs(R(0, 0)))) ++rank;
  const MatrixXd Q = qr.householderQ() * MatrixXd::Identity(nx, nx);
  // Aeq·Q₁ = Π·R₁ᵀ: the first `rank` permuted equations fix y, then x0 = Q₁·y.
  const Eigen::Matrix<double, 6, 1> bp = qr.colsPermutation().transpose() * b;
  const Eigen::VectorXd y = R.topLeftCorner(rank, rank).transpose().triangularView<Eigen::Lower>().solve(bp.head(rank));
  P->x0 = Q.leftCols(rank) * y;
  P->Z = Q.rightCols(nx - rank);
  return (Aeq * P->x0 - b).norm() <= tol::kEquilibriumResidual;
}

// The contact forces of an iterate y (scaled units).
std::vector<Vector3d> Forces(const Problem& P, const ContactMarginInput& in, const VectorXd& y) {
  const VectorXd x = P.x0 + P.Z * y.head(P.k());
  std::vector<Vector3d> f;
  int ic = 0, ir = 0;
  for (const PointContact& c : in.contacts)
    f.push_back(c.mu_s > 0.0 ? Vector3d(x.segment<3>(P.cones[ic++].offset))
                             : Vector3d(x(P.rays[ir++].offset) * c.normal.normalized()));
  return f;
}

// The largest fraction of a cone the forces use, and each contact's into *each. (A contact whose
// force is negligible against the others' — rounding — uses none of its cone.)
double FractionOf(const ContactMarginInput& in, const std::vector<Vector3d>& f, std::vector<double>* each) {
  double worst = 0.0, total = 0.0;
  for (const Vector3d& fi : f) total += fi.norm();
  for (size_t i = 0; i < f.size(); ++i) {
    const Vector3d n = in.contacts[i].normal.normalized();
    const double a = n.dot(f[i]);
    double r = 0.0;
    if (in.contacts[i].mu_s > 0.0 && f[i].norm() > tol::kNegligibleForce * total)
      r = a > 0.0 ? (f[i] - a * n).norm() / (in.contacts[i].mu_s * a) : std::numeric_limits<double>::infinity();
    if (each) each->push_back(r);
    worst = std::max(worst, r);
  }
  return worst;
}

// Each contact's normal force at an iterate, bounded below: the weights of the Dinkelbach step.
void NormalWeights(const Problem& P, const VectorXd& y, std::vector<double>* w) {
  const VectorXd x = P.x0 + P.Z * y.head(P.k());
  int i = 0;
  for (const Cone& c : P.cones) (*w)[i++] = std::max(c.n.dot(x.segment<3>(c.offset)), tol::kMinWeight);
  for (const Ray& r : P.rays) (*w)[i++] = std::max(x(r.offset), tol::kMinWeight);
}

// ---- The KKT polish (G4) ----
//
// ρ* also solves  minimise ρ  subject to  g_i(z, ρ) = |v_i(z)| − ρ·μs_i·a_i(z) ≤ 0  (each cone) and
// the linear constraints c_l(z) ≤ 0 (rays a ≥ 0, the caps), with a_i = n_i·f_i and v_i = B_iᵀf_i
// affine in z. Each ratio |v_i|/(μs_i·a_i) is pseudoconvex where a_i > 0 (a convex function over a
// positive affine one), so a point that satisfies the KKT conditions with non-negative multipliers
// is a global minimum of the largest ratio (G4): it needs no interior-point certificate. Given the
// set J of cones at the largest fraction and the binding linear constraints K, those conditions
// are a square smooth system in (z, ρ, λ_J, ν_K), solved by Newton's method in a few steps from
// a nearby point; the result is kept only if every multiplier is ≥ 0 and every other constraint
// holds, else J and K are corrected and the polish repeated, or it gives up.

// The linear constraints of the problem: rays a ≥ 0, then every contact's cap a ≤ cap.
std::vector<Linear> LinearConstraints(const Problem& P) {
  const int k = P.k();
  std::vector<Linear> out;
  for (const Ray& r : P.rays) out.push_back({RowVec(-P.Z.row(r.offset)), -P.x0(r.offset)});
  for (const Cone& c : P.cones) {
    RowVec row(k);
    row = c.n.transpose() * P.Z.middleRows(c.offset, 3);
    out.push_back({row, c.n.dot(P.x0.segment<3>(c.offset)) - P.cap});
  }
  for (const Ray& r : P.rays) out.push_back({RowVec(P.Z.row(r.offset)), P.x0(r.offset) - P.cap});
  return out;
}

struct ConeAt {  // a cone's pieces at z: a = α·z + a0, v = V·z + v0
  double a{}, nv{};
  RowVec alpha;
  Mat2X V;
  Eigen::Vector2d v;
};

ConeAt EvaluateCone(const Problem& P, const Cone& c, const VectorXd& z) {
  const auto Zi = P.Z.middleRows(c.offset, 3);
  const Vector3d f = P.x0.segment<3>(c.offset) + Zi * z;
  ConeAt q;
  q.alpha = c.n.transpose() * Zi;
  q.V = c.B.transpose() * Zi;
  q.a = c.n.dot(f);
  q.v = c.B.transpose() * f;
  q.nv = q.v.norm();
  return q;
}

struct Polished {
  bool ok{false};
  VectorXd z;
  int steps{0};
};

// The active set of the polish: J, the cones at the largest fraction; K, the binding linear
// constraints; apex, the cones whose contact carries no force (a wheel about to lift: the cone's
// constraint is active at its apex, where it is not smooth, so the force itself is held at zero).
struct ActiveSet {
  std::vector<int> J, K, apex;
  int Size(int k) const {
    return k + 1 + static_cast<int>(J.size() + K.size() + 3 * apex.size());
  }
  bool Has(int cone) const {
    return std::find(J.begin(), J.end(), cone) != J.end() || std::find(apex.begin(), apex.end(), cone) != apex.end();
  }
};

// The KKT system of one active set at (z, ρ, λ, ν): its residual r and Jacobian M (symmetric),
// unknowns in the order z, ρ, λ_J, then ν: ν_K and three per apex cone. False where an active cone has no tangential force or no
// normal one (the ratio is not smooth there).
bool KktSystem(const Problem& P, const std::vector<Linear>& lin, const ActiveSet& S, const VectorXd& z, double rho,
               const VectorXd& lambda, const VectorXd& nu, MatrixXd* M, VectorXd* r) {
  const std::vector<int>& J = S.J;
  const std::vector<int>& K = S.K;
  const int k = P.k(), nj = static_cast<int>(J.size()), nk = static_cast<int>(K.size());
  const int N = S.Size(k);
  M->setZero(N, N);
  r->setZero(N);
  (*r)(k) = 1.0;
  for (int jj = 0; jj < nj; ++jj) {
    const Cone& c = P.cones[J[jj]];
    const ConeAt q = EvaluateCone(P, c, z);
    if (!(q.nv > 1e-12) || !(q.a > 0.0)) return false;
    const Eigen::Vector2d vh = q.v / q.nv;
    const RowVec grad = vh.transpose() * q.V - rho * c.mu * q.alpha;  // ∇z g_j
    // λ_j ∇²g_j = λ_j Vᵀ(I − v̂v̂ᵀ)V/|v|: the curvature of |v| across v.
    const Eigen::Vector2d perp(-vh.y(), vh.x());
    const RowVec pv = perp.transpose() * q.V;
    M->topLeftCorner(k, k).noalias() += (lambda(jj) / q.nv) * pv.transpose() * pv;
    M->block(0, k, k, 1) -= (lambda(jj) * c.mu) * q.alpha.transpose();
    M->block(0, k + 1 + jj, k, 1) = grad.transpose();
    (*M)(k, k + 1 + jj) = -c.mu * q.a;
    r->head(k) += lambda(jj) * grad.transpose();
    (*r)(k) -= lambda(jj) * c.mu * q.a;
    (*r)(k + 1 + jj) = q.nv - rho * c.mu * q.a;
  }
  for (int kk = 0; kk < nk; ++kk) {
    const Linear& l = lin[K[kk]];
    M->block(0, k + 1 + nj + kk, k, 1) = l.row.transpose();
    r->head(k) += nu(kk) * l.row.transpose();
    (*r)(k + 1 + nj + kk) = l.row.dot(z) + l.c0;
  }
  // A cone at its apex: f_i(z) = 0, with the multiplier η_i ∈ R³.
  for (size_t aa = 0; aa < S.apex.size(); ++aa) {
    const Cone& c = P.cones[S.apex[aa]];
    const int col = k + 1 + nj + nk + 3 * static_cast<int>(aa);
    const auto Zi = P.Z.middleRows(c.offset, 3);
    M->block(0, col, k, 3) = Zi.transpose();
    r->head(k) += Zi.transpose() * nu.segment<3>(nk + 3 * static_cast<int>(aa));
    r->segment<3>(col) = P.x0.segment<3>(c.offset) + Zi * z;
  }
  const int nm = N - k - 1;
  M->block(k, 0, 1, k) = M->block(0, k, k, 1).transpose();
  M->bottomLeftCorner(nm, k + 1) = M->topRightCorner(k + 1, nm).transpose();
  return true;
}

// Newton's method on the KKT system of one active set, from z and ρ; true when it converged.
bool SolveActiveSet(const Problem& P, const std::vector<Linear>& lin, const ActiveSet& S, VectorXd* z, double* rho,
                    VectorXd* lambda, VectorXd* nu, int* steps) {
  const int k = P.k(), nj = static_cast<int>(S.J.size());
  const int N = S.Size(k), nn = N - k - 1 - nj;
  if (N > kMaxVars) return false;
  MatrixXd M(N, N), Mt(N, N);
  VectorXd r(N), rt(N), d(N);
  // The multipliers enter linearly: the least-squares ones at the start, so that Newton's first
  // step is not spent on them (from a poor guess it can drive them all to zero).
  lambda->setZero(nj);
  nu->setZero(nn);
  if (!KktSystem(P, lin, S, *z, *rho, *lambda, *nu, &M, &r)) return false;
  {
    const MatrixXd B = M.block(0, k + 1, k + 1, N - k - 1);  // ∂(∇z L, ∂L/∂ρ)/∂(λ, ν)
    VectorXd rhs = VectorXd::Zero(k + 1);
    rhs(k) = -1.0;  // r(k) = 1 + (∂r(k)/∂λ)·λ
    const VectorXd mult = B.completeOrthogonalDecomposition().solve(rhs);
    lambda->head(nj) = mult.head(nj);
    nu->head(nn) = mult.tail(nn);
  }
  if (!KktSystem(P, lin, S, *z, *rho, *lambda, *nu, &M, &r)) return false;
  double norm = r.norm();
  for (int it = 0; it < 10; ++it) {
    if (r.lpNorm<Eigen::Infinity>() < 1e-13) return true;
    ++*steps;
    // Newton's step by LU; a least-squares step where the system is singular (the optimum is not
    // unique: a flat direction of the forces), the shortest, which keeps to the current point along it.
    d = -M.partialPivLu().solve(r);
    if (!d.allFinite() || (M * d + r).lpNorm<Eigen::Infinity>() > 1e-9 * (1.0 + r.lpNorm<Eigen::Infinity>()))
      d = -M.completeOrthogonalDecomposition().solve(r);
    if (!d.allFinite()) return false;
    bool moved = false;
    for (double t = 1.0; t > 1e-3 && !moved; t *= 0.5) {  // backtracking on the residual's norm
      VectorXd zt = *z, lt = *lambda, nt = *nu;
      zt.head(k) += t * d.head(k);
      const double rho_t = *rho + t * d(k);
      lt.head(nj) += t * d.segment(k + 1, nj);
      nt.head(nn) += t * d.segment(k + 1 + nj, nn);
      if (!KktSystem(P, lin, S, zt, rho_t, lt, nt, &Mt, &rt)) continue;
      const double n2 = rt.norm();
      if (n2 < (1.0 - 1e-4 * t) * norm || n2 < 1e-13) {
        *z = zt, *rho = rho_t, *lambda = lt, *nu = nt, M = Mt, r = rt, norm = n2;
        moved = true;
      }
    }
    if (!moved) break;
  }
  return r.lpNorm<Eigen::Infinity>() < 1e-11;
}

// The polish from a point z near the optimum: J, the cones whose fraction there is within a
// relative `band` of the largest; apex, the cones with (almost) no force; K, the linear constraints
// within reach. Up to four corrections, one contact or constraint at a time.
Polished PolishKkt(const Problem& P, const VectorXd& z0, double band, const ActiveSet* hint = nullptr) {
  Polished out;
  const int k = P.k(), nc = static_cast<int>(P.cones.size());
  const std::vector<Linear>& lin = P.linear;
  VectorXd z = z0.head(k);
  std::vector<double> ratio(nc, 0.0);
  std::vector<ConeAt> at(nc);
  double rho = 0.0, total = 0.0;
  for (int i = 0; i < nc; ++i) {
    at[i] = EvaluateCone(P, P.cones[i], z);
    total += std::hypot(at[i].a, at[i].nv);  // |f_i|: n and B are orthonormal
  }
  ActiveSet S;
  for (int i = 0; i < nc; ++i) {
    const ConeAt& q = at[i];
    if (std::hypot(q.a, q.nv) <= kApexForce * total) {
      S.apex.push_back(i);
      continue;
    }
    if (!(q.a > 0.0)) return out;
    ratio[i] = q.nv / (P.cones[i].mu * q.a);
    rho = std::max(rho, ratio[i]);
  }
  if (!(rho > 1e-9)) return out;  // no friction needed: no active cone to polish on
  if (hint) {
    S.J = hint->J;
    S.apex = hint->apex;
  } else {
    for (int i = 0; i < nc; ++i)
      if (!S.Has(i) && ratio[i] >= rho * (1.0 - band)) S.J.push_back(i);
  }
  for (int l = 0; l < static_cast<int>(lin.size()); ++l)
    if (lin[l].row.dot(z) + lin[l].c0 > -1e-6) S.K.push_back(l);
  const double tiny = 1e-10;
  for (int attempt = 0; attempt < 5; ++attempt) {
    VectorXd lambda, nu;
    VectorXd zt = z;
    double rt = rho;
    if (!SolveActiveSet(P, lin, S, &zt, &rt, &lambda, &nu, &out.steps) || !(rt >= 0.0)) return out;
    // Verification (G4): the multipliers in their cones, every other constraint satisfied. The
    // worst violation is corrected: a multiplier of the wrong sign releases its constraint, a
    // violated constraint joins.
    enum class Fix { kNone, kDropJ, kDropK, kDropApex, kAddJ, kAddK } fix = Fix::kNone;
    int which = -1;
    double worst = tiny;
    const auto consider = [&](double violation, Fix f, int w) {
      if (violation > worst) worst = violation, fix = f, which = w;
    };
    for (size_t jj = 0; jj < S.J.size(); ++jj) consider(-lambda(jj), Fix::kDropJ, static_cast<int>(jj));
    for (size_t kk = 0; kk < S.K.size(); ++kk) consider(-nu(kk), Fix::kDropK, static_cast<int>(kk));
    for (size_t aa = 0; aa < S.apex.size(); ++aa) {
      // −η must lie in the dual cone {y : ρ·μs·|Bᵀy| ≤ n·y}.
      const Cone& c = P.cones[S.apex[aa]];
      const Vector3d y = -nu.segment<3>(S.K.size() + 3 * aa);
      consider(rt * c.mu * (c.B.transpose() * y).norm() - c.n.dot(y), Fix::kDropApex, static_cast<int>(aa));
    }
    for (int i = 0; i < nc; ++i) {
      if (S.Has(i)) continue;
      const ConeAt q = EvaluateCone(P, P.cones[i], zt);
      consider(q.a >= 0.0 ? q.nv - rt * P.cones[i].mu * q.a : std::numeric_limits<double>::infinity(), Fix::kAddJ, i);
    }
    for (int l = 0; l < static_cast<int>(lin.size()); ++l)
      if (std::find(S.K.begin(), S.K.end(), l) == S.K.end()) consider(lin[l].row.dot(zt) + lin[l].c0, Fix::kAddK, l);
    switch (fix) {
      case Fix::kNone:
        out.ok = true;
        out.z = VectorXd::Zero(k + 1);
        out.z.head(k) = zt;
        return out;
      case Fix::kDropJ: S.J.erase(S.J.begin() + which); break;
      case Fix::kDropK: S.K.erase(S.K.begin() + which); break;
      case Fix::kDropApex: S.J.push_back(S.apex[which]), S.apex.erase(S.apex.begin() + which); break;
      case Fix::kAddJ: S.J.push_back(which); break;
      case Fix::kAddK: S.K.push_back(which); break;
    }
    if (S.J.empty()) return out;
    z = zt;
    rho = rt;
  }
  return out;
}

// ρ* (G4) from a feasible point: the generalised Dinkelbach iteration of fractional programming
// (Crouzeix, Ferland & Schaible 1985): at the current upper bound ρ_k, solve G3 with each contact's
// shift weighted by its current normal force (so that s measures every cone's fraction alike); its
// optimal forces use the fraction ρ_{k+1} < ρ_k while s* < 0, and s* = 0 exactly at ρ*. Where it
// stalls (s* ≥ 0 numerically) the bound is ρ* to the solver's precision.
// ρ* by bisection on [0, hi], `best` a point at fraction hi: each phase-I solve at the midpoint
// either finds forces within it (hi falls to their fraction) or certifies that none exist (lo rises
// to it), until the two are within the tolerance; each new point is offered to the polish, which
// ends the search where it verifies. Linear in log(hi / tolerance) whatever the problem's
// conditioning, where the Dinkelbach steps slow down (thin cones near ρ* ≈ 0). A small hi is
// first tested against the tolerance itself: ρ* within it of 0 is the common case there.
VectorXd Bisect(const Problem& P, const ContactMarginInput& in, const ContactMarginOptions& opt, double hi,
                VectorXd best, std::vector<double>* w, ContactMarginResult* out) {
  double lo = 0.0;
  for (int k = 0; k < 60 && hi - lo > opt.rho_tolerance; ++k) {
    const double mid = k == 0 && hi < kSmallFraction ? opt.rho_tolerance : 0.5 * (lo + hi);
    const PhaseOne d = Decide(P, mid, *w, best, true);
    out->newton_steps += d.steps;
    ++out->outer_steps;
    if (d.verdict == Verdict::kInfeasible) {
      lo = mid;
      continue;
    }
    const double used = FractionOf(in, Forces(P, in, d.y), nullptr);
    if (used < hi) {
      best = d.y;
      hi = used;
    }
    if (d.verdict == Verdict::kBoundary) lo = std::max(lo, std::min(mid, hi));  // ρ* at mid, within the gap
    if (hi - lo <= opt.rho_tolerance) break;
    const Polished pk = PolishKkt(P, best, kPolishBand);
    out->newton_steps += pk.steps;
    if (pk.ok && FractionOf(in, Forces(P, in, pk.z), nullptr) <= hi * (1.0 + 1e-12)) {
      out->polished = true;
      return pk.z;
    }
  }
  return best;
}

VectorXd MinimiseFraction(const Problem& P, const ContactMarginInput& in, const ContactMarginOptions& opt,
                          const VectorXd& feasible, std::vector<double>* w, ContactMarginResult* out, bool warm = false) {
  VectorXd best = feasible;
  double hi = std::min(opt.rho_max, FractionOf(in, Forces(P, in, best), nullptr));
  double last_gain = 0.0;
  int exact_steps = 0;
  // While the polish is to end the iteration, each step needs only to bring the iterate near the
  // optimum (a loose gap); once a polish has failed, the steps are exact again.
  bool loose = opt.polish;
  for (int k = 0; k < 60 && hi > 0.0; ++k) {
    NormalWeights(P, best, w);
    PhaseOne d = Decide(P, hi, *w, best, false, loose ? kLooseGap : 1e-10, k > 0 || warm ? kWarmT0 : 1.0);
    out->newton_steps += d.steps;
    ++out->outer_steps;
    const double used = FractionOf(in, Forces(P, in, d.y), nullptr);
    if (d.verdict != Verdict::kFeasible || !(used < hi)) {
      if (!loose) break;
      loose = false;  // an inexact step that gained nothing: the exact ones decide
      continue;
    }
    best = d.y;
    const double gain = hi - used;
    hi = used;
    // Near ρ* = 0 the cones are thin and the steps slow: the tolerance itself is tested first.
    if (opt.polish && hi < kSmallFraction && hi > opt.rho_tolerance) return Bisect(P, in, opt, hi, best, w, out);
    if (gain <= opt.rho_tolerance) {
      if (!loose) break;
      loose = false;
      continue;
    }
    // Near ρ* the cones at the largest fraction are known: the KKT polish (G4) ends the iteration.
    // (While a step still gains a large share of ρ, the iterate is too far from the optimum.)
    if (opt.polish && gain < 0.35 * (hi + gain)) {
      const Polished pk = PolishKkt(P, best, kPolishBand);
      out->newton_steps += pk.steps;
      if (pk.ok && FractionOf(in, Forces(P, in, pk.z), nullptr) <= hi * (1.0 + 1e-12)) {
        out->polished = true;
        return pk.z;
      }
      loose = false;
    }
    // Exact steps (the polish has failed) that keep gaining more than half of the one before
    // converge too slowly: bisect.
    if (opt.polish && !loose && ++exact_steps > kExactStepsBeforeBisection && gain > 0.5 * last_gain)
      return Bisect(P, in, opt, hi, best, w, out);
    last_gain = gain;
  }
  return best;
}

// ρ* = 0 (G4): forces without any tangential part balance the load — every contact pressed along
// its normal, within the bounds. The shortest such forces in the null space, or nothing.
std::optional<VectorXd> FrictionlessBalance(const Problem& P) {
  const int k = P.k(), nc = static_cast<int>(P.cones.size());
  if (nc == 0) return std::nullopt;
  MatrixXd V(2 * nc, k);
  VectorXd rhs(2 * nc);
  for (int i = 0; i < nc; ++i) {
    const Cone& c = P.cones[i];
    V.middleRows(2 * i, 2) = c.B.transpose() * P.Z.middleRows(c.offset, 3);
    rhs.segment<2>(2 * i) = -(c.B.transpose() * P.x0.segment<3>(c.offset));
  }
  const VectorXd z = V.completeOrthogonalDecomposition().solve(rhs);
  if (!z.allFinite() || (V * z - rhs).lpNorm<Eigen::Infinity>() > 1e-12) return std::nullopt;
  for (const Linear& l : P.linear)
    if (l.row.dot(z) + l.c0 > 0.0) return std::nullopt;
  for (const Cone& c : P.cones)
    if (c.n.dot(P.x0.segment<3>(c.offset) + P.Z.middleRows(c.offset, 3) * z) < 0.0) return std::nullopt;
  VectorXd y = VectorXd::Zero(k + 1);
  y.head(k) = z;
  return y;
}

// A neighbouring state's active set, as cone indices of this input: its cones at the largest
// fraction, and those without force.
ActiveSet ActiveSetOf(const ContactMarginInput& in, const ContactMarginResult& near) {
  ActiveSet S;
  double total = 0.0;
  for (const Vector3d& f : near.force_N) total += f.norm();
  for (size_t i = 0, cone = 0; i < in.contacts.size(); ++i) {
    if (!(in.contacts[i].mu_s > 0.0)) continue;
    if (near.force_N[i].norm() <= kApexForce * total) {
      S.apex.push_back(static_cast<int>(cone));
    } else if (near.fraction[i] >= *near.rho * (1.0 - 1e-6)) {
      S.J.push_back(static_cast<int>(cone));
    }
    ++cone;
  }
  return S;
}

// A start for the polish from another state's forces (scaled units, projected on this state's
// equilibrium: Z has orthonormal columns).
VectorXd StartFrom(const Problem& P, const ContactMarginInput& in, const LoadScale& ls,
                   const std::vector<Vector3d>& force_N) {
  VectorXd x(P.x0.size());
  int ic = 0, ir = 0;
  for (size_t i = 0; i < in.contacts.size(); ++i) {
    const Vector3d f = force_N[i] / ls.scale;
    if (in.contacts[i].mu_s > 0.0) {
      x.segment<3>(P.cones[ic++].offset) = f;
    } else {
      x(P.rays[ir++].offset) = in.contacts[i].normal.normalized().dot(f);
    }
  }
  VectorXd y = VectorXd::Zero(P.k() + 1);
  y.head(P.k()) = P.Z.transpose() * (x - P.x0);
  return y;
}

}  // namespace

namespace {

// ρ*, the fractions and the residual of the forces in `out` (scaled back to newtons), and the status.
void Finish(const ContactMarginInput& in, const ContactMarginOptions& opt, const LoadScale& ls, ContactMarginResult* out) {
  const double rho = FractionOf(in, out->force_N, &out->fraction);
  Vector3d fsum = in.force_N, msum = in.moment_Nm;
  for (size_t i = 0; i < out->force_N.size(); ++i) {
    fsum += out->force_N[i];
    msum += in.contacts[i].point_m.cross(out->force_N[i]);
  }
  out->residual_N = fsum.norm() + (msum - ls.centroid.cross(fsum)).norm() / ls.L;
  if (!std::isfinite(rho) || rho > opt.rho_max) {
    out->status = ContactMarginStatus::kNoEquilibrium;
    out->message = "no contact forces with non-negative normals balance the load";
    out->force_N.clear();
    out->fraction.clear();
    return;
  }
  out->status = ContactMarginStatus::kOk;
  out->rho = rho;
  out->beyond_limit = rho > 1.0;
  out->margin = std::clamp(1.0 - rho, 0.0, 1.0);
}

// G2b: every contact on one plane (one normal n, the points in one plane normal to it), one μs, and
// a load that is one force — the wrench the contacts must supply, (R, M) about any point, has no
// pitch (M·R = 0), so that its line of action meets the plane at one point c. Then the forces
// f_i = λ_i R, all parallel, λ_i ≥ 0 with Σ λ_i = 1 and Σ λ_i p_i = c (c inside the contacts'
// hull), balance it with every contact at the fraction |R_t| / (μs R_n) of its cone; and no forces
// need less, since Σ|t_i| ≥ |Σ t_i| = |R_t| and Σ μs N_i = μs R_n. The weight alone is one force
// (the common case: the chassis on a single surface); a pressing end effector adds a couple.
// Empty where any condition fails (the general solver decides).
std::optional<std::vector<Vector3d>> SinglePlaneForces(const ContactMarginInput& in, const LoadScale& ls) {
  const std::size_t m = in.contacts.size();
  if (m < 3 || m > 4) return std::nullopt;
  const PointContact& c0 = in.contacts[0];
  const Vector3d n = c0.normal.normalized();
  if (!(c0.mu_s > 0.0)) return std::nullopt;
  for (const PointContact& c : in.contacts)
    if (c.mu_s != c0.mu_s || (c.normal.normalized() - n).norm() > 1e-12 ||
        std::abs(n.dot(c.point_m - c0.point_m)) > 1e-12 * ls.L)
      return std::nullopt;
  const Vector3d R = -in.force_N, M = -(in.moment_Nm - c0.point_m.cross(in.force_N));  // about p0
  const double Rn = R.dot(n);
  if (!(Rn > 1e-9 * R.norm()) || std::abs(M.dot(R)) > 1e-12 * R.squaredNorm() * ls.L) return std::nullopt;
  // The line of action through the plane of the contacts: c × R = M with n·c = 0.
  const Vector3d c_on_line = R.cross(M) / R.squaredNorm();
  const Vector3d c = c_on_line - (n.dot(c_on_line) / Rn) * R;
  if (((c.cross(R) - M).norm()) > 1e-9 * (M.norm() + R.norm() * ls.L)) return std::nullopt;
  // Weights λ on the contacts with centroid c: the least-norm ones, else a triangle's barycentric.
  const Eigen::Matrix<double, 3, 2> uv = Tangents(n);
  const Vector3d u = uv.col(0), v = uv.col(1);
  Eigen::Matrix<double, 3, Eigen::Dynamic> A(3, m);
  for (std::size_t i = 0; i < m; ++i) {
    const Vector3d q = in.contacts[i].point_m - c0.point_m;
    A.col(i) << 1.0, u.dot(q), v.dot(q);
  }
  const Vector3d b(1.0, u.dot(c), v.dot(c));
  const Eigen::Matrix3d AAt = A * A.transpose();
  if (!(std::abs(AAt.determinant()) > 1e-18 * std::pow(ls.L, 4))) return std::nullopt;
  Eigen::VectorXd lambda = A.transpose() * AAt.ldlt().solve(b);
  if (lambda.minCoeff() < 0.0 && m == 4) {
    bool found = false;
    for (int drop = 0; drop < 4 && !found; ++drop) {
      Eigen::Matrix3d T;
      for (int i = 0, k = 0; i < 4; ++i)
        if (i != drop) T.col(k++) = A.col(i);
      if (!(std::abs(T.determinant()) > 1e-12 * ls.L * ls.L)) continue;
      const Vector3d w = T.partialPivLu().solve(b);
      if (w.minCoeff() < 0.0) continue;
      for (int i = 0, k = 0; i < 4; ++i) lambda[i] = i == drop ? 0.0 : w[k++];
      found = true;
    }
    if (!found) return std::nullopt;
  }
  if (lambda.minCoeff() < 0.0) return std::nullopt;  // c outside the hull: it tips
  std::vector<Vector3d> f(m);
  for (std::size_t i = 0; i < m; ++i) f[i] = lambda[static_cast<Eigen::Index>(i)] * R;
  return f;
}

// A start for the Dinkelbach steps: within the bounds, and within the cones at a finite fraction
// no larger than rho_limit.
bool StartsInside(const Problem& P, const ContactMarginInput& in, const ContactMarginOptions& opt, const VectorXd& y) {
  const double f = FractionOf(in, Forces(P, in, y), nullptr);
  const bool bounded = std::all_of(P.linear.begin(), P.linear.end(),
                                   [&](const Linear& l) { return l.row.dot(y.head(P.k())) + l.c0 <= 0.0; });
  return bounded && std::isfinite(f) && f <= std::min(opt.rho_limit, opt.rho_max);
}

// The cold solve (G3, G4): a first feasible point, then the Dinkelbach steps. Where ρ* above
// rho_limit is not needed, the first phase-I solve is at rho_limit: forces within it start the
// steps below it; else the one at rho_max decides whether there are any forces at all. Empty where
// `out` is already the answer: no equilibrium, or ρ* certified beyond rho_limit.
std::optional<VectorXd> SolveFromScratch(const Problem& P, const ContactMarginInput& in, const ContactMarginOptions& opt,
                                         std::vector<double>* w, ContactMarginResult* out) {
  const bool limited = opt.rho_limit < opt.rho_max;
  PhaseOne top;
  if (limited) {
    top = Decide(P, opt.rho_limit, *w, VectorXd::Zero(P.k() + 1), true);
    out->newton_steps += top.steps;
  }
  const bool within_limit = limited && top.verdict == Verdict::kFeasible;
  const bool beyond_limit = limited && top.verdict == Verdict::kInfeasible;
  if (!within_limit) {
    top = Decide(P, opt.rho_max, *w, VectorXd::Zero(P.k() + 1), true);
    out->newton_steps += top.steps;
  }
  if (top.verdict == Verdict::kInfeasible) {
    out->status = ContactMarginStatus::kNoEquilibrium;
    out->message = "no contact forces with non-negative normals balance the load (tipping, or a contact would have to pull)";
    return std::nullopt;
  }
  if (beyond_limit) {  // forces exist, but none within rho_limit: certified
    out->status = ContactMarginStatus::kOk;
    out->rho = opt.rho_limit;
    out->margin = std::clamp(1.0 - opt.rho_limit, 0.0, 1.0);
    out->beyond_limit = opt.rho_limit >= 1.0;
    out->limit_only = true;
    return std::nullopt;
  }
  return MinimiseFraction(P, in, opt, top.y, w, out);
}

}  // namespace

ContactMarginResult EvaluateContactMargin(const ContactMarginInput& in, const ContactMarginOptions& opt) {
  return EvaluateContactMargin(in, opt, nullptr);
}

ContactMarginResult EvaluateContactMargin(const ContactMarginInput& in, const ContactMarginOptions& opt,
                                          const ContactMarginResult* near) {
  ContactMarginResult out;
  out.message = InputProblem(in, opt);
  if (!out.message.empty()) return out;
  const LoadScale ls = ScaleLoad(in);
  if (!(ls.scale > 0.0)) {  // no load: no force, no friction
    out.status = ContactMarginStatus::kOk;
    out.rho = 0.0;
    out.margin = 1.0;
    out.force_N.assign(in.contacts.size(), Vector3d::Zero());
    out.fraction.assign(in.contacts.size(), 0.0);
    return out;
  }
  if (opt.polish)
    if (std::optional<std::vector<Vector3d>> f = SinglePlaneForces(in, ls)) {
      out.force_N = std::move(*f);
      out.single_plane = true;
      Finish(in, opt, ls, &out);
      return out;
    }
  Problem P;
  if (!BuildProblem(in, opt, ls, &P)) {
    out.status = ContactMarginStatus::kNoEquilibrium;
    out.message = "the contacts cannot balance the load in any direction (too few contacts, or all on one line)";
    return out;
  }
  if (opt.polish) P.linear = LinearConstraints(P);
  VectorXd best;
  const auto frictionless = [&] {
    if (const std::optional<VectorXd> y = FrictionlessBalance(P)) {
      best = *y;
      out.polished = true;
    }
  };
  std::optional<VectorXd> near_start;
  // ρ* = 0 first, unless the neighbour needed friction (then after its polish).
  const bool near_needs_friction = near && near->ok() && near->rho && *near->rho > 0.0;
  if (opt.polish && !near_needs_friction) frictionless();
  // A neighbouring state's optimum: the polish from its forces, which needs no interior point.
  if (opt.polish && !out.polished && near && near->ok() && near->force_N.size() == in.contacts.size() &&
      near->fraction.size() == in.contacts.size()) {
    const ActiveSet hint = ActiveSetOf(in, *near);
    near_start = StartFrom(P, in, ls, near->force_N);
    const Polished pk = PolishKkt(P, *near_start, kPolishBand, &hint);
    out.newton_steps += pk.steps;
    if (pk.ok) {
      best = pk.z;
      out.polished = true;
    }
  }
  if (opt.polish && !out.polished && near_needs_friction) frictionless();
  if (!out.polished) {
    // Where the polish from the neighbour failed, its forces (on this state's equilibrium) still
    // start the Dinkelbach steps near ρ*, if they are within the cones at some fraction and the
    // bounds; else the solve starts from scratch.
    std::vector<double> w(P.cones.size() + P.rays.size(), 1.0);
    if (near_start && StartsInside(P, in, opt, *near_start)) {
      best = MinimiseFraction(P, in, opt, *near_start, &w, &out, true);
    } else {
      std::optional<VectorXd> y = SolveFromScratch(P, in, opt, &w, &out);
      if (!y) return out;
      best = *y;
    }
  }
  out.force_N = Forces(P, in, best);
  for (Vector3d& f : out.force_N) f *= ls.scale;
  Finish(in, opt, ls, &out);
  return out;
}

// ---- robot states as contact sets (G5) ----

namespace internal {

RobotLoad RobotLoadOf(const RobotContactState& st, const RobotState& rs) {
  const RobotModel& robot = st.robot;
  RobotLoad out;
  const double half = 0.5 * robot.track_m;
  const double xs[4] = {robot.x_front_m, robot.x_front_m, -robot.x_rear_m, -robot.x_rear_m};
  const double ys[4] = {half, -half, half, -half};
  double last_pitch = std::numeric_limits<double>::quiet_NaN(), sp = 0.0, cp = 1.0;
  for (int w = 0; w < 4; ++w) {
    if (!st.wheel_surface[w]) continue;
    const double pitch = st.wheel_surface[w]->attitude.pitch_rad;
    if (!(pitch == last_pitch)) {  // the wheels of a pair share their surface
      sp = std::sin(pitch);
      cp = std::cos(pitch);
      last_pitch = pitch;
    }
    out.point[out.n] = {xs[w] + ContactShift(robot, rs, sp, cp), ys[w], 0.0};  // §3.2
    out.wheel[out.n++] = w;
  }
  const Vector3d G_C(rs.W_c.x(), -rs.W_c.y(), -rs.W_c.z());  // gravity in C (I2)
  out.force = G_C;
  out.moment = rs.cog_C.cross(G_C);
  if (st.ee == RobotContactState::EndEffector::kPressing) {
    const Vector3d n_ee = rs.R_WC.transpose() * AttitudeMatrix(st.ee_surface.attitude).col(2);
    const Vector3d F5 = st.ee_force_N * n_ee;  // eqs 11–13
    out.force += F5;
    out.moment += rs.ee_C.cross(F5);
  } else if (st.ee == RobotContactState::EndEffector::kContact) {
    out.point[out.n] = rs.ee_C;
    out.wheel[out.n++] = -1;
  }
  return out;
}

}  // namespace internal

ContactMarginInput RobotContacts(const RobotContactState& st) {
  const internal::RobotState rs = internal::MakeRobotState(st.robot, st.robot_attitude, st.arm);
  const internal::RobotLoad load = internal::RobotLoadOf(st, rs);
  ContactMarginInput in;
  for (std::size_t k = 0; k < load.n; ++k) {
    PointContact c;
    c.point_m = load.point[k];
    const int w = load.wheel[k];
    if (w >= 0) {
      const Surface& s = *st.wheel_surface[w];
      c.normal = rs.R_WC.transpose() * AttitudeMatrix(s.attitude).col(2);
      c.mu_s = s.mu_s;
      c.surface = st.wheel_surface_id[w];
    } else {
      c.normal = rs.R_WC.transpose() * AttitudeMatrix(st.ee_surface.attitude).col(2);
      c.mu_s = 0.0;  // the paper's end effector slides freely (§8)
      c.surface = st.ee_surface_id;
    }
    in.contacts.push_back(c);
  }
  in.force_N = load.force;
  in.moment_Nm = load.moment;
  return in;
}

SlipResult EvaluateSlipByContactSet(const SlipInput& in, const std::array<bool, 4>& touching,
                                    const ContactMarginOptions& options) {
  RobotContactState st = ContactStateOf(in);
  for (int w = 0; w < 4; ++w)
    if (!touching[w]) st.wheel_surface[w].reset();
  const ContactMarginInput ci = RobotContacts(st);
  const ContactMarginResult m = EvaluateContactMargin(ci, options);
  SlipResult r;
  r.contact_case = in.contact_case;
  if (m.status == ContactMarginStatus::kInvalidInput) {
    r.status = SlipStatus::kDegenerate;
    return r;
  }
  if (!m.ok()) {
    r.status = SlipStatus::kLiftOff;
    return r;
  }
  r.status = SlipStatus::kOk;
  std::array<Vector3d, 2> F{Vector3d::Zero(), Vector3d::Zero()};
  std::array<Vector3d, 2> n{};
  std::array<double, 2> worst{0.0, 0.0};
  std::array<bool, 2> has{false, false};
  for (size_t i = 0; i < ci.contacts.size(); ++i) {
    if (ci.contacts[i].mu_s == 0.0) continue;  // the end effector
    const int s = ci.contacts[i].surface == 2 ? 1 : 0;
    F[s] += m.force_N[i];
    n[s] = ci.contacts[i].normal;
    worst[s] = std::max(worst[s], m.fraction[i]);
    has[s] = true;
  }
  for (int s = 0; s < 2; ++s) {
    if (!has[s]) continue;
    const double N = n[s].dot(F[s]);
    const double mu = N > 0.0 ? (F[s] - N * n[s]).norm() / N : 0.0;
    (s == 0 ? r.N_s1 : r.N_s2) = N;
    (s == 0 ? r.mu1 : r.mu2) = mu;
    (s == 0 ? r.Is1 : r.Is2) = std::clamp(1.0 - worst[s], 0.0, 1.0);
  }
  r.Isg = *m.margin;
  r.beyond_limit = m.beyond_limit;
  return r;
}

RobotContactState ContactStateOf(const SlipInput& input) {
  RobotContactState st;
  st.robot = input.robot;
  st.robot_attitude = input.robot_attitude;
  st.arm = input.arm;
  const Surface& s1 = input.surfaces[0];
  const Surface& s2 = input.surfaces[1];
  // Which wheels are on S2 (1) and which on S1 (0), in WheelId order FL, FR, RL, RR.
  std::array<int, 4> on{};
  switch (input.contact_case) {
    case ContactCase::kFront: on = {1, 1, 0, 0}; break;
    case ContactCase::kRear: on = {0, 0, 1, 1}; break;
    case ContactCase::kRight: on = {0, 1, 0, 1}; break;
    case ContactCase::kLeft: on = {1, 0, 1, 0}; break;
    case ContactCase::kTwoWheel: {
      const int sp = input.two_wheel.surface == 2 ? 1 : 0;
      std::array<bool, 4> present{};
      switch (input.two_wheel.pair) {
        case SupportPair::kRear: present = {false, false, true, true}; break;
        case SupportPair::kFront: present = {true, true, false, false}; break;
        case SupportPair::kRight: present = {false, true, false, true}; break;
        case SupportPair::kLeft: present = {true, false, true, false}; break;
      }
      for (int w = 0; w < 4; ++w) {
        if (present[w]) st.wheel_surface[w] = sp ? s2 : s1;
        st.wheel_surface_id[w] = sp + 1;
      }
      st.ee = RobotContactState::EndEffector::kContact;
      st.ee_surface = input.ee.surface == 2 ? s2 : s1;
      st.ee_surface_id = input.ee.surface;
      return st;
    }
  }
  for (int w = 0; w < 4; ++w) {
    st.wheel_surface[w] = on[w] ? s2 : s1;
    st.wheel_surface_id[w] = on[w] + 1;
  }
  if (input.ee.force_N != 0.0) {
    st.ee = RobotContactState::EndEffector::kPressing;
    st.ee_force_N = input.ee.force_N;
    st.ee_surface = input.ee.surface == 2 ? s2 : s1;
    st.ee_surface_id = input.ee.surface;
  }
  return st;
}

}  // namespace slipnav::slip
