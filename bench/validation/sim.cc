// MuJoCo model and simulation of the validation experiments.

#include "sim.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include <cstring>

namespace slipnav::validation {
namespace {

constexpr double kGravity = 9.81;
constexpr double kTimestep = 0.0005;
constexpr double kThickness = 0.05;

// Why these settings: elliptic friction cones with a high impratio make the friction constraint
// nearly as stiff as the normal one, and the noslip post-processor removes the residual creep of
// MuJoCo's soft contacts, so a robot below the friction limit stays put (creep well under the
// 60 mm/s onset criterion); stiff contacts (time constant 2 ms at a 0.5 ms step) keep the
// penetration below a millimetre so the contact geometry is the one the model assumes.
constexpr const char* kOption =
    R"(<option timestep="0.0005" gravity="0 0 -9.81" cone="elliptic" impratio="50" noslip_iterations="50" tolerance="1e-12" iterations="200"/>)";

std::string Quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  std::ostringstream os;
  os.precision(17);
  os << q.w() << " " << q.x() << " " << q.y() << " " << q.z();
  return os.str();
}

std::string V3(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os.precision(17);
  os << v.x() << " " << v.y() << " " << v.z();
  return os.str();
}

Eigen::Matrix3d SurfaceRotation(const SimSurface& s, double t) {
  return Eigen::AngleAxisd(s.rate_rad_s * t, s.axis_W.normalized()).toRotationMatrix() *
         slip::AttitudeMatrix(s.initial);
}

// Contact points of the robot in its frame C (slip-model.md §3.2 without the shift: point-like wheels).
std::array<Eigen::Vector3d, 4> WheelPoints(const slip::RobotModel& r) {
  const double y = 0.5 * r.track_m;
  return {Eigen::Vector3d(r.x_front_m, y, 0), Eigen::Vector3d(r.x_front_m, -y, 0), Eigen::Vector3d(-r.x_rear_m, y, 0),
          Eigen::Vector3d(-r.x_rear_m, -y, 0)};
}

Eigen::Vector3d CogC(const slip::RobotModel& r, const slip::ArmState& arm) {
  const double d2 = arm.d2_m.value_or(r.arm_d2c_m);
  return {r.cog.ka_m + r.cog.kr_m * std::cos(arm.theta1_rad), r.cog.kb_m + r.cog.kr_m * std::sin(arm.theta1_rad),
          r.cog.kc * d2 + r.cog.kd_m};
}

Eigen::Vector3d EeC(const slip::RobotModel& r, const slip::ArmState& arm) {
  const double d2 = arm.d2_m.value_or(r.arm_d2c_m);
  return {r.arm_a1_m * std::cos(arm.theta1_rad), r.arm_a1_m * std::sin(arm.theta1_rad), d2 - r.arm_d2c_m};
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

}  // namespace

std::string SolverSettings() {
  return "MuJoCo 2.2, timestep 0.5 ms, elliptic cones, impratio 50, noslip_iterations 50, "
         "contact solref 0.002 s / damping ratio 1, wheels as 5 mm spheres (condim 3)";
}

std::string BuildMjcf(const SimExperiment& e) {
  const slip::RobotModel& r = e.robot;
  const double rho = e.contact_radius_m;
  const double mass = r.weight_N / kGravity;
  std::ostringstream x;
  x.precision(17);
  x << "<mujoco model=\"" << e.name << "\">\n  " << kOption << "\n";
  x << "  <default><geom solref=\"0.002 1\" solimp=\"0.95 0.99 0.001\"/></default>\n";
  x << "  <worldbody>\n";
  for (size_t s = 0; s < e.surfaces.size(); ++s) {
    const SimSurface& sf = e.surfaces[s];
    const Eigen::Vector3d c((sf.x_range[0] + sf.x_range[1]) / 2, (sf.y_range[0] + sf.y_range[1]) / 2, -kThickness / 2);
    const Eigen::Vector3d h((sf.x_range[1] - sf.x_range[0]) / 2, (sf.y_range[1] - sf.y_range[0]) / 2, kThickness / 2);
    // A body on a hinge through the origin: its angle and rate are imposed at every step (a kinematic
    // joint), so that the contact solver sees the surface's velocity, not a sequence of jumps.
    const Eigen::Vector3d axis_S = slip::AttitudeMatrix(sf.initial).transpose() * sf.axis_W.normalized();
    x << "    <body name=\"S" << s + 1 << "\" pos=\"0 0 0\" quat=\"" << Quat(SurfaceRotation(sf, 0.0))
      << "\">\n      <joint name=\"hinge" << s + 1 << "\" type=\"hinge\" axis=\"" << V3(axis_S)
      << "\" armature=\"1000\" damping=\"0\"/>\n      <inertial pos=\"0 0 0\" mass=\"1000\" diaginertia=\"100 100 100\"/>\n      <geom name=\"S" << s + 1 << "\" type=\"box\" pos=\"" << V3(c) << "\" size=\"" << V3(h)
      << "\" friction=\"" << sf.mu_s << " 0 0\" contype=\"0\" conaffinity=\"1\" condim=\"3\"/>\n    </body>\n";
  }
  // The robot: a free body with its frame at Oc, its contact plane at z = 0 of that frame.
  const Eigen::Vector3d cog = CogC(r, e.arm);
  const double lx = 0.5, ly = 0.4, lz = 0.2;  // inertia of a box of the robot's size
  const Eigen::Vector3d I(mass * (ly * ly + lz * lz) / 12, mass * (lx * lx + lz * lz) / 12, mass * (lx * lx + ly * ly) / 12);
  // It starts on S1 at S1's initial attitude (the surfaces are coplanar at t = 0 in every protocol).
  const Eigen::Matrix3d R0 = e.surfaces.empty() ? Eigen::Matrix3d::Identity() : slip::AttitudeMatrix(e.surfaces[0].initial);
  x << "    <body name=\"robot\" pos=\"0 0 0\" quat=\"" << Quat(R0) << "\">\n      <freejoint/>\n";
  x << "      <inertial pos=\"" << V3(cog) << "\" mass=\"" << mass << "\" diaginertia=\"" << V3(I) << "\"/>\n";
  const auto wheels = WheelPoints(r);
  static constexpr const char* kNames[] = {"FL", "FR", "RL", "RR"};
  for (int w = 0; w < 4; ++w) {
    if (!e.wheel_present[w]) continue;
    x << "      <geom name=\"" << kNames[w] << "\" type=\"sphere\" size=\"" << rho << "\" pos=\""
      << V3(wheels[w] + Eigen::Vector3d(0, 0, rho + e.wheel_dz_m[w])) << "\" friction=\"0 0 0\" contype=\"1\" conaffinity=\"0\" condim=\"3\" mass=\"0\"/>\n";
  }
  if (e.ee_contact) {
    // Frictionless end effector touching at the §3.3 point. MuJoCo mixes geom friction by the
    // maximum, so the end effector gets no automatic contacts; explicit condim-1 pairs below.
    x << "      <geom name=\"EE\" type=\"sphere\" size=\"" << rho << "\" pos=\""
      << V3(EeC(r, e.arm) + Eigen::Vector3d(0, 0, rho)) << "\" contype=\"0\" conaffinity=\"0\" mass=\"0\"/>\n";
  }
  x << "    </body>\n  </worldbody>\n";
  if (e.ee_contact) {
    x << "  <contact>\n";
    for (size_t s = 0; s < e.surfaces.size(); ++s)
      x << "    <pair geom1=\"EE\" geom2=\"S" << s + 1 << "\" condim=\"1\"/>\n";  // normal force only
    x << "  </contact>\n";
  }
  x << "</mujoco>\n";
  return x.str();
}

namespace {

// A loaded experiment: the MuJoCo model and data, and the ids the loop needs.
struct Engine {
  std::unique_ptr<mjModel, ModelDeleter> m;
  std::unique_ptr<mjData, DataDeleter> d;
  int robot{-1};
  std::array<int, 2> surf_geom{-1, -1}, surf_body{-1, -1};
  std::array<int, 4> wheel_geom{};
  int ee_geom{-2};
  Eigen::Vector3d ee_C;
};

Engine Load(const SimExperiment& e, const std::string& xml) {
  Engine g;
  // Load from memory through a virtual file system.
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const std::string fname = "experiment.xml";
  if (mj_makeEmptyFileVFS(&vfs, fname.c_str(), static_cast<int>(xml.size())) != 0)
    throw std::runtime_error(e.name + ": MuJoCo VFS error");
  std::memcpy(vfs.filedata[vfs.nfile - 1], xml.data(), xml.size());
  char error[1000] = "";
  g.m.reset(mj_loadXML(fname.c_str(), &vfs, error, sizeof error));
  mj_deleteVFS(&vfs);
  if (!g.m) throw std::runtime_error(e.name + ": MuJoCo rejected the model: " + error);
  g.d.reset(mj_makeData(g.m.get()));
  g.robot = mj_name2id(g.m.get(), mjOBJ_BODY, "robot");
  for (size_t s = 0; s < e.surfaces.size(); ++s) {
    g.surf_geom[s] = mj_name2id(g.m.get(), mjOBJ_GEOM, ("S" + std::to_string(s + 1)).c_str());
    g.surf_body[s] = mj_name2id(g.m.get(), mjOBJ_BODY, ("S" + std::to_string(s + 1)).c_str());
  }
  static constexpr const char* kNames[] = {"FL", "FR", "RL", "RR"};
  for (int w = 0; w < 4; ++w) g.wheel_geom[w] = e.wheel_present[w] ? mj_name2id(g.m.get(), mjOBJ_GEOM, kNames[w]) : -2;
  g.ee_geom = e.ee_contact ? mj_name2id(g.m.get(), mjOBJ_GEOM, "EE") : -2;
  g.ee_C = EeC(e.robot, e.arm);
  return g;
}

// Imposes the surfaces' hinge angles (at time t of the turning, or held) and the end-effector
// force, then steps once.
void Step(Engine& g, const SimExperiment& e, double t, bool turning) {
  mjModel* m = g.m.get();
  mjData* d = g.d.get();
  for (size_t s = 0; s < e.surfaces.size(); ++s) {
    const int j = m->body_jntadr[g.surf_body[s]];
    d->qpos[m->jnt_qposadr[j]] = e.surfaces[s].rate_rad_s * t;
    d->qvel[m->jnt_dofadr[j]] = turning ? e.surfaces[s].rate_rad_s : 0.0;
  }
  // The end-effector force: normal to its surface, at the end-effector point, through xfrc_applied
  // (which acts at the body's centre of mass).
  mj_kinematics(m, d);
  mj_comPos(m, d);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_WC(d->xmat + 9 * g.robot);
  const Eigen::Map<const Eigen::Vector3d> p_WC(d->xpos + 3 * g.robot);
  const Eigen::Map<const Eigen::Vector3d> com_W(d->xipos + 3 * g.robot);
  mjtNum* xfrc = d->xfrc_applied + 6 * g.robot;
  for (int i = 0; i < 6; ++i) xfrc[i] = 0.0;
  if (e.ee_force_N > 0.0 && !e.surfaces.empty()) {
    const Eigen::Vector3d n = SurfaceRotation(e.surfaces[e.ee_surface - 1], t).col(2);
    const Eigen::Vector3d F = e.ee_force_N * n;
    const Eigen::Vector3d torque = (p_WC + R_WC * g.ee_C - com_W).cross(F);
    for (int i = 0; i < 3; ++i) { xfrc[i] = F[i]; xfrc[3 + i] = torque[i]; }
  }
  mj_step(m, d);
}

// What the engine reports now (the surfaces at time t of their turning; `turning`: they move).
SimSample Observe(Engine& g, const SimExperiment& e, double t, bool turning) {
  mjModel* m = g.m.get();
  mjData* d = g.d.get();
  const int robot = g.robot;
  const auto& surf_geom = g.surf_geom;
  const auto& wheel_geom = g.wheel_geom;
  const int ee_geom = g.ee_geom;
  mj_forward(m, d);  // contacts and forces consistent with the state being logged
  SimSample smp;
  smp.t = t;
  // The angle turned by the moving surface (S2 if it moves, else S1).
  const SimSurface& moving = (e.surfaces.size() > 1 && e.surfaces[1].rate_rad_s != 0.0) ? e.surfaces[1] : e.surfaces[0];
  smp.turned_rad = std::abs(moving.rate_rad_s) * t;
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->xmat + 9 * robot);
  smp.yaw_rad = std::atan2(R(1, 0), R(0, 0));
  const Eigen::Matrix3d R_no_yaw = Eigen::AngleAxisd(-smp.yaw_rad, Eigen::Vector3d::UnitZ()) * R;
  smp.robot = {std::atan2(R_no_yaw(2, 1), R_no_yaw(2, 2)),
               std::atan2(-R_no_yaw(2, 0), std::hypot(R_no_yaw(2, 1), R_no_yaw(2, 2)))};
  for (size_t s = 0; s < e.surfaces.size(); ++s) smp.n_W[s] = SurfaceRotation(e.surfaces[s], t).col(2);
  if (e.surfaces.size() == 1) smp.n_W[1] = smp.n_W[0];
  // Free joint: qvel = (linear velocity of the body origin in W, angular velocity in the body frame).
  const int dof = m->jnt_dofadr[m->body_jntadr[robot]];
  const Eigen::Vector3d v_o(d->qvel[dof], d->qvel[dof + 1], d->qvel[dof + 2]);
  const Eigen::Vector3d w_W = R * Eigen::Vector3d(d->qvel[dof + 3], d->qvel[dof + 4], d->qvel[dof + 5]);
  const Eigen::Map<const Eigen::Vector3d> p_o(d->xpos + 3 * robot);
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    int wheel = -1, surf = -1;
    for (int w = 0; w < 4; ++w)
      if (con.geom1 == wheel_geom[w] || con.geom2 == wheel_geom[w]) wheel = w;
    for (int s = 0; s < 2; ++s)
      if (surf_geom[s] >= 0 && (con.geom1 == surf_geom[s] || con.geom2 == surf_geom[s])) surf = s;
    const bool is_ee = con.geom1 == ee_geom || con.geom2 == ee_geom;
    if (surf < 0 || (wheel < 0 && !is_ee)) continue;
    mjtNum f6[6];
    mj_contactForce(m, d, c, f6);
    // The contact frame's rows are the normal and two tangents; orient the force to push the robot
    // out of the surface.
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> frame(con.frame);
    Eigen::Vector3d F = frame.transpose() * Eigen::Vector3d(f6[0], f6[1], f6[2]);
    const Eigen::Vector3d& n = smp.n_W[surf];
    if (F.dot(n) < 0) F = -F;
    if (!is_ee && std::abs(frame.row(0).dot(n)) < std::cos(5.0 * slip::kPi / 180.0)) ++smp.edge_contacts;
    if (is_ee) {
      smp.ee_normal_N += F.dot(n);
      continue;
    }
    // Sums per wheel pair: the pair the protocol puts on S1 or S2 (on one plane both are the same).
    smp.wheel_force_W[wheel] += F;
    const int pair = e.wheel_surface[wheel];
    smp.normal_sum_N[pair] += F.dot(n);
    smp.friction_W[pair] += F - F.dot(n) * n;
    smp.contacts[pair] += 1;
  }
  // Sliding speed of each wheel, in contact or not: the robot's velocity at the wheel's contact
  // point minus the velocity of its surface there (ω × p), projected on the surface's plane.
  const auto wheels_C = WheelPoints(e.robot);
  for (int w = 0; w < 4; ++w) {
    if (!e.wheel_present[w]) continue;
    const int surf = std::min<int>(e.wheel_surface[w], static_cast<int>(e.surfaces.size()) - 1);
    const Eigen::Vector3d& n = smp.n_W[surf];
    const Eigen::Vector3d p = p_o + R * wheels_C[w];
    const SimSurface& sf = e.surfaces[surf];
    const Eigen::Vector3d v_surface = turning ? Eigen::Vector3d((sf.rate_rad_s * sf.axis_W.normalized()).cross(p)) : Eigen::Vector3d::Zero();
    // Touching: the wheel sphere within 1 mm of its plane (the soft contacts penetrate less; a
    // momentary loss of contact force is not a lifted wheel, a rigid robot on twisted planes is).
    smp.wheel_gap_m[w] = n.dot(p + R * Eigen::Vector3d(0, 0, e.contact_radius_m + e.wheel_dz_m[w])) - e.contact_radius_m;
    smp.wheel_contact[w] = smp.wheel_gap_m[w] < 0.001;
    smp.nominal_gap_m[w] = n.dot(p + R * Eigen::Vector3d(0, 0, e.contact_radius_m)) - e.contact_radius_m;
    Eigen::Vector3d v_rel = v_o + w_W.cross(p - p_o) - v_surface;
    v_rel -= v_rel.dot(n) * n;
    smp.max_slide_mps = std::max(smp.max_slide_mps, v_rel.norm());
  }
  for (int s = 0; s < 2; ++s) {
    if (smp.normal_sum_N[s] <= 0.0) continue;
    smp.mu[s] = smp.friction_W[s].norm() / smp.normal_sum_N[s];
    // Friction direction in the surface's plane, from Xs towards Ys, in the robot's heading frame
    // (the surface frame of slip-model.md §2.1 is yaw-free: Xs lies in the vertical plane of the heading).
    const Eigen::Vector3d n_H = Eigen::AngleAxisd(-smp.yaw_rad, Eigen::Vector3d::UnitZ()) * smp.n_W[s];
    const Eigen::Matrix3d R_S = slip::AttitudeMatrix(slip::AttitudeFromNormal(n_H));
    const Eigen::Vector3d f_S =
        R_S.transpose() * (Eigen::AngleAxisd(-smp.yaw_rad, Eigen::Vector3d::UnitZ()) * smp.friction_W[s]);
    if (std::hypot(f_S.x(), f_S.y()) > 1e-9) smp.delta_rad[s] = std::atan2(f_S.y(), f_S.x());
  }
  return smp;
}

}  // namespace

