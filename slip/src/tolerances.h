#pragma once
// The slip core's numerical tolerances, each with what it guards. Those of docs/slip-model.md §7.4,
// §7.6, §7.7 and §8.4 are part of the model's definition (two implementations agree only with the
// same ones); the others are slipnav's.

namespace slipnav::slip::tol {

/// A pair whose load (§7.4) or normal force (§8.4) is at most this fraction of the weight would
/// have to pull on the ground: it lifts off.
inline constexpr double kLiftOffLoad = 1e-9;
/// A moment arm p (§7.2) or a two-wheel denominator (§8.1) within this fraction of the robot's
/// size is zero: the loads are undefined (degenerate).
inline constexpr double kZeroLeverArm = 1e-9;
/// combine = load (§7.5): a tangential load below this fraction of the weight has no direction.
inline constexpr double kZeroTangentialLoad = 1e-12;
/// §7.6 numerics 1: every coefficient of the quadratic below this, relative to W·|p|·max(μs, 1).
inline constexpr double kDegenerateQuadratic = 1e-13;
/// §7.6 numerics 2–3, after normalising the coefficients: a leading (or linear) coefficient below
/// this is zero, and a discriminant this far below 0 (relative) is rounding.
inline constexpr double kNormalisedZero = 1e-12;
/// §7.6: a normal sum's denominator μ·e + f must exceed this (admissible roots), and so must the
/// limit denominators μs·e + f of §7.7.
inline constexpr double kMinDenominator = 1e-12;
/// §7.6: two roots whose |μ2| differ by at most this relative amount are tied; a chosen |μ2| at
/// most this is exactly 0 (the zero rule).
inline constexpr double kRootTie = 1e-12;
inline constexpr double kZeroRoot = 1e-12;
/// §6.2: a surface (or the robot) whose inclination is at most this is level [rad].
inline constexpr double kLevel = 1e-12;
/// §6.3: the robot's horizontal fall direction h_c, or the crossing direction's horizontal part
/// u_h, shorter than this has no direction (a level robot; an attitude within ~1e-9 rad of 90°).
inline constexpr double kNoDirection = 1e-9;
/// §6.3: a concavity Δσ, or a difference of inclinations, below this decides nothing.
inline constexpr double kNoShape = 1e-12;

// The mechanics model (docs/mechanics-model.md).
/// A surface whose normal in the robot frame has n_z at most this stands at 90° or more to the
/// chassis: no pair can rest on it.
inline constexpr double kMinNormalZ = 1e-9;
/// The six equilibrium residuals of a solution, relative to W (forces) and W·max(x_t, y_t)
/// (moments), above which it is not a balance.
inline constexpr double kBalanced = 1e-7;

// The contact-set margin (docs/contact-margin.md).
/// A contact normal whose length differs from 1 by more than this is refused (input validation).
inline constexpr double kUnitNormal = 1e-6;
/// Singular values of the equilibrium matrix below this, relative to the largest, span its null
/// space; a particular solution leaving a residual above kEquilibriumResidual balances nothing.
inline constexpr double kRank = 1e-10;
inline constexpr double kEquilibriumResidual = 1e-9;
/// A contact force below this fraction of the total is rounding: it uses none of its cone.
inline constexpr double kNegligibleForce = 1e-12;
/// The Dinkelbach weights (normal forces, scaled) are at least this, so that no cone's fraction
/// is weighted by zero.
inline constexpr double kMinWeight = 1e-3;

}  // namespace slipnav::slip::tol
