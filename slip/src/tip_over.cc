// The force-angle tip-over margin (tip_over.h, docs/tip-over.md T1–T3).

#include "slipnav/slip/tip_over.h"

#include <algorithm>
#include <cmath>
#include <numeric>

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

// The support polygon seen from above (along −f): indices of the convex hull's vertices,
// clockwise, collinear and coincident points left out (Andrew's monotone chain, reversed).
std::vector<int> ClockwiseHull(const std::vector<Vector3d>& p, const Vector3d& up, double scale) {
  Vector3d e1 = up.unitOrthogonal();
  const Vector3d e2 = up.cross(e1);
  std::vector<Vector2d> q(p.size());
  for (size_t i = 0; i < p.size(); ++i) q[i] = {p[i].dot(e1), p[i].dot(e2)};
  std::vector<int> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return q[a].x() < q[b].x() || (q[a].x() == q[b].x() && q[a].y() < q[b].y());
  });
  const double eps = 1e-12 * scale * scale;  // a turn this small is a straight line
  std::vector<int> hull;
  for (int pass = 0; pass < 2; ++pass) {  // lower chain, then upper chain: counter-clockwise
    const size_t start = hull.size();
    for (int k = 0; k < static_cast<int>(order.size()); ++k) {
      const int i = pass == 0 ? order[k] : order[order.size() - 1 - k];
      while (hull.size() >= start + 2 && Turn(q[hull[hull.size() - 2]], q[hull.back()], q[i]) <= eps) hull.pop_back();
      hull.push_back(i);
    }
    hull.pop_back();  // the chain's last point starts the other chain
  }
  // Coincident projections: keep one of them.
  std::vector<int> out;
  for (int i : hull)
    if (out.empty() || (q[i] - q[out.back()]).norm() > 1e-9 * scale) out.push_back(i);
  if (out.size() > 1 && (q[out.front()] - q[out.back()]).norm() <= 1e-9 * scale) out.pop_back();
  std::reverse(out.begin(), out.end());
  return out;
}

// θ_i and β_i of the axis from a to b (T1–T3).
void AxisAngle(const Vector3d& a, const Vector3d& b, const TipOverInput& in, double* theta, double* beta) {
  const Vector3d axis = (b - a).normalized();
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - axis * axis.transpose();
  const Vector3d l = P * (b - in.cog_m);  // T1
  const double l_norm = l.norm();
  if (l_norm < 1e-12) {  // the CoG on the axis: balanced on it
    *theta = 0.0;
    *beta = 0.0;
    return;
  }
  const Vector3d l_hat = l / l_norm;
  const Vector3d f = P * in.force_N + l_hat.cross(axis * axis.dot(in.moment_Nm)) / l_norm;  // T2
  const double f_norm = f.norm();
  if (f_norm < 1e-12 * std::max(1.0, in.force_N.norm())) {  // nothing tips the body about this axis
    *theta = kPi;
    *beta = 0.0;
    return;
  }
  const Vector3d f_hat = f / f_norm;
  const double sigma = l_hat.cross(f_hat).dot(axis) < 0.0 ? 1.0 : -1.0;  // T3, the axes clockwise from above
  *theta = sigma * std::acos(std::clamp(f_hat.dot(l_hat), -1.0, 1.0));
  const Vector3d d = -l + l.dot(f_hat) * f_hat;
  *beta = *theta * d.norm() * f_norm;
}

}  // namespace

TipOverResult EvaluateTipOver(const TipOverInput& in) {
  TipOverResult r;
  if (in.support_m.size() < 2) {
    r.message = "need at least two supports";
    return r;
  }
  for (size_t i = 0; i < in.support_m.size(); ++i)
    if (!Finite(in.support_m[i])) {
      r.message = "support " + std::to_string(i) + " is not finite";
      return r;
    }
  if (!Finite(in.cog_m) || !Finite(in.force_N) || !Finite(in.moment_Nm)) {
    r.message = "the CoG, force or moment is not finite";
    return r;
  }
  if (!(in.force_N.norm() > 0.0)) {
    r.message = "no force: nothing to tip the body";
    return r;
  }
  double scale = 0.0;
  for (const Vector3d& p : in.support_m) scale = std::max(scale, (p - in.cog_m).norm());
  const std::vector<int> hull = ClockwiseHull(in.support_m, -in.force_N.normalized(), std::max(scale, 1e-3));
  r.status = TipOverStatus::kOk;
  if (hull.size() < 2) {  // every support on one line along the force: balanced on a point
    r.angle_rad = 0.0;
    r.axis = {hull.empty() ? 0 : hull[0], hull.empty() ? 0 : hull[0]};
    return r;
  }
  // A polygon of two vertices is a segment: its two edges, both ways, are the two axes.
  r.angle_rad = kPi;
  const size_t n = hull.size();
  for (size_t k = 0; k < n; ++k) {
    const int a = hull[k], b = hull[(k + 1) % n];
    double theta = 0.0, beta = 0.0;
    AxisAngle(in.support_m[a], in.support_m[b], in, &theta, &beta);
    r.axis_angle_rad.push_back(theta);
    if (theta < r.angle_rad) {
      r.angle_rad = theta;
      r.beta_Nm = beta;
      r.axis = {a, b};
    }
  }
  return r;
}

namespace {

// The force angle of a robot state: its contacts, its CoG (eq 4), its load reduced to the CoG.
TipOverResult RobotStateTipOver(const RobotContactState& st) {
  const ContactMarginInput c = RobotContacts(st);
  TipOverInput in;
  for (const PointContact& pc : c.contacts) in.support_m.push_back(pc.point_m);
  in.cog_m = internal::MakeRobotState(st.robot, st.robot_attitude, st.arm).cog_C;
  in.force_N = c.force_N;
  in.moment_Nm = c.moment_Nm - in.cog_m.cross(c.force_N);  // about the CoG
  return EvaluateTipOver(in);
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
