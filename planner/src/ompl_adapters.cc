// OMPL adapters: state to pose, verdict to bool. No physics here.

#include "slipnav/planner/ompl_adapters.h"

#include <algorithm>
#include <cmath>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>

namespace slipnav::planner {
namespace ob = ompl::base;

namespace {
const ob::SE2StateSpace::StateType& AsSE2(const ob::State* s) { return *s->as<ob::SE2StateSpace::StateType>(); }
}  // namespace

SlipValidityChecker::SlipValidityChecker(const ob::SpaceInformationPtr& si, std::shared_ptr<const PoseModel> model,
                                         std::shared_ptr<RejectionCounts> counts)
    : ob::StateValidityChecker(si), model_(std::move(model)), counts_(std::move(counts)) {
  specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
}

PoseVerdict SlipValidityChecker::Verdict(const ob::State* state) const {
  const auto& s = AsSE2(state);
  return model_->Evaluate(s.getX(), s.getY(), s.getYaw());
}

bool SlipValidityChecker::isValid(const ob::State* state) const {
  const auto& s = AsSE2(state);
  const Rejection r = model_->Check(s.getX(), s.getY(), s.getYaw());
  if (counts_ && r != Rejection::kNone) counts_->Add(r);
  return r == Rejection::kNone;
}

bool SlipValidityChecker::IsValidFrom(const ob::State* state, PoseVerdict* verdict) const {
  if (!model_->StartsFromNear()) return isValid(state);  // nothing to carry along the motion
  const auto& s = AsSE2(state);
  *verdict = model_->EvaluateNear(s.getX(), s.getY(), s.getYaw(), *verdict);
  if (counts_ && !verdict->valid()) counts_->Add(verdict->rejection);
  return verdict->valid();
}

double SlipValidityChecker::clearance(const ob::State* state) const {
  return Verdict(state).isg - model_->isg_threshold();
}

SlipMotionValidator::SlipMotionValidator(const ob::SpaceInformationPtr& si, double position_step_m,
                                         double heading_step_rad)
    : ob::MotionValidator(si), position_step_m_(position_step_m), heading_step_rad_(heading_step_rad) {}

unsigned SlipMotionValidator::Steps(const ob::State* s1, const ob::State* s2) const {
  const auto& a = AsSE2(s1);
  const auto& b = AsSE2(s2);
  const double d = std::hypot(b.getX() - a.getX(), b.getY() - a.getY());
  double dyaw = std::abs(std::remainder(b.getYaw() - a.getYaw(), 2.0 * M_PI));
  const double n = std::max(d / position_step_m_, dyaw / heading_step_rad_);
  return std::max(1u, static_cast<unsigned>(std::ceil(n)));
}

bool SlipMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  std::pair<ob::State*, double> unused{nullptr, 0.0};
  return checkMotion(s1, s2, unused);
}

bool SlipMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                      std::pair<ob::State*, double>& last_valid) const {
  // Along the motion each state is evaluated from the one before (PoseModel::EvaluateNear: the
  // contact-set margin's warm start) where the checker is ours.
  const auto* checker = dynamic_cast<const SlipValidityChecker*>(si_->getStateValidityChecker().get());
  PoseVerdict chain;
  const auto valid = [&](const ob::State* s) { return checker ? checker->IsValidFrom(s, &chain) : si_->isValid(s); };
  // Both ends are checked: OMPL assumes s1 valid, but a path simplifier's shortcut can start at a
  // point interpolated on a validated motion between its check points, inside a narrow invalid
  // window (an edge crossed just off square, a wheel just lifting).
  if (!si_->isValid(s2) || !valid(s1)) {
    invalid_++;
    if (last_valid.first) si_->copyState(last_valid.first, s1);
    last_valid.second = 0.0;
    return false;
  }
  const unsigned n = Steps(s1, s2);
  ob::State* test = si_->allocState();
  bool ok = true;
  unsigned k = 1;
  for (; k < n; ++k) {
    si_->getStateSpace()->interpolate(s1, s2, static_cast<double>(k) / n, test);
    if (!valid(test)) {
      ok = false;
      break;
    }
  }
  if (!ok) {
    invalid_++;
    if (last_valid.first) si_->getStateSpace()->interpolate(s1, s2, static_cast<double>(k - 1) / n, last_valid.first);
    last_valid.second = static_cast<double>(k - 1) / n;
  } else {
    valid_++;
  }
  si_->freeState(test);
  return ok;
}

SlipRiskObjective::SlipRiskObjective(const ob::SpaceInformationPtr& si, std::shared_ptr<const PoseModel> model,
                                     double weight)
    : ob::StateCostIntegralObjective(si, /*enableMotionCostInterpolation=*/true), model_(std::move(model)),
      weight_(weight) {
  description_ = "slip risk: integral of weight * (1 - Isg)";
}

ob::Cost SlipRiskObjective::stateCost(const ob::State* s) const {
  const auto& p = AsSE2(s);
  return ob::Cost(weight_ * (1.0 - model_->Evaluate(p.getX(), p.getY(), p.getYaw()).isg));
}

ob::Cost SlipRiskObjective::motionCost(const ob::State* s1, const ob::State* s2) const {
  PoseVerdict chain;
  const auto cost = [&](const ob::State* s) {
    const auto& p = AsSE2(s);
    chain = model_->EvaluateNear(p.getX(), p.getY(), p.getYaw(), chain);
    return ob::Cost(weight_ * (1.0 - chain.isg));
  };
  const int nd = static_cast<int>(si_->getStateSpace()->validSegmentCount(s1, s2));
  ob::State* a = si_->cloneState(s1);
  ob::State* b = si_->allocState();
  ob::Cost prev = cost(a), total = identityCost();
  for (int j = 1; j < nd; ++j) {
    si_->getStateSpace()->interpolate(s1, s2, static_cast<double>(j) / nd, b);
    const ob::Cost next = cost(b);
    total = ob::Cost(total.value() + trapezoid(prev, next, si_->distance(a, b)).value());
    std::swap(a, b);
    prev = next;
  }
  total = ob::Cost(total.value() + trapezoid(prev, cost(s2), si_->distance(a, s2)).value());
  si_->freeState(a);
  si_->freeState(b);
  return total;
}

}  // namespace slipnav::planner
