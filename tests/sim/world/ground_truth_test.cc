// GroundTruth against independent analytic distances: a spherical (or box) vehicle
// at known poses next to one obstacle geom of each type, planes, and the rules
// for which geoms count.
#include "sim/world/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "sim/base/errors.h"
#include "tests/sim/render/test_models.h"

namespace saa::sim {
namespace {

using saa::sim::testing::DataPtr;
using saa::sim::testing::LoadModel;
using saa::sim::testing::MakeData;
using saa::sim::testing::ModelPtr;

// FCL's sphere-sphere/box/capsule/cylinder distances and our plane formulas are
// closed form, so only rounding on O(1) m values remains (observed < 1e-14 m).
constexpr double kClosedFormTol = 1e-12;
// Box-box goes through libccd's GJK, which on polytopes ends on an exact simplex
// (observed < 1e-14 m); the margin covers other vertex orderings.
constexpr double kGjkPolytopeTol = 1e-9;
// Sphere-ellipsoid goes through GJK too, which converges slowly on smooth shapes;
// its stopping rule bounds the last iteration's gain, not the error (observed up
// to 7e-7 m over 20 clutter seeds of the pruning test): 1e-5 m, far below what
// metrics resolve (cm).
constexpr double kGjkSmoothTol = 1e-5;
// MuJoCo stores mesh vertices as float: about 6e-8 relative error on O(1) m coordinates.
constexpr double kMeshTol = 1e-6;
constexpr double kR = 0.1;  // vehicle sphere radius [m]
const std::string kVehicle = R"(<geom type="sphere" size="0.1"/>)";

// A world with `obstacles` and a free "vehicle" body made of `vehicle` geoms.
std::string World(const std::string& obstacles, const std::string& vehicle = kVehicle, const std::string& assets = "") {
  return "<mujoco><asset>" + assets + "</asset><worldbody>" + obstacles + R"(<body name="vehicle"><freejoint/>)" +
         vehicle + "</body></worldbody></mujoco>";
}

// A compiled world with data and the vehicle's ground truth.
struct Fixture {
  explicit Fixture(const std::string& xml)
      : m(LoadModel(xml)),
        d(MakeData(m.get())),
        vehicle(mj_name2id(m.get(), mjOBJ_BODY, "vehicle")),
        gt(m.get(), vehicle) {}
  // Puts the vehicle at p_W with orientation R_WB and recomputes kinematics.
  void Place(const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_WB = Eigen::Quaterniond::Identity()) {
    mjtNum* qpos = d->qpos + m->jnt_qposadr[m->body_jntadr[vehicle]];
    for (int k = 0; k < 3; ++k) qpos[k] = p_W[k];
    qpos[3] = q_WB.w(), qpos[4] = q_WB.x(), qpos[5] = q_WB.y(), qpos[6] = q_WB.z();
    mj_forward(m.get(), d.get());
  }
  int Geom(const char* name) const { return mj_name2id(m.get(), mjOBJ_GEOM, name); }
  ModelPtr m;
  DataPtr d;
  int vehicle;
  GroundTruth gt;
};

Eigen::Matrix3d Rot(const Eigen::Vector3d& axis, double deg) {
  return Eigen::AngleAxisd(deg * M_PI / 180, axis.normalized()).toRotationMatrix();
}

// Distance from a point, given in the shape's frame, to each solid [m] (0 inside).
double BoxDist(const Eigen::Vector3d& q, const Eigen::Vector3d& half) {
  return (q.cwiseAbs() - half).cwiseMax(0.0).norm();
}
double CylinderDist(const Eigen::Vector3d& q, double radius, double half_len) {
  return std::hypot(std::max(0.0, std::hypot(q.x(), q.y()) - radius), std::max(0.0, std::abs(q.z()) - half_len));
}
double CapsuleDist(const Eigen::Vector3d& q, double radius, double half_len) {
  const Eigen::Vector3d on_axis(0, 0, std::clamp(q.z(), -half_len, half_len));
  return std::max(0.0, (q - on_axis).norm() - radius);
}
// Outside an ellipsoid with semi-axes a, the nearest point is x = a^2 q / (a^2 + t)
// with t > 0 the root of sum (a q / (a^2 + t))^2 = 1, found by bisection.
double EllipsoidDist(const Eigen::Vector3d& q, const Eigen::Vector3d& a) {
  if (q.cwiseQuotient(a).squaredNorm() <= 1) return 0;
  const Eigen::Vector3d a2 = a.cwiseProduct(a);
  auto x_of = [&](double t) { return Eigen::Vector3d(a2.array() * q.array() / (a2.array() + t)); };
  double lo = 0, hi = q.norm() * a.maxCoeff();
  for (int i = 0; i < 200; ++i) {
    const double t = 0.5 * (lo + hi);
    (x_of(t).cwiseQuotient(a).squaredNorm() > 1 ? lo : hi) = t;
  }
  return (q - x_of(lo)).norm();
}

// Probe points at distance `reach` from an obstacle at p_WO, along six world
// directions (axes, diagonals, an oblique ray) that meet the rotated shapes' faces,
// edges and curved parts.
std::vector<Eigen::Vector3d> Probes(const Eigen::Vector3d& p_WO, double reach) {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& dir :
       {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 1, 0),
        Eigen::Vector3d(-1, 1, 1), Eigen::Vector3d(0.3, -0.7, -0.5)}) {
    out.push_back(p_WO + reach * dir.normalized());
  }
  return out;
}

