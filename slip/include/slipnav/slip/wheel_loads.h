#pragma once
/// @file
/// Which wheels of a rigid four-wheel chassis carry load (docs/contact-margin.md G9): the chassis on
/// four compliant contacts, decided by statics rather than by a wheel's distance from a plane.
///
/// In the chassis frame C the wheel contacts lie in the plane z = 0. Whatever the friction forces,
/// the z components N_i of the contact forces obey three of the six equilibrium equations exactly
/// (friction in that plane has no moment about its axes):
///
///     Σ N_i = −F_z,   Σ N_i y_i = −M_x,   Σ N_i x_i = M_y                                      (G9a)
///
/// Four unknowns, three equations: the fourth is the contacts' compliance. Each contact is a spring
/// along z_C, as stiff as makes a quarter of the load deflect it by `deflection_m`, that pushes and
/// never pulls. The chassis' own displacement (a rigid plane) takes up any part of the ground
/// heights that is a plane; the part it cannot take up is the twist, the ground heights'
/// component along s, the unit null vector of the 3 × 4 matrix A = [1; x_i; y_i]:
///
///     N = N_eq − k (s·g) s   with all four loaded, N_eq = Aᵀ(AAᵀ)⁻¹ b the equal-compliance loads  (G9b)
///
/// where g_i is wheel i's ground below the contact plane and b the right-hand side of G9a. Where
/// that makes a load negative the wheel lifts and the other three carry the chassis, their loads
/// fixed by G9a alone. Springs that only push make the rest the minimum of a convex energy: for
/// each twist exactly one wheel set is consistent (its loads ≥ 0, the lifted wheel's spring not
/// compressed), and across a range of twists the sets change at most twice (three wheels, four,
/// the other three).

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "slipnav/slip/contact_margin.h"

namespace slipnav::slip {

/// A rigid chassis on four wheel contacts, in its frame C (the contacts at z = 0), WheelId order.
struct ChassisSupportInput {
  std::array<Eigen::Vector2d, 4> contact_xy_m{};  ///< the wheels' contact points (x, y) in C [m]
  /// Each wheel's ground below the contact plane, along z_C [m]; negative: above it (pressed in).
  /// Only the twist matters: adding a plane (a + b x + c y) to all four changes nothing.
  std::array<double, 4> ground_gap_m{};
  Eigen::Vector3d force_N{Eigen::Vector3d::Zero()};    ///< external force in C (weight, F5) [N]
  Eigen::Vector3d moment_Nm{Eigen::Vector3d::Zero()};  ///< its moment about C's origin [N·m]
  double deflection_m{0.002};  ///< a contact's deflection under a quarter of the load [m], > 0
  /// How far each wheel's ground may be from ground_gap_m [m] (the map's accuracy; ≥ 0): every
  /// wheel set the chassis takes for some ground heights within this of the given ones is a
  /// candidate (the twist moves by at most this × Σ|s_i|).
  double height_uncertainty_m{0.0};
};

/// One rest: the wheels that carry load and their z loads (0 for a lifted wheel) [N].
struct WheelSet {
  std::array<bool, 4> loaded{true, true, true, true};
  std::array<double, 4> load_N{};
  int Lifted() const;  ///< the lifted wheel, or −1 with all four loaded
};

struct ChassisSupport {
  /// The set at the nominal ground heights; nullopt where no set holds the chassis (its weight
  /// outside every wheel triangle and the rectangle: it tips) or the input is degenerate.
  std::optional<WheelSet> nominal;
  /// Every set the chassis takes for ground heights within height_uncertainty_m of the given ones
  /// (the nominal set first); empty where `nominal` is.
  std::vector<WheelSet> candidates;
  double twist_m{0.0};  ///< s·g of G9b: the ground's twist [m]
};

/// The rests of G9 (see the file comment). Never throws; non-finite input gives no rest.
ChassisSupport SupportingWheels(const ChassisSupportInput& in);

/// The z loads of three wheels (the one `lifted` left out) from G9a alone; nullopt where the three
/// contacts are collinear. Negative loads mean the three cannot carry the chassis.
std::optional<std::array<double, 4>> TripleLoads(const ChassisSupportInput& in, int lifted);

/// The statics' input for a robot's four wheels as a contact set (RobotContacts of a state with
/// every wheel on a surface and no end-effector contact: the wheels in WheelId order, in the chassis
/// frame): their contact points and the set's load, each wheel's ground `ground_gap_m` below the
/// contact plane.
ChassisSupportInput ChassisSupportOf(const ContactMarginInput& wheels, const std::array<double, 4>& ground_gap_m,
                                     double deflection_m, double height_uncertainty_m = 0.0);

}  // namespace slipnav::slip
