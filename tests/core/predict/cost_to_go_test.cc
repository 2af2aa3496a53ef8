// Tests for core/predict/cost_to_go: the straight-line distance where the way is open,
// the way around a column against its exact geodesic (tangents and an arc), blocked
// floors and unreachable goals, and the evasion it ranks: with a trunk dead ahead the
// chosen setpoint goes round it instead of stopping at its bubble.
#include "core/predict/cost_to_go.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/predict/evasion.h"

namespace saa::predict {
namespace {

// Cell centres of a vertical column of radius r at (cx, cy), from z0 to z1, every 0.25 m.
std::vector<Eigen::Vector3d> Column(double cx, double cy, double r, double z0, double z1) {
  std::vector<Eigen::Vector3d> cells;
  for (double z = z0; z <= z1 + 1e-9; z += 0.25) {
    for (int k = 0; k < 16; ++k) {
      const double a = 2 * M_PI * k / 16;
      cells.emplace_back(cx + r * std::cos(a), cy + r * std::sin(a), z);
    }
    cells.emplace_back(cx, cy, z);
  }
  return cells;
}

// Shortest planar path from a to b around a disc of radius R at c (both outside it):
// straight if the chord clears the disc, else two tangents and the arc between them.
double Geodesic2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                  double R) {
  const Eigen::Vector2d d = b - a;
  const double u = std::clamp((c - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  if ((a + u * d - c).norm() >= R) return d.norm();
  const double da = (a - c).norm(), db = (b - c).norm();
  const double ta = std::sqrt(da * da - R * R), tb = std::sqrt(db * db - R * R);
  const double angle = std::acos(std::clamp((a - c).dot(b - c) / (da * db), -1.0, 1.0));
  const double arc = angle - std::acos(R / da) - std::acos(R / db);
  return ta + tb + R * arc;
}

TEST(CostToGoTest, WithTheWayOpenTheCostIsTheStraightLine) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-4, 4);
  const Eigen::Vector3d centre(0, 0, 2), goal(10, 0, 2);
  // A column well off to the side: no segment to the goal comes near it.
  const std::vector<Eigen::Vector3d> cells = Column(0, 5.5, 0.2, 0, 5);
  const CostToGo ctg(centre, goal, cells);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d x = centre + Eigen::Vector3d(u(rng), u(rng) * 0.5 - 1.5, u(rng) * 0.25);
    ASSERT_TRUE(ctg.LineOfSight(x));
    EXPECT_DOUBLE_EQ(ctg.At(x), (x - goal).norm());
  }
  // Nothing at all: the same.
  const CostToGo empty(centre, goal, {});
  EXPECT_DOUBLE_EQ(empty.At(centre), 10.0);
}

TEST(CostToGoTest, AroundAColumnTheCostIsItsGeodesicWithinTheLatticesError) {
  // A column through the whole lattice at x = 3: the shortest way from points before it to
  // a goal behind it is planar, around the blocked set. Its cells are a ring of radius 0.2
  // and its axis, so that set (their balls of the 1.75 m clearance) lies between the discs
  // of radius 1.75 and 1.95: the geodesic lies between the ways around those two.
  const Eigen::Vector3d centre(0, 0, 2), goal(8, 0, 2);
  const std::vector<Eigen::Vector3d> cells = Column(3, 0, 0.2, -2, 6);
  const CostToGo ctg(centre, goal, cells);
  const double R_in = 1.75, R_out = 1.75 + 0.2;
  for (const Eigen::Vector2d& xy : {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.5, 0.3),
                                    Eigen::Vector2d(1.0, -0.2), Eigen::Vector2d(-1, 0.8)}) {
    const Eigen::Vector3d x(xy.x(), xy.y(), 2);
    ASSERT_FALSE(ctg.LineOfSight(x));
    const double lo = Geodesic2d(xy, goal.head<2>(), Eigen::Vector2d(3, 0), R_in);
    const double hi = Geodesic2d(xy, goal.head<2>(), Eigen::Vector2d(3, 0), R_out);
    const double got = ctg.At(x);
    // The 26-connected lattice's paths are at most 8 % longer than straight ones
    // (1 + (sqrt 2 - 1) / 2.4 off its axes), and a chord between free nodes may cut a
    // blocked ball by up to a quarter cell.
    EXPECT_GT(got, lo - 0.15) << xy.transpose();
    EXPECT_LT(got, 1.08 * hi + 0.15) << xy.transpose();
    EXPECT_GT(got, (x - goal).norm() + 0.3) << "a detour, not the straight line";
  }
}