// Checks Compute against `analytic` (distance from the vehicle centre, given in
// the obstacle frame, to the obstacle) for a sphere vehicle around "obs".
template <typename F>
void ExpectSphereClearance(const std::string& obstacle_xml, const Eigen::Vector3d& p_WO, const Eigen::Matrix3d& R_WO,
                           double reach, double tol, F analytic) {
  Fixture f(World(obstacle_xml));
  for (const Eigen::Vector3d& p : Probes(p_WO, reach)) {
    f.Place(p);
    const double expected = analytic(Eigen::Vector3d(R_WO.transpose() * (p - p_WO))) - kR;
    ASSERT_GT(expected, 0.01) << "probe must be outside";
    const Clearance c = f.gt.Compute(f.d.get());
    EXPECT_NEAR(c.obstacle_m, expected, tol) << "vehicle at " << p.transpose();
    EXPECT_EQ(c.nearest_geom, f.Geom("obs"));
    // Closest points: on the vehicle sphere, on the obstacle's surface at the
    // distance of the nearest surface point from the centre, and as far apart as the clearance.
    EXPECT_NEAR((c.p_vehicle_W - p).norm(), kR, 10 * tol);
    EXPECT_NEAR(analytic(Eigen::Vector3d(R_WO.transpose() * (c.p_obstacle_W - p_WO))), 0, 10 * tol);
    EXPECT_NEAR((c.p_obstacle_W - p).norm(), kR + expected, 10 * tol);
    EXPECT_NEAR((c.p_vehicle_W - c.p_obstacle_W).norm(), c.obstacle_m, 10 * tol);
  }
}

const Eigen::Vector3d kP(1, 2, 0.5);   // obstacle position in the tests below [m]
const Eigen::Vector3d kAxis(1, 1, 0);  // and its rotation: 40 deg about this axis
const std::string kPose = R"( pos="1 2 0.5" axisangle="1 1 0 40")";

TEST(GroundTruth, SphereObstacle) {
  ExpectSphereClearance(R"(<geom name="obs" type="sphere" size="0.7")" + kPose + "/>", kP, Rot(kAxis, 40), 1.3,
                        kClosedFormTol, [](const Eigen::Vector3d& q) { return q.norm() - 0.7; });
}

TEST(GroundTruth, RotatedBoxObstacle) {
  ExpectSphereClearance(R"(<geom name="obs" type="box" size="0.3 0.5 0.8")" + kPose + "/>", kP, Rot(kAxis, 40), 1.5,
                        kClosedFormTol, [](const Eigen::Vector3d& q) {
                          return BoxDist(q, {0.3, 0.5, 0.8});
                        });
}

TEST(GroundTruth, RotatedCylinderObstacle) {
  ExpectSphereClearance(R"(<geom name="obs" type="cylinder" size="0.4 0.6")" + kPose + "/>", kP, Rot(kAxis, 40), 1.2,
                        kClosedFormTol, [](const Eigen::Vector3d& q) { return CylinderDist(q, 0.4, 0.6); });
}

TEST(GroundTruth, RotatedCapsuleObstacle) {
  ExpectSphereClearance(R"(<geom name="obs" type="capsule" size="0.3 0.6")" + kPose + "/>", kP, Rot(kAxis, 40), 1.3,
                        kClosedFormTol, [](const Eigen::Vector3d& q) { return CapsuleDist(q, 0.3, 0.6); });
}

