// Pose → contacts → surfaces → settled chassis → slip core.

#include "slipnav/planner/pose_evaluator.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace slipnav::planner {

std::string_view ToString(Rejection r) {
  switch (r) {
    case Rejection::kNone: return "valid";
    case Rejection::kOffMap: return "off_map";
    case Rejection::kWheelOverGap: return "wheel_over_gap";
    case Rejection::kObstacleSurface: return "obstacle_surface";
    case Rejection::kUnsupportedSplit: return "unsupported_split";
    case Rejection::kLiftedWheel: return "lifted_wheel";
    case Rejection::kModelFailure: return "model_failure";
    case Rejection::kBelowThreshold: return "isg_below_threshold";
    case Rejection::kCollision: return "collision";
    case Rejection::kCount: break;
  }
  return "?";
}

namespace {

// The support plane of four contacts: z = a·x + b·y + c by least squares (3 × 3 normal equations,
// relative to the centroid so that c drops out); returns the largest perpendicular distance of a
// contact from it.
double SupportPlane(const std::array<Eigen::Vector3d, 4>& p_W, Eigen::Vector3d* centroid, Eigen::Vector3d* n) {
  *centroid = Eigen::Vector3d::Zero();
  for (const auto& p : p_W) *centroid += p / 4.0;
  double sxx = 0, sxy = 0, syy = 0, sxz = 0, syz = 0;
  for (const auto& p : p_W) {
    const Eigen::Vector3d d = p - *centroid;
    sxx += d.x() * d.x(); sxy += d.x() * d.y(); syy += d.y() * d.y();
    sxz += d.x() * d.z(); syz += d.y() * d.z();
  }
  const double det = sxx * syy - sxy * sxy;  // > 0: the contacts span a rectangle
  const double a = (sxz * syy - syz * sxy) / det, b = (syz * sxx - sxz * sxy) / det;
  *n = Eigen::Vector3d(-a, -b, 1.0).normalized();
  double worst = 0.0;
  for (const auto& p : p_W) worst = std::max(worst, std::abs(n->dot(p - *centroid)));
  return worst;
}

}  // namespace

PoseEvaluator::PoseEvaluator(std::shared_ptr<const maps::TerrainMap> map, slip::RobotModel robot,
                             PoseEvaluatorOptions options)
    : map_(std::move(map)), robot_(std::move(robot)), options_(options) {
  const double y = 0.5 * robot_.track_m;
  contacts_C_ = {Eigen::Vector2d(robot_.x_front_m, y), Eigen::Vector2d(robot_.x_front_m, -y),
                 Eigen::Vector2d(-robot_.x_rear_m, y), Eigen::Vector2d(-robot_.x_rear_m, -y)};
}

