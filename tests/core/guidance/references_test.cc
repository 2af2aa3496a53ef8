// Guidance references: analytic derivatives against numeric ones, limits, and the
// mission's avoid/resume bookkeeping.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/guidance/mission.h"
#include "core/guidance/waypoint_reference.h"

namespace saa::guidance {
namespace {

// Central difference of f at t with step h.
template <class F>
Eigen::Vector3d Diff(const F& f, double t, double h) {
  return (f(t + h) - f(t - h)) / (2 * h);
}

TEST(LegProfileTest, RespectsSpeedAndAccelerationLimits) {
  for (const double L : {0.5, 2.0, 5.0, 30.0}) {
    const LegProfile leg = PlanLeg(L, 2.0, 1.5);
    double v_max = 0, a_max = 0;
    for (double t = 0; t <= leg.duration; t += 1e-3) {
      const auto s = SampleLeg(leg, t);
      v_max = std::max(v_max, std::abs(s(1)));
      a_max = std::max(a_max, std::abs(s(2)));
    }
    EXPECT_LE(v_max, 2.0 + 1e-9) << L;
    EXPECT_LE(a_max, 1.5 + 1e-9) << L;
    EXPECT_NEAR(SampleLeg(leg, leg.duration)(0), L, 1e-9);  // ends at the waypoint
    EXPECT_NEAR(SampleLeg(leg, leg.duration)(1), 0, 1e-9);  // at rest
  }
}

TEST(LegProfileTest, AtRestFromTheEndOn) {
  // The 1 - cos acceleration has a snap of A w^2 / 2 at its phase ends; after the leg
  // the reference must hold still, or the flatness feed-forward keeps turning the
  // vehicle (a 4 mm leg, as a resume next to the waypoint gives, is among these).
  for (const double L : {0.004, 0.5, 30.0}) {
    const LegProfile leg = PlanLeg(L, 2.0, 2.0);
    for (const double t : {leg.duration, leg.duration + 1e-3, leg.duration + 100}) {
      const auto s = SampleLeg(leg, t);
      EXPECT_EQ(s(0), L) << L << " t=" << t;
      EXPECT_EQ(s.tail<4>().norm(), 0.0) << L << " t=" << t;
    }
  }
}

TEST(LegProfileTest, DerivativesMatchNumericDifferentiation) {
  const LegProfile leg = PlanLeg(6.0, 2.0, 1.5);
  const double h = 1e-5;
  for (double t = 0.05; t < leg.duration; t += 0.173) {
    for (int k = 0; k < 4; ++k) {
      const double num = (SampleLeg(leg, t + h)(k) - SampleLeg(leg, t - h)(k)) / (2 * h);
      // Central difference error ~h^2 times the next derivative (<= ~10 here), plus
      // rounding 1e-16/h; snap jumps only at phase boundaries, which t avoids.
      EXPECT_NEAR(num, SampleLeg(leg, t)(k + 1), 1e-6) << "t=" << t << " k=" << k;
    }
  }
}

TEST(WaypointReferenceTest, PassesThroughEveryWaypointAtRest) {
  const std::vector<Waypoint> wps = {{{5, 0, 2}, 0}, {{5, 5, 3}, 0}, {{0, 5, 3}, M_PI / 2}};
  const WaypointReference ref(Eigen::Vector3d(0, 0, 2), 0, wps, ReferenceLimits{});
  // The first sample of each next leg is where the previous one ended, at rest.
  double t = 0;
  for (size_t i = 0; i + 1 < wps.size(); ++i) {
    while (ref.LegIndex(t) == i) t += 1e-4;
    const control::FlatReference r = ref.Sample(t);
    EXPECT_LT((r.p_W - wps[i].p_W).norm(), 1e-6) << i;  // 0.1 ms into a leg from rest
    EXPECT_LT(r.v_W.norm(), 1e-3) << i;
  }
  EXPECT_LT((ref.Sample(ref.duration()).p_W - wps.back().p_W).norm(), 1e-12);
  EXPECT_NEAR(ref.Sample(ref.duration() + 5).yaw, M_PI / 2, 1e-12);
}

TEST(EvasiveReferenceTest, StartsFromTheGivenStateAndConverges) {
  const Eigen::Vector3d p0(1, 2, 3), v0(2, -1, 0.5), target(0, 0, 2);
  const EvasiveReference ref(p0, v0, target, 0.3, 3.0);
  EXPECT_LT((ref.Sample(0).p_W - p0).norm(), 1e-12);
  EXPECT_LT((ref.Sample(0).v_W - v0).norm(), 1e-12);
  EXPECT_LT((ref.Sample(10).p_W - target).norm(), 1e-9);  // e^-30 of the offset
  const double h = 1e-5;
  for (double t = 0.01; t < 3; t += 0.37) {
    const auto r = ref.Sample(t);
    EXPECT_LT((Diff([&](double x) { return ref.Sample(x).p_W; }, t, h) - r.v_W).norm(), 1e-6);
    EXPECT_LT((Diff([&](double x) { return ref.Sample(x).v_W; }, t, h) - r.a_W).norm(), 1e-6);
    EXPECT_LT((Diff([&](double x) { return ref.Sample(x).a_W; }, t, h) - r.j_W).norm(), 1e-5);
    EXPECT_LT((Diff([&](double x) { return ref.Sample(x).j_W; }, t, h) - r.s_W).norm(), 1e-4);
  }
}

// A level vehicle at p_W moving at v_W.
control::BodyState At(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W = Eigen::Vector3d::Zero()) {
  control::BodyState s;
  s.p_WB = p_W;
  s.v_WB_W = v_W;
  return s;
}

TEST(MissionGuidanceTest, AvoidSuspendsAndResumeReturnsToTheSameWaypoint) {
  const std::vector<Waypoint> wps = {{{5, 0, 2}, 0}, {{10, 0, 2}, 0}};
  MissionGuidance g(Eigen::Vector3d(0, 0, 2), 0, wps, ReferenceLimits{}, 3.0);
  EXPECT_EQ(g.target(1.0).p_W, wps[0].p_W);
  EXPECT_TRUE(g.Avoid(1.0, At({1, 0, 2}, {1, 0, 0}), Eigen::Vector3d(1, 1, 2), 0.25));
  EXPECT_TRUE(g.evasive());
  EXPECT_FALSE(g.on_final_leg(50));
  // The same setpoint again within tolerance changes nothing.
  EXPECT_FALSE(g.Avoid(1.1, At({1, 0, 2}), Eigen::Vector3d(1.1, 1, 2), 0.25));
  EXPECT_FALSE(g.Goal(50).has_value());  // suspended: reaching the goal does not count
  EXPECT_LT((g.Sample(20).p_W - Eigen::Vector3d(1, 1, 2)).norm(), 1e-6);
  EXPECT_EQ(g.target(20).p_W, wps[0].p_W);  // still heading for waypoint 0
  g.Resume(20, At({1, 1, 2}));
  EXPECT_FALSE(g.evasive());
  EXPECT_LT((g.Sample(100).p_W - Eigen::Vector3d(10, 0, 2)).norm(), 1e-9);
  EXPECT_TRUE(g.on_final_leg(100));
  ASSERT_TRUE(g.Goal(100).has_value());
  EXPECT_EQ(*g.Goal(100), wps[1].p_W);
  EXPECT_FALSE(g.Goal(1.0 + 20).has_value());  // heading for waypoint 0 again: not the final leg
}

// The loop flies either guidance through the one interface; the mission's Target is
// its waypoint, and Brake holds the position the vehicle had.
TEST(MissionGuidanceTest, BrakeHoldsThePositionThroughTheGuidanceInterface) {
  const std::vector<Waypoint> wps = {{{5, 0, 2}, 0}};
  MissionGuidance mission(Eigen::Vector3d(0, 0, 2), 0, wps, ReferenceLimits{}, 3.0);
  Guidance& g = mission;
  EXPECT_EQ(g.Target(0.5), wps[0].p_W);
  g.Brake(0.5, At({0.4, 0, 2}, {0.5, 0, 0}));
  EXPECT_LT((g.Sample(20).p_W - Eigen::Vector3d(0.4, 0, 2)).norm(), 1e-6);
  EXPECT_LT(g.Sample(20).v_W.norm(), 1e-6);
  EXPECT_EQ(g.Target(20), wps[0].p_W);
}

}  // namespace
}  // namespace saa::guidance
