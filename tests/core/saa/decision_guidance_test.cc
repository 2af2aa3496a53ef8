// The guidance that flies decisions, over a real waypoint mission: damped manoeuvres are
// the mission's own (bit for bit), a flyable one keeps position, velocity and
// acceleration continuous at every switch and reaches its setpoint, a speed cap slows
// the mission along its own path within the cap's deceleration, and without a cap (or
// when governing is off) the mission's clock and reference are untouched.
#include "core/saa/decision_guidance.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/guidance/mission.h"

namespace saa {
namespace {

constexpr double kDt = 0.002;  // the loop's control step [s]

guidance::MissionGuidance Mission() {
  guidance::ReferenceLimits cruise;
  cruise.cruise_speed_mps = 2.0;
  cruise.max_accel_mps2 = 1.5;
  return guidance::MissionGuidance(Eigen::Vector3d(0, 0, 2), 0, {{Eigen::Vector3d(20, 0, 2)}}, cruise, 3.0);
}

control::BodyState At(const control::FlatReference& r) {
  control::BodyState s;
  s.p_WB = r.p_W;
  s.v_WB_W = r.v_W;
  return s;
}

Decision Avoid(const Eigen::Vector3d& p_W, Manoeuvre::Reference reference, double same_m = 0) {
  Decision d;
  d.action = Action::kAvoid;
  d.setpoint_W = p_W;
  d.manoeuvre.reference = reference;
  d.manoeuvre.same_setpoint_m = same_m;
  return d;
}

TEST(DecisionGuidance, WithoutDecisionsItIsThePlannedReferenceBitForBit) {
  guidance::MissionGuidance a = Mission(), b = Mission();
  DecisionGuidance guide(b, true);
  for (double t = 0; t < 5; t += kDt) {
    const control::FlatReference x = a.Sample(t), y = guide.Sample(t);
    ASSERT_EQ(x.p_W, y.p_W) << t;
    ASSERT_EQ(x.v_W, y.v_W) << t;
    ASSERT_EQ(x.a_W, y.a_W) << t;
    ASSERT_EQ(a.Target(t), guide.Target(t));
  }
}

TEST(DecisionGuidance, DampedManoeuvresAreTheMissionsOwn) {
  guidance::MissionGuidance a = Mission(), b = Mission();
  DecisionGuidance guide(b, true);
  control::FlatReference r;
  for (double t = 0; t < 2; t += kDt) r = guide.Sample(t), a.Sample(t);
  const Eigen::Vector3d side(4, 2, 2);
  const Decision d = Avoid(side, Manoeuvre::Reference::kDamped, 0.25);
  EXPECT_EQ(guide.Apply(2, At(r), d), Action::kAvoid);
  ASSERT_TRUE(a.Avoid(2, At(r), side, 0.25));
  // The same command again, and one within the tolerance, change nothing.
  EXPECT_FALSE(guide.Apply(2.1, At(r), d).has_value());
  EXPECT_FALSE(guide.Apply(2.1, At(r), Avoid(side + Eigen::Vector3d(0.1, 0, 0), Manoeuvre::Reference::kDamped, 0.25))
                   .has_value());
  for (double t = 2; t < 4; t += kDt) ASSERT_EQ(a.Sample(t).p_W, guide.Sample(t).p_W) << t;
  Decision brake;
  brake.action = Action::kBrake;
  EXPECT_EQ(guide.Apply(4, At(r), brake), Action::kBrake);  // a brake always takes effect
}

TEST(DecisionGuidance, AFlyableManoeuvreIsContinuousAndReachesItsSetpoint) {
  guidance::MissionGuidance m = Mission();
  DecisionGuidance guide(m, true);
  control::FlatReference prev = guide.Sample(0);
  double t = kDt;
  auto step = [&](double until, double* worst) {
    for (; t < until; t += kDt) {
      const control::FlatReference r = guide.Sample(t);
      // Continuous p, v, a: a step is what the derivatives carry over one control step.
      const double jump_p = (r.p_W - prev.p_W - prev.v_W * kDt).norm();
      const double jump_v = (r.v_W - prev.v_W).norm();
      *worst = std::max(*worst, std::max(jump_p / kDt, jump_v / (10 * kDt)));  // [m/s], [10 m/s^2]
      prev = r;
    }
  };
  double worst = 0;
  step(2, &worst);
  const Eigen::Vector3d side = prev.p_W + Eigen::Vector3d(0, 2, 0);
  EXPECT_EQ(guide.Apply(t, At(prev), Avoid(side, Manoeuvre::Reference::kFlyable)), Action::kAvoid);
  step(3, &worst);
  // A new setpoint while flying restarts from the reference's own state.
  const Eigen::Vector3d other = side + Eigen::Vector3d(1, 1, 0);
  EXPECT_EQ(guide.Apply(t, At(prev), Avoid(other, Manoeuvre::Reference::kFlyable)), Action::kAvoid);
  step(8, &worst);
  EXPECT_LT((prev.p_W - other).norm(), 0.05);
  EXPECT_LT(worst, 2.5);  // 2 m/s cruise, 7.8 m/s^2 at most: no jump
  EXPECT_TRUE(guide.evading());
  Decision go_on;
  EXPECT_FALSE(guide.Apply(t, At(prev), go_on).has_value());
  EXPECT_FALSE(guide.evading());
  step(14, &worst);
  EXPECT_GT(prev.p_W.x(), other.x() + 3);  // back on the mission toward x = 20
}

// Continuing under a cap of 0.5 m/s toward +x: the reference slows to it along its
// own straight path, no faster than the cap's deceleration.
TEST(DecisionGuidance, ASpeedCapSlowsTheMissionAlongItsPath) {
  guidance::MissionGuidance m = Mission();
  DecisionGuidance guide(m, true);
  control::FlatReference r;
  double t = 0;
  for (; t < 3; t += kDt) r = guide.Sample(t);
  ASSERT_NEAR(r.v_W.x(), 2.0, 1e-6);  // at cruise
  Decision cap;
  cap.speed_cap.enabled = true;
  cap.speed_cap.v_max_mps.fill(100);
  for (int k = 0; k < predict::kNumDirections; ++k) {
    if (predict::CubeDirections()[k] == Eigen::Vector3d(1, 0, 0)) cap.speed_cap.v_max_mps[k] = 0.5;
  }
  cap.speed_cap.decel_mps2 = 2.0;
  EXPECT_FALSE(guide.Apply(t, At(r), cap).has_value());
  double prev_speed = r.v_W.norm();
  for (; t < 6; t += kDt) {
    r = guide.Sample(t);
    EXPECT_LT(std::abs(r.p_W.y()) + std::abs(r.p_W.z() - 2), 1e-12);  // on the path
    EXPECT_GE(r.v_W.norm(), prev_speed - 2.0 * kDt - 1e-9);           // the deceleration bound
    prev_speed = r.v_W.norm();
  }
  EXPECT_NEAR(r.v_W.x(), 0.5, 1e-6);
  EXPECT_NEAR(guide.clock_rate(), 0.25, 1e-6);
}

TEST(DecisionGuidance, WithoutGoverningACapChangesNothing) {
  guidance::MissionGuidance a = Mission(), b = Mission();
  DecisionGuidance guide(b, false);
  control::FlatReference r;
  for (double t = 0; t < 2; t += kDt) r = guide.Sample(t), a.Sample(t);
  Decision cap;
  cap.speed_cap.enabled = true;
  cap.speed_cap.v_max_mps.fill(0);
  cap.speed_cap.decel_mps2 = 2.0;
  guide.Apply(2, At(r), cap);
  for (double t = 2; t < 4; t += kDt) ASSERT_EQ(a.Sample(t).p_W, guide.Sample(t).p_W) << t;
}

}  // namespace
}  // namespace saa
