// Which wheels carry load: the rigid chassis on four compliant contacts (docs/contact-margin.md G9).

#include "slipnav/slip/wheel_loads.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace slipnav::slip {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::Vector4d;

constexpr double kInf = std::numeric_limits<double>::infinity();

// A range of twist offsets τ (added to the nominal twist) [m].
struct Interval {
  double lo{-kInf}, hi{kInf};
  bool Empty() const { return !(lo <= hi); }
  bool Meets(double a, double b) const { return !Empty() && lo <= b && hi >= a; }
  // τ with c0 + slope·τ ≥ 0 (a load) or ≤ 0 (a compression) kept: one half-line.
  void KeepNonNegative(double c0, double slope, double eps) {
    if (std::abs(slope) <= eps) {
      if (c0 < -eps) lo = kInf, hi = -kInf;
      return;
    }
    const double t = -c0 / slope;
    if (slope > 0.0) lo = std::max(lo, t);
    else hi = std::min(hi, t);
  }
};

// G9a's matrix A = [1; x_i; y_i] (3 × 4) and right-hand side b.
struct Statics {
  Eigen::Matrix<double, 3, 4> A;
  Vector3d b;
  double k{0.0};  // each contact's stiffness [N/m]
  Vector4d g, s;  // ground gaps, unit twist mode
};

// The columns of A (or entries of v) of the three wheels other than `lifted`, in WheelId order.
Matrix3d ThreeColumns(const Eigen::Matrix<double, 3, 4>& A, int lifted) {
  Matrix3d m;
  for (int c = 0, j = 0; c < 4; ++c)
    if (c != lifted) m.col(j++) = A.col(c);
  return m;
}
Vector3d ThreeEntries(const Vector4d& v, int lifted) {
  Vector3d t;
  for (int c = 0, j = 0; c < 4; ++c)
    if (c != lifted) t[j++] = v[c];
  return t;
}

// G9a on the three wheels other than `lifted`: their loads (0 for `lifted`), or nullopt where the
// three contacts are collinear.
std::optional<std::array<double, 4>> ThreeWheelLoads(const Eigen::Matrix<double, 3, 4>& A, const Vector3d& b, int lifted) {
  const Matrix3d At = ThreeColumns(A, lifted);
  if (!At.allFinite() || !b.allFinite() || !(std::abs(At.determinant()) > 1e-12)) return std::nullopt;
  const Vector3d nT = At.partialPivLu().solve(b);
  std::array<double, 4> loads{};
  for (int c = 0, j = 0; c < 4; ++c)
    if (c != lifted) loads[c] = nT[j++];
  return loads;
}

bool MakeStatics(const ChassisSupportInput& in, Statics* st) {
  for (int w = 0; w < 4; ++w) {
    st->A.col(w) << 1.0, in.contact_xy_m[w].x(), in.contact_xy_m[w].y();
    st->g[w] = in.ground_gap_m[w];
  }
  const double load = -in.force_N.z();
  st->b << load, in.moment_Nm.y(), -in.moment_Nm.x();
  if (!st->A.allFinite() || !st->g.allFinite() || !st->b.allFinite()) return false;
  if (!(load > 0.0) || !(in.deflection_m > 0.0) || !std::isfinite(in.deflection_m) ||
      !(in.height_uncertainty_m >= 0.0) || !std::isfinite(in.height_uncertainty_m))
    return false;
  st->k = 0.25 * load / in.deflection_m;
  // The twist mode: the null vector of A, by cofactors (A has rank 3 for any chassis whose
  // contacts are not collinear).
  for (int i = 0; i < 4; ++i) st->s[i] = (i % 2 == 0 ? 1.0 : -1.0) * ThreeColumns(st->A, i).determinant();
  const double norm = st->s.norm();
  if (!(norm > 1e-12)) return false;
  st->s /= norm;
  if (st->s[0] < 0.0) st->s = -st->s;
  return true;
}

// All four loaded (G9b): the loads at offset τ are N_eq − k (γ + τ) s.
Interval QuadInterval(const Statics& st, double gamma, Vector4d* n_eq) {
  *n_eq = st.A.transpose() * (st.A * st.A.transpose()).ldlt().solve(st.b);
  Interval r;
  const double eps = 1e-12 * st.b[0];
  for (int i = 0; i < 4; ++i) r.KeepNonNegative((*n_eq)[i] - st.k * gamma * st.s[i], -st.k * st.s[i], eps);
  return r;
}

