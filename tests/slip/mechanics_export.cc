// Writes plausible random four-wheel states (slip-model.md §11) as the physics of the mechanics model's pair
// problem — pair midpoints and axis, surface normals, friction, external force and moment, all in
// the robot frame C and computed here from the formulas of slip-model.md (test_util.h), not by the library —
// with the library's ρ*, for tests/slip/mechanics_reference.py to solve independently (CVXOPT).
// Usage: mechanics_export COUNT SEED > cases.json

#include <cstdio>
#include <cstdlib>
#include <random>

#include "test_util.h"

using namespace slipnav::slip;

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::atoi(argv[1]) : 100;
  std::mt19937_64 rng(argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1);
  auto vec = [](const Eigen::Vector3d& v) {
    char b[160];
    std::snprintf(b, sizeof b, "[%.17g, %.17g, %.17g]", v.x(), v.y(), v.z());
    return std::string(b);
  };
  std::printf("[\n");
  int written = 0;
  for (int i = 0; written < count && i < 100 * count; ++i) {
    SlipInput in = testing::PlausibleRandom(rng, static_cast<ContactCase>(i % 4), i % 3 != 0, i % 5 == 0);
    in.options.delta_model = DeltaModel::kMechanics;
    const SlipResult r = EvaluateSlip(in);
    if (!r.ok()) continue;
    const RobotModel& rb = in.robot;
    const Eigen::Matrix3d Rc = testing::RotationAA(in.robot_attitude);
    const Eigen::Vector3d n1 = Rc.transpose() * testing::RotationAA(in.surfaces[0].attitude) * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d n2 = Rc.transpose() * testing::RotationAA(in.surfaces[1].attitude) * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d ne = in.ee.surface == 1 ? n1 : n2;
    const Eigen::Vector3d G = Rc.transpose() * Eigen::Vector3d(0, 0, -rb.weight_N), F5 = in.ee.force_N * ne;
    const Eigen::Vector3d E = G + F5, M = testing::CogC(in).cross(G) + testing::EeC(in).cross(F5);
    // Pair midpoints (§3.2 shifts for the front and rear crossings) and the pair axis.
    const double phic = in.robot_attitude.pitch_rad;
    auto dx = [&](int s) { return rb.wheel_radius_m * std::sin(phic - in.surfaces[s].attitude.pitch_rad); };
    Eigen::Vector3d c1, c2, d;
    switch (in.contact_case) {
      case ContactCase::kFront: c2 = {rb.x_front_m + dx(1), 0, 0}; c1 = {-rb.x_rear_m + dx(0), 0, 0}; d = {0, 1, 0}; break;
      case ContactCase::kRear: c2 = {-rb.x_rear_m + dx(1), 0, 0}; c1 = {rb.x_front_m + dx(0), 0, 0}; d = {0, 1, 0}; break;
      case ContactCase::kRight:
        c2 = {0.5 * (rb.x_front_m - rb.x_rear_m), -rb.track_m / 2, 0};
        c1 = {0.5 * (rb.x_front_m - rb.x_rear_m), rb.track_m / 2, 0};
        d = {1, 0, 0};
        break;
      default:
        c2 = {0.5 * (rb.x_front_m - rb.x_rear_m), rb.track_m / 2, 0};
        c1 = {0.5 * (rb.x_front_m - rb.x_rear_m), -rb.track_m / 2, 0};
        d = {1, 0, 0};
        break;
    }
    std::printf("%s{\"c1\": %s, \"c2\": %s, \"d\": %s, \"n1\": %s, \"n2\": %s, \"mu1\": %.17g, \"mu2\": %.17g, "
                "\"E\": %s, \"M\": %s, \"rho\": %.17g}\n",
                written ? "," : "", vec(c1).c_str(), vec(c2).c_str(), vec(d).c_str(), vec(n1).c_str(), vec(n2).c_str(),
                in.surfaces[0].mu_s, in.surfaces[1].mu_s, vec(E).c_str(), vec(M).c_str(), r.four_wheel->mechanics->rho);
    ++written;
  }
  std::printf("]\n");
  return written == count ? 0 : 1;
}
