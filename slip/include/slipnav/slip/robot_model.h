#pragma once
/// @file
/// Description of a four-wheel skid-steer robot with an optional arm (slip-model.md §3). SI units.
/// Frames and angles: see conventions.h.

#include <string>

namespace slipnav::slip {

/// Constants of the centre of gravity, paper eq 4 (slip-model.md §3.4), printed in the paper as a, b, c, d, r:
///   xg = ka + kr·cos θ1,  yg = kb + kr·sin θ1,  zg = kc·d2 + kd      (robot frame C)
/// The defaults are **placeholders** (not paper data, slip-model.md §3.1).
struct CogConstants {
  double ka_m{0.005};   ///< [m]   constant x offset of the CoG.        Placeholder.
  double kb_m{0.0};     ///< [m]   constant y offset of the CoG.        Placeholder.
  double kc{0.10};      ///< [-]   CoG height gain per unit of d2.      Placeholder.
  double kd_m{0.180};   ///< [m]   constant CoG height.                 Placeholder.
  double kr_m{0.035};   ///< [m]   CoG shift radius with the arm angle. Placeholder.
};

/// Robot description. Defaults: the Lazaro robot of the paper (Tab. 1, W = 255.1 N), with the
/// placeholders where the paper gives no value (marked below; slip-model.md §3.1).
struct RobotModel {
  std::string name{"lazaro"};
  double weight_N{255.1};          ///< W [N], paper text.
  double x_front_m{0.209};         ///< x_f [m]: Oc → front contact line along Xc. Tab. 1 (row order unconfirmed, slip-model.md §3.1).
  double x_rear_m{0.191};          ///< x_r [m]: Oc → rear contact line along −Xc. Tab. 1 (unconfirmed, slip-model.md §3.1).
  double track_m{0.398};           ///< y_t [m]: distance between left and right contact lines. Tab. 1.
  double wheel_radius_m{0.100};    ///< r_w [m] (the paper's R_c). Placeholder: not in the paper.
  bool has_arm{true};              ///< false: no arm; F5 must be 0 and the two-wheel case is unavailable.
  double arm_a1_m{0.420};          ///< a1 [m]: horizontal reach of the end effector. Tab. 1.
  double arm_d2c_m{-0.2825};       ///< d2c [m]: constant of the prismatic joint. Tab. 1.
  CogConstants cog{};              ///< eq 4 constants. Placeholders.
  bool placeholders{true};         ///< true while any value above is a placeholder (Lazaro default).

  /// Wheelbase x_t = x_f + x_r [m] (slip-model.md §3.1: implementations use the sum).
  double wheelbase_m() const { return x_front_m + x_rear_m; }
};

/// The Lazaro robot with the defaults above (the project's default robot).
inline RobotModel LazaroRobot() { return RobotModel{}; }

}  // namespace slipnav::slip