PoseVerdict PoseEvaluator::Evaluate(double x, double y, double yaw) const {
  PoseVerdict v;
  const double c = std::cos(yaw), s = std::sin(yaw);
  std::array<Eigen::Vector2d, 4> q_W;
  std::array<std::array<maps::SurfaceId, 5>, 4> cand;  // [0]: the surface at the point; then within edge_snap_m
  const Eigen::Vector2d lo = map_->min_xy(), hi = map_->max_xy();
  const double snap = options_.edge_snap_m;
  for (int w = 0; w < 4; ++w) {
    const Eigen::Vector2d& q = contacts_C_[w];
    const double px = x + c * q.x() - s * q.y(), py = y + s * q.x() + c * q.y();
    if (!(px >= lo.x() && px <= hi.x() && py >= lo.y() && py <= hi.y())) {
      v.rejection = Rejection::kOffMap;
      return v;
    }
    q_W[w] = {px, py};
    cand[w][0] = map_->SurfaceAt(px, py);
    if (cand[w][0] == maps::kNoSurface) {
      v.rejection = Rejection::kWheelOverGap;
      return v;
    }
    if (!map_->surfaces()[cand[w][0]].traversable) {
      v.rejection = Rejection::kObstacleSurface;
      return v;
    }
    static constexpr double kDirs[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    // Far from its surface's boundary a wheel has no other surface within the snap distance.
    const bool near_boundary =
        snap > 0.0 && maps::DistanceToBoundaryXY(map_->surfaces()[cand[w][0]].boundary_W, px, py) <= snap;
    for (int k = 0; k < 4; ++k) {
      if (!near_boundary) {
        cand[w][k + 1] = cand[w][0];
        continue;
      }
      const maps::SurfaceId id = map_->SurfaceAt(px + snap * kDirs[k][0], py + snap * kDirs[k][1]);
      cand[w][k + 1] = (id != maps::kNoSurface && map_->surfaces()[id].traversable) ? id : cand[w][0];
    }
  }
  auto has = [&](int w, maps::SurfaceId id) {
    return std::find(cand[w].begin(), cand[w].end(), id) != cand[w].end();
  };
  auto agree = [&](int w, maps::SurfaceId id) { return cand[w][0] == id ? 1 : 0; };
  // Which wheels share a surface — one surface, a front/rear split, a left/right split — choosing,
  // among the surfaces within edge_snap_m of each wheel, the assignment that keeps the most wheels
  // on the surface actually under them. Anything else is not covered by the model.
  int best = -1;
  maps::SurfaceId s1 = cand[0][0], s2 = cand[0][0];
  for (int w = 0; w < 4; ++w)
    for (maps::SurfaceId id : cand[w]) {
      if (has(0, id) && has(1, id) && has(2, id) && has(3, id)) {
        const int score = 2 * (agree(0, id) + agree(1, id) + agree(2, id) + agree(3, id)) + 1;  // prefer one surface
        if (score > best) { best = score; s1 = s2 = id; v.single_surface = true; v.contact_case = slip::ContactCase::kFront; }
      }
    }
  for (maps::SurfaceId f : cand[0])
    for (maps::SurfaceId r : cand[2]) {
      if (f == r || !has(1, f) || !has(3, r)) continue;
      const int score = 2 * (agree(0, f) + agree(1, f) + agree(2, r) + agree(3, r));
      if (score > best) { best = score; s1 = r; s2 = f; v.single_surface = false; v.contact_case = slip::ContactCase::kFront; }
    }
  for (maps::SurfaceId l : cand[0])
    for (maps::SurfaceId r : cand[1]) {
      if (l == r || !has(2, l) || !has(3, r)) continue;
      const int score = 2 * (agree(0, l) + agree(2, l) + agree(1, r) + agree(3, r));
      if (score > best) { best = score; s1 = l; s2 = r; v.single_surface = false; v.contact_case = slip::ContactCase::kRight; }
    }
  if (best < 0) {
    v.wheel_surface = {cand[0][0], cand[1][0], cand[2][0], cand[3][0]};
    if (options_.contact_set && !options_.slope_only) {
      EvaluateContactSet(yaw, q_W, v.wheel_surface, &v);
      return v;
    }
    v.rejection = Rejection::kUnsupportedSplit;
    return v;
  }
  // Front case: front pair (FL, FR) on S2; right case: right pair (FR, RR) on S2.
  if (v.single_surface) v.wheel_surface = {s1, s1, s1, s1};
  else if (v.contact_case == slip::ContactCase::kFront) v.wheel_surface = {s2, s2, s1, s1};
  else v.wheel_surface = {s1, s2, s1, s2};
  // The chassis rests on the terrain actually under the wheels (the surface at each point), whatever
  // surface the model assigns a wheel within edge_snap_m of an edge.
  std::array<Eigen::Vector3d, 4> p_W;
  for (int w = 0; w < 4; ++w)
    p_W[w] = {q_W[w].x(), q_W[w].y(), map_->surfaces()[cand[w][0]].HeightAt(q_W[w].x(), q_W[w].y())};
  // Support plane through the four contacts; a contact farther than the compliance tolerance means
  // a wheel is lifted (the rigid chassis rests on three).
  Eigen::Vector3d centroid, n;
  const double worst = SupportPlane(p_W, &centroid, &n);
  if (worst > options_.compliance_tol_m) {
    if (options_.arm_support && robot_.has_arm &&
        SettleOnArm(yaw, q_W, {cand[0][0], cand[1][0], cand[2][0], cand[3][0]}, &v))
      return v;
    if (options_.contact_set && !options_.slope_only) {
      v = PoseVerdict{};
      EvaluateContactSet(yaw, q_W, {cand[0][0], cand[1][0], cand[2][0], cand[3][0]}, &v);
      return v;
    }
    v.rejection = Rejection::kLiftedWheel;
    return v;
  }
  v.robot = maps::SurfaceAttitudeForHeading(n, yaw);
  if (options_.arm_support && robot_.has_arm) {
    // A lowered end effector may touch the ground before the wheels do: with the chassis on the
    // four contacts, is it below the ground under it? Then the chassis rests on a pair and the end
    // effector instead (or, when no pair can carry it there, the pose is not covered).
    const slip::ArmState& arm = *options_.arm_support;
    const Eigen::Vector3d h(std::cos(yaw), std::sin(yaw), 0.0);
    const Eigen::Vector3d xa = (h - h.dot(n) * n).normalized(), ya = n.cross(xa);
    const Eigen::Vector3d oc = centroid - 0.5 * (robot_.x_front_m - robot_.x_rear_m) * xa;
    const Eigen::Vector3d e = oc + robot_.arm_a1_m * (std::cos(arm.theta1_rad) * xa + std::sin(arm.theta1_rad) * ya) +
                              (arm.d2_m.value_or(robot_.arm_d2c_m) - robot_.arm_d2c_m) * n;
    const auto ground = map_->HeightAt(e.x(), e.y());
    if (ground && e.z() < *ground - options_.compliance_tol_m) {
      if (SettleOnArm(yaw, q_W, {cand[0][0], cand[1][0], cand[2][0], cand[3][0]}, &v)) return v;
      v.rejection = Rejection::kLiftedWheel;
      return v;
    }
  }
  if (options_.slope_only) {
    v.isg = 1.0;
    for (maps::SurfaceId id : {s1, s2}) {
      const maps::PlanarSurface& sf = map_->surfaces()[id];
      const double isg_plane = 1.0 - std::tan(sf.InclinationRad()) / sf.mu_s;  // single-plane closed form
      v.isg = std::min(v.isg, std::max(0.0, isg_plane));
    }
    if (v.isg < options_.isg_threshold) v.rejection = Rejection::kBelowThreshold;
    CheckCollision(centroid, n, yaw, &v);
    return v;
  }

  slip::SlipInput in;
  in.contact_case = v.contact_case;
  in.robot = robot_;
  in.robot_attitude = v.robot;
  in.options = options_.slip;
  const maps::PlanarSurface& surf1 = map_->surfaces()[s1];
  const maps::PlanarSurface& surf2 = map_->surfaces()[s2];
  in.surfaces[0] = {maps::SurfaceAttitudeForHeading(surf1.n_W, yaw), surf1.mu_s};
  in.surfaces[1] = {maps::SurfaceAttitudeForHeading(surf2.n_W, yaw), surf2.mu_s};
  if (v.single_surface) in.robot_attitude = in.surfaces[0].attitude;  // the chassis lies on the plane
  v.slip = slip::EvaluateSlip(in);
  v.isg = v.slip.SafeIsg();
  if (!v.slip.ok()) {
    v.rejection = Rejection::kModelFailure;
  } else if (v.isg < options_.isg_threshold) {
    v.rejection = Rejection::kBelowThreshold;
  }
  CheckCollision(centroid, n, yaw, &v);
  return v;
}

void PoseEvaluator::EvaluateContactSet(double yaw, const std::array<Eigen::Vector2d, 4>& q_W,
                                       const std::array<maps::SurfaceId, 4>& under, PoseVerdict* v) const {
  v->wheel_surface = under;
  v->single_surface = false;
  std::array<Eigen::Vector3d, 4> p_W;
  for (int w = 0; w < 4; ++w)
    p_W[w] = {q_W[w].x(), q_W[w].y(), map_->surfaces()[under[w]].HeightAt(q_W[w].x(), q_W[w].y())};
  // The chassis on all four (their plane within the compliance tolerance of each), or on three with
  // the fourth wheel's ground below their plane: every such rest is a candidate.
  struct Rest {
    Eigen::Vector3d n, centroid;
    std::array<bool, 4> touching;
  };
  std::vector<Rest> rests;
  {
    Eigen::Vector3d c, n;
    if (SupportPlane(p_W, &c, &n) <= options_.compliance_tol_m) rests.push_back({n, c, {true, true, true, true}});
  }
  if (rests.empty()) {
    for (int drop = 0; drop < 4; ++drop) {
      std::array<int, 3> t{};
      int k = 0;
      for (int w = 0; w < 4; ++w)
        if (w != drop) t[k++] = w;
      Eigen::Vector3d n = (p_W[t[1]] - p_W[t[0]]).cross(p_W[t[2]] - p_W[t[0]]).normalized();
      if (n.z() < 0) n = -n;
      if (!(n.z() > 0.1)) continue;
      if (n.dot(p_W[drop] - p_W[t[0]]) >= 0.0) continue;  // the fourth wheel's ground is above: not a rest
      std::array<bool, 4> touching{true, true, true, true};
      touching[drop] = false;
      rests.push_back({n, (p_W[t[0]] + p_W[t[1]] + p_W[t[2]]) / 3.0, touching});
    }
  }
  if (rests.empty()) {
    v->rejection = Rejection::kLiftedWheel;
    return;
  }
  std::optional<double> lowest;
  const Rest* chosen = nullptr;
  bool any_beyond = false;
  for (const Rest& r : rests) {
    slip::RobotContactState st;
    st.robot = robot_;
    st.robot_attitude = maps::SurfaceAttitudeForHeading(r.n, yaw);
    if (options_.arm_support) st.arm = *options_.arm_support;
    for (int w = 0; w < 4; ++w) {
      if (!r.touching[w]) continue;
      const maps::PlanarSurface& sf = map_->surfaces()[under[w]];
      st.wheel_surface[w] = slip::Surface{maps::SurfaceAttitudeForHeading(sf.n_W, yaw), sf.mu_s};
      st.wheel_surface_id[w] = static_cast<int>(under[w]);
    }
    slip::ContactMarginOptions mo;
    mo.rho_tolerance = 1e-6;
    const slip::ContactMarginResult m = slip::EvaluateContactMargin(slip::RobotContacts(st), mo);
    // A rest the robot cannot hold even with the whole of every cone (ρ* > 1: it would tip onto
    // another rest, or over — only fictitious internal forces balance it there) is not where it
    // stands; if no rest holds, the state is unsafe.
    if (!m.ok() || m.beyond_limit) {
      any_beyond |= m.ok();
      continue;
    }
    if (!lowest || *m.margin < *lowest) {
      lowest = *m.margin;
      chosen = &r;
      v->contact_set = m;
      v->robot = st.robot_attitude;
      v->wheel_touching = r.touching;
    }
  }
  if (!lowest) {
    // No rest holds: slip (some rest balances with more than the cones) or tipping (none at all).
    v->rejection = any_beyond ? Rejection::kBelowThreshold : Rejection::kModelFailure;
    v->isg = 0.0;
    return;
  }
  v->isg = *lowest;
  v->rejection = *lowest < options_.isg_threshold ? Rejection::kBelowThreshold : Rejection::kNone;
  // The four contacts' centroid on the rest plane (the lifted wheel's point projected onto it).
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : p_W) c += (p - (chosen->n.dot(p - chosen->centroid) / chosen->n.z()) * Eigen::Vector3d::UnitZ()) / 4.0;
  CheckCollision(c, chosen->n, yaw, v);
}

