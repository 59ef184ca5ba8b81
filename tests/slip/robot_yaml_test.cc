// Robot description files: the shipped Lazaro file, round trips and bad files.

#include <gtest/gtest.h>

#include "slipnav/slip/io/robot_yaml.h"
#include "slipnav/slip/slip_index.h"

namespace slipnav::slip {
namespace {

void ExpectSameRobot(const RobotModel& a, const RobotModel& b) {
  EXPECT_DOUBLE_EQ(a.weight_N, b.weight_N);
  EXPECT_DOUBLE_EQ(a.x_front_m, b.x_front_m);
  EXPECT_DOUBLE_EQ(a.x_rear_m, b.x_rear_m);
  EXPECT_DOUBLE_EQ(a.track_m, b.track_m);
  EXPECT_DOUBLE_EQ(a.wheel_radius_m, b.wheel_radius_m);
  EXPECT_EQ(a.has_arm, b.has_arm);
  EXPECT_DOUBLE_EQ(a.arm_a1_m, b.arm_a1_m);
  EXPECT_DOUBLE_EQ(a.arm_d2c_m, b.arm_d2c_m);
  EXPECT_DOUBLE_EQ(a.cog.ka_m, b.cog.ka_m);
  EXPECT_DOUBLE_EQ(a.cog.kb_m, b.cog.kb_m);
  EXPECT_DOUBLE_EQ(a.cog.kc, b.cog.kc);
  EXPECT_DOUBLE_EQ(a.cog.kd_m, b.cog.kd_m);
  EXPECT_DOUBLE_EQ(a.cog.kr_m, b.cog.kr_m);
}

TEST(RobotYaml, ShippedLazaroFileIsTheBuiltInDefault) {
  const RobotModel r = io::LoadRobotYaml(SLIPNAV_SOURCE_DIR "/data/robots/lazaro.yaml");
  ExpectSameRobot(r, LazaroRobot());
  EXPECT_EQ(r.name, "lazaro");
  EXPECT_TRUE(r.placeholders);
  // Tab. 1 of the paper: W = 255.1 N, x_f + x_r = x_t = 400 mm, y_t = 398 mm, a1 = 420 mm, d2c = −282.5 mm.
  EXPECT_DOUBLE_EQ(r.weight_N, 255.1);
  EXPECT_NEAR(r.wheelbase_m(), 0.400, 1e-15);
  EXPECT_DOUBLE_EQ(r.track_m, 0.398);
  EXPECT_DOUBLE_EQ(r.arm_a1_m, 0.420);
  EXPECT_DOUBLE_EQ(r.arm_d2c_m, -0.2825);
}

TEST(RobotYaml, RoundTrip) {
  RobotModel r;
  r.name = "other";
  r.weight_N = 812.25;
  r.x_front_m = 0.31;
  r.x_rear_m = 0.27;
  r.track_m = 0.55;
  r.wheel_radius_m = 0.125;
  r.cog = {0.011, -0.004, 0.0, 0.25, 0.0};
  r.has_arm = false;
  const RobotModel back = io::ParseRobotYaml(io::RobotToYaml(r), "round trip");
  EXPECT_FALSE(back.has_arm);
  r.arm_a1_m = back.arm_a1_m;
  r.arm_d2c_m = back.arm_d2c_m;
  ExpectSameRobot(back, r);
  ExpectSameRobot(io::ParseRobotYaml(io::RobotToYaml(LazaroRobot())), LazaroRobot());
}

TEST(RobotYaml, RobotWithoutArmNeedsNoArmConstants) {
  const RobotModel r = io::ParseRobotYaml(R"(
name: cart
weight_N: 400
wheels: {x_front_m: 0.3, x_rear_m: 0.3, track_m: 0.5, radius_m: 0.1}
cog: {ka_m: 0.0, kd_m: 0.2}
)",
                                          "cart.yaml");
  EXPECT_FALSE(r.has_arm);
  EXPECT_EQ(r.cog.kc, 0.0);
  EXPECT_EQ(r.cog.kr_m, 0.0);
  SlipInput in = MakeSingleSurfaceInput(Surface{{0.2, 0.0}, 0.6}, r);
  EXPECT_TRUE(EvaluateSlip(in).ok());
}

void ExpectRejected(const std::string& yaml, const std::string& fragment) {
  try {
    io::ParseRobotYaml(yaml, "bad.yaml");
    ADD_FAILURE() << "accepted: " << yaml;
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(RobotYaml, BadFilesNameFileAndField) {
  const std::string wheels = "wheels: {x_front_m: 0.3, x_rear_m: 0.3, track_m: 0.5}\ncog: {ka_m: 0, kd_m: 0.2}\n";
  ExpectRejected("weight_N: -3\n" + wheels, "weight_N");
  ExpectRejected("weight_N: heavy\n" + wheels, "weight_N");
  ExpectRejected("weight_N: 100\nwheelz: {}\n" + wheels, "wheelz: unknown key");
  ExpectRejected("weight_N: 100\ncog: {ka_m: 0, kd_m: 0.2}\n", "wheels: missing");
  ExpectRejected("weight_N: 100\nwheels: {x_front_m: 0.3, x_rear_m: 0.3}\ncog: {ka_m: 0, kd_m: 0.2}\n",
                 "wheels.track_m");
  ExpectRejected("weight_N: 100\n" + wheels + "arm: {a1_m: 0.4}\n", "arm.d2c_m");
  ExpectRejected("weight_N: [1, 2\n", "malformed YAML");
  ExpectRejected("- just\n- a list\n", "mapping");
  ExpectRejected("format: other/2\nweight_N: 100\n" + wheels, "format");
  EXPECT_THROW(io::LoadRobotYaml("/nonexistent/robot.yaml"), std::runtime_error);
}

}  // namespace
}  // namespace slipnav::slip
