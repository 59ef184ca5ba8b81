// The force-angle tip-over margin (tip_over.h, docs/tip-over.md T1–T3).

#include "slipnav/slip/tip_over.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Geometry>

#include "model_internal.h"

namespace slipnav::slip {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;


bool Finite(const Vector3d& v) { return v.allFinite(); }

// 2-D cross product of (a − o) and (b − o): > 0 for a left turn.
double Turn(const Vector2d& o, const Vector2d& a, const Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Up to this many supports the hull works in arrays on the stack (a robot has four or five).
constexpr std::size_t kSmall = 8;

// Indices of points, on the stack for a few and on the heap beyond.
class Indices {
 public:
  explicit Indices(std::size_t capacity) {
    if (capacity > small_.size()) heap_.resize(capacity);
  }
  int* data() { return heap_.empty() ? small_.data() : heap_.data(); }

 private:
  std::array<int, 2 * kSmall + 2> small_{};
  std::vector<int> heap_;
};

// The support polygon seen from above (along −f): indices of the convex hull's vertices,
// clockwise, collinear and coincident points left out (Andrew's monotone chain, reversed). Equal
// projections are ordered by index, so that the hull does not depend on the sort's algorithm. The
// hull's indices go to `out_store` (n of them at most); returns their count.
std::size_t ClockwiseHull(const Vector3d* p, std::size_t n, const Vector3d& up, double scale, Indices* out_store) {
  Vector3d e1 = up.unitOrthogonal();
  const Vector3d e2 = up.cross(e1);
  std::array<Vector2d, kSmall> q_small;
  std::vector<Vector2d> q_heap(n > kSmall ? n : 0);
  Vector2d* q = n > kSmall ? q_heap.data() : q_small.data();
  for (size_t i = 0; i < n; ++i) q[i] = {p[i].dot(e1), p[i].dot(e2)};
  Indices order_store(n), hull_store(2 * n + 2);
  int* order = order_store.data();
  for (size_t i = 0; i < n; ++i) order[i] = static_cast<int>(i);
  const auto before = [&](int a, int b) {
    return q[a].x() < q[b].x() || (q[a].x() == q[b].x() && (q[a].y() < q[b].y() || (q[a].y() == q[b].y() && a < b)));
  };
  std::sort(order, order + n, before);
  const double eps = 1e-12 * scale * scale;  // a turn this small is a straight line
  int* hull = hull_store.data();
  std::size_t size = 0;
  for (int pass = 0; pass < 2; ++pass) {  // lower chain, then upper chain: counter-clockwise
    const size_t start = size;
    for (size_t k = 0; k < n; ++k) {
      const int i = pass == 0 ? order[k] : order[n - 1 - k];
      while (size >= start + 2 && Turn(q[hull[size - 2]], q[hull[size - 1]], q[i]) <= eps) --size;
      hull[size++] = i;
    }
    --size;  // the chain's last point starts the other chain
  }
  // Coincident projections (closer than 1e-9·scale): keep one of them.
  const double coincident2 = (1e-9 * scale) * (1e-9 * scale);
  int* out = out_store->data();
  std::size_t m = 0;
  for (std::size_t k = 0; k < size; ++k) {
    const int i = hull[k];
    if (m == 0 || (q[i] - q[out[m - 1]]).squaredNorm() > coincident2) out[m++] = i;
  }
  if (m > 1 && (q[out[0]] - q[out[m - 1]]).squaredNorm() <= coincident2) --m;
  std::reverse(out, out + m);
  return m;
}

// θ_i of the axis from a to b (T1–T3), and what β_i needs of it (Beta() gives β_i: only the
// critical axis needs it). With P = I − aaᵀ the projection off the axis: l = P(b − c) (T1), and
// f = P·f + (l̂ × a)(a·m)/|l| = P·f + (l × a)(a·m)/|l|² (T2), so that no unit vector is formed.
struct Axis {
  double theta{0.0};
  double l2{0.0}, lf{0.0}, f2{0.0};  // |l|², l·f, |f|²
  double Beta() const {              // β = θ·|d|·|f|, |d|² = |l|² − (l·f)²/|f|²
    if (!(f2 > 0.0)) return 0.0;
    return theta * std::sqrt(std::max(0.0, l2 - lf * lf / f2)) * std::sqrt(f2);
  }
};

// The load of the force angle: the CoG, the net non-support force and moment about the CoG.
struct Load {
  const Vector3d& cog;
  const Vector3d& force;
  const Vector3d& moment;
};

Axis AxisAngle(const Vector3d& a, const Vector3d& b, const Load& in) {
  Axis out;
  const Vector3d axis = (b - a).normalized();
  const Vector3d r = b - in.cog;
  const Vector3d l = r - axis * axis.dot(r);  // T1
  const double l2 = l.squaredNorm();
  if (l2 < 1e-24) return out;  // the CoG on the axis: balanced on it
  const Vector3d f = in.force - axis * axis.dot(in.force) + l.cross(axis) * (axis.dot(in.moment) / l2);  // T2
  const double f2 = f.squaredNorm();
  const double scale = std::max(1.0, in.force.norm());
  if (f2 < 1e-24 * scale * scale) {  // nothing tips the body about this axis
    out.theta = kPi;
    return out;
  }
  const double lf = l.dot(f);
  const double sigma = l.cross(f).dot(axis) < 0.0 ? 1.0 : -1.0;  // T3, the axes clockwise from above
  out.theta = sigma * std::acos(std::clamp(lf / std::sqrt(l2 * f2), -1.0, 1.0));
  out.l2 = l2;
  out.lf = lf;
  out.f2 = f2;
  return out;
}

// T1–T3 over `n` supports: EvaluateTipOver() on arrays.
TipOverResult ForceAngle(const Vector3d* support, std::size_t n, const Load& load) {
  TipOverResult r;
  if (n < 2) {
    r.message = "need at least two supports";
    return r;
  }
  for (size_t i = 0; i < n; ++i)
    if (!Finite(support[i])) {
      r.message = "support " + std::to_string(i) + " is not finite";
      return r;
    }
  if (!Finite(load.cog) || !Finite(load.force) || !Finite(load.moment)) {
    r.message = "the CoG, force or moment is not finite";
    return r;
  }
  if (!(load.force.norm() > 0.0)) {
    r.message = "no force: nothing to tip the body";
    return r;
  }
  double scale2 = 0.0;  // the farthest support from the CoG, squared
  for (std::size_t i = 0; i < n; ++i) scale2 = std::max(scale2, (support[i] - load.cog).squaredNorm());
  const double scale = std::sqrt(scale2);
  Indices hull_store(2 * n + 2);
  const std::size_t m = ClockwiseHull(support, n, -load.force.normalized(), std::max(scale, 1e-3), &hull_store);
  const int* hull = hull_store.data();
  r.status = TipOverStatus::kOk;
  if (m < 2) {  // every support on one line along the force: balanced on a point
    r.angle_rad = 0.0;
    r.axis = {m == 0 ? 0 : hull[0], m == 0 ? 0 : hull[0]};
    return r;
  }
  // A polygon of two vertices is a segment: its two edges, both ways, are the two axes.
  r.angle_rad = kPi;
  r.axis_angle_rad.reserve(m);
  Axis critical;
  for (size_t k = 0; k < m; ++k) {
    const int a = hull[k], b = hull[(k + 1) % m];
    const Axis axis = AxisAngle(support[a], support[b], load);
    r.axis_angle_rad.push_back(axis.theta);
    if (axis.theta < r.angle_rad) {
      r.angle_rad = axis.theta;
      critical = axis;
      r.axis = {a, b};
    }
  }
  r.beta_Nm = critical.Beta();
  return r;
}

}  // namespace

TipOverResult EvaluateTipOver(const TipOverInput& in) {
  return ForceAngle(in.support_m.data(), in.support_m.size(), Load{in.cog_m, in.force_N, in.moment_Nm});
}

namespace {

// The force angle of a robot state: its contacts' points, its CoG (eq 4), its load reduced to the
// CoG — RobotContacts()'s points, force and moment (internal::RobotLoadOf), without the contacts'
// normals, which the force angle does not use.
TipOverResult RobotStateTipOver(const RobotContactState& st) {
  const internal::RobotState rs = internal::MakeRobotState(st.robot, st.robot_attitude, st.arm);
  const internal::RobotLoad load = internal::RobotLoadOf(st, rs);
  const Vector3d moment_cog = load.moment - rs.cog_C.cross(load.force);  // about the CoG
  return ForceAngle(load.point.data(), load.n, Load{rs.cog_C, load.force, moment_cog});
}

}  // namespace

double LevelTipAngle(const RobotModel& robot, const ArmState& arm) {
  RobotContactState level;
  level.robot = robot;
  level.arm = arm;
  for (auto& s : level.wheel_surface) s = Surface{};
  const TipOverResult l = RobotStateTipOver(level);
  return l.ok() ? l.angle_rad : 0.0;
}

RobotTipOver EvaluateRobotTipOver(const RobotContactState& state, double level_angle_rad) {
  RobotTipOver out;
  out.result = RobotStateTipOver(state);
  out.level_angle_rad = level_angle_rad;
  out.margin = out.result.ok() && level_angle_rad > 0.0 ? out.result.angle_rad / level_angle_rad : 0.0;
  return out;
}

RobotTipOver EvaluateRobotTipOver(const RobotContactState& state) {
  return EvaluateRobotTipOver(state, LevelTipAngle(state.robot, state.arm));
}

std::string_view ToString(TipOverStatus status) {
  switch (status) {
    case TipOverStatus::kOk: return "ok";
    case TipOverStatus::kInvalidInput: return "invalid_input";
  }
  return "?";
}

}  // namespace slipnav::slip
