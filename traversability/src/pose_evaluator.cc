// Pose → wheel contacts → surfaces under them → settled chassis → the slip core's case → Isg,
// then body collision. Each stage is a function below, in that order.

#include "slipnav/traversability/pose_evaluator.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "slipnav/slip/contact_margin.h"
#include "slipnav/slip/wheel_loads.h"
#include "slipnav/traversability/surface_attitude.h"
#include "tolerances.h"

namespace slipnav::traversability {

std::string_view ToString(Rejection r) {
  switch (r) {
    case Rejection::kNone: return "valid";
    case Rejection::kOffMap: return "off_map";
    case Rejection::kWheelOverGap: return "wheel_over_gap";
    case Rejection::kObstacleSurface: return "obstacle_surface";
    case Rejection::kUnsupportedSplit: return "unsupported_split";
    case Rejection::kLiftedWheel: return "lifted_wheel";
    case Rejection::kRoughGround: return "rough_ground";
    case Rejection::kModelFailure: return "model_failure";
    case Rejection::kBelowThreshold: return "isg_below_threshold";
    case Rejection::kCollision: return "collision";
    case Rejection::kTipOver: return "tip_over";
    case Rejection::kCount: break;
  }
  return "?";
}

std::string_view ToString(Bound b) { return b == Bound::kTipOver ? "tip_over" : "slip"; }

std::string_view ToString(Model m) {
  switch (m) {
    case Model::kPaper: return "paper";
    case Model::kMechanics: return "mechanics";
    case Model::kContactSet: return "contact-set";
  }
  return "?";
}

std::optional<Model> ModelFromString(std::string_view name) {
  for (const Model m : {Model::kPaper, Model::kMechanics, Model::kContactSet})
    if (name == ToString(m)) return m;
  return std::nullopt;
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


// The wheels' contact points in W and, per wheel, the surface under it ([0]) and the surfaces
// within the edge-snap distance in ±x and ±y ([1..4], the wheel's own where there is none).
struct WheelContacts {
  std::array<Eigen::Vector2d, 4> q_W;
  std::array<std::array<maps::SurfaceId, 5>, 4> cand;
  std::array<maps::SurfaceId, 4> Under() const { return {cand[0][0], cand[1][0], cand[2][0], cand[3][0]}; }
  bool Has(int w, maps::SurfaceId id) const { return std::find(cand[w].begin(), cand[w].end(), id) != cand[w].end(); }
  int Agree(int w, maps::SurfaceId id) const { return cand[w][0] == id ? 1 : 0; }
};

// The plane a wheel at (x, y) over no surface spans a gap on: along any of four directions, the
// surfaces first met on the two sides within `span` in all, where they are one plane (tolerances.h).
maps::SurfaceId BridgedSurface(const maps::TerrainMap& map, double x, double y, double span) {
  static constexpr double kDirs[4][2] = {{1, 0}, {0, 1}, {0.7071067811865476, 0.7071067811865476},
                                         {0.7071067811865476, -0.7071067811865476}};
  const double step = std::min(0.5 * map.index_options().resolution_m, 0.25 * span);
  for (const auto& d : kDirs) {
    maps::SurfaceId side[2] = {maps::kNoSurface, maps::kNoSurface};
    double reach[2] = {0.0, 0.0};
    for (int k = 0; k < 2; ++k) {
      const double sign = k == 0 ? 1.0 : -1.0;
      for (double t = step; t <= span && side[k] == maps::kNoSurface; t += step) {
        side[k] = map.SurfaceAt(x + sign * t * d[0], y + sign * t * d[1]);
        reach[k] = t;
      }
    }
    if (side[0] == maps::kNoSurface || side[1] == maps::kNoSurface || reach[0] + reach[1] > span) continue;
    const maps::PlanarSurface &a = map.surfaces()[side[0]], &b = map.surfaces()[side[1]];
    if (!a.traversable || !b.traversable) continue;
    if (side[0] == side[1]) return side[0];
    const double angle = std::acos(std::clamp(a.n_W.dot(b.n_W), -1.0, 1.0));
    if (angle <= tol::kBridgeAngle_rad && std::abs(a.HeightAt(x, y) - b.HeightAt(x, y)) <= tol::kBridgeOffset_m)
      return side[0];
  }
  return maps::kNoSurface;
}

// Places the four wheels; kNone, or why the pose is rejected (off the map, a gap, an obstacle).
Rejection PlaceWheels(const maps::TerrainMap& map, const Eigen::AlignedBox2d& bounds,
                      const std::array<Eigen::Vector2d, 4>& contacts_C, double snap, double bridge, double x, double y,
                      double c, double s, WheelContacts* wc) {
  const Eigen::Vector2d lo = bounds.min(), hi = bounds.max();
  for (int w = 0; w < 4; ++w) {
    const Eigen::Vector2d& q = contacts_C[w];
    const double px = x + c * q.x() - s * q.y(), py = y + s * q.x() + c * q.y();
    if (!(px >= lo.x() && px <= hi.x() && py >= lo.y() && py <= hi.y())) return Rejection::kOffMap;
    wc->q_W[w] = {px, py};
    auto& cand = wc->cand[w];
    cand[0] = map.SurfaceAt(px, py);
    if (cand[0] == maps::kNoSurface && bridge > 0.0) cand[0] = BridgedSurface(map, px, py, bridge);
    if (cand[0] == maps::kNoSurface) return Rejection::kWheelOverGap;
    if (!map.surfaces()[cand[0]].traversable) return Rejection::kObstacleSurface;
    static constexpr double kDirs[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    // Far from its surface's boundary a wheel has no other surface within the snap distance.
    const bool near_boundary =
        snap > 0.0 && maps::NearBoundaryXY(map.surfaces()[cand[0]].boundary_W, px, py, snap);
    for (int k = 0; k < 4; ++k) {
      if (!near_boundary) {
        cand[k + 1] = cand[0];
        continue;
      }
      const maps::SurfaceId id = map.SurfaceAt(px + snap * kDirs[k][0], py + snap * kDirs[k][1]);
      cand[k + 1] = (id != maps::kNoSurface && map.surfaces()[id].traversable) ? id : cand[0];
    }
  }
  return Rejection::kNone;
}

// Which wheels share a surface — one surface, a front/rear split, a left/right split — choosing,
// among the surfaces within edge_snap_m of each wheel, the assignment that keeps the most wheels
// on the surface actually under them (slip-model.md §7: the cases the paper's model covers). Sets
// the verdict's case and single_surface; false when no case fits (a diagonal split, three or more
// surfaces).
bool AssignSurfaces(const WheelContacts& wc, maps::SurfaceId* s1, maps::SurfaceId* s2, PoseVerdict* v) {
  int best = -1;
  *s1 = *s2 = wc.cand[0][0];
  for (int w = 0; w < 4; ++w)
    for (maps::SurfaceId id : wc.cand[w]) {
      if (wc.Has(0, id) && wc.Has(1, id) && wc.Has(2, id) && wc.Has(3, id)) {
        const int score = 2 * (wc.Agree(0, id) + wc.Agree(1, id) + wc.Agree(2, id) + wc.Agree(3, id)) + 1;  // prefer one surface
        if (score > best) { best = score; *s1 = *s2 = id; v->single_surface = true; v->contact_case = slip::ContactCase::kFront; }
      }
    }
  for (maps::SurfaceId f : wc.cand[0])
    for (maps::SurfaceId r : wc.cand[2]) {
      if (f == r || !wc.Has(1, f) || !wc.Has(3, r)) continue;
      const int score = 2 * (wc.Agree(0, f) + wc.Agree(1, f) + wc.Agree(2, r) + wc.Agree(3, r));
      if (score > best) { best = score; *s1 = r; *s2 = f; v->single_surface = false; v->contact_case = slip::ContactCase::kFront; }
    }
  for (maps::SurfaceId l : wc.cand[0])
    for (maps::SurfaceId r : wc.cand[1]) {
      if (l == r || !wc.Has(2, l) || !wc.Has(3, r)) continue;
      const int score = 2 * (wc.Agree(0, l) + wc.Agree(2, l) + wc.Agree(1, r) + wc.Agree(3, r));
      if (score > best) { best = score; *s1 = l; *s2 = r; v->single_surface = false; v->contact_case = slip::ContactCase::kRight; }
    }
  return best >= 0;
}

// The contact points on the terrain actually under the wheels (the surface at each point), whatever
// surface the model assigns a wheel within edge_snap_m of an edge.
std::array<Eigen::Vector3d, 4> GroundPoints(const maps::TerrainMap& map, const std::array<Eigen::Vector2d, 4>& q_W,
                                            const std::array<maps::SurfaceId, 4>& under) {
  std::array<Eigen::Vector3d, 4> p_W;
  for (int w = 0; w < 4; ++w)
    p_W[w] = {q_W[w].x(), q_W[w].y(), map.surfaces()[under[w]].HeightAt(q_W[w].x(), q_W[w].y())};
  return p_W;
}

// The plane of a wheel triple (the wheel `drop` left out): its upward normal and the three
// points' centroid; false where it is steeper than a chassis can stand.
bool TriplePlane(const std::array<Eigen::Vector3d, 4>& p_W, int drop, Eigen::Vector3d* n, Eigen::Vector3d* centroid) {
  std::array<int, 3> t{};
  for (int w = 0, k = 0; w < 4; ++w)
    if (w != drop) t[k++] = w;
  *n = (p_W[t[1]] - p_W[t[0]]).cross(p_W[t[2]] - p_W[t[0]]).normalized();
  if (n->z() < 0) *n = -*n;
  *centroid = (p_W[t[0]] + p_W[t[1]] + p_W[t[2]]) / 3.0;
  return n->z() > tol::kMinRestNormalZ;
}

// A neighbour's margin on the wheels `touching` (RobotContacts' order: the touching wheels, FL to
// RR): its force and fraction for each wheel it also stood on, none for the others; false where it
// has no forces for every one of its wheels.
bool CarryOver(const PoseVerdict::RestMargin& from, const std::array<bool, 4>& touching,
               slip::ContactMarginResult* out) {
  const slip::ContactMarginResult& m = from.margin;
  const auto on = std::count(from.touching.begin(), from.touching.end(), true);
  if (!m.ok() || !m.rho || m.force_N.size() != static_cast<std::size_t>(on) || m.fraction.size() != m.force_N.size())
    return false;
  *out = slip::ContactMarginResult{};
  out->status = slip::ContactMarginStatus::kOk;
  out->rho = m.rho;
  for (int w = 0, i = 0; w < 4; ++w) {
    const bool had = from.touching[w];
    if (touching[w]) {
      out->force_N.push_back(had ? m.force_N[i] : Eigen::Vector3d::Zero());
      out->fraction.push_back(had ? m.fraction[i] : 0.0);
    }
    i += had;
  }
  return true;
}

bool OnFour(const std::array<bool, 4>& touching) {
  return std::all_of(touching.begin(), touching.end(), [](bool t) { return t; });
}

std::array<bool, 4> AllBut(int lifted) {
  std::array<bool, 4> t{true, true, true, true};
  if (lifted >= 0) t[lifted] = false;
  return t;
}

// A wheel pair that can carry the chassis with the end effector (slip-model.md §8), and the wheels
// it lifts; indices into FL, FR, RL, RR.
struct SupportPairWheels {
  slip::SupportPair pair;
  int a, b, lifted1, lifted2;
};
constexpr SupportPairWheels kSupportPairs[] = {{slip::SupportPair::kRear, 2, 3, 0, 1},
                                               {slip::SupportPair::kFront, 0, 1, 2, 3},
                                               {slip::SupportPair::kRight, 1, 3, 0, 2},
                                               {slip::SupportPair::kLeft, 0, 2, 1, 3}};

// A thread's last results of one computation by their whole input — the evaluator that asks and
// kKey numbers, compared bit for bit — in a direct-mapped table of 64: a costmap's row and a
// motion's states meet the same surfaces at the same headings again and again.
template <class T, int kKey>
class LastResults {
 public:
  using Key = std::array<double, kKey>;
  /// The result for (owner, key): the one kept, or make()'s, kept in its place.
  template <class Make>
  const T& For(std::uint64_t owner, const Key& key, Make make) {
    std::uint64_t h = owner * 0x9E3779B97F4A7C15ull;
    for (const double k : key) {
      std::uint64_t bits;
      std::memcpy(&bits, &k, sizeof bits);
      h = (h ^ bits) * 0xff51afd7ed558ccdull;
    }
    Entry& e = entries_[(h >> 32) % entries_.size()];
    if (!e.value || e.owner != owner || std::memcmp(e.key.data(), key.data(), sizeof(double) * kKey) != 0) {
      e.value.emplace(make());
      e.owner = owner;
      e.key = key;
    }
    return *e.value;
  }

 private:
  struct Entry {
    std::uint64_t owner{0};
    Key key{};
    std::optional<T> value;
  };
  std::array<Entry, 64> entries_;
};

// The hoisted slip evaluators (slip::SlipEvaluator: the surfaces' rotations, normals, fall and
// rise lines computed once) by their fixed input: the contact case and the two surfaces as seen at
// the state's heading. The index is the one EvaluateSlip() would give, since it builds the same
// evaluator for each state.
slip::SlipResult EvaluateSlipHoisted(std::uint64_t owner, const slip::SlipInput& in) {
  thread_local LastResults<slip::SlipEvaluator, 7> evaluators;
  const slip::Attitude &a = in.surfaces[0].attitude, &b = in.surfaces[1].attitude;
  const LastResults<slip::SlipEvaluator, 7>::Key key{static_cast<double>(in.contact_case), a.roll_rad, a.pitch_rad,
                                                      in.surfaces[0].mu_s, b.roll_rad, b.pitch_rad, in.surfaces[1].mu_s};
  const slip::SlipEvaluator& ev = evaluators.For(owner, key, [&] { return slip::SlipEvaluator(in); });
  return ev.Evaluate(slip::SlipState{in.robot_attitude, in.arm, in.ee.force_N});
}

// The tip-over margin by its whole input: the robot's attitude, the arm, the end effector, θ_level
// and each wheel's surface (the states of one plane at one heading rest on it alike).
const slip::RobotTipOver& TipOverKept(std::uint64_t owner, const slip::RobotContactState& st, double level) {
  thread_local LastResults<slip::RobotTipOver, 18> tip_overs;
  LastResults<slip::RobotTipOver, 18>::Key key{
      st.robot_attitude.roll_rad, st.robot_attitude.pitch_rad, st.arm.theta1_rad,
      st.arm.d2_m.value_or(std::numeric_limits<double>::quiet_NaN()), static_cast<double>(st.ee), st.ee_force_N,
      st.ee_surface.attitude.roll_rad, st.ee_surface.attitude.pitch_rad, st.ee_surface.mu_s, level};
  for (int w = 0; w < 4; ++w) {
    const bool on = st.wheel_surface[w].has_value();
    key[10 + 2 * w] = on ? st.wheel_surface[w]->attitude.roll_rad : std::numeric_limits<double>::infinity();
    key[11 + 2 * w] = on ? st.wheel_surface[w]->attitude.pitch_rad : std::numeric_limits<double>::infinity();
  }
  return tip_overs.For(owner, key, [&] { return slip::EvaluateRobotTipOver(st, level); });
}

}  // namespace

PoseEvaluator::PoseEvaluator(std::shared_ptr<const maps::TerrainMap> map, slip::RobotModel robot,
                             PoseEvaluatorOptions options)
    : map_(std::move(map)), robot_(std::move(robot)), options_(options) {
  if (!(options_.contact_deflection_m > 0.0 && std::isfinite(options_.contact_deflection_m)))
    throw std::invalid_argument("PoseEvaluatorOptions::contact_deflection_m must be > 0 [m], got " +
                                std::to_string(options_.contact_deflection_m));
  if (!(options_.height_uncertainty_m >= 0.0 && std::isfinite(options_.height_uncertainty_m)))
    throw std::invalid_argument("PoseEvaluatorOptions::height_uncertainty_m must be >= 0 [m], got " +
                                std::to_string(options_.height_uncertainty_m));
  options_.slip.delta_model = options_.model == Model::kMechanics ? slip::DeltaModel::kMechanics : slip::DeltaModel::kRules;
  const double y = 0.5 * robot_.track_m;
  contacts_C_ = {Eigen::Vector2d(robot_.x_front_m, y), Eigen::Vector2d(robot_.x_front_m, -y),
                 Eigen::Vector2d(-robot_.x_rear_m, y), Eigen::Vector2d(-robot_.x_rear_m, -y)};
  bounds_ = options_.map_bounds_xy.value_or(Eigen::AlignedBox2d(map_->min_xy(), map_->max_xy()));
  static std::atomic<std::uint64_t> next_id{1};
  id_ = next_id.fetch_add(1, std::memory_order_relaxed);
  level_tip_stowed_rad_ = slip::LevelTipAngle(robot_, slip::ArmState{});
  if (options_.arm_support) level_tip_support_rad_ = slip::LevelTipAngle(robot_, *options_.arm_support);
  one_plane_closed_form_ = ProbeOnePlane();
  // 1 − θ/θ_level ≥ tip_threshold (+ rounding) ⇔ θ ≤ k·θ_level ⇔ cos θ ≥ cos(k·θ_level), k·θ_level ≤ π;
  // a negative threshold rejects nothing.
  const double k = 1.0 - options_.tip_threshold - tol::kTipBoundMargin;
  tip_min_cos_ = options_.tip_threshold < 0.0 ? -std::numeric_limits<double>::infinity()
                 : k >= 0.0 && level_tip_stowed_rad_ > 0.0 ? std::cos(std::min(k * level_tip_stowed_rad_, slip::kPi))
                                                           : std::numeric_limits<double>::infinity();
}

double PoseEvaluator::reach_xy_m() const {
  // Wheels (and the snap probes around them); the end effector, a1 from Oc at most a wheelbase
  // off the origin once the chassis turns onto a pair; the body box's corners.
  const double wheels = std::hypot(std::max(robot_.x_front_m, robot_.x_rear_m), 0.5 * robot_.track_m) +
                        std::max(options_.edge_snap_m, options_.bridge_gap_m);
  const double arm = robot_.has_arm ? robot_.arm_a1_m + robot_.wheelbase_m() : 0.0;
  double body = 0.0;
  if (options_.collision) {
    const BodyBox& b = options_.collision->box();
    body = std::hypot(std::abs(b.x_offset_m) + 0.5 * b.length_m, 0.5 * b.width_m) + b.clearance_m + b.height_m;
  }
  return std::max({wheels, arm, body});
}

PoseVerdict PoseEvaluator::Evaluate(double x_m, double y_m, double yaw_rad) const {
  return EvaluateFrom(x_m, y_m, yaw_rad, nullptr);
}

PoseVerdict PoseEvaluator::EvaluateNear(double x_m, double y_m, double yaw_rad, const PoseVerdict& near) const {
  return EvaluateFrom(x_m, y_m, yaw_rad, near.rest_margins.empty() ? nullptr : &near);
}

Rejection PoseEvaluator::Check(double x_m, double y_m, double yaw_rad) const {
  return EvaluateFrom(x_m, y_m, yaw_rad, nullptr, /*verdict_only=*/true).rejection;
}

PoseVerdict PoseEvaluator::EvaluateFrom(double x_m, double y_m, double yaw_rad, const PoseVerdict* near,
                                        bool verdict_only) const {
  const double yaw = yaw_rad;
  PoseVerdict v;
  WheelContacts wc;
  const double cos_yaw = std::cos(yaw), sin_yaw = std::sin(yaw);
  v.rejection = PlaceWheels(*map_, bounds_, contacts_C_, options_.edge_snap_m, options_.bridge_gap_m, x_m, y_m, cos_yaw,
                            sin_yaw, &wc);
  if (v.rejection != Rejection::kNone) return v;
  for (const maps::SurfaceId id : wc.Under()) v.roughness_m = std::max(v.roughness_m, map_->surfaces()[id].fit_rms_m);
  if (v.roughness_m > options_.max_roughness_m) {
    v.wheel_surface = wc.Under();
    v.rejection = Rejection::kRoughGround;
    return v;
  }
  maps::SurfaceId s1, s2;
  if (!AssignSurfaces(wc, &s1, &s2, &v)) {
    v.wheel_surface = wc.Under();
    if (UsesContactSet()) {
      EvaluateContactSet(yaw, wc.q_W, v.wheel_surface, near, &v);
      return v;
    }
    v.rejection = Rejection::kUnsupportedSplit;
    return v;
  }
  // Front case: front pair (FL, FR) on S2; right case: right pair (FR, RR) on S2.
  if (v.single_surface) v.wheel_surface = {s1, s1, s1, s1};
  else if (v.contact_case == slip::ContactCase::kFront) v.wheel_surface = {s2, s2, s1, s1};
  else v.wheel_surface = {s1, s2, s1, s2};
  const std::array<Eigen::Vector3d, 4> p_W = GroundPoints(*map_, wc.q_W, wc.Under());
  // Support plane through the four contacts; a contact farther than the compliance tolerance means
  // a wheel is lifted (the rigid chassis rests on three).
  Eigen::Vector3d centroid, n;
  if (SupportPlane(p_W, &centroid, &n) > options_.compliance_tol_m) {
    EvaluateLiftedWheel(yaw, wc.q_W, wc.Under(), near, &v);
    return v;
  }
  v.robot = SurfaceAttitudeForHeading(n, cos_yaw, sin_yaw);
  if (options_.arm_support && robot_.has_arm && EndEffectorInGround(yaw, centroid, n)) {
    // The lowered end effector touches the ground before the wheels do: the chassis rests on a pair
    // and the end effector instead (or, when no pair can carry it there, the pose is not covered).
    if (!SettleOnArm(yaw, wc.q_W, wc.Under(), &v)) v.rejection = Rejection::kLiftedWheel;
    return v;
  }
  if (options_.slope_only) {
    EvaluateSlopeOnly(s1, s2, &v);
  } else if (options_.model == Model::kContactSet) {
    EvaluateContactSet(yaw, wc.q_W, wc.Under(), near, &v);  // its own collision check, on its rest
    return v;
  } else if (!(verdict_only && v.single_surface && OnePlaneClears(s1, cos_yaw, sin_yaw))) {
    EvaluateTwoSurfaces(s1, s2, cos_yaw, sin_yaw, &v);
  }
  CheckCollision(centroid, n, yaw, &v);
  return v;
}

void PoseEvaluator::EvaluateLiftedWheel(double yaw, const std::array<Eigen::Vector2d, 4>& q_W,
                                        const std::array<maps::SurfaceId, 4>& under, const PoseVerdict* near,
                                        PoseVerdict* v) const {
  if (options_.arm_support && robot_.has_arm && SettleOnArm(yaw, q_W, under, v)) return;
  if (UsesContactSet()) {
    *v = PoseVerdict{};
    EvaluateContactSet(yaw, q_W, under, near, v);
    return;
  }
  v->rejection = Rejection::kLiftedWheel;
}

bool PoseEvaluator::EndEffectorInGround(double yaw, const Eigen::Vector3d& centroid, const Eigen::Vector3d& n) const {
  // With the chassis on the four contacts, is the lowered end effector below the ground under it?
  const slip::ArmState& arm = *options_.arm_support;
  const Eigen::Vector3d h(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d xa = (h - h.dot(n) * n).normalized(), ya = n.cross(xa);
  const Eigen::Vector3d oc = centroid - 0.5 * (robot_.x_front_m - robot_.x_rear_m) * xa;
  const Eigen::Vector3d e = oc + robot_.arm_a1_m * (std::cos(arm.theta1_rad) * xa + std::sin(arm.theta1_rad) * ya) +
                            (arm.d2_m.value_or(robot_.arm_d2c_m) - robot_.arm_d2c_m) * n;
  const auto ground = map_->HeightAt(e.x(), e.y());
  return ground && e.z() < *ground - options_.compliance_tol_m;
}

void PoseEvaluator::EvaluateSlopeOnly(maps::SurfaceId s1, maps::SurfaceId s2, PoseVerdict* v) const {
  v->isg = 1.0;
  for (maps::SurfaceId id : {s1, s2}) {
    const maps::PlanarSurface& sf = map_->surfaces()[id];
    const double isg_plane = 1.0 - std::tan(sf.InclinationRad()) / sf.mu_s;  // single-plane closed form (I4)
    v->isg = std::min(v->isg, std::max(0.0, isg_plane));
  }
  if (v->isg < options_.isg_threshold) v->rejection = Rejection::kBelowThreshold;
}

bool PoseEvaluator::OnePlaneClears(maps::SurfaceId s, double c, double sn) const {
  if (!one_plane_closed_form_) return false;
  const maps::PlanarSurface& sf = map_->surfaces()[s];
  // The normal in the heading frame (surface_attitude.cc), n = (sφ·cα, −sα, cφ·cα): cos θ = n_z.
  const double nx = c * sf.n_W.x() + sn * sf.n_W.y(), ny = -sn * sf.n_W.x() + c * sf.n_W.y(), nz = sf.n_W.z();
  if (!(nz > 0.0)) return false;
  // The rise line ε (eq 20): its atan2 arguments are (−nx, −ny·nz) times (nx² + nz²)/nz > 0, so
  // that |cos ε + sin ε|/√2 = |nx + ny·nz|/(√2·|(nx, ny·nz)|), compared squared.
  const double ey = ny * nz, s2 = nx + ey;
  if (s2 * s2 < 2.0 * tol::kMinBlindMeasure * tol::kMinBlindMeasure * (nx * nx + ey * ey)) return false;
  // I4: Isg = 1 − tan θ/μs ≥ threshold + margin ⇔ tan θ = |(nx, ny)|/nz ≤ μs·(1 − threshold − margin).
  const double tan_max = sf.mu_s * (1.0 - options_.isg_threshold - tol::kClosedFormMargin);
  if (!(tan_max > 0.0 && nx * nx + ny * ny <= tan_max * tan_max * nz * nz)) return false;
  // T4: on one plane of inclination θ the tip-over margin is at least 1 − θ/θ_level, which clears
  // its threshold where cos θ ≥ tip_min_cos_ (computed once).
  return nz >= tip_min_cos_;
}

bool PoseEvaluator::ProbeOnePlane() const {
  if (options_.model != Model::kPaper || options_.slope_only || options_.slip.delta_model != slip::DeltaModel::kRules)
    return false;
  // The paper's model on planes of 0–30° at 16 headings against I4, in the same input the
  // evaluation builds (EvaluateTwoSurfaces): a robot or options for which one of them fails, or
  // strays from the closed form, never takes the closed form.
  for (const double theta_deg : {0.0, 0.5, 3.0, 12.0, 30.0})
    for (int k = 0; k < 16; ++k) {
      const double yaw = (k + 0.37) * slip::kPi / 8.0;
      const double t = slip::DegToRad(theta_deg);
      const Eigen::Vector3d n_W(std::sin(t) * std::cos(yaw), std::sin(t) * std::sin(yaw), std::cos(t));
      const slip::SlipInput in =
          slip::MakeSingleSurfaceInput(slip::Surface{SurfaceAttitudeForHeading(n_W, 1.0, 0.0), 0.8}, robot_, options_.slip);
      const slip::SlipResult r = slip::EvaluateSlip(in);
      const double closed = std::max(0.0, 1.0 - std::tan(slip::Inclination(in.surfaces[0].attitude)) / 0.8);
      if (!r.ok() || !(std::abs(r.SafeIsg() - closed) <= 0.01 * tol::kClosedFormMargin)) return false;
    }
  return true;
}

void PoseEvaluator::EvaluateTwoSurfaces(maps::SurfaceId s1, maps::SurfaceId s2, double c, double s,
                                        PoseVerdict* v) const {
  slip::SlipInput in;
  in.contact_case = v->contact_case;
  in.robot = robot_;
  in.robot_attitude = v->robot;
  in.options = options_.slip;
  const maps::PlanarSurface& surf1 = map_->surfaces()[s1];
  const maps::PlanarSurface& surf2 = map_->surfaces()[s2];
  in.surfaces[0] = slip::Surface{SurfaceAttitudeForHeading(surf1.n_W, c, s), surf1.mu_s};
  in.surfaces[1] = s2 == s1 ? in.surfaces[0] : slip::Surface{SurfaceAttitudeForHeading(surf2.n_W, c, s), surf2.mu_s};
  if (v->single_surface) in.robot_attitude = in.surfaces[0].attitude;  // the chassis lies on the plane
  v->slip = EvaluateSlipHoisted(id_, in);
  v->isg = v->slip.SafeIsg();
  if (!v->slip.ok()) {
    v->rejection = Rejection::kModelFailure;
  } else if (v->isg < options_.isg_threshold) {
    v->rejection = Rejection::kBelowThreshold;
  }
  CheckTipOver(slip::ContactStateOf(in), v);
}

slip::RobotContactState PoseEvaluator::RestState(double yaw, const Eigen::Vector3d& n_W, const std::array<bool, 4>& touching,
                                                 const std::array<maps::SurfaceId, 4>& under) const {
  slip::RobotContactState st;
  st.robot = robot_;
  st.robot_attitude = SurfaceAttitudeForHeading(n_W, yaw);
  if (options_.arm_support) st.arm = *options_.arm_support;
  for (int w = 0; w < 4; ++w) {
    if (!touching[w]) continue;
    const maps::PlanarSurface& sf = map_->surfaces()[under[w]];
    st.wheel_surface[w] = slip::Surface{SurfaceAttitudeForHeading(sf.n_W, yaw), sf.mu_s};
    st.wheel_surface_id[w] = static_cast<int>(under[w]);
  }
  return st;
}

std::vector<PoseEvaluator::Rest> PoseEvaluator::ChassisRests(double yaw, const std::array<Eigen::Vector3d, 4>& p_W,
                                                             const std::array<maps::SurfaceId, 4>& under) const {
  // The statics of compliant contacts (docs/contact-margin.md G9) in the frame of the four ground
  // points' plane: each wheel's ground below it, the weight and F5 as the margin sees them.
  Eigen::Vector3d c, n;
  const double off = SupportPlane(p_W, &c, &n);
  const std::array<bool, 4> four{true, true, true, true};
  const slip::RobotContactState on_four = RestState(yaw, n, four, under);
  const slip::ContactMarginInput ci = slip::RobotContacts(on_four);
  std::array<double, 4> gap_m;
  for (int w = 0; w < 4; ++w) gap_m[w] = n.dot(c - p_W[w]);
  const slip::ChassisSupportInput in =
      slip::ChassisSupportOf(ci, gap_m, options_.contact_deflection_m, options_.height_uncertainty_m);
  const slip::ChassisSupport support = slip::SupportingWheels(in);
  std::vector<Rest> rests;
  // Each rest with its robot state and contact set (the four on the ground points' plane are the
  // statics' own).
  const auto add = [&](Eigen::Vector3d rn, Eigen::Vector3d rc, const std::array<bool, 4>& touching) {
    if (rn == n && touching == four) {
      rests.push_back({rn, rc, touching, on_four, ci});
      return;
    }
    slip::RobotContactState st = RestState(yaw, rn, touching, under);
    slip::ContactMarginInput contacts = slip::RobotContacts(st);
    rests.push_back({rn, rc, touching, std::move(st), std::move(contacts)});
  };
  // The nominal rest on its own plane; the others the band adds (the heights off by at most
  // height_uncertainty_m, so their planes are no better known than within it) on the nominal one:
  // then a triple and the four share one attitude, and the triple never needs less friction.
  for (const slip::WheelSet& set : support.candidates) {
    const int lifted = set.Lifted();
    Eigen::Vector3d rn = n, rc = c;
    if (!rests.empty()) rn = rests.front().n, rc = rests.front().centroid;
    else if (lifted >= 0 && !TriplePlane(p_W, lifted, &rn, &rc)) continue;
    add(rn, rc, set.loaded);
  }
  // Far from coplanar, every triple the rigid chassis can take — its fourth wheel's ground below its
  // plane, its loads (G9a) not negative — as well: a robot rocked onto one stays there.
  if (off <= options_.compliance_tol_m) return rests;
  for (int drop = 0; drop < 4; ++drop) {
    const std::array<bool, 4> touching = AllBut(drop);
    Eigen::Vector3d rn, rc;
    if (!TriplePlane(p_W, drop, &rn, &rc)) continue;
    if (std::any_of(rests.begin(), rests.end(), [&](const Rest& q) { return q.touching == touching; })) continue;
    if (rn.dot(p_W[drop] - rc) >= 0.0) continue;  // the fourth wheel's ground is above: not a rest
    const std::optional<std::array<double, 4>> loads = slip::TripleLoads(in, drop);
    if (!loads || *std::min_element(loads->begin(), loads->end()) < 0.0) continue;
    add(rn, rc, touching);
  }
  return rests;
}

void PoseEvaluator::EvaluateContactSet(double yaw, const std::array<Eigen::Vector2d, 4>& q_W,
                                       const std::array<maps::SurfaceId, 4>& under, const PoseVerdict* near,
                                       PoseVerdict* v) const {
  v->wheel_surface = under;
  v->single_surface = false;
  const std::array<Eigen::Vector3d, 4> p_W = GroundPoints(*map_, q_W, under);
  const std::vector<Rest> rests = ChassisRests(yaw, p_W, under);
  if (rests.empty()) {
    v->rejection = Rejection::kLiftedWheel;
    return;
  }
  std::optional<double> lowest;
  const Rest* chosen = nullptr;
  bool any_beyond = false;
  // Fewer wheels on the same plane never need less friction (the others' forces, with none on the
  // wheel left out, balance the same load): once a triple holds, the four on its plane cannot be
  // the lowest margin. Triples first.
  std::vector<const Rest*> order;
  for (const Rest& r : rests) order.push_back(&r);
  std::stable_partition(order.begin(), order.end(), [](const Rest* r) { return !OnFour(r->touching); });
  std::vector<Eigen::Vector3d> held_triple_planes;
  for (const Rest* rp : order) {
    const Rest& r = *rp;
    if (OnFour(r.touching) &&
        std::any_of(held_triple_planes.begin(), held_triple_planes.end(), [&](const Eigen::Vector3d& q) { return q == r.n; }))
      continue;
    slip::ContactMarginOptions mo;
    mo.rho_tolerance = tol::kContactMarginRho;
    mo.rho_limit = 1.0;  // a rest that needs more than the whole cones is not one the robot holds
    // The neighbour's margin on the same wheels starts the solve; else its margin on other wheels,
    // carried over wheel by wheel (no force on a wheel it lifted).
    const slip::ContactMarginResult* from = nullptr;
    slip::ContactMarginResult carried;
    if (near) {
      for (const PoseVerdict::RestMargin& rm : near->rest_margins)
        if (rm.touching == r.touching) from = &rm.margin;
      if (!from && !near->rest_margins.empty() && CarryOver(near->rest_margins.front(), r.touching, &carried))
        from = &carried;
    }
    const slip::ContactMarginResult m = slip::EvaluateContactMargin(r.contacts, mo, from);
    if (m.ok()) v->rest_margins.push_back({r.touching, m});
    // A rest the robot cannot hold even with the whole of every cone (ρ* > 1: it would tip onto
    // another rest, or over — only fictitious internal forces balance it there) is not where it
    // stands; if no rest holds, the state is unsafe.
    if (!m.ok() || m.beyond_limit) {
      any_beyond |= m.ok();
      continue;
    }
    if (!OnFour(r.touching)) held_triple_planes.push_back(r.n);
    if (!lowest || *m.margin < *lowest) {
      lowest = *m.margin;
      chosen = &r;
      v->contact_set = m;
      v->robot = r.state.robot_attitude;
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
  CheckTipOver(chosen->state, v);
  // The four contacts' centroid on the rest plane (the lifted wheel's point projected onto it).
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : p_W) c += (p - (chosen->n.dot(p - chosen->centroid) / chosen->n.z()) * Eigen::Vector3d::UnitZ()) / 4.0;
  CheckCollision(c, chosen->n, yaw, v);
}

bool PoseEvaluator::SettleOnArm(double yaw, const std::array<Eigen::Vector2d, 4>& q_W,
                                const std::array<maps::SurfaceId, 4>& under, PoseVerdict* v) const {
  for (const SupportPairWheels& pr : kSupportPairs) {
    const maps::SurfaceId sp = under[pr.a];
    if (sp != under[pr.b]) continue;
    const std::optional<ArmRest> rest = TurnOntoEndEffector(yaw, q_W, pr.a, pr.b, sp);
    if (!rest || !PairClear(*rest, pr.lifted1, pr.lifted2)) continue;
    EvaluateOnArm(yaw, under, pr.pair, *rest, v);
    return true;
  }
  return false;
}

std::optional<PoseEvaluator::ArmRest> PoseEvaluator::TurnOntoEndEffector(double yaw,
                                                                          const std::array<Eigen::Vector2d, 4>& q_W,
                                                                          int a, int b, maps::SurfaceId sp) const {
  const slip::ArmState& arm = *options_.arm_support;
  const double d2 = arm.d2_m.value_or(robot_.arm_d2c_m);
  // The end effector in the robot frame (slip-model.md §3.3): a1 ahead at θ1, d2 − d2c above the contact plane.
  const Eigen::Vector3d e_C(robot_.arm_a1_m * std::cos(arm.theta1_rad), robot_.arm_a1_m * std::sin(arm.theta1_rad),
                            d2 - robot_.arm_d2c_m);
  const Eigen::Vector3d h(std::cos(yaw), std::sin(yaw), 0.0);
  ArmRest r;
  r.support = sp;
  const maps::PlanarSurface& Sp = map_->surfaces()[sp];
  // The chassis frame resting on S_p: z its normal, x the heading projected on it.
  r.R_ref.col(2) = Sp.n_W;
  r.R_ref.col(0) = (h - h.dot(Sp.n_W) * Sp.n_W).normalized();
  r.R_ref.col(1) = r.R_ref.col(2).cross(r.R_ref.col(0));
  auto on_sp = [&](int w) { return Eigen::Vector3d(q_W[w].x(), q_W[w].y(), Sp.HeightAt(q_W[w].x(), q_W[w].y())); };
  r.m_W = 0.5 * (on_sp(a) + on_sp(b));
  const Eigen::Vector2d m2 = 0.5 * (contacts_C_[a] + contacts_C_[b]);
  r.m_C = Eigen::Vector3d(m2.x(), m2.y(), 0.0);
  const Eigen::Vector2d ab = contacts_C_[b] - contacts_C_[a];
  const Eigen::Vector3d u = (r.R_ref * Eigen::Vector3d(ab.x(), ab.y(), 0.0)).normalized();
  const Eigen::Vector3d d = r.R_ref * (e_C - r.m_C);
  // The surface under the end effector with the chassis on S_p, then the turn ψ about u that puts
  // the end effector on its plane: n·Rot(u, ψ)d + n·m + d_e = A cos ψ + B sin ψ + C = 0 (Rodrigues).
  const Eigen::Vector3d e0 = r.m_W + d;
  r.end_effector = map_->SurfaceAt(e0.x(), e0.y());
  if (r.end_effector == maps::kNoSurface || !map_->surfaces()[r.end_effector].traversable) return std::nullopt;
  const maps::PlanarSurface& Se = map_->surfaces()[r.end_effector];
  const Eigen::Vector3d& n = Se.n_W;
  const double A = n.dot(d) - n.dot(u) * u.dot(d), B = n.dot(u.cross(d));
  const double C = n.dot(r.m_W) + Se.offset_m + n.dot(u) * u.dot(d);
  const double Rm = std::hypot(A, B);
  if (!(Rm > tol::kMinTurnAmplitude_m) || std::abs(C) > Rm) return std::nullopt;
  const double base = std::atan2(B, A), off = std::acos(std::clamp(-C / Rm, -1.0, 1.0));
  double psi = std::remainder(base + off, 2.0 * slip::kPi);
  const double psi2 = std::remainder(base - off, 2.0 * slip::kPi);
  if (std::abs(psi2) < std::abs(psi)) psi = psi2;
  if (std::abs(psi) > tol::kMaxArmTurn_rad) return std::nullopt;
  r.Rot = Eigen::AngleAxisd(psi, u).toRotationMatrix();
  const Eigen::Vector3d e_W = r.m_W + r.Rot * d;
  if (map_->SurfaceAt(e_W.x(), e_W.y()) != r.end_effector) return std::nullopt;
  return r;
}

bool PoseEvaluator::PairClear(const ArmRest& r, int lifted1, int lifted2) const {
  // The other pair must be clear of the ground (else the chassis rests on it).
  for (int w : {lifted1, lifted2}) {
    const Eigen::Vector2d c2 = contacts_C_[w];
    const Eigen::Vector3d w_W = r.m_W + r.Rot * (r.R_ref * (Eigen::Vector3d(c2.x(), c2.y(), 0.0) - r.m_C));
    const auto ground = map_->HeightAt(w_W.x(), w_W.y());
    if (ground && w_W.z() - *ground <= options_.compliance_tol_m) return false;
  }
  return true;
}

void PoseEvaluator::EvaluateOnArm(double yaw, const std::array<maps::SurfaceId, 4>& under, slip::SupportPair pair,
                                  const ArmRest& r, PoseVerdict* v) const {
  const maps::PlanarSurface& Sp = map_->surfaces()[r.support];
  const maps::PlanarSurface& Se = map_->surfaces()[r.end_effector];
  const Eigen::Vector3d n_c = r.Rot * Sp.n_W;
  v->contact_case = slip::ContactCase::kTwoWheel;
  v->single_surface = false;
  v->wheel_surface = under;
  v->robot = SurfaceAttitudeForHeading(n_c, yaw);
  slip::SlipInput in;
  in.contact_case = slip::ContactCase::kTwoWheel;
  in.robot = robot_;
  in.robot_attitude = v->robot;
  in.arm = *options_.arm_support;
  in.options = options_.slip;
  in.surfaces[0] = slip::Surface{SurfaceAttitudeForHeading(Sp.n_W, yaw), Sp.mu_s};
  in.surfaces[1] = slip::Surface{SurfaceAttitudeForHeading(Se.n_W, yaw), Se.mu_s};
  in.two_wheel = {pair, 1};
  in.ee.surface = 2;
  v->slip = slip::EvaluateSlip(in);
  v->isg = v->slip.SafeIsg();
  v->rejection = !v->slip.ok() ? Rejection::kModelFailure
                 : v->isg < options_.isg_threshold ? Rejection::kBelowThreshold
                                                   : Rejection::kNone;
  CheckTipOver(slip::ContactStateOf(in), v);
  const Eigen::Vector2d cc(0.5 * (robot_.x_front_m - robot_.x_rear_m), 0.0);
  CheckCollision(r.m_W + r.Rot * (r.R_ref * (Eigen::Vector3d(cc.x(), cc.y(), 0.0) - r.m_C)), n_c, yaw, v);
}

void PoseEvaluator::CheckTipOver(const slip::RobotContactState& rest, PoseVerdict* v) const {
  // Every wheel bounds the support polygon, the lifted ones too: tipping towards a wheel just off
  // the ground (a three-wheel rest, the pair lifted by the end effector) rocks the chassis onto
  // it; a fall is a turn about the outline of all four.
  slip::RobotContactState st = rest;
  std::optional<slip::Surface> any;
  for (const auto& s : st.wheel_surface) any = any ? any : s;
  if (any)
    for (auto& s : st.wheel_surface)
      if (!s) s = *any;
  const auto same_arm = [](const slip::ArmState& a, const slip::ArmState& b) {
    return a.theta1_rad == b.theta1_rad && a.d2_m == b.d2_m;
  };
  const double level = same_arm(st.arm, slip::ArmState{}) ? level_tip_stowed_rad_
                       : options_.arm_support && same_arm(st.arm, *options_.arm_support)
                           ? level_tip_support_rad_
                           : slip::LevelTipAngle(robot_, st.arm);
  v->tip = TipOverKept(id_, st, level);
  const double tip = v->tip->result.ok() ? v->tip->margin : 0.0;
  // The bound is the margin nearer its threshold; an unevaluable tip-over state counts as tipping.
  v->bound = tip - options_.tip_threshold < v->isg - options_.isg_threshold ? Bound::kTipOver : Bound::kSlip;
  if (v->valid() && options_.tip_threshold >= 0.0 && tip < options_.tip_threshold) v->rejection = Rejection::kTipOver;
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

}  // namespace slipnav::traversability
