// Model vs engine for one run.

#include "compare.h"

#include <chrono>
#include <map>
#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

#include "slipnav/maps/terrain_map.h"
#include "slipnav/slip/contact_margin.h"

namespace slipnav::validation {
namespace {

constexpr double kMinMuForMape = 0.02;     // μ below this (the first degrees) is left out of MAPE
constexpr double kMinTurnForStats = 0.035;  // ≈ 2°: forces before that are at rest on level ground

void Accumulate(std::vector<double>* err, std::vector<double>* rel, double model, double sim, double floor) {
  err->push_back(model - sim);
  if (std::abs(sim) >= floor) rel->push_back(std::abs(model - sim) / std::abs(sim));
}

ErrorStats Stats(const std::vector<double>& err, const std::vector<double>& rel) {
  ErrorStats s;
  s.n = static_cast<int>(err.size());
  if (err.empty()) return s;
  for (double e : err) s.mean += e;
  s.mean /= static_cast<double>(err.size());
  for (double e : err) s.stddev += (e - s.mean) * (e - s.mean);
  s.stddev = std::sqrt(s.stddev / static_cast<double>(err.size()));
  for (double r : rel) s.mape_pct += r;
  s.mape_pct = rel.empty() ? 0.0 : 100.0 * s.mape_pct / static_cast<double>(rel.size());
  return s;
}

// The contact-set margin in the shape of a SlipResult: Isg = the margin, Is_s = 1 − the largest
// fraction on surface s, the pairs' normal sums and μ from the resultant of each surface's wheel
// forces; no equilibrium is reported as lift_off.
slip::SlipResult ContactSetResult(const slip::SlipInput& in) {
  const slip::ContactMarginInput ci = slip::RobotContacts(slip::ContactStateOf(in));
  const slip::ContactMarginResult m = slip::EvaluateContactMargin(ci);
  slip::SlipResult r;
  r.contact_case = in.contact_case;
  if (m.status == slip::ContactMarginStatus::kInvalidInput) {
    r.status = slip::SlipStatus::kDegenerate;
    return r;
  }
  if (!m.ok()) {
    r.status = slip::SlipStatus::kLiftOff;
    return r;
  }
  r.status = slip::SlipStatus::kOk;
  std::array<Eigen::Vector3d, 2> F{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<Eigen::Vector3d, 2> n{};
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
    const double is = std::clamp(1.0 - worst[s], 0.0, 1.0);
    (s == 0 ? r.N_s1 : r.N_s2) = N;
    (s == 0 ? r.mu1 : r.mu2) = mu;
    (s == 0 ? r.Is1 : r.Is2) = is;
  }
  r.Isg = *m.margin;
  r.beyond_limit = m.beyond_limit;
  return r;
}

}  // namespace

std::vector<ModelVariant> Variants() {
  using slip::CombineMode;
  using slip::DeltaModel;
  return {{"sum_rules", CombineMode::kSum, false},
          {"load_rules", CombineMode::kLoad, false},
          {"sum_simdelta", CombineMode::kSum, true},
          {"load_simdelta", CombineMode::kLoad, true},
          {"mechanics", CombineMode::kSum, false, DeltaModel::kMechanics},
          {"contact_set", CombineMode::kSum, false, DeltaModel::kRules, true}};
}

slip::SlipInput ModelInput(const Protocol& p, const SimSample& s, const ModelVariant& v) {
  const SimExperiment& e = p.experiment;
  slip::SlipInput in;
  in.contact_case = p.contact_case;
  in.robot = e.robot;
  in.robot.wheel_radius_m = e.contact_radius_m;  // the engine's wheels are small spheres
  in.arm = e.arm;
  for (int k = 0; k < 2; ++k) {
    const size_t src = std::min<size_t>(k, e.surfaces.size() - 1);
    in.surfaces[k].attitude = maps::SurfaceAttitudeForHeading(s.n_W[src], s.yaw_rad);
    in.surfaces[k].mu_s = e.surfaces[src].mu_s;
  }
  in.robot_attitude = s.robot;
  in.ee = {e.ee_force_N, e.ee_surface};
  in.two_wheel = p.two_wheel;
  in.options.combine = v.combine;
  in.options.delta_model = v.delta_model;
  if (v.delta_from_sim && s.delta_rad[0] && s.delta_rad[1])
    in.options.delta_override_rad = std::array<double, 2>{*s.delta_rad[0], *s.delta_rad[1]};
  return in;
}

RunResult RunProtocol(const Protocol& p) {
  const auto t0 = std::chrono::steady_clock::now();
  RunResult r;
  r.protocol = p;
  r.sim = Simulate(p.experiment);
  if (r.sim.onset) r.sim_onset_deg = slip::RadToDeg(r.sim.samples[*r.sim.onset].turned_rad);
  const bool two = p.contact_case == slip::ContactCase::kTwoWheel;
  for (const ModelVariant& v : Variants()) {
    VariantResult vr;
    std::map<std::string, int> failure_counts;
    std::vector<double> e_n1, r_n1, e_n2, r_n2, e_m1, r_m1, e_m2, r_m2;
    for (size_t i = 0; i < r.sim.samples.size(); ++i) {
      const SimSample& s = r.sim.samples[i];
      slip::SlipResult res;
      if (!v.contact_set) res = slip::EvaluateSlip(ModelInput(p, s, v));
      else if (i % kContactSetStride == 0 || vr.results.empty()) res = ContactSetResult(ModelInput(p, s, v));
      else res = vr.results.back();
      vr.results.push_back(res);
      if (!vr.onset_deg && res.ok() && *res.Isg <= 0.0) vr.onset_deg = slip::RadToDeg(s.turned_rad);
      // Errors while the robot is at rest on all its contacts (before the onset of slip).
      const bool before_onset = !r.sim.onset || i < *r.sim.onset;
      if (!res.ok() && before_onset) {
        ++vr.failures;
        ++failure_counts[std::string(slip::ToString(res.status))];
      }
      const int wheels_needed = two ? 2 : 4;
      if (!res.ok() || !before_onset || s.turned_rad < kMinTurnForStats ||
          s.contacts[0] + s.contacts[1] < wheels_needed)
        continue;
      if (res.N_s1) Accumulate(&e_n1, &r_n1, *res.N_s1, s.normal_sum_N[0], 1.0);
      if (res.N_s2) Accumulate(&e_n2, &r_n2, *res.N_s2, s.normal_sum_N[1], 1.0);
      if (res.mu1) Accumulate(&e_m1, &r_m1, *res.mu1, s.mu[0], kMinMuForMape);
      if (res.mu2) Accumulate(&e_m2, &r_m2, *res.mu2, s.mu[1], kMinMuForMape);
    }
    int most = 0;
    for (const auto& [status, count] : failure_counts)
      if (count > most) { most = count; vr.main_failure = status; }
    vr.normal_s1 = Stats(e_n1, r_n1);
    vr.normal_s2 = Stats(e_n2, r_n2);
    vr.mu_s1 = Stats(e_m1, r_m1);
    vr.mu_s2 = Stats(e_m2, r_m2);
    r.variants.push_back(std::move(vr));
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::string RunCsv(const RunResult& r) {
  std::ostringstream os;
  os.precision(9);
  os << "t_s,turned_deg,robot_roll_deg,robot_pitch_deg,sim_N_s1,sim_N_s2,sim_mu1,sim_mu2,sim_delta1_deg,sim_delta2_deg,"
        "sim_ee_N,sim_contacts_s1,sim_contacts_s2,sim_slide_mps";
  const auto variants = Variants();
  for (const auto& v : variants)
    for (const char* k : {"status", "N_s1", "N_s2", "mu1", "mu2", "Is1", "Is2", "Isg", "F5"}) os << "," << v.name << "_" << k;
  os << "\n";
  auto opt = [](const std::optional<double>& x) { return x ? std::to_string(*x) : std::string(); };
  for (size_t i = 0; i < r.sim.samples.size(); ++i) {
    const SimSample& s = r.sim.samples[i];
    os << s.t << "," << slip::RadToDeg(s.turned_rad) << "," << slip::RadToDeg(s.robot.roll_rad) << ","
       << slip::RadToDeg(s.robot.pitch_rad) << "," << s.normal_sum_N[0] << "," << s.normal_sum_N[1] << "," << s.mu[0]
       << "," << s.mu[1] << "," << (s.delta_rad[0] ? std::to_string(slip::RadToDeg(*s.delta_rad[0])) : "") << ","
       << (s.delta_rad[1] ? std::to_string(slip::RadToDeg(*s.delta_rad[1])) : "") << "," << s.ee_normal_N << ","
       << s.contacts[0] << "," << s.contacts[1] << "," << s.max_slide_mps;
    for (const auto& vr : r.variants) {
      const slip::SlipResult& m = vr.results[i];
      os << "," << slip::ToString(m.status) << "," << opt(m.N_s1) << "," << opt(m.N_s2) << "," << opt(m.mu1) << ","
         << opt(m.mu2) << "," << opt(m.Is1) << "," << opt(m.Is2) << "," << opt(m.Isg) << "," << opt(m.F5_N);
    }
    os << "\n";
  }
  return os.str();
}

}  // namespace slipnav::validation
