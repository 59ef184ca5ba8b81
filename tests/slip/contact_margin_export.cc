// Writes random contact sets — 1 to 6 point contacts on planes of random tilt, some frictionless,
// under a weight at a random centre of gravity and sometimes a pushing force — with the library's
// verdict (ρ* or no equilibrium), cold and started from a neighbouring case's optimum, for
// tests/slip/contact_margin_reference.py to solve with CVXOPT.
// Usage: contact_margin_export COUNT SEED > cases.json

#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "slipnav/slip/contact_margin.h"

using namespace slipnav::slip;

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::atoi(argv[1]) : 100;
  std::mt19937_64 rng(argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  auto vec = [](const Eigen::Vector3d& v) {
    char b[160];
    std::snprintf(b, sizeof b, "[%.17g, %.17g, %.17g]", v.x(), v.y(), v.z());
    return std::string(b);
  };
  const ContactMarginOptions options;
  std::printf("{\"normal_cap\": %.17g, \"rho_max\": %.17g, \"cases\": [\n", options.normal_cap, options.rho_max);
  for (int i = 0; i < count; ++i) {
    ContactMarginInput in;
    const int n = 1 + static_cast<int>(u01(rng) * 6.0) % 6;
    const double tilt = 0.45 * u01(rng);  // up to ~26° between the contacts' planes and the vertical
    for (int k = 0; k < n; ++k) {
      PointContact c;
      c.point_m = {0.25 * u(rng), 0.25 * u(rng), 0.03 * u(rng)};
      const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), 0.0).normalized();
      c.normal = Eigen::AngleAxisd(tilt * u01(rng), axis) * Eigen::Vector3d::UnitZ();
      c.mu_s = u01(rng) < 0.15 ? 0.0 : 0.3 + 0.7 * u01(rng);
      in.contacts.push_back(c);
    }
    const Eigen::Vector3d down = (Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), -1.0)).normalized();
    const Eigen::Vector3d cog(0.1 * u(rng), 0.1 * u(rng), 0.1 + 0.2 * u01(rng));
    in.force_N = 255.1 * down;
    in.moment_Nm = cog.cross(in.force_N);
    if (u01(rng) < 0.3) {  // an end effector pressing down somewhere
      const Eigen::Vector3d F5 = 40.0 * u01(rng) * Eigen::Vector3d(0.2 * u(rng), 0.2 * u(rng), -1.0).normalized();
      const Eigen::Vector3d p5(0.4 * u(rng), 0.3 * u(rng), 0.0);
      in.force_N += F5;
      in.moment_Nm += p5.cross(F5);
    }
    const ContactMarginResult r = EvaluateContactMargin(in, options);
    std::string contacts;
    for (const PointContact& c : in.contacts)
      contacts += (contacts.empty() ? "" : ", ") + std::string("{\"p\": ") + vec(c.point_m) + ", \"n\": " + vec(c.normal) +
                  ", \"mu\": " + std::to_string(c.mu_s) + "}";
    // mu printed with 6 decimals by to_string: re-evaluate with exactly those values.
    for (PointContact& c : in.contacts) c.mu_s = std::stod(std::to_string(c.mu_s));
    const ContactMarginResult r2 = EvaluateContactMargin(in, options);
    (void)r;
    // The same case started from a neighbour's optimum (normals turned by up to 1°, points moved by
    // up to 5 mm, the load turned by up to 1°): what a costmap's next heading or a motion's next
    // state gets.
    ContactMarginInput near = in;
    const Eigen::AngleAxisd turn(0.0175 * u01(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized());
    for (PointContact& c : near.contacts) {
      c.normal = (turn * c.normal).normalized();
      c.point_m += 0.005 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    }
    near.force_N = turn * in.force_N;
    const ContactMarginResult rn = EvaluateContactMargin(near, options);
    const ContactMarginResult rw = EvaluateContactMargin(in, options, &rn);
    std::printf("%s{\"contacts\": [%s], \"F\": %s, \"M\": %s, \"status\": \"%s\", \"rho\": %.17g, "
                "\"status_warm\": \"%s\", \"rho_warm\": %.17g, \"polished_warm\": %s}\n",
                i ? "," : "", contacts.c_str(), vec(in.force_N).c_str(), vec(in.moment_Nm).c_str(),
                std::string(ToString(r2.status)).c_str(), r2.rho.value_or(-1.0), std::string(ToString(rw.status)).c_str(),
                rw.rho.value_or(-1.0), rw.polished && rw.outer_steps == 0 ? "true" : "false");
  }
  std::printf("]}\n");
  return 0;
}