bool PoseEvaluator::SettleOnArm(double yaw, const std::array<Eigen::Vector2d, 4>& q_W,
                                const std::array<maps::SurfaceId, 4>& under, PoseVerdict* v) const {
  const slip::ArmState& arm = *options_.arm_support;
  const double d2 = arm.d2_m.value_or(robot_.arm_d2c_m);
  // The end effector in the robot frame (spec §3.3): a1 ahead at θ1, d2 − d2c above the contact plane.
  const Eigen::Vector3d e_C(robot_.arm_a1_m * std::cos(arm.theta1_rad), robot_.arm_a1_m * std::sin(arm.theta1_rad),
                            d2 - robot_.arm_d2c_m);
  struct Pair {
    slip::SupportPair pair;
    int a, b, lifted1, lifted2;
  };
  static constexpr Pair kPairs[] = {{slip::SupportPair::kRear, 2, 3, 0, 1},
                                    {slip::SupportPair::kFront, 0, 1, 2, 3},
                                    {slip::SupportPair::kRight, 1, 3, 0, 2},
                                    {slip::SupportPair::kLeft, 0, 2, 1, 3}};
  const Eigen::Vector3d h(std::cos(yaw), std::sin(yaw), 0.0);
  for (const Pair& pr : kPairs) {
    const maps::SurfaceId sp = under[pr.a];
    if (sp != under[pr.b]) continue;
    const maps::PlanarSurface& Sp = map_->surfaces()[sp];
    // The chassis frame resting on S_p: z its normal, x the heading projected on it.
    Eigen::Matrix3d R_ref;
    R_ref.col(2) = Sp.n_W;
    R_ref.col(0) = (h - h.dot(Sp.n_W) * Sp.n_W).normalized();
    R_ref.col(1) = R_ref.col(2).cross(R_ref.col(0));
    auto on_sp = [&](int w) { return Eigen::Vector3d(q_W[w].x(), q_W[w].y(), Sp.HeightAt(q_W[w].x(), q_W[w].y())); };
    const Eigen::Vector3d m_W = 0.5 * (on_sp(pr.a) + on_sp(pr.b));
    const Eigen::Vector2d m2 = 0.5 * (contacts_C_[pr.a] + contacts_C_[pr.b]);
    const Eigen::Vector3d m_C(m2.x(), m2.y(), 0.0);
    const Eigen::Vector2d ab = contacts_C_[pr.b] - contacts_C_[pr.a];
    const Eigen::Vector3d u = (R_ref * Eigen::Vector3d(ab.x(), ab.y(), 0.0)).normalized();
    const Eigen::Vector3d d = R_ref * (e_C - m_C);
    // The surface under the end effector with the chassis on S_p, then the turn ψ about u that puts
    // the end effector on its plane: n·Rot(u, ψ)d + n·m + d_e = A cos ψ + B sin ψ + C = 0 (Rodrigues).
    const Eigen::Vector3d e0 = m_W + d;
    const maps::SurfaceId se = map_->SurfaceAt(e0.x(), e0.y());
    if (se == maps::kNoSurface || !map_->surfaces()[se].traversable) continue;
    const maps::PlanarSurface& Se = map_->surfaces()[se];
    const Eigen::Vector3d& n = Se.n_W;
    const double A = n.dot(d) - n.dot(u) * u.dot(d), B = n.dot(u.cross(d));
    const double C = n.dot(m_W) + Se.offset_m + n.dot(u) * u.dot(d);
    const double Rm = std::hypot(A, B);
    if (!(Rm > 1e-12) || std::abs(C) > Rm) continue;
    const double base = std::atan2(B, A), off = std::acos(std::clamp(-C / Rm, -1.0, 1.0));
    double psi = std::remainder(base + off, 2.0 * slip::kPi);
    const double psi2 = std::remainder(base - off, 2.0 * slip::kPi);
    if (std::abs(psi2) < std::abs(psi)) psi = psi2;
    if (std::abs(psi) > slip::DegToRad(35.0)) continue;
    const Eigen::Matrix3d Rot = Eigen::AngleAxisd(psi, u).toRotationMatrix();
    const Eigen::Vector3d e_W = m_W + Rot * d;
    if (map_->SurfaceAt(e_W.x(), e_W.y()) != se) continue;
    // The other pair must be clear of the ground (else the chassis rests on it).
    bool clear = true;
    for (int w : {pr.lifted1, pr.lifted2}) {
      const Eigen::Vector2d c2 = contacts_C_[w];
      const Eigen::Vector3d w_W = m_W + Rot * (R_ref * (Eigen::Vector3d(c2.x(), c2.y(), 0.0) - m_C));
      const auto ground = map_->HeightAt(w_W.x(), w_W.y());
      if (ground && w_W.z() - *ground <= options_.compliance_tol_m) clear = false;
    }
    if (!clear) continue;
    const Eigen::Vector3d n_c = Rot * Sp.n_W;
    v->contact_case = slip::ContactCase::kTwoWheel;
    v->single_surface = false;
    v->wheel_surface = under;
    v->robot = maps::SurfaceAttitudeForHeading(n_c, yaw);
    slip::SlipInput in;
    in.contact_case = slip::ContactCase::kTwoWheel;
    in.robot = robot_;
    in.robot_attitude = v->robot;
    in.arm = arm;
    in.options = options_.slip;
    in.surfaces[0] = {maps::SurfaceAttitudeForHeading(Sp.n_W, yaw), Sp.mu_s};
    in.surfaces[1] = {maps::SurfaceAttitudeForHeading(Se.n_W, yaw), Se.mu_s};
    in.two_wheel = {pr.pair, 1};
    in.ee.surface = 2;
    v->slip = slip::EvaluateSlip(in);
    v->isg = v->slip.SafeIsg();
    v->rejection = !v->slip.ok() ? Rejection::kModelFailure
                   : v->isg < options_.isg_threshold ? Rejection::kBelowThreshold
                                                     : Rejection::kNone;
    const Eigen::Vector2d cc(0.5 * (robot_.x_front_m - robot_.x_rear_m), 0.0);
    CheckCollision(m_W + Rot * (R_ref * (Eigen::Vector3d(cc.x(), cc.y(), 0.0) - m_C)), n_c, yaw, v);
    return true;
  }
  return false;
}

void PoseEvaluator::CheckCollision(const Eigen::Vector3d& contacts_centroid_W, const Eigen::Vector3d& n_W, double yaw,
                                   PoseVerdict* v) const {
  if (!v->valid() || !options_.collision) return;
  // The contacts' centroid lies (x_f − x_r)/2 ahead of Oc on the support plane.
  const Eigen::Vector3d h(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d x = (h - h.dot(n_W) * n_W).normalized();
  const Eigen::Vector3d under_oc = contacts_centroid_W - 0.5 * (robot_.x_front_m - robot_.x_rear_m) * x;
  if (options_.collision->InCollision(options_.collision->BoxPose(under_oc, n_W, yaw)))
    v->rejection = Rejection::kCollision;
}

}  // namespace slipnav::planner
