// The field reference printed by `slipnav score --help` (slip-model.md §13.1 and §9.3).

#include "slipnav/slip/io/score_json.h"

namespace slipnav::slip::io {

std::string_view ConfigFieldHelp() {
  return R"(CONFIGURATION (one JSON object; docs/slip-model.md §13.1). Units at this edge: mm, N, degrees.
A key that is absent or null takes its default. Unknown keys are an error (--allow-unknown-keys: ignored).
  case                      "front" | "lateral" (= "right") | "rear" | "left" | "two_wheel"   [front]
                            which pair stands on S2 (front/rear/right/left), or two wheels + end effector
  robot.W                   robot weight, N, > 0                                    [255.1 or --robot]
  robot.x_f, robot.x_r      Oc to the front / rear contact line, mm, > 0            [209.0, 191.0]
  robot.y_t                 track width, mm, > 0                                    [398.0]
  robot.a1                  reach of the end effector, mm, > 0                      [420.0]
  robot.d2c                 prismatic joint constant, mm                            [-282.5]
  robot.R_c                 wheel radius r_w, mm, >= 0                              [100.0, placeholder]
  robot.cog.a .b .c .d .r   CoG constants of eq 4: xg = a + r cos(theta1), yg = b + r sin(theta1),
                            zg = c*d2 + d; mm except c                              [5, 0, 0.1, 180, 35, placeholders]
  s1.roll_deg, s1.pitch_deg attitude of surface 1, |.| < 90 (roll > 0: left up; pitch > 0: nose down)  [0]
  s1.mu_s                   static friction of surface 1, > 0                       REQUIRED
  s2.*                      the same for surface 2                                  (s2.mu_s REQUIRED)
  robot_pose.roll_deg, robot_pose.pitch_deg   robot attitude (IMU), |.| < 90        [0]
  arm.theta1_deg            arm revolute joint about Zc, 0 = forward                [0]
  arm.d2                    arm prismatic joint, mm                                 [robot.d2c]
  ee.Fs                     measured end-effector force F5, N, >= 0 (four wheels)  [0]
  ee.surface                surface touched by the end effector, 1 | 2              [1]
  two_wheel.support         "rear" | "front" | "right" | "left": the pair on the ground  [rear]
  two_wheel.surface         surface of that pair, 1 | 2 (read only for case two_wheel)   [1]
  options.horizontal_tol_deg  tol_h of the delta rules, >= 0                        [1.0]
  options.rule4             "conditional" | "always"                                [conditional]
  options.combine           "sum" (the paper: x + y) | "load" (projected on the load)  [sum]
  options.delta             "rules" (the paper, slip-model.md §6) | "mechanics" (the static balance,
                            docs/mechanics-model.md; four-wheel cases)               [rules]
  options.delta_override_deg  null | [delta1, delta2], degrees, each in its surface's frame  [null]
  options.literal_signs     true | false: the printed signs of eq 30 m and eq 37 (study only)  [false]

RESULT (one JSON object per configuration; slip-model.md §9.3). Every key is present; null = undefined.
  case, status              status: ok | invalid_input | lift_off | degenerate | no_real_root |
                            no_admissible_root | limit_invalid | ee_tension
  flags                     "friction_reversed", "beyond_limit" (ok only)
  problems                  messages naming each invalid field (invalid_input only)
  delta_rule                both_level | all_level | s1_horizontal | s2_horizontal | similar |
                            opposed_robot | opposed_fallback | override
  delta1_deg, delta2_deg    friction directions in the surfaces' planes, (-180, 180]
  F5, F5_c                  end-effector force, N, and [F5x, F5y, F5z] in the robot frame
  mu1, mu2                  friction coefficients of the pairs on S1, S2
  N_s1, N_s2, N_s1_lim, N_s2_lim   normal-force sums and their values at the limit, N
  Is1_raw, Is2_raw, Is1, Is2, Isg  slip indices (clamped to [0, 1]); Isg = min(Is1, Is2).
                            1 = full grip, 0 = imminent slip; below 0.2 is unsafe. A planner must
                            read a null Isg (any status but ok) as unsafe.
  four-wheel diagnostics    W_c, cog, ee_pos, p, q, m, n, o, load_z_s2, load_z_s1, dx_s2_pair,
                            dx_s1_pair, delta_diag, lift_off, combine_weights, process, quadratic, mechanics,
                            limit_den, residual_x/y/z/M (mm, N, N*mm)
  two-wheel diagnostics     support, support_surface, W_c, cog, ee_pos, dx_pair, F5_num, F5_den,
                            F_pair_c, F_pair_s
)";
}

}  // namespace slipnav::slip::io