TEST(CostToGoTest, TheFloorIsBlockedAndAnEnclosedGoalIsUnreachable) {
  const Eigen::Vector3d centre(0, 0, 2), goal(3, 0, 2);
  CostToGoParams p;
  p.floor_z_W = 1.0;
  const CostToGo ctg(centre, goal, {}, p);
  EXPECT_TRUE(ctg.Blocked({0, 0, 0}));                              // z = -1
  EXPECT_FALSE(ctg.Blocked(ctg.dims() / 2));                         // the centre node
  // A shell of cells around the goal (inside the lattice): nothing reaches it, so every
  // blocked point costs its straight line plus the penalty, larger than any path.
  std::vector<Eigen::Vector3d> shell;
  for (int i = 0; i < 400; ++i) {
    const double z = -1 + 2.0 * (i + 0.5) / 400, a = 2.39996 * i;
    const double r = std::sqrt(1 - z * z);
    shell.push_back(goal + 2.2 * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z));
  }
  const CostToGo boxed(centre, goal, shell);
  const Eigen::Vector3d x(-2, 0, 2);
  EXPECT_FALSE(boxed.LineOfSight(x));
  EXPECT_DOUBLE_EQ(boxed.At(x), (x - goal).norm() + boxed.unreachable_penalty_m());
}

TEST(CostToGoTest, WithATrunkDeadAheadTheEvasionGoesRoundInsteadOfStoppingAtItsBubble) {
  // A drone hovering 2 m before a trunk (cells within 0.25 m of x = 2.25) on the line to
  // its waypoint. eq. 7's |V - W| is least on the bubble's edge straight ahead, a setpoint
  // that makes no way round; the cost-to-go's is beside the trunk.
  const Eigen::Vector3d p(0, 0, 2), goal(10, 0, 2);
  const std::vector<Eigen::Vector3d> cells = Column(2.25, 0, 0.0, 0.25, 4.0);
  EvasionParams ep;
  ep.static_cell_pad_m = 0.25;
  ep.floor_z_W = 1.0;
  EvasionInput in;
  in.reference.p = p;
  in.p_d_W = p;
  in.waypoint_W = goal;
  in.static_cells_W = cells;
  in.t_star_s = 2.0;
  const EvasionResult straight = ChooseEvasion(in, ep);
  ASSERT_TRUE(straight.feasible);

  CostToGoParams cp;
  cp.clearance_m = ep.bubble_radius_m + ep.static_cell_pad_m;
  cp.floor_z_W = ep.floor_z_W;
  const CostToGo ctg(p, goal, cells, cp);
  in.cost_to_go = [&](const Eigen::Vector3d& v) { return ctg.At(v); };
  const EvasionResult around = ChooseEvasion(in, ep);
  ASSERT_TRUE(around.feasible);
  // By eq. 7 the straight choice is the better one (nearer the waypoint) ...
  EXPECT_LT((straight.setpoint_W - goal).norm(), (around.setpoint_W - goal).norm());
  // ... but it ends on the bubble before the trunk: its way round is 0.4 m longer than
  // the one of the setpoint chosen by the cost-to-go, which is a full metre aside.
  EXPECT_LT(ctg.At(around.setpoint_W), ctg.At(straight.setpoint_W) - 0.4)
      << straight.setpoint_W.transpose() << " / " << around.setpoint_W.transpose();
  EXPECT_GE(std::abs(around.setpoint_W.y()), 1.0 - 1e-9);
  EXPECT_LT(std::abs(straight.setpoint_W.y()), 0.6);
}

}  // namespace
}  // namespace saa::predict
