#include "sim/world/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/ellipsoid.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

#include "sim/base/errors.h"

namespace saa::sim {

namespace internal {
struct GeomShape {
  int geom_id = -1;
  int type = mjGEOM_NONE;  // mjtGeom
  std::string name;        // MuJoCo geom name; empty if unnamed
  Eigen::Vector3d size;    // MuJoCo's geom_size (half-lengths) [m]
  double rbound_m = 0;     // radius of a sphere about the geom origin that holds the shape [m]
  std::shared_ptr<const fcl::CollisionGeometryd> fcl;  // null for planes
  // Mesh vertices in the geom frame [m], the support set of MuJoCo's convex hull; null otherwise.
  std::shared_ptr<const std::vector<Eigen::Vector3d>> vertices_G;
};
}  // namespace internal

namespace {

using Shape = internal::GeomShape;
using RowMajor3d = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// libccd's GJK stops once an iteration gains less than this [m]. On smooth shapes
// the gain shrinks faster than the error: at 1e-7, ellipsoid distances were off by
// up to 1e-5 m; at 1e-9 by < 1e-6 m, at no measurable cost (polytopes end exactly).
// FCL's own GJK (GST_INDEP) is more precise, but reports -1 (contact) when it runs
// out of iterations; libccd returns its best distance so far.
constexpr double kGjkTolerance = 1e-9;

// Axis-aligned box in the world [m].
struct Aabb {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-kInf);
  void Extend(const Aabb& o) {
    lo = lo.cwiseMin(o.lo);
    hi = hi.cwiseMax(o.hi);
  }
};

// A shape at its pose in one mjData.
struct Posed {
  fcl::Transform3d X_WG;  // geom pose in the world
  Aabb box;               // its world bounding box
};

const char* TypeName(int type) {
  switch (type) {
    case mjGEOM_PLANE: return "plane";
    case mjGEOM_HFIELD: return "hfield";
    case mjGEOM_SPHERE: return "sphere";
    case mjGEOM_CAPSULE: return "capsule";
    case mjGEOM_ELLIPSOID: return "ellipsoid";
    case mjGEOM_CYLINDER: return "cylinder";
    case mjGEOM_BOX: return "box";
    case mjGEOM_MESH: return "mesh";
    default: return "unknown";
  }
}

std::string Label(const mjModel* m, int g) {
  const char* name = mj_id2name(m, mjOBJ_GEOM, g);
  return (name ? "geom '" + std::string(name) + "' (id " : "geom (id ") + std::to_string(g) + ")";
}

fcl::Transform3d PoseOf(const mjData* d, int g) {
  fcl::Transform3d X_WG = fcl::Transform3d::Identity();
  X_WG.linear() = Eigen::Map<const RowMajor3d>(d->geom_xmat + 9 * g);
  X_WG.translation() = Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * g);
  return X_WG;
}

// How far the shape reaches along the unit direction n_W from its origin:
// max over shape points x of n_W . (x - p_WG) [m]. Exact for every supported type.
double Reach(const Shape& s, const Eigen::Matrix3d& R_WG, const Eigen::Vector3d& n_W) {
  const Eigen::Vector3d n_G = R_WG.transpose() * n_W;
  switch (s.type) {
    case mjGEOM_SPHERE: return s.size.x();
    case mjGEOM_CAPSULE: return std::abs(n_G.z()) * s.size.y() + s.size.x();
    case mjGEOM_CYLINDER:
      return std::abs(n_G.z()) * s.size.y() + s.size.x() * std::sqrt(std::max(0.0, 1.0 - n_G.z() * n_G.z()));
    case mjGEOM_ELLIPSOID: return s.size.cwiseProduct(n_G).norm();
    case mjGEOM_BOX: return n_G.cwiseAbs().dot(s.size);
    default: {  // mesh: the convex hull's support is attained at a vertex
      double reach = -kInf;
      for (const Eigen::Vector3d& v : *s.vertices_G) reach = std::max(reach, n_G.dot(v));
      return reach;
    }
  }
}

Posed Pose(const Shape& s, const mjData* d) {
  Posed p{PoseOf(d, s.geom_id), {}};
  const Eigen::Matrix3d R_WG = p.X_WG.linear();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e_W = Eigen::Vector3d::Unit(k);
    p.box.lo[k] = p.X_WG.translation()[k] - Reach(s, R_WG, -e_W);
    p.box.hi[k] = p.X_WG.translation()[k] + Reach(s, R_WG, e_W);
  }
  return p;
}

