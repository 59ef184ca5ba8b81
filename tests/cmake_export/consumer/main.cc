// Scores one pose with the installed library: robot on a 20° roll plane, μs = 0.522.
#include <cmath>
#include <cstdio>

#include <slipnav/slip/io/score_json.h>
#include <slipnav/slip/slip_index.h>

int main() {
  using namespace slipnav::slip;
  const SlipResult r = EvaluateSlip(MakeSingleSurfaceInput(Surface{{DegToRad(20.0), 0.0}, 0.522}));
  const double expected = 1.0 - std::tan(DegToRad(20.0)) / 0.522;  // spec I4
  std::printf("Isg = %.6f (expected %.6f)\n", r.SafeIsg(), expected);
  const bool json_ok = io::ScoreJson(R"({"s1":{"mu_s":0.5},"s2":{"mu_s":0.5}})", {}).find("\"ok\"") != std::string::npos;
  return (r.ok() && std::abs(r.SafeIsg() - expected) < 1e-9 && json_ok) ? 0 : 1;
}