TEST(GroundTruth, RotatedEllipsoidObstacle) {
  ExpectSphereClearance(R"(<geom name="obs" type="ellipsoid" size="0.3 0.5 0.8")" + kPose + "/>", kP, Rot(kAxis, 40),
                        1.4, kGjkSmoothTol, [](const Eigen::Vector3d& q) {
                          return EllipsoidDist(q, {0.3, 0.5, 0.8});
                        });
}

// MuJoCo's size "1 2 3" is half extents: faces at +-1, +-2, +-3.
TEST(GroundTruth, BoxSizesAreHalfExtents) {
  Fixture f(World(R"(<geom name="obs" type="box" size="1 2 3" pos="0.5 -1 2"/>)"));
  const Eigen::Vector3d p_WO(0.5, -1, 2), half(1, 2, 3);
  for (int k = 0; k < 3; ++k) {
    for (double side : {-1.0, 1.0}) {
      const double gap = 0.25;  // face to vehicle surface [m]
      f.Place(p_WO + side * (half[k] + gap + kR) * Eigen::Vector3d::Unit(k));
      EXPECT_NEAR(f.gt.Compute(f.d.get()).obstacle_m, gap, kClosedFormTol) << "axis " << k << " side " << side;
    }
  }
}

// A box vehicle through GJK: rotated 45 deg about z, its vertical edge faces a wall.
TEST(GroundTruth, BoxVehicleNextToBoxObstacle) {
  Fixture f(
      World(R"(<geom name="obs" type="box" size="0.1 3 3" pos="2 0 0"/>)", R"(<geom type="box" size="0.2 0.2 0.1"/>)"));
  f.Place({0.5, 0.3, 0.4}, Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ())));
  const Clearance c = f.gt.Compute(f.d.get());
  EXPECT_NEAR(c.obstacle_m, 1.9 - (0.5 + 0.2 * std::sqrt(2.0)), kGjkPolytopeTol);
  EXPECT_NEAR(c.p_obstacle_W.x(), 1.9, kGjkPolytopeTol);
}

// Lowest point of a box with half extents h, tilted by t about x: h_y sin t + h_z cos t below the centre.
TEST(GroundTruth, TiltedBoxVehicleGroundClearance) {
  Fixture f(World(R"(<geom name="ground" type="plane" size="5 5 1"/>
                     <geom name="low" type="plane" size="5 5 1" pos="0 0 -1"/>)",
                  R"(<geom type="box" size="0.3 0.2 0.05"/>)"));
  for (double deg : {0.0, 20.0, 75.0, 160.0}) {
    const double t = deg * M_PI / 180;
    f.Place({0.4, -0.2, 0.5}, Eigen::Quaterniond(Eigen::AngleAxisd(t, Eigen::Vector3d::UnitX())));
    const Clearance c = f.gt.Compute(f.d.get());
    EXPECT_NEAR(c.ground_m, 0.5 - (0.2 * std::abs(std::sin(t)) + 0.05 * std::abs(std::cos(t))), kClosedFormTol)
        << deg << " deg";
    EXPECT_EQ(c.ground_geom, f.Geom("ground"));
  }
  f.Place({0, 0, -0.02});  // the bottom face 7 cm into the ground: negative, the depth
  EXPECT_NEAR(f.gt.Compute(f.d.get()).ground_m, -0.07, kClosedFormTol);
}

// Round shapes tilted by t about x: the cylinder's lowest point is its rim,
// L cos t + r sin t below the centre; the capsule's L cos t + r; the ellipsoid's
// sqrt((b sin t)^2 + (c cos t)^2).
TEST(GroundTruth, TiltedRoundVehiclesGroundClearance) {
  const double t = 30 * M_PI / 180, z = 1.0;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(t, Eigen::Vector3d::UnitX()));
  struct Case {
    std::string geom;
    double depth;  // of the lowest point below the centre [m]
  };
  for (const Case& k :
       {Case{R"(<geom type="cylinder" size="0.2 0.3"/>)", 0.3 * std::cos(t) + 0.2 * std::sin(t)},
        Case{R"(<geom type="capsule" size="0.2 0.3"/>)", 0.3 * std::cos(t) + 0.2},
        Case{R"(<geom type="ellipsoid" size="0.1 0.2 0.3"/>)", std::hypot(0.2 * std::sin(t), 0.3 * std::cos(t))}}) {
    Fixture f(World(R"(<geom type="plane" size="5 5 1"/>)", k.geom));
    f.Place({0, 0, z}, q);
    EXPECT_NEAR(f.gt.Compute(f.d.get()).ground_m, z - k.depth, kClosedFormTol) << k.geom;
  }
}