// Three loaded, `lifted` not: its loads from G9a alone; consistent where they are ≥ 0 and the
// lifted wheel's spring is not compressed by the chassis' plane through the other three.
Interval TripleInterval(const Statics& st, int lifted, std::array<double, 4>* loads) {
  const std::optional<std::array<double, 4>> n = ThreeWheelLoads(st.A, st.b, lifted);
  if (!n) return {kInf, -kInf};
  *loads = *n;
  for (int c = 0; c < 4; ++c)
    if ((*loads)[c] < -1e-12 * st.b[0]) return {kInf, -kInf};
  // The chassis' plane h = αᵀ[1, x, y] presses each loaded spring by N/k: Aᵀ_T α = g_T + N_T / k.
  const Eigen::PartialPivLU<Matrix3d> lut(ThreeColumns(st.A, lifted).transpose());
  const Vector4d n4 = Eigen::Map<const Vector4d>(loads->data());
  const Vector3d alpha = lut.solve(ThreeEntries(st.g, lifted) + ThreeEntries(n4, lifted) / st.k);
  const Vector3d dalpha = lut.solve(ThreeEntries(st.s, lifted));
  const Vector3d aj = st.A.col(lifted);
  // Compression at the lifted wheel, h_j − g_j, must stay ≤ 0: −(h_j − g_j) ≥ 0.
  Interval r;
  r.KeepNonNegative(-(aj.dot(alpha) - st.g[lifted]), -(aj.dot(dalpha) - st.s[lifted]), 1e-15);
  return r;
}

}  // namespace

int WheelSet::Lifted() const {
  for (int w = 0; w < 4; ++w)
    if (!loaded[w]) return w;
  return -1;
}

std::optional<std::array<double, 4>> TripleLoads(const ChassisSupportInput& in, int lifted) {
  Eigen::Matrix<double, 3, 4> A;
  for (int w = 0; w < 4; ++w) A.col(w) << 1.0, in.contact_xy_m[w].x(), in.contact_xy_m[w].y();
  return ThreeWheelLoads(A, Vector3d(-in.force_N.z(), in.moment_Nm.y(), -in.moment_Nm.x()), lifted);
}

ChassisSupportInput ChassisSupportOf(const ContactMarginInput& wheels, const std::array<double, 4>& ground_gap_m,
                                     double deflection_m, double height_uncertainty_m) {
  ChassisSupportInput in;
  for (int w = 0; w < 4; ++w) {
    in.contact_xy_m[w] = wheels.contacts[static_cast<std::size_t>(w)].point_m.head<2>();
    in.ground_gap_m[w] = ground_gap_m[w];
  }
  in.force_N = wheels.force_N;
  in.moment_Nm = wheels.moment_Nm;
  in.deflection_m = deflection_m;
  in.height_uncertainty_m = height_uncertainty_m;
  return in;
}

ChassisSupport SupportingWheels(const ChassisSupportInput& in) {
  ChassisSupport out;
  Statics st;
  if (!MakeStatics(in, &st)) return out;
  // Heights each off by at most u move the twist by at most u·Σ|s_i| (all off by u, in s's signs).
  const double gamma = st.s.dot(st.g), u = in.height_uncertainty_m * st.s.lpNorm<1>();
  out.twist_m = gamma;
  // Five sets: all four, then each wheel lifted; each consistent over an interval of τ.
  std::array<WheelSet, 5> sets;
  std::array<Interval, 5> range;
  Vector4d n_eq;
  range[0] = QuadInterval(st, gamma, &n_eq);
  // The quad's loads where it holds nearest the nominal twist.
  const double tau = range[0].Empty() ? 0.0 : std::clamp(0.0, range[0].lo, range[0].hi);
  for (int w = 0; w < 4; ++w) sets[0].load_N[w] = std::max(0.0, n_eq[w] - st.k * (gamma + tau) * st.s[w]);
  for (int j = 0; j < 4; ++j) {
    sets[j + 1].loaded[j] = false;
    range[j + 1] = TripleInterval(st, j, &sets[j + 1].load_N);
  }
  // The nominal set: the one consistent at τ = 0 (at a boundary between two, the first met).
  const double eps = 1e-12;
  for (int k = 0; k < 5 && !out.nominal; ++k)
    if (range[k].Meets(-eps, eps)) out.nominal = sets[k];
  if (!out.nominal) return out;
  out.candidates.push_back(*out.nominal);
  for (int k = 0; k < 5; ++k)
    if (range[k].Meets(-u - eps, u + eps) && sets[k].loaded != out.nominal->loaded) out.candidates.push_back(sets[k]);
  return out;
}

}  // namespace slipnav::slip
