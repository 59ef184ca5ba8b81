#pragma once
/// @file
/// Thin OMPL adapters over a traversability::PoseModel for an SE(2) state space: a thread-safe
/// state-validity checker, a motion validator with separate position and heading resolutions, and a
/// slip-risk optimisation objective. No physics here: every verdict comes from the model.

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/StateCostIntegralObjective.h>

#include "slipnav/traversability/pose_model.h"

namespace slipnav::planner {

using traversability::PoseModel;
using traversability::PoseVerdict;
using traversability::Rejection;

/// Counts of rejected states by reason (thread-safe).
class RejectionCounts {
 public:
  void Add(Rejection r) { counts_[static_cast<size_t>(r)].fetch_add(1, std::memory_order_relaxed); }
  std::int64_t Get(Rejection r) const { return counts_[static_cast<size_t>(r)].load(std::memory_order_relaxed); }

 private:
  std::array<std::atomic<std::int64_t>, static_cast<size_t>(Rejection::kCount)> counts_{};
};

/// A state is valid iff it is on the map, supported as the paper's model covers, and Isg ≥ threshold.
/// `clearance()` is Isg − threshold (negative, or −threshold, where invalid).
class SlipValidityChecker final : public ompl::base::StateValidityChecker {
 public:
  SlipValidityChecker(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const PoseModel> model,
                      std::shared_ptr<RejectionCounts> counts = nullptr);
  bool isValid(const ompl::base::State* state) const override;
  double clearance(const ompl::base::State* state) const override;
  PoseVerdict Verdict(const ompl::base::State* state) const;
  /// isValid, from a neighbouring state's verdict (PoseModel::EvaluateNear), which it replaces by
  /// this state's; for a model that does not start from its neighbour (PoseModel::StartsFromNear),
  /// isValid, `verdict` left as it is. isValid asks the model's Check: the verdict, not its margins.
  bool IsValidFrom(const ompl::base::State* state, PoseVerdict* verdict) const;

 private:
  std::shared_ptr<const PoseModel> model_;
  std::shared_ptr<RejectionCounts> counts_;
};

/// Checks a motion at steps of at most `position_step_m` and `heading_step_rad`, whichever needs
/// more (OMPL's own resolution is one fraction for position and heading together).
class SlipMotionValidator final : public ompl::base::MotionValidator {
 public:
  SlipMotionValidator(const ompl::base::SpaceInformationPtr& si, double position_step_m, double heading_step_rad);
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override;
  /// Number of interpolation steps used between two states.
  unsigned Steps(const ompl::base::State* s1, const ompl::base::State* s2) const;

 private:
  double position_step_m_, heading_step_rad_;
};

/// Slip risk integrated along motions: state cost = weight · (1 − Isg).
class SlipRiskObjective final : public ompl::base::StateCostIntegralObjective {
 public:
  SlipRiskObjective(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const PoseModel> model,
                    double weight = 1.0);
  ompl::base::Cost stateCost(const ompl::base::State* s) const override;
  /// OMPL's interpolated integral (the trapezoid rule over the space's valid segments), each state
  /// evaluated from the one before (PoseModel::EvaluateNear).
  ompl::base::Cost motionCost(const ompl::base::State* s1, const ompl::base::State* s2) const override;

 private:
  std::shared_ptr<const PoseModel> model_;
  double weight_;
};

}  // namespace slipnav::planner
