// The OMPL adapters against a fake PoseModel whose verdicts are known in closed form: a field with a
// band that is below the threshold. No terrain, no slip core: what is tested is how verdicts become
// validity, clearance, motion checks, cost and plans.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <memory>

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "slipnav/planner/ompl_adapters.h"
#include "slipnav/planner/planning.h"

namespace slipnav::planner {
namespace {

namespace ob = ompl::base;

// A 10 m × 4 m field, Isg 0.9 everywhere except the band x ∈ [4, 6], y < 1, where Isg is 0.1.
class FakeModel final : public PoseModel {
 public:
  PoseVerdict Evaluate(double x_m, double y_m, double /*yaw_rad*/) const override {
    calls.fetch_add(1, std::memory_order_relaxed);
    PoseVerdict v;
    v.isg = InBand(x_m, y_m) ? 0.1 : 0.9;
    if (v.isg < isg_threshold()) v.rejection = Rejection::kBelowThreshold;
    return v;
  }
  double isg_threshold() const override { return 0.2; }
  Eigen::AlignedBox2d bounds_xy() const override { return {Eigen::Vector2d(0.0, -2.0), Eigen::Vector2d(10.0, 2.0)}; }
  static bool InBand(double x, double y) { return x >= 4.0 && x <= 6.0 && y < 1.0; }
  mutable std::atomic<long> calls{0};
};

struct Fixture {
  std::shared_ptr<FakeModel> model = std::make_shared<FakeModel>();
  std::shared_ptr<ob::SE2StateSpace> space = std::make_shared<ob::SE2StateSpace>();
  std::shared_ptr<ob::SpaceInformation> si;
  std::shared_ptr<RejectionCounts> counts = std::make_shared<RejectionCounts>();
  Fixture() {
    ob::RealVectorBounds b(2);
    b.setLow(0, 0.0);
    b.setLow(1, -2.0);
    b.setHigh(0, 10.0);
    b.setHigh(1, 2.0);
    space->setBounds(b);
    si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(std::make_shared<SlipValidityChecker>(si, model, counts));
    si->setMotionValidator(std::make_shared<SlipMotionValidator>(si, 0.01, 0.05));
    si->setup();
  }
  ob::ScopedState<ob::SE2StateSpace> State(double x, double y, double yaw = 0.0) const {
    ob::ScopedState<ob::SE2StateSpace> s(space);
    s->setXY(x, y);
    s->setYaw(yaw);
    return s;
  }
};

TEST(OmplAdapters, CheckerTakesValidityAndClearanceFromTheVerdict) {
  Fixture f;
  const auto free = f.State(2.0, 0.0), band = f.State(5.0, 0.0);
  const auto& checker = *f.si->getStateValidityChecker();
  EXPECT_TRUE(checker.isValid(free.get()));
  EXPECT_FALSE(checker.isValid(band.get()));
  EXPECT_NEAR(checker.clearance(free.get()), 0.9 - 0.2, 1e-15);
  EXPECT_NEAR(checker.clearance(band.get()), 0.1 - 0.2, 1e-15);
  EXPECT_EQ(f.counts->Get(Rejection::kBelowThreshold), 1);  // one invalid isValid(); clearance() counts nothing
  EXPECT_EQ(f.counts->Get(Rejection::kOffMap), 0);
}

TEST(OmplAdapters, RiskObjectiveIsWeightTimesOneMinusIsg) {
  Fixture f;
  const SlipRiskObjective risk(f.si, f.model, 2.0);
  EXPECT_NEAR(risk.stateCost(f.State(2.0, 0.0).get()).value(), 2.0 * (1.0 - 0.9), 1e-15);
  EXPECT_NEAR(risk.stateCost(f.State(5.0, 0.0).get()).value(), 2.0 * (1.0 - 0.1), 1e-15);
}

TEST(OmplAdapters, MotionStopsAtTheLastValidStepBeforeTheBand) {
  Fixture f;
  const auto a = f.State(3.0, 0.0), b = f.State(7.0, 0.0), c = f.State(3.0, 1.5), d = f.State(7.0, 1.5);
  const auto& mv = *f.si->getMotionValidator();
  ob::ScopedState<ob::SE2StateSpace> last(f.space);
  std::pair<ob::State*, double> last_valid{last.get(), -1.0};
  // 4 m in steps of at most 1 cm: 400 steps; step k is at x = 3 + 0.01·k, in the band from k = 100.
  EXPECT_FALSE(mv.checkMotion(a.get(), b.get(), last_valid));
  EXPECT_NEAR(last_valid.second, 99.0 / 400.0, 1e-12);
  EXPECT_NEAR(last->getX(), 3.99, 1e-12);
  EXPECT_TRUE(mv.checkMotion(c.get(), d.get()));  // above the band
}

TEST(OmplAdapters, PlanOverAFakeModelGoesRoundTheBand) {
  auto model = std::make_shared<FakeModel>();
  PlanRequest req;
  req.start = {1.0, 0.0, 0.0};
  req.goal = {9.0, 0.0, 0.0};
  req.time_s = 2.0;
  req.seed = 3;
  const PlanReport rep = Plan(model, req);
  ASSERT_EQ(rep.status, PlanStatus::kFound) << rep.message;
  ASSERT_FALSE(rep.path.empty());
  for (const PathState& s : rep.path) {
    EXPECT_FALSE(FakeModel::InBand(s.pose.x, s.pose.y)) << s.pose.x << ", " << s.pose.y;
    EXPECT_TRUE(s.verdict.valid());
  }
  ASSERT_TRUE(rep.min_isg);
  EXPECT_DOUBLE_EQ(*rep.min_isg, 0.9);
  // No shorter way round than (1, 0) → (4, 1) → (6, 1) → (9, 0): 2·√10 + 2.
  EXPECT_GT(rep.length_m, 2.0 * std::sqrt(10.0) + 2.0 - 1e-9);
  EXPECT_GT(rep.rejected.at("isg_below_threshold"), 0);
  // A goal inside the band is refused before planning, with the model's reason and threshold.
  req.goal = {5.0, 0.0, 0.0};
  const PlanReport bad = Plan(model, req);
  EXPECT_EQ(bad.status, PlanStatus::kGoalInvalid);
  EXPECT_NE(bad.message.find("isg_below_threshold (Isg 0.100 < 0.200)"), std::string::npos) << bad.message;
}

}  // namespace
}  // namespace slipnav::planner