// A tilted plane counts by its own normal: a wall plane at x = -2 facing +x.
TEST(GroundTruth, WallPlaneIsGroundNotObstacle) {
  Fixture f(World(R"(<geom type="plane" size="5 5 1"/>
                     <geom name="wall" type="plane" size="5 5 1" pos="-2 0 0" zaxis="1 0 0"/>)"));
  f.Place({-1.5, 0, 3});
  const Clearance c = f.gt.Compute(f.d.get());
  EXPECT_NEAR(c.ground_m, 0.5 - kR, kClosedFormTol);
  EXPECT_EQ(c.ground_geom, f.Geom("wall"));
  EXPECT_EQ(c.obstacle_m, std::numeric_limits<double>::infinity());
  EXPECT_EQ(c.nearest_geom, -1);
  EXPECT_EQ(f.gt.PointDistance(f.d.get(), {-1.9, 0, 0.05}), std::numeric_limits<double>::infinity());
}

TEST(GroundTruth, VisualOnlyGeomsAreIgnored) {
  Fixture f(World(R"(<geom name="ghost" type="box" size="0.5 0.5 0.5" pos="0.7 0 0" contype="0" conaffinity="0"/>
                     <geom name="ghost_floor" type="plane" size="5 5 1" pos="0 0 -0.2" contype="0" conaffinity="0"/>
                     <geom name="obs" type="sphere" size="0.5" pos="3 0 0"/>)",
                  R"(<geom type="sphere" size="0.1"/>
                     <geom type="sphere" size="5" contype="0" conaffinity="0"/>)"));
  f.Place({0, 0, 0});
  const Clearance c = f.gt.Compute(f.d.get());
  EXPECT_NEAR(c.obstacle_m, 3 - 0.5 - kR, kClosedFormTol);
  EXPECT_EQ(c.nearest_geom, f.Geom("obs"));
  EXPECT_EQ(c.ground_m, std::numeric_limits<double>::infinity());
  for (const ObstacleInfo& o : f.gt.Obstacles(f.d.get())) EXPECT_EQ(o.name, "obs");
}

// Geoms anywhere in the vehicle's tree are vehicle, however close to each other.
TEST(GroundTruth, OwnGeomsAreNeverObstacles) {
  Fixture f(World(R"(<geom name="obs" type="sphere" size="0.2" pos="0.25 0 2"/>)",
                  R"(<geom type="box" size="0.2 0.2 0.05"/>
                     <body name="arm" pos="0.25 0 0"><geom name="rotor" type="cylinder" size="0.1 0.01"/>
                       <body><geom type="sphere" size="0.05" pos="0 0 0.05"/></body></body>)"));
  f.Place({0, 0, 0});
  const Clearance c = f.gt.Compute(f.d.get());
  // Obstacle bottom to the top of the grandchild sphere, the vehicle's highest point under it.
  EXPECT_NEAR(c.obstacle_m, 2 - 0.2 - 0.1, kClosedFormTol);
  EXPECT_EQ(c.nearest_geom, f.Geom("obs"));
  ASSERT_EQ(f.gt.Obstacles(f.d.get()).size(), 1u);
}

TEST(GroundTruth, NearestGeomAmongSeveral) {
  Fixture f(World(R"(<geom name="a" type="sphere" size="0.5" pos="3 0 0"/>
                     <geom name="b" type="box" size="0.5 0.5 0.5" pos="0 -2 0"/>
                     <geom name="c" type="capsule" size="0.2 1" pos="0 0 -1.7"/>
                     <geom name="d" type="cylinder" size="0.2 1" pos="-4 0 0"/>)"));
  struct Case {
    Eigen::Vector3d p_W;
    const char* nearest;
    double clearance_m;
  };
  for (const Case& k : {Case{{0, -0.8, 0.3}, "b", 0.7 - kR}, Case{{1.5, 0, 0}, "a", 1 - kR},
                        Case{{0, 0, -0.1}, "c", 0.4 - kR}, Case{{-3, 0, 0}, "d", 0.8 - kR}}) {
    f.Place(k.p_W);
    const Clearance c = f.gt.Compute(f.d.get());
    EXPECT_EQ(c.nearest_geom, f.Geom(k.nearest)) << k.nearest;
    EXPECT_NEAR(c.obstacle_m, k.clearance_m, kClosedFormTol) << k.nearest;
  }
}

// The search order comes from box and sphere bounds only: a long diagonal rod
// whose box holds the vehicle is visited first, yet a sphere can still be nearer.
// The rod's axis passes 1 m from the origin.
TEST(GroundTruth, BoundsOnlyOrderTheSearch) {
  for (const double sphere_y : {-1.2, -1.3}) {
    Fixture f(World(R"(<geom name="rod" type="capsule" size="0.05 3" pos="1.4142135623730951 0 0" zaxis="1 1 0"/>
                       <geom name="ball" type="sphere" size="0.3" pos="0 )" +
                    std::to_string(sphere_y) + R"( 0"/>)"));
    f.Place({0, 0, 0});
    const Clearance c = f.gt.Compute(f.d.get());
    const double to_rod = 1 - 0.05 - kR, to_ball = -sphere_y - 0.3 - kR;
    EXPECT_NEAR(c.obstacle_m, std::min(to_rod, to_ball), kClosedFormTol) << sphere_y;
    EXPECT_EQ(c.nearest_geom, f.Geom(to_ball < to_rod ? "ball" : "rod")) << sphere_y;
  }
}

// The pruned search against an exhaustive analytic minimum over a clutter of
// rotated boxes, capsules, cylinders, ellipsoids and spheres, from many vehicle positions: a
// bound that is not a lower bound would lose the true nearest geom somewhere.
TEST(GroundTruth, PrunedSearchMatchesExhaustiveMinimum) {
  std::mt19937 rng(7);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * (rng() / 4294967296.0); };
  // A point in a box, one draw per statement (the order of argument evaluation is unspecified).
  auto draw = [&](double lo0, double hi0, double lo1, double hi1, double lo2, double hi2) {
    Eigen::Vector3d v;
    v.x() = uniform(lo0, hi0);
    v.y() = uniform(lo1, hi1);
    v.z() = uniform(lo2, hi2);
    return v;
  };
  struct Obstacle {
    std::string name;
    int type;
    Eigen::Vector3d half, p_W;
    Eigen::Matrix3d R_W;
  };
  std::vector<Obstacle> obstacles;
  std::string xml;
  const int types[] = {mjGEOM_BOX, mjGEOM_CAPSULE, mjGEOM_CYLINDER, mjGEOM_ELLIPSOID, mjGEOM_SPHERE};
  for (int n = 0; n < 15; ++n) {
    Obstacle o;
    o.name = "o";
    o.name += std::to_string(n);
    o.type = types[n % 5];
    o.half = draw(0.1, 0.6, 0.1, 1.5, 0.1, 0.6);
    o.p_W = draw(-3, 3, -3, 3, -1, 1);
    const Eigen::Vector3d axis = draw(-1, 1, -1, 1, 0.1, 1);
    const double deg = uniform(0, 180);
    o.R_W = Rot(axis, deg);
    const char* type_name = o.type == mjGEOM_BOX         ? "box"
                            : o.type == mjGEOM_CAPSULE   ? "capsule"
                            : o.type == mjGEOM_CYLINDER  ? "cylinder"
                            : o.type == mjGEOM_ELLIPSOID ? "ellipsoid"
                                                         : "sphere";
    std::ostringstream geom;
    geom.precision(17);
    geom << "<geom name=\"" << o.name << "\" type=\"" << type_name << "\" size=\"" << o.half.transpose() << "\" pos=\""
         << o.p_W.transpose() << "\" axisangle=\"" << axis.transpose() << " " << deg << "\"/>";
    xml += geom.str();
    obstacles.push_back(o);
  }
  Fixture f(World(xml));
  int checked = 0;
  for (int n = 0; n < 300; ++n) {
    const Eigen::Vector3d p = draw(-4, 4, -4, 4, -2, 2);
    double expected = std::numeric_limits<double>::infinity(), tol = 0, second = expected;
    std::string nearest;
    for (const Obstacle& o : obstacles) {
      const Eigen::Vector3d q = o.R_W.transpose() * (p - o.p_W);
      const double dist = o.type == mjGEOM_BOX         ? BoxDist(q, o.half)
                          : o.type == mjGEOM_CAPSULE   ? CapsuleDist(q, o.half.x(), o.half.y())
                          : o.type == mjGEOM_CYLINDER  ? CylinderDist(q, o.half.x(), o.half.y())
                          : o.type == mjGEOM_ELLIPSOID ? EllipsoidDist(q, o.half)
                                                       : std::max(0.0, q.norm() - o.half.x());
      if (dist - kR < expected) {
        second = expected;
        expected = dist - kR, nearest = o.name;
        tol = o.type == mjGEOM_ELLIPSOID ? kGjkSmoothTol : kClosedFormTol;
      } else {
        second = std::min(second, dist - kR);
      }
    }
    // Skip contact (clearance 0, tested elsewhere) and near-ties, which GJK's tolerance could swap.
    if (expected < 0.01 || second - expected < 1e-4) continue;
    f.Place(p);
    const Clearance c = f.gt.Compute(f.d.get());
    EXPECT_NEAR(c.obstacle_m, expected, tol) << "vehicle at " << p.transpose();
    EXPECT_EQ(c.nearest_geom, f.Geom(nearest.c_str())) << "vehicle at " << p.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 200);  // most positions are clear of the clutter
}

TEST(GroundTruth, PenetrationIsZeroClearance) {
  Fixture f(World(R"(<geom name="obs" type="box" size="0.5 0.5 0.5"/>)"));
  f.Place({0.55, 0, 0});
  const Clearance c = f.gt.Compute(f.d.get());
  EXPECT_EQ(c.obstacle_m, 0);
  EXPECT_EQ(c.nearest_geom, f.Geom("obs"));
  EXPECT_TRUE(c.p_vehicle_W.array().isNaN().all());
}

TEST(GroundTruth, FollowsMovedFreeBody) {
  Fixture f(World(R"(<body name="ball"><freejoint/><geom name="obs" type="box" size="0.2 0.2 0.2"/></body>)"));
  const int ball = mj_name2id(f.m.get(), mjOBJ_BODY, "ball");
  f.Place({0, 0, 0});  // sets the vehicle; the ball then moves
  mjtNum* qpos = f.d->qpos + f.m->jnt_qposadr[f.m->body_jntadr[ball]];
  qpos[0] = 1, qpos[1] = 0, qpos[2] = 0;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()));  // an edge towards -x
  qpos[3] = q.w(), qpos[4] = q.x(), qpos[5] = q.y(), qpos[6] = q.z();
  mj_forward(f.m.get(), f.d.get());
  EXPECT_NEAR(f.gt.Compute(f.d.get()).obstacle_m, 1 - 0.2 * std::sqrt(2.0) - kR, kClosedFormTol);
  const std::vector<ObstacleInfo> obstacles = f.gt.Obstacles(f.d.get());
  ASSERT_EQ(obstacles.size(), 1u);
  EXPECT_TRUE(obstacles[0].p_W.isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE(obstacles[0].R_W.isApprox(q.toRotationMatrix()));
}

TEST(GroundTruth, PointDistanceToSphereAndBox) {
  Fixture f(World(R"(<geom name="s" type="sphere" size="0.5" pos="0 3 0"/>
                     <geom name="b" type="box" size="0.3 0.5 0.8")" +
                  kPose + "/>"));
  const Eigen::Matrix3d R_WO = Rot(kAxis, 40);
  for (const Eigen::Vector3d& p : Probes(kP, 1.4)) {
    const double to_box = BoxDist(R_WO.transpose() * (p - kP), {0.3, 0.5, 0.8});
    const double to_sphere = (p - Eigen::Vector3d(0, 3, 0)).norm() - 0.5;
    EXPECT_NEAR(f.gt.PointDistance(f.d.get(), p), std::min(to_box, to_sphere), kClosedFormTol) << p.transpose();
  }
  EXPECT_NEAR(f.gt.PointDistance(f.d.get(), {0, 3.8, 0}), 0.3, kClosedFormTol);  // sphere only
  EXPECT_EQ(f.gt.PointDistance(f.d.get(), kP), 0);                               // inside the box
}

// The point query on the other round shapes, each rotated (tolerances as for Compute).
TEST(GroundTruth, PointDistanceToRoundShapes) {
  const Eigen::Matrix3d R_WO = Rot(kAxis, 40);
  struct Case {
    std::string geom;
    double (*analytic)(const Eigen::Vector3d&);  // distance from a point in the obstacle frame [m]
    double tol;
  };
  for (const Case& k : {Case{R"(<geom type="cylinder" size="0.4 0.6")",
                             [](const Eigen::Vector3d& q) { return CylinderDist(q, 0.4, 0.6); }, kClosedFormTol},
                        Case{R"(<geom type="capsule" size="0.3 0.6")",
                             [](const Eigen::Vector3d& q) { return CapsuleDist(q, 0.3, 0.6); }, kClosedFormTol},
                        Case{R"(<geom type="ellipsoid" size="0.3 0.5 0.8")",
                             [](const Eigen::Vector3d& q) {
                               return EllipsoidDist(q, {0.3, 0.5, 0.8});
                             },
                             kGjkSmoothTol}}) {
    Fixture f(World(k.geom + kPose + "/>"));
    for (const Eigen::Vector3d& p : Probes(kP, 1.2)) {
      EXPECT_NEAR(f.gt.PointDistance(f.d.get(), p), k.analytic(R_WO.transpose() * (p - kP)), k.tol)
          << k.geom << " at " << p.transpose();
    }
    EXPECT_EQ(f.gt.PointDistance(f.d.get(), kP), 0) << k.geom;
  }
}

// A mesh is its convex hull, in MuJoCo's geom frame: the compiler moves the
// vertices to the mesh's centre of mass and the geom there. The cuboid spans
// [2, 3] x [0, 1] x [0, 2] in the asset; (2.5, 0.5, 1) is an interior vertex.
TEST(GroundTruth, MeshObstacleAndVehicle) {
  const std::string meshes =
      R"(<mesh name="cuboid" vertex="2 0 0  3 0 0  2 1 0  3 1 0  2 0 2  3 0 2  2 1 2  3 1 2  2.5 0.5 1"/>
         <mesh name="tetra" vertex="0 0 0  0.2 0 0  0 0.2 0  0 0 0.2"/>)";
  Fixture f(World(R"(<geom type="plane" size="5 5 1"/>
                     <body pos="0 0 1" axisangle="0 0 1 90"><geom name="obs" type="mesh" mesh="cuboid"/></body>
                     <geom name="decoy" type="sphere" size="0.2" pos="-0.4 0.4 2.1"/>)",
                  R"(<geom type="mesh" mesh="tetra"/>)", meshes));
  // The body turns the cuboid by 90 deg about z: it spans [-1, 0] x [2, 3] x [1, 3] in the world.
  // The decoy is farther (0.9 m) than the cuboid's surface (0.3 m) but nearer than its
  // centre (0.95 m), so a bound that ignored a mesh's extent would prune the cuboid.
  f.Place({-0.5, 1.5, 2.0});  // the tetra spans [-0.5, -0.3] x [1.5, 1.7] x [2, 2.2]
  Clearance c = f.gt.Compute(f.d.get());
  EXPECT_NEAR(c.obstacle_m, 2 - (1.5 + 0.2), kMeshTol);
  EXPECT_EQ(c.nearest_geom, f.Geom("obs"));
  EXPECT_NEAR(c.ground_m, 2.0, kMeshTol);  // the tetra's lowest vertices are at its origin's height
  // Turned upside down about x, the tetra's (0, 0, 0.2) vertex is lowest.
  f.Place({-0.5, 1.5, 2.0}, Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX())));
  c = f.gt.Compute(f.d.get());
  EXPECT_NEAR(c.ground_m, 1.8, kMeshTol);
  EXPECT_NEAR(c.obstacle_m, 2 - (1.5 + 0.0), kMeshTol);  // (0, 0.2, 0) now points to -y
  EXPECT_NEAR(f.gt.PointDistance(f.d.get(), {-0.5, 2.5, 3.4}), 0.4, kMeshTol);
}

