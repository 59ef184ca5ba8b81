#pragma once
// Friction-direction selection of slip-model.md §6.2–§6.3 (paper Section 2.3.2). Private.

#include "model_internal.h"

namespace slipnav::slip::internal {

struct DeltaChoice {
  double delta1, delta2;  // [rad], wrapped
  double c1, s1, c2, s2;  // cos and sin of delta1, delta2
  DeltaRule rule;
};

DeltaChoice SelectDeltas(const std::array<SlipEvaluator::SurfaceCache, 2>& surfaces,
                         const Attitude& robot,
                         const RobotState& rs, ContactCase contact_case, const SlipOptions& options,
                         DeltaDiagnostics* diag);  // filled when not null

}  // namespace slipnav::slip::internal
