// slip_validation: the paper's simulation protocol reproduced in MuJoCo, with one command.
//   slip_validation [--out DIR] [--threads N] [--only PREFIX] [--stress-free]
// writes DIR/runs/<id>.csv, DIR/plots/<id>.png, DIR/onset_scatter.png and DIR/summary.md.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include "plots.h"
#include "protocols.h"

namespace fs = std::filesystem;
using namespace slipnav;
using namespace slipnav::validation;

namespace {

std::string F(const std::optional<double>& x, const char* fmt = "%.2f") {
  if (!x) return "–";
  char b[32];
  std::snprintf(b, sizeof b, fmt, *x);
  return b;
}
std::string F(double x, const char* fmt = "%.2f") { return F(std::optional<double>(x), fmt); }

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// One run as the targets see it: the engine's onset, the variant's, and the variant's margin when
// the engine slid (0 where it could not evaluate).
struct TargetRun {
  std::string id;
  std::optional<double> sim_onset_deg, onset_deg;
  double isg_at_sim_onset{0.0};
};

// A row of a targets table: onset within 1° (or neither slides), and missed warnings (the engine
// slides while the margin is above 0.05), with the runs missed.
std::string TargetRow(const std::string& variant, const std::vector<TargetRun>& runs) {
  int match = 0, missed = 0;
  std::string which;
  for (const TargetRun& r : runs) {
    const auto& o = r.onset_deg;
    if ((!o && !r.sim_onset_deg) || (o && r.sim_onset_deg && std::abs(*o - *r.sim_onset_deg) <= 1.0 + 1e-9)) ++match;
    if (r.sim_onset_deg && r.isg_at_sim_onset > 0.05) {
      ++missed;
      which += (which.empty() ? "" : ", ") + r.id + " (" + F(r.isg_at_sim_onset) + ")";
    }
  }
  std::ostringstream row;
  row << "| " << variant << " | " << match << " of " << runs.size() << " ("
      << F(runs.empty() ? 0.0 : 100.0 * match / static_cast<double>(runs.size()), "%.0f") << " %) | " << missed << " | "
      << (which.empty() ? "–" : which) << " |\n";
  return row.str();
}

}  // namespace

