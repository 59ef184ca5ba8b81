// Model vs engine for one run.

#include "compare.h"

#include <algorithm>

#include "slipnav/slip/tip_over.h"

#include <chrono>
#include <map>
#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

#include "slipnav/maps/terrain_map.h"
#include "slipnav/slip/contact_margin.h"
#include "slipnav/slip/wheel_loads.h"
#include "slipnav/traversability/surface_attitude.h"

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

// The contact-set margin in the shape of a SlipResult (slip::EvaluateSlipByContactSet), on the
// wheels the statics of compliant contacts (slip/wheel_loads.h) loads: the nominal robot at the
// engine's pose — what a model that knows the pose and the description, not the real wheels,
// computes — its wheels as stiff as the engine's. Where the description's heights are uncertain
// (Protocol::height_uncertainty_m), every wheel set the chassis takes within it is evaluated and
// the lowest margin counts. The two-wheel runs stand on their pair and the end effector.
slip::SlipResult ContactSetResult(const slip::SlipInput& in, const SimSample& s, const Protocol& p) {
  if (p.contact_case == slip::ContactCase::kTwoWheel) return slip::EvaluateSlipByContactSet(in);
  slip::ChassisSupportInput cs = EngineChassisSupport(in, s.nominal_gap_m);
  cs.height_uncertainty_m = p.height_uncertainty_m;
  const slip::ChassisSupport support = slip::SupportingWheels(cs);
  slip::SlipResult lowest;
  lowest.status = slip::SlipStatus::kLiftOff;  // no wheel set carries the chassis: it tips
  for (const slip::WheelSet& set : support.candidates) {
    const slip::SlipResult r = slip::EvaluateSlipByContactSet(in, set.loaded);
    if (r.ok() && (!lowest.ok() || *r.Isg < *lowest.Isg)) lowest = r;
  }
  return lowest;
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
    in.surfaces[k].attitude = traversability::SurfaceAttitudeForHeading(s.n_W[src], s.yaw_rad);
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

slip::ChassisSupportInput EngineChassisSupport(const slip::SlipInput& in, const std::array<double, 4>& gap_m) {
  return slip::ChassisSupportOf(slip::RobotContacts(slip::ContactStateOf(in)), gap_m, kEngineDeflection_m);
}

std::optional<double> EngineTipOnsetDeg(const SimRun& run) {
  for (const SimSample& s : run.samples) {
    const bool left_up = !s.wheel_contact[kFrontLeft] && !s.wheel_contact[kRearLeft];
    const bool right_up = !s.wheel_contact[kFrontRight] && !s.wheel_contact[kRearRight];
    if (left_up || right_up) return slip::RadToDeg(s.turned_rad);
  }
  return std::nullopt;
}

std::optional<double> ModelTipOnsetDeg(const Protocol& p, const SimRun& run) {
  for (const SimSample& s : run.samples) {
    const slip::RobotTipOver t = slip::EvaluateRobotTipOver(slip::ContactStateOf(ModelInput(p, s, Variants()[0])));
    if (t.result.ok() && t.result.angle_rad <= 0.0) return slip::RadToDeg(s.turned_rad);
  }
  return std::nullopt;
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
      else if (i % kContactSetStride == 0 || vr.results.empty()) res = ContactSetResult(ModelInput(p, s, v), s, p);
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
    if (r.sim.onset && *r.sim.onset > 0 && (!vr.onset_deg || *vr.onset_deg > *r.sim_onset_deg)) {
      // Not at 0 by the engine's onset: extend the line through the last samples at rest.
      const size_t last = *r.sim.onset - 1;
      const double a_last = r.sim.samples[last].turned_rad;
      size_t first = last;
      while (first > 0 && a_last - r.sim.samples[first].turned_rad < slip::DegToRad(1.0)) --first;
      const double i0 = vr.results[first].SafeIsg(), i1 = vr.results[last].SafeIsg();
      const double da = a_last - r.sim.samples[first].turned_rad;
      if (first < last && i1 > 0.0 && i1 < i0 && da > 0.0) {
        vr.onset_deg = slip::RadToDeg(a_last + i1 * da / (i0 - i1));
        vr.onset_extrapolated = true;
      }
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
        "sim_ee_N,sim_contacts_s1,sim_contacts_s2,sim_slide_mps,sim_edge_contacts,sim_wheels_touching";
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
       << s.contacts[0] << "," << s.contacts[1] << "," << s.max_slide_mps << "," << s.edge_contacts << ","
       << s.wheel_contact[0] << s.wheel_contact[1] << s.wheel_contact[2] << s.wheel_contact[3];
    for (const auto& vr : r.variants) {
      const slip::SlipResult& m = vr.results[i];
      os << "," << slip::ToString(m.status) << "," << opt(m.N_s1) << "," << opt(m.N_s2) << "," << opt(m.mu1) << ","
         << opt(m.mu2) << "," << opt(m.Is1) << "," << opt(m.Is2) << "," << opt(m.Isg) << "," << opt(m.F5_N);
    }
    os << "\n";
  }
  return os.str();
}

namespace {

slip::SlipResult EvaluateVariant(const Protocol& p, const SimSample& s, const ModelVariant& v) {
  return v.contact_set ? ContactSetResult(ModelInput(p, s, v), s, p) : slip::EvaluateSlip(ModelInput(p, s, v));
}

}  // namespace

StaticRunResult RunStatic(const Protocol& p, double max_turn_deg) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto variants = Variants();
  StaticRunResult r;
  r.protocol = p;
  std::map<long, StaticPoint> by_angle;  // keyed by tenths of a degree
  auto trial = [&](long tenths) {
    if (by_angle.count(tenths)) return;
    StaticPoint pt;
    pt.turned_deg = 0.1 * static_cast<double>(tenths);
    const StaticTrial st = SimulateAt(p.experiment, slip::DegToRad(pt.turned_deg));
    pt.slid = st.slid;
    pt.settled = st.settled;
    for (const ModelVariant& v : variants) pt.variants.push_back(EvaluateVariant(p, st.settled, v));
    by_angle[tenths] = std::move(pt);
  };
  // The engine's onset: the first angle at which the robot slides. A variant's: where its SafeIsg,
  // over the poses at rest (up to the engine's onset), reaches 0 — the first pose with 0, or the
  // straight line through the last two poses extended (a model is judged on the poses it is given,
  // and after the onset the engine's poses are mid-slide).
  auto onsets = [&] {
    r.sim_onset_deg.reset();
    r.onset_deg.assign(variants.size(), std::nullopt);
    for (const auto& [tenths, pt] : by_angle)
      if (pt.slid) {
        r.sim_onset_deg = pt.turned_deg;
        break;
      }
    for (size_t v = 0; v < variants.size(); ++v) {
      const StaticPoint* prev = nullptr;
      const StaticPoint* last = nullptr;
      for (const auto& [tenths, pt] : by_angle) {
        if (pt.slid) break;
        if (pt.variants[v].SafeIsg() <= 0.0) {
          r.onset_deg[v] = pt.turned_deg;
          break;
        }
        prev = last;
        last = &pt;
      }
      if (r.onset_deg[v] || !r.sim_onset_deg || !prev) continue;
      const double i0 = prev->variants[v].SafeIsg(), i1 = last->variants[v].SafeIsg();
      if (i1 < i0) r.onset_deg[v] = last->turned_deg + i1 * (last->turned_deg - prev->turned_deg) / (i0 - i1);
    }
  };
  const long max_tenths = std::lround(10.0 * max_turn_deg);
  for (long a = 10; a <= max_tenths; a += 10) {
    trial(a);
    onsets();
    if (r.sim_onset_deg && 0.1 * static_cast<double>(a) >= *r.sim_onset_deg + 3.0) break;
  }
  std::vector<double> coarse;
  if (r.sim_onset_deg) coarse.push_back(*r.sim_onset_deg);
  for (const auto& o : r.onset_deg)
    if (o) coarse.push_back(*o);
  for (double c : coarse)
    for (long k = 1; k <= 9; ++k) trial(std::lround(10.0 * c) - k);
  onsets();
  for (auto& [tenths, pt] : by_angle) r.points.push_back(std::move(pt));
  // The margin the variant gave at the last pose at rest before the engine slid (0.1° below).
  r.isg_at_sim_onset.assign(variants.size(), 0.0);
  if (r.sim_onset_deg) {
    const StaticPoint* rest = nullptr;
    for (const StaticPoint& pt : r.points) {
      if (pt.slid) break;
      rest = &pt;
    }
    if (rest)
      for (size_t v = 0; v < variants.size(); ++v) r.isg_at_sim_onset[v] = rest->variants[v].SafeIsg();
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::string StaticCsv(const StaticRunResult& r) {
  std::ostringstream os;
  os.precision(9);
  os << "turned_deg,slid,robot_roll_deg,robot_pitch_deg,sim_N_s1,sim_N_s2,sim_mu1,sim_mu2";
  const auto variants = Variants();
  for (const auto& v : variants) os << "," << v.name << "_status," << v.name << "_Isg";
  os << "\n";
  for (const StaticPoint& pt : r.points) {
    const SimSample& s = pt.settled;
    os << pt.turned_deg << "," << (pt.slid ? 1 : 0) << "," << slip::RadToDeg(s.robot.roll_rad) << ","
       << slip::RadToDeg(s.robot.pitch_rad) << "," << s.normal_sum_N[0] << "," << s.normal_sum_N[1] << "," << s.mu[0] << ","
       << s.mu[1];
    for (const auto& m : pt.variants) os << "," << slip::ToString(m.status) << "," << (m.Isg ? std::to_string(*m.Isg) : "");
    os << "\n";
  }
  return os.str();
}

}  // namespace slipnav::validation