SimRun Simulate(const SimExperiment& e) {
  SimRun run;
  run.xml = BuildMjcf(e);
  Engine g = Load(e, run.xml);
  const int steps_settle = static_cast<int>(std::lround(e.settle_s / kTimestep));
  const int steps_turn = static_cast<int>(std::lround(e.duration_s / kTimestep));
  const int log_every = std::max(1, static_cast<int>(std::lround(e.log_dt_s / kTimestep)));
  std::optional<int> stop_at;
  for (int k = -steps_settle; k <= steps_turn; ++k) {
    const double t = std::max(0, k) * kTimestep;
    Step(g, e, t, k >= 0);
    if (k < 0 || k % log_every != 0) continue;
    SimSample smp = Observe(g, e, t, true);
    run.samples.push_back(smp);
    if (!run.onset && smp.max_slide_mps > e.slide_speed_mps) {
      run.onset = run.samples.size() - 1;
      stop_at = k + static_cast<int>(std::lround(1.0 / kTimestep));
    }
    if (stop_at && k >= *stop_at) break;
  }
  return run;
}

StaticTrial SimulateAt(const SimExperiment& e, double turned_rad, const StaticTrialOptions& o) {
  const std::string xml = BuildMjcf(e);
  Engine g = Load(e, xml);
  mjModel* m = g.m.get();
  mjData* d = g.d.get();
  const SimSurface& moving = (e.surfaces.size() > 1 && e.surfaces[1].rate_rad_s != 0.0) ? e.surfaces[1] : e.surfaces[0];
  const double t = moving.rate_rad_s != 0.0 ? turned_rad / std::abs(moving.rate_rad_s) : 0.0;
  // The robot's pose with every contact sphere touching its plane (the planes pass through the
  // origin): Gauss-Newton, least-norm steps from the pose on S1, on n·(p + R(c + r·z)) = r, with
  // the robot's heading kept (no turn about Zw: five unknowns for four or five contacts).
  const double rho = e.contact_radius_m;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pts;  // (point in C, normal of its plane)
  const auto wheels = WheelPoints(e.robot);
  for (int w = 0; w < 4; ++w)
    if (e.wheel_present[w])
      pts.push_back({wheels[w] + Eigen::Vector3d(0, 0, rho + e.wheel_dz_m[w]),
                     SurfaceRotation(e.surfaces[std::min<size_t>(e.wheel_surface[w], e.surfaces.size() - 1)], t).col(2)});
  if (e.ee_contact)
    pts.push_back({EeC(e.robot, e.arm) + Eigen::Vector3d(0, 0, rho),
                   SurfaceRotation(e.surfaces[std::min<size_t>(e.ee_surface - 1, e.surfaces.size() - 1)], t).col(2)});
  // Fits the pose to a subset of the contacts; returns the largest residual.
  auto fit = [&](const std::vector<size_t>& use, Eigen::Matrix3d* R_out, Eigen::Vector3d* p_out) {
    Eigen::Matrix3d R = SurfaceRotation(e.surfaces[0], t);
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    double worst = 0.0;
    for (int it = 0; it < 300; ++it) {
      Eigen::MatrixXd J(use.size(), 5);
      Eigen::VectorXd r(use.size());
      for (size_t k = 0; k < use.size(); ++k) {
        const Eigen::Vector3d q = R * pts[use[k]].first;
        const Eigen::Vector3d& n = pts[use[k]].second;
        r(k) = n.dot(p + q) - rho;
        J.block<1, 3>(k, 0) = n.transpose();
        J.block<1, 2>(k, 3) = q.cross(n).head<2>().transpose();
      }
      worst = r.cwiseAbs().maxCoeff();
      if (worst < 1e-12) break;
      Eigen::VectorXd step = -J.transpose() * (J * J.transpose()).ldlt().solve(r);
      // Damped: at most 0.05 rad and 1 cm a step, so that it stays on the branch near the start.
      step *= std::min({1.0, 0.05 / std::max(step.tail<2>().norm(), 1e-300), 0.01 / std::max(step.head<3>().norm(), 1e-300)});
      p += step.head<3>();
      const Eigen::Vector3d w(step(3), step(4), 0.0);
      if (w.norm() > 0) R = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * R;
    }
    *R_out = R;
    *p_out = p;
    return worst;
  };
  std::vector<size_t> all(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) all[i] = i;
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  if (fit(all, &R, &p) > 1e-9) {
    // Four wheels on two planes turned in two directions: a rigid robot cannot touch with all of
    // them (its axles would have to twist). It rests on three, the fourth clear of its plane, with
    // its centre of gravity over the three (horizontal projection).
    const Eigen::Vector3d cog_C = CogC(e.robot, e.arm);
    for (size_t drop = 0; drop < pts.size(); ++drop) {
      std::vector<size_t> use;
      for (size_t i = 0; i < pts.size(); ++i)
        if (i != drop) use.push_back(i);
      Eigen::Matrix3d Rt;
      Eigen::Vector3d pt;
      if (fit(use, &Rt, &pt) > 1e-9) continue;
      if (pts[drop].second.dot(pt + Rt * pts[drop].first) - rho <= 0.0) continue;  // it would be in its plane
      if (use.size() == 3) {
        const Eigen::Vector3d cog_W = pt + Rt * cog_C;
        auto side = [&](size_t a, size_t b) {
          const Eigen::Vector3d A = pt + Rt * pts[a].first, B = pt + Rt * pts[b].first;
          return (B.x() - A.x()) * (cog_W.y() - A.y()) - (B.y() - A.y()) * (cog_W.x() - A.x());
        };
        const double s0 = side(use[0], use[1]), s1 = side(use[1], use[2]), s2 = side(use[2], use[0]);
        if (!((s0 > 0 && s1 > 0 && s2 > 0) || (s0 < 0 && s1 < 0 && s2 < 0))) continue;
      }
      R = Rt;
      p = pt;
      break;
    }
  }
  p += o.drop_m * SurfaceRotation(e.surfaces[0], t).col(2);
  const int q0 = m->jnt_qposadr[m->body_jntadr[g.robot]];
  const Eigen::Quaterniond quat(R);
  d->qpos[q0] = p.x(); d->qpos[q0 + 1] = p.y(); d->qpos[q0 + 2] = p.z();
  d->qpos[q0 + 3] = quat.w(); d->qpos[q0 + 4] = quat.x(); d->qpos[q0 + 5] = quat.y(); d->qpos[q0 + 6] = quat.z();

  StaticTrial out;
  const int settle = static_cast<int>(std::lround(o.settle_s / kTimestep));
  const int hold = static_cast<int>(std::lround(o.hold_s / kTimestep));
  for (int k = 0; k < settle; ++k) Step(g, e, t, false);
  out.settled = Observe(g, e, t, false);
  out.settled.turned_rad = turned_rad;
  for (int k = 1; k <= hold; ++k) {
    Step(g, e, t, false);
    if (k % 20 != 0) continue;
    out.max_slide_mps = std::max(out.max_slide_mps, Observe(g, e, t, false).max_slide_mps);
    if (out.max_slide_mps > o.slide_mps) {
      out.slid = true;
      break;
    }
  }
  return out;
}

}  // namespace slipnav::validation
