# slipnav robot description. SI units: metres, newtons (degrees only where a key ends in _deg).
# The Lazaro robot of Garcia & Duarte (2025), Tab. 1. Values the paper does not give are the
# specification's placeholders (slip-model.md §3.1) and are listed under `placeholders`.
format: slipnav-robot/1
name: lazaro
weight_N: 255.1            # W, paper text
wheels:
  x_front_m: 0.209         # Oc -> front contact line (Tab. 1; row order unconfirmed, slip-model.md §3.1)
  x_rear_m: 0.191          # Oc -> rear contact line
  track_m: 0.398           # distance between left and right contact lines
  radius_m: 0.100          # wheel radius r_w (placeholder)
arm:                       # omit (or null) for a robot without an arm
  a1_m: 0.420              # horizontal reach of the end effector
  d2c_m: -0.2825           # constant of the prismatic joint
cog:                       # eq 4: xg = ka + kr cos(theta1), yg = kb + kr sin(theta1), zg = kc d2 + kd
  ka_m: 0.005
  kb_m: 0.0
  kc: 0.10
  kd_m: 0.180
  kr_m: 0.035
placeholders: [wheels.radius_m, cog]