int main(int argc, char** argv) {
  std::string out = "validation-out", only;
  bool stress_free = false;
  unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--threads" && i + 1 < argc) threads = static_cast<unsigned>(std::max(1, std::atoi(argv[++i])));
    else if (a == "--only" && i + 1 < argc) only = argv[++i];
    else if (a == "--stress-free") stress_free = true;
    else {
      std::fprintf(stderr, "usage: slip_validation [--out DIR] [--threads N] [--only ID_PREFIX] [--stress-free]\n");
      return 1;
    }
  }
  std::vector<Protocol> protocols;
  for (auto& p : FourWheelProtocols()) protocols.push_back(p);
  for (auto& p : TwoWheelProtocols()) protocols.push_back(p);
  for (auto& p : PlatformProtocols()) protocols.push_back(p);
  for (auto& p : CompoundProtocols()) protocols.push_back(p);
  protocols.push_back(SingleSurfaceOracle());
  if (!only.empty())
    protocols.erase(std::remove_if(protocols.begin(), protocols.end(),
                                   [&](const Protocol& p) { return p.id.rfind(only, 0) != 0; }),
                    protocols.end());
  fs::create_directories(fs::path(out) / "runs");
  fs::create_directories(fs::path(out) / "plots");

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<RunResult> results(protocols.size());
  std::atomic<size_t> next{0};
  std::mutex io;
  auto worker = [&] {
    for (size_t i; (i = next++) < protocols.size();) {
      results[i] = RunProtocol(protocols[i]);
      std::ofstream(fs::path(out) / "runs" / (protocols[i].id + ".csv")) << RunCsv(results[i]);
      PlotRun(results[i], (fs::path(out) / "plots" / (protocols[i].id + ".png")).string());
      std::lock_guard<std::mutex> lock(io);
      std::fprintf(stderr, "[%zu/%zu] %-16s sim onset %s deg, paper model %s deg (%.1f s)\n", i + 1, protocols.size(),
                   protocols[i].id.c_str(), F(results[i].sim_onset_deg).c_str(),
                   F(results[i].variants[0].onset_deg).c_str(), results[i].wall_s);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  PlotOnsetScatter(results, (fs::path(out) / "onset_scatter.png").string());
  // The stress-free protocol on the same experiments.
  std::vector<StaticRunResult> statics(stress_free ? protocols.size() : 0);
  next = 0;
  auto static_worker = [&] {
    for (size_t i; (i = next++) < statics.size();) {
      statics[i] = RunStatic(protocols[i]);
      std::ofstream(fs::path(out) / "runs" / (protocols[i].id + "-static.csv")) << StaticCsv(statics[i]);
      std::lock_guard<std::mutex> lock(io);
      std::fprintf(stderr, "[%zu/%zu] %-16s stress-free: sim onset %s deg, mechanics %s deg (%zu poses, %.1f s)\n", i + 1,
                   protocols.size(), protocols[i].id.c_str(), F(statics[i].sim_onset_deg).c_str(),
                   F(statics[i].onset_deg[4]).c_str(), statics[i].points.size(), statics[i].wall_s);
    }
  };
  pool.clear();
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(static_worker);
  for (auto& t : pool) t.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // ---- summary -----------------------------------------------------------------------------
  const auto variants = Variants();
  std::ostringstream md;
  md << "# Slip core vs MuJoCo\n\n" << protocols.size() << " runs, " << wall << " s wall time on " << threads
     << " threads. Engine: " << SolverSettings() << ". Surfaces turn at " << kRateDegPerS
     << " deg/s; onset of slip in the engine: a wheel slides faster than 60 mm/s (the paper's criterion). "
        "Angles are degrees turned by the moving surface. Model variants: sum_rules is the paper "
        "(combine = sum, δ rules); load_rules uses combine = load; *_simdelta take δ1, δ2 measured in the engine; "
        "mechanics is DeltaModel::kMechanics (docs/mechanics-model.md); contact_set is the general contact-set margin "
        "(docs/contact-margin.md) on the wheels the statics of compliant contacts loads (G9), every " << kContactSetStride << "th sample.\n\n";
  md << "## Onset of slip\n\nAngle turned (deg) when the engine slides and when each variant's Isg first reaches 0; the instant "
        "is the angle divided by the rate (" << kRateDegPerS << " deg/s), and the error is predicted minus simulated. "
        "⚠ marks the share of samples before the onset that the variant could not evaluate (its most frequent status). "
        "~: the variant's Isg had not reached 0 at the engine's onset; the angle is where the line through its values 1° "
        "and 0° before that onset reaches 0.\n\n"
        "| run | description | sim onset (deg, s) |";
  for (const auto& v : variants) md << " " << v.name << " (error) |";
  md << "\n|---|---|---|";
  for (size_t v = 0; v < variants.size(); ++v) md << "---|";
  md << "\n";
  std::vector<int> within(variants.size(), 0);
  int four_wheel_slid = 0;
  for (const auto& r : results) {
    md << "| " << r.protocol.id << " | " << r.protocol.description << " | " << F(r.sim_onset_deg);
    if (r.sim_onset_deg) md << ", " << F(*r.sim_onset_deg / kRateDegPerS, "%.1f") << " s";
    md << " |";
    const bool four = r.protocol.contact_case != slip::ContactCase::kTwoWheel && r.protocol.id != "oracle" &&
                      r.protocol.id.rfind("fig18", 0) != 0;
    if (four && r.sim_onset_deg) ++four_wheel_slid;
    for (size_t v = 0; v < variants.size(); ++v) {
      const auto& o = r.variants[v].onset_deg;
      std::optional<double> err;
      if (o && r.sim_onset_deg) err = *o - *r.sim_onset_deg;
      if (four && err && std::abs(*err) <= 1.0) ++within[v];
      const auto& vr = r.variants[v];
      md << " " << (vr.onset_extrapolated ? "~" : "") << F(o) << " ("
         << (err ? F(err, "%+.2f") : std::string(o || r.sim_onset_deg ? "no match" : "–")) << ")";
      if (vr.failures > 0 && !r.sim.samples.empty())
        md << " ⚠ " << vr.main_failure << " in " << F(100.0 * vr.failures / static_cast<double>(r.sim.onset.value_or(r.sim.samples.size())), "%.0f") << " %";
      md << " |";
    }
    md << "\n";
  }
  md << "\n## Errors before the onset (shape of the paper's Tab. 2 and 3), paper model (sum_rules)\n\n"
        "Mean error and standard deviation in N (force sums) or in units of μ; MAPE in %.\n\n"
        "| run | N_s1 mean | N_s1 std | N_s1 MAPE | N_s2 mean | N_s2 std | N_s2 MAPE | μ1 mean | μ1 std | μ1 MAPE | μ2 mean | μ2 std | μ2 MAPE |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : results) {
    const auto& p = r.variants[0];
    md << "| " << r.protocol.id;
    for (const ErrorStats* s : {&p.normal_s1, &p.normal_s2})
      md << " | " << (s->n ? F(s->mean) : "–") << " | " << (s->n ? F(s->stddev) : "–") << " | " << (s->n ? F(s->mape_pct, "%.1f") : "–");
    for (const ErrorStats* s : {&p.mu_s1, &p.mu_s2})
      md << " | " << (s->n ? F(s->mean, "%.4f") : "–") << " | " << (s->n ? F(s->stddev, "%.4f") : "–") << " | "
         << (s->n ? F(s->mape_pct, "%.1f") : "–");
    md << " |\n";
  }
  md << "\n## MAPE of μ per model variant (both pairs pooled: the larger of μ1, μ2 MAPE per run)\n\n| variant | median over runs | worst run | runs ≤ 20 % |\n|---|---|---|---|\n";
  for (size_t v = 0; v < variants.size(); ++v) {
    std::vector<double> m;
    for (const auto& r : results) {
      const auto& vr = r.variants[v];
      double worst = -1;
      if (vr.mu_s1.n) worst = std::max(worst, vr.mu_s1.mape_pct);
      if (vr.mu_s2.n) worst = std::max(worst, vr.mu_s2.mape_pct);
      if (worst >= 0) m.push_back(worst);
    }
    const double mx = m.empty() ? NAN : *std::max_element(m.begin(), m.end());
    const long ok20 = std::count_if(m.begin(), m.end(), [](double x) { return x <= 20.0; });
    md << "| " << variants[v].name << " | " << F(Median(m), "%.1f") << " % | " << F(mx, "%.1f") << " % | " << ok20 << " of "
       << m.size() << " |\n";
  }
  md << "\n## Targets (four-wheel runs a–f)\n\nOnset within 1.0 deg of the engine, target ≥ 90 % of the runs that slid (" << four_wheel_slid << "):\n\n";
  for (size_t v = 0; v < variants.size(); ++v)
    md << "- " << variants[v].name << ": " << within[v] << " of " << four_wheel_slid << " ("
       << F(four_wheel_slid ? 100.0 * within[v] / four_wheel_slid : 0.0, "%.0f") << " %)\n";
  // The requirements, over every run: the onset within 1 deg (or neither the engine nor
  // the variant slides within the run), and no missed warning (the engine slides while the
  // variant's margin — 0 where it cannot evaluate — is above 0.05).
  md << "\n## Targets over all " << results.size()
     << " runs\n\nOnset within 1.0 deg of the engine, or no onset in either (target ≥ 90 % of the runs); "
        "missed warnings: runs where the engine slides while the variant's Isg (0 where it cannot evaluate) is above 0.05 "
        "(target: none).\n\n| variant | onset within 1 deg | missed warnings | runs missed |\n|---|---|---|---|\n";
  for (size_t v = 0; v < variants.size(); ++v) {
    std::vector<TargetRun> runs;
    for (const auto& r : results)
      runs.push_back({r.protocol.id, r.sim_onset_deg, r.variants[v].onset_deg,
                      r.sim.onset ? r.variants[v].results[*r.sim.onset].SafeIsg() : 0.0});
    md << TargetRow(variants[v].name, runs);
  }
  // ---- the stress-free protocol (experimental, --stress-free) ----
  if (stress_free) {
    md << "\n## Stress-free protocol: the robot settled at each angle\n\n"
          "Turning the surfaces under the braked robot forces its four contacts to move against each other (their "
          "distances on two turning planes change), so friction builds up in the engine that no model of the pose can "
          "know (in the two-direction runs a pair on the level S1 reaches its friction limit long before the robot slides). "
          "Here the surfaces are instead placed where they are after turning each angle, the robot is put on them (every "
          "contact touching, 0.5 mm above), settles 0.5 s and is held 1.5 s; it slid if a wheel moved faster than 10 mm/s. "
          "1° grid, then 0.1° in the degree below each onset. A variant's onset: the first pose at rest where its Isg (0 "
          "where it cannot evaluate) is 0, or where the line through its last two poses at rest reaches 0. The "
          "contact_set variant is given the wheels that touch in the engine (on planes turned in two directions the "
          "rigid robot stands on three). Onset (error), in degrees turned.\n\n| run | sim onset |";
    for (const auto& v : variants) md << " " << v.name << " |";
    md << "\n|---|---|";
    for (size_t v = 0; v < variants.size(); ++v) md << "---|";
    md << "\n";
    for (const auto& r : statics) {
      md << "| " << r.protocol.id << " | " << F(r.sim_onset_deg) << " |";
      for (size_t v = 0; v < variants.size(); ++v) {
        const auto& o = r.onset_deg[v];
        std::optional<double> err;
        if (o && r.sim_onset_deg) err = *o - *r.sim_onset_deg;
        md << " " << F(o) << " (" << (err ? F(err, "%+.1f") : std::string(o || r.sim_onset_deg ? "no match" : "–")) << ")";
        if (r.sim_onset_deg && r.isg_at_sim_onset[v] > 0.05) md << " ⚠ Isg " << F(r.isg_at_sim_onset[v]);
        md << " |";
      }
      md << "\n";
    }
    md << "\n⚠: a missed warning — the variant's Isg (0 where it cannot evaluate) at the last pose at rest before the "
          "engine's onset (0.1° below it) is above 0.05.\n\n"
          "| variant | onset within 1 deg, or neither | missed warnings | runs missed |\n|---|---|---|---|\n";
    for (size_t v = 0; v < variants.size(); ++v) {
      std::vector<TargetRun> runs;
      for (const auto& r : statics) runs.push_back({r.protocol.id, r.sim_onset_deg, r.onset_deg[v], r.isg_at_sim_onset[v]});
      md << TargetRow(variants[v].name, runs);
    }
  }
  std::ofstream(fs::path(out) / "summary.md") << md.str();
  std::printf("%s", md.str().c_str());
  return 0;
}