// Euclidean distance between two boxes: a lower bound on the distance of what they hold [m].
double Gap(const Aabb& a, const Aabb& b) { return (a.lo - b.hi).cwiseMax(b.lo - a.hi).cwiseMax(0.0).norm(); }

// A lower bound on the distance between two posed shapes: the larger of their
// boxes' gap and their bounding spheres' gap [m].
double LowerBound(const Shape& a, const Posed& pa, const Shape& b, const Posed& pb) {
  const double spheres_m = (pa.X_WG.translation() - pb.X_WG.translation()).norm() - a.rbound_m - b.rbound_m;
  return std::max(Gap(pa.box, pb.box), spheres_m);
}

// Signed height of the shape's lowest point above the plane geom's z = 0 [m].
double HeightAbove(const Shape& s, const Posed& p, const fcl::Transform3d& X_WP) {
  const Eigen::Vector3d n_W = X_WP.linear().col(2);
  return n_W.dot(p.X_WG.translation() - X_WP.translation()) - Reach(s, p.X_WG.linear(), -n_W);
}

// FCL distance and closest points (world frame); distance <= 0 means touching or penetrating.
struct PairDistance {
  double distance_m;
  Eigen::Vector3d p1_W, p2_W;
};
PairDistance Distance(const fcl::CollisionGeometryd& a, const fcl::Transform3d& X_WA, const fcl::CollisionGeometryd& b,
                      const fcl::Transform3d& X_WB) {
  fcl::DistanceRequestd request(/*enable_nearest_points=*/true);
  request.distance_tolerance = kGjkTolerance;
  fcl::DistanceResultd result;
  fcl::distance(&a, X_WA, &b, X_WB, request, result);
  return {result.min_distance, result.nearest_points[0], result.nearest_points[1]};
}

Shape MakeShape(const mjModel* m, int g) {
  Shape s;
  s.geom_id = g;
  s.type = m->geom_type[g];
  const char* name = mj_id2name(m, mjOBJ_GEOM, g);
  s.name = name ? name : "";
  s.size = Eigen::Map<const Eigen::Vector3d>(m->geom_size + 3 * g);
  const Eigen::Vector3d& h = s.size;
  // MuJoCo sizes are half-lengths; FCL's box sides and cylinder/capsule lengths are full.
  switch (s.type) {
    case mjGEOM_PLANE: break;
    case mjGEOM_SPHERE:
      s.fcl = std::make_shared<fcl::Sphered>(h.x());
      s.rbound_m = h.x();
      break;
    case mjGEOM_CAPSULE:
      s.fcl = std::make_shared<fcl::Capsuled>(h.x(), 2 * h.y());
      s.rbound_m = h.x() + h.y();
      break;
    case mjGEOM_ELLIPSOID:
      s.fcl = std::make_shared<fcl::Ellipsoidd>(h);
      s.rbound_m = h.maxCoeff();
      break;
    case mjGEOM_CYLINDER:
      s.fcl = std::make_shared<fcl::Cylinderd>(h.x(), 2 * h.y());
      s.rbound_m = std::hypot(h.x(), h.y());
      break;
    case mjGEOM_BOX:
      s.fcl = std::make_shared<fcl::Boxd>(2 * h);
      s.rbound_m = h.norm();
      break;
    case mjGEOM_MESH: {
      // MuJoCo stores mesh vertices in the geom frame and collides their convex hull.
      // A Convex without faces makes FCL's support a scan over all vertices, which
      // is that hull's support whether or not the mesh itself is convex.
      const int mesh = m->geom_dataid[g];
      auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>();
      for (int i = 0; i < m->mesh_vertnum[mesh]; ++i) {
        const float* v = m->mesh_vert + 3 * (m->mesh_vertadr[mesh] + i);
        vertices->emplace_back(v[0], v[1], v[2]);
        s.rbound_m = std::max(s.rbound_m, vertices->back().norm());
      }
      s.vertices_G = vertices;
      s.fcl = std::make_shared<fcl::Convexd>(s.vertices_G, 0, std::make_shared<const std::vector<int>>());
      break;
    }
    default:
      throw InputError("ground truth: " + Label(m, g) + " has type " + TypeName(s.type) +
                       ", which has no distance model; expected sphere, capsule, ellipsoid, "
                       "cylinder, box, mesh or (outside the vehicle) plane");
  }
  return s;
}

}  // namespace

