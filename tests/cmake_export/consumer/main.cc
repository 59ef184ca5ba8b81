// A downstream program built against the installed package: the README's C++ example, checked.
#include <cmath>
#include <cstdio>

#include <slipnav/maps/io/terrain_json.h>
#include <slipnav/maps/sim/scenes.h>
#include <slipnav/slip/io/score_json.h>
#include <slipnav/slip/slip_index.h>

int main() {
  using namespace slipnav::slip;
  // --- the README example ---
  SlipInput in;  // Lazaro robot, front crossing, paper options
  in.surfaces = {Surface{{0.0, DegToRad(-5)}, 0.6}, Surface{{DegToRad(-2.6), DegToRad(9.7)}, 0.6}};
  in.robot_attitude = {DegToRad(-1.3), DegToRad(2.3)};
  SlipResult r = EvaluateSlip(in);  // r.status, r.Isg (optional), r.SafeIsg()

  const SlipEvaluator evaluator(in, /*diagnostics=*/false);
  SlipResult out;
  evaluator.Evaluate(SlipState{in.robot_attitude, in.arm, /*ee_force_N=*/0.0}, &out);
  // --- end of the example ---
  std::printf("Isg = %.6f (one shot), %.6f (evaluator), status %s\n", r.SafeIsg(), out.SafeIsg(),
              std::string(ToString(r.status)).c_str());
  if (!r.ok() || !out.ok() || *r.Isg != *out.Isg) return 1;

  // Spec I4: a 20° roll plane, μs = 0.522: Isg = 1 − tan 20°/0.522.
  const SlipResult plane = EvaluateSlip(MakeSingleSurfaceInput(Surface{{DegToRad(20.0), 0.0}, 0.522}));
  const double expected = 1.0 - std::tan(DegToRad(20.0)) / 0.522;
  if (!plane.ok() || std::abs(plane.SafeIsg() - expected) > 1e-9) return 1;
  // The terrain map: a 10° ramp of 2 m; its height at x = 1 m is tan 10°.
  const slipnav::maps::TerrainMap ramp = slipnav::maps::MakeRampScene(DegToRad(10.0), 2.0);
  const auto z = slipnav::maps::io::TerrainMapFromJson(slipnav::maps::io::TerrainMapToJson(ramp)).HeightAt(1.0, 0.0);
  if (!z || std::abs(*z - std::tan(DegToRad(10.0))) > 1e-12) return 1;
  // The JSON interface links too.
  return io::ScoreJson(R"({"s1":{"mu_s":0.5},"s2":{"mu_s":0.5}})", {}).find("\"ok\"") != std::string::npos ? 0 : 1;
}