TEST(GroundTruth, ObstaclesListing) {
  Fixture f(World(R"(<geom name="ground" type="plane" size="5 5 1"/>
                     <geom name="b" type="box" size="1 2 3")" +
                  kPose + "/>"));
  const std::vector<ObstacleInfo> obstacles = f.gt.Obstacles(f.d.get());
  ASSERT_EQ(obstacles.size(), 2u);
  EXPECT_EQ(obstacles[0].name, "ground");
  EXPECT_EQ(obstacles[0].type, "plane");
  EXPECT_TRUE(obstacles[0].is_plane);
  EXPECT_EQ(obstacles[1].geom_id, f.Geom("b"));
  EXPECT_EQ(obstacles[1].type, "box");
  EXPECT_FALSE(obstacles[1].is_plane);
  EXPECT_EQ(obstacles[1].size, Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(obstacles[1].p_W.isApprox(kP));
  EXPECT_TRUE(obstacles[1].R_W.isApprox(Rot(kAxis, 40), 1e-9));
}

TEST(GroundTruth, RejectsBadInput) {
  const std::string hfield = R"(<hfield name="h" nrow="2" ncol="2" size="1 1 0.1 0.1"/>)";
  // A visual hfield is fine; a colliding one has no distance model and is named.
  EXPECT_NO_THROW(Fixture(World(R"(<geom type="hfield" hfield="h" contype="0" conaffinity="0"/>)", kVehicle, hfield)));
  try {
    Fixture(World(R"(<geom name="terrain" type="hfield" hfield="h"/>)", kVehicle, hfield));
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'terrain'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("hfield"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Fixture(World("", R"(<geom type="sphere" size="0.1" contype="0" conaffinity="0"/>)")), InputError);
  const ModelPtr m = LoadModel(World("", R"(<body name="child"><geom type="sphere" size="0.1"/></body>)"));
  EXPECT_THROW(GroundTruth(m.get(), mj_name2id(m.get(), mjOBJ_BODY, "child")), InputError);
  EXPECT_THROW(GroundTruth(m.get(), 0), InputError);
  // MuJoCo allows planes only in static bodies, so only a jointless vehicle can have one.
  const ModelPtr welded = LoadModel(R"(<mujoco><worldbody><body name="vehicle">
      <geom type="sphere" size="0.1"/><geom name="deck" type="plane" size="1 1 1"/></body></worldbody></mujoco>)");
  EXPECT_THROW(GroundTruth(welded.get(), mj_name2id(welded.get(), mjOBJ_BODY, "vehicle")), InputError);
}

// The taxonomy's queries: which obstacles reach into a box (a probable cell's
// neighbourhood), and how far shapes reach horizontally.
TEST(GroundTruthTaxonomy, ObstaclesInABoxAndHorizontalReach) {
  Fixture f(World(R"(<geom name="pole" type="cylinder" size="0.2 1" pos="3 0 1"/>
                     <geom name="crate" type="box" size="0.3 0.1 0.2" pos="0 3 1" euler="0 0 30"/>)",
                  R"(<geom type="box" size="0.4 0.1 0.05"/>)"));
  f.Place({0, 0, 1});
  const int pole = mj_name2id(f.m.get(), mjOBJ_GEOM, "pole"), crate = mj_name2id(f.m.get(), mjOBJ_GEOM, "crate");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(3.5, 0, 1);  // a 0.2 m half-size box 0.1 m beyond the pole's surface
  EXPECT_TRUE(f.gt.ObstaclesInBox(f.d.get(), X, Eigen::Vector3d::Constant(0.2)).empty());
  X.translation() = Eigen::Vector3d(3.35, 0, 1);  // now reaching 0.05 m into it
  EXPECT_EQ(f.gt.ObstaclesInBox(f.d.get(), X, Eigen::Vector3d::Constant(0.2)), std::vector<int>{pole});
  X.translation() = Eigen::Vector3d(1.5, 1.5, 1);  // a big box touching both
  EXPECT_EQ(f.gt.ObstaclesInBox(f.d.get(), X, Eigen::Vector3d::Constant(1.6)), (std::vector<int>{pole, crate}));
  // Reach from the geom's own origin: the cylinder's radius; the box's horizontal
  // half-diagonal whatever its yaw; the vehicle's box from its centre likewise.
  const Eigen::Vector3d p_pole(f.d->geom_xpos + 3 * pole), p_crate(f.d->geom_xpos + 3 * crate);
  EXPECT_NEAR(f.gt.HorizontalReach(f.d.get(), {pole}, p_pole), 0.2, 1e-9);
  EXPECT_NEAR(f.gt.HorizontalReach(f.d.get(), {crate}, p_crate), std::hypot(0.3, 0.1), 1e-4);  // 1 deg sampling
  EXPECT_NEAR(f.gt.HorizontalReach(f.d.get(), f.gt.VehicleGeoms(), Eigen::Vector3d(0, 0, 1)), std::hypot(0.4, 0.1),
              1e-4);
  EXPECT_EQ(f.gt.VehicleGeoms().size(), 1u);
}

}  // namespace
}  // namespace saa::sim