GroundTruth::GroundTruth(const mjModel* m, int vehicle_body_id) {
  if (vehicle_body_id <= 0 || vehicle_body_id >= m->nbody || m->body_rootid[vehicle_body_id] != vehicle_body_id) {
    throw InputError("ground truth: body id " + std::to_string(vehicle_body_id) +
                     " is not a root body (a child of the world); expected the vehicle's free body");
  }
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0) continue;  // visual only
    const bool in_vehicle = m->body_rootid[m->geom_bodyid[g]] == vehicle_body_id;
    if (in_vehicle && m->geom_type[g] == mjGEOM_PLANE) {
      throw InputError("ground truth: vehicle " + Label(m, g) +
                       " is a plane; expected sphere, capsule, ellipsoid, cylinder, box or mesh");
    }
    Shape s = MakeShape(m, g);
    if (in_vehicle) {
      vehicle_.push_back(std::move(s));
    } else if (s.type == mjGEOM_PLANE) {
      planes_.push_back(std::move(s));
    } else {
      obstacles_.push_back(std::move(s));
    }
  }
  if (vehicle_.empty()) {
    const char* name = mj_id2name(m, mjOBJ_BODY, vehicle_body_id);
    throw InputError("ground truth: vehicle body '" + std::string(name ? name : "") + "' (id " +
                     std::to_string(vehicle_body_id) + ") has no collision geom (all have contype = conaffinity = 0)");
  }
}

GroundTruth::~GroundTruth() = default;
GroundTruth::GroundTruth(GroundTruth&&) noexcept = default;
GroundTruth& GroundTruth::operator=(GroundTruth&&) noexcept = default;

Clearance GroundTruth::Compute(const mjData* d) const {
  Clearance c;
  std::vector<Posed> vehicle;
  vehicle.reserve(vehicle_.size());
  Aabb vehicle_box;
  for (const Shape& s : vehicle_) {
    vehicle.push_back(Pose(s, d));
    vehicle_box.Extend(vehicle.back().box);
  }

  for (const Shape& plane : planes_) {
    const fcl::Transform3d X_WP = PoseOf(d, plane.geom_id);
    for (std::size_t i = 0; i < vehicle_.size(); ++i) {
      const double h = HeightAbove(vehicle_[i], vehicle[i], X_WP);
      if (h < c.ground_m) {
        c.ground_m = h;
        c.ground_geom = plane.geom_id;
      }
    }
  }

  std::vector<Posed> obstacles;
  obstacles.reserve(obstacles_.size());
  for (const Shape& s : obstacles_) obstacles.push_back(Pose(s, d));

  // Lower bounds for every pair whose bound beats the nearest pair of geom origins
  // (an upper bound on the clearance: origins lie inside their shapes, MuJoCo puts
  // a mesh's at its centre of mass); the narrow phase then runs nearest-bound-first,
  // so early results prune the rest.
  double upper_m = kInf;
  for (const Posed& v : vehicle) {
    for (const Posed& o : obstacles) upper_m = std::min(upper_m, (v.X_WG.translation() - o.X_WG.translation()).norm());
  }
  struct Pair {
    double bound_m;    // lower bound on the pair's distance [m]
    std::size_t i, j;  // vehicle and obstacle index
  };
  std::vector<Pair> pairs;
  for (std::size_t j = 0; j < obstacles.size(); ++j) {
    if (Gap(vehicle_box, obstacles[j].box) > upper_m) continue;
    for (std::size_t i = 0; i < vehicle.size(); ++i) {
      const double bound_m = LowerBound(vehicle_[i], vehicle[i], obstacles_[j], obstacles[j]);
      if (bound_m <= upper_m) pairs.push_back({bound_m, i, j});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.bound_m < b.bound_m; });

  for (const auto& [bound_m, i, j] : pairs) {
    if (bound_m >= c.obstacle_m) break;
    const PairDistance r = Distance(*vehicle_[i].fcl, vehicle[i].X_WG, *obstacles_[j].fcl, obstacles[j].X_WG);
    if (r.distance_m >= c.obstacle_m) continue;
    c.nearest_geom = obstacles_[j].geom_id;
    if (r.distance_m <= 0) {
      c.obstacle_m = 0;
      c.p_vehicle_W = c.p_obstacle_W = Eigen::Vector3d::Constant(kNaN);
      return c;  // nothing is nearer than contact
    }
    c.obstacle_m = r.distance_m;
    c.p_vehicle_W = r.p1_W;
    c.p_obstacle_W = r.p2_W;
  }
  return c;
}

