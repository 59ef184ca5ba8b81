#pragma once
// Traversability's numerical tolerances and fixed limits, each with what it guards. The physical
// settings a user may change (compliance, edge snapping, the threshold) are PoseEvaluatorOptions.

#include "slipnav/slip/conventions.h"

namespace slipnav::traversability::tol {

/// A rest on three wheels needs a plane that is not steeper than acos(0.1) ≈ 84°: steeper, the
/// chassis would be standing on its side, which no model here describes.
inline constexpr double kMinRestNormalZ = 0.1;
/// The contact-set margin's ρ* to this absolute precision: far below the threshold's resolution.
inline constexpr double kContactMarginRho = 1e-6;
/// The end effector's turn equation A cos ψ + B sin ψ + C = 0 needs |(A, B)| above this [m]: below,
/// the turn about the pair's line does not move the end effector towards its plane.
inline constexpr double kMinTurnAmplitude_m = 1e-12;
/// The chassis turned onto a pair and the end effector by more than this is not a state the
/// two-wheel model is meant for (its tilt relative to the ground) [rad].
inline constexpr double kMaxArmTurn_rad = slip::DegToRad(35.0);

/// Two surfaces on either side of a narrow gap are one plane for a wheel spanning it when their
/// normals agree within this and their heights under the wheel within kBridgeOffset_m: what the
/// perception's merge of coplanar neighbours would have joined (data/perception.yaml, merge).
inline constexpr double kBridgeAngle_rad = slip::DegToRad(2.0);
inline constexpr double kBridgeOffset_m = 0.01;

/// Check decides a one-plane state by I4's closed form only where the form clears the Isg
/// threshold by more than this: the paper's model meets the form within 3e−8 on one plane away from
/// its blind line (docs/slip-model.md, I4), so the verdict cannot differ.
inline constexpr double kClosedFormMargin = 1e-6;
/// … and only where the plane's rise line is at least this far (|cos ε + sin ε|/√2) from the blind
/// direction of the paper's x + y sum (I12), where the model itself may fail (degenerate).
inline constexpr double kMinBlindMeasure = 1e-3;
/// The tip-over bound must clear its threshold by this: the bound is exact, this is rounding.
inline constexpr double kTipBoundMargin = 1e-9;

}  // namespace slipnav::traversability::tol