double GroundTruth::PointDistance(const mjData* d, const Eigen::Vector3d& p_W) const {
  const fcl::Sphered point(0.0);  // FCL's sphere-shape routines handle radius 0 as a point
  fcl::Transform3d X_WQ = fcl::Transform3d::Identity();
  X_WQ.translation() = p_W;
  Aabb point_box;
  point_box.lo = point_box.hi = p_W;

  std::vector<std::pair<double, std::size_t>> order;  // (lower bound [m], obstacle index)
  std::vector<Posed> poses;
  order.reserve(obstacles_.size());
  poses.reserve(obstacles_.size());
  for (std::size_t j = 0; j < obstacles_.size(); ++j) {
    const Posed& o = poses.emplace_back(Pose(obstacles_[j], d));
    const double sphere_m = (p_W - o.X_WG.translation()).norm() - obstacles_[j].rbound_m;
    order.emplace_back(std::max(Gap(point_box, o.box), sphere_m), j);
  }
  std::sort(order.begin(), order.end());

  double best = kInf;
  for (const auto& [bound_m, j] : order) {
    if (bound_m >= best) break;
    best = std::min(best, std::max(0.0, Distance(point, X_WQ, *obstacles_[j].fcl, poses[j].X_WG).distance_m));
  }
  return best;
}

std::vector<ObstacleInfo> GroundTruth::Obstacles(const mjData* d) const {
  std::vector<ObstacleInfo> out;
  for (const auto* list : {&obstacles_, &planes_}) {
    for (const Shape& s : *list) {
      const fcl::Transform3d X_WG = PoseOf(d, s.geom_id);
      out.push_back(
          {s.geom_id, s.name, TypeName(s.type), s.size, X_WG.translation(), X_WG.linear(), s.type == mjGEOM_PLANE});
    }
  }
  std::sort(out.begin(), out.end(), [](const ObstacleInfo& a, const ObstacleInfo& b) { return a.geom_id < b.geom_id; });
  return out;
}

std::vector<int> GroundTruth::ObstaclesInBox(const mjData* d, const Eigen::Isometry3d& X_WBox,
                                             const Eigen::Vector3d& half_m) const {
  const fcl::Boxd box(2 * half_m);
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.linear() = X_WBox.linear();
  X.translation() = X_WBox.translation();
  const double rbound_m = half_m.norm();
  std::vector<int> out;
  for (const Shape& s : obstacles_) {
    const Posed p = Pose(s, d);
    if ((p.X_WG.translation() - X.translation()).norm() > s.rbound_m + rbound_m) continue;
    if (Distance(box, X, *s.fcl, p.X_WG).distance_m <= 0) out.push_back(s.geom_id);
  }
  std::sort(out.begin(), out.end());
  return out;
}

double GroundTruth::HorizontalReach(const mjData* d, const std::vector<int>& geoms, const Eigen::Vector3d& p_W) const {
  double reach = -kInf;
  for (const auto* list : {&vehicle_, &obstacles_}) {
    for (const Shape& s : *list) {
      if (std::find(geoms.begin(), geoms.end(), s.geom_id) == geoms.end()) continue;
      const fcl::Transform3d X_WG = PoseOf(d, s.geom_id);
      for (int deg = 0; deg < 360; ++deg) {
        const Eigen::Vector3d n_W(std::cos(deg * M_PI / 180), std::sin(deg * M_PI / 180), 0);
        reach = std::max(reach, n_W.dot(X_WG.translation() - p_W) + Reach(s, X_WG.linear(), n_W));
      }
    }
  }
  return reach;
}

std::vector<int> GroundTruth::VehicleGeoms() const {
  std::vector<int> out;
  for (const Shape& s : vehicle_) out.push_back(s.geom_id);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace saa::sim
