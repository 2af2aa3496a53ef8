// Ground-truth clearance for metrics: distances between the
// vehicle's collision shape and the world's collision geoms, from MuJoCo's geom
// poses, with FCL for obstacles and exact formulas for planes.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

namespace saa::sim {

// One collision geom outside the vehicle, as listed in obstacles.json.
struct ObstacleInfo {
  int geom_id = -1;
  std::string name;       // MuJoCo geom name; empty if unnamed
  std::string type;       // "plane", "sphere", "capsule", "ellipsoid", "cylinder", "box", "mesh"
  Eigen::Vector3d size;   // MuJoCo's geom_size: half-lengths, radii, semi-axes (mesh: its box's half-sizes) [m]
  Eigen::Vector3d p_W;    // geom origin in the world [m]
  Eigen::Matrix3d R_W;    // geom orientation, geom-frame vectors to world
  bool is_plane = false;  // planes are ground, not obstacles
};

// The vehicle's distances at one instant.
struct Clearance {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  // Min distance vehicle shape <-> any non-plane obstacle [m]; 0 when touching or
  // penetrating (FCL 0.7's unsigned GJK gives no depth); infinity without obstacles.
  double obstacle_m = std::numeric_limits<double>::infinity();
  int nearest_geom = -1;  // geom id of that obstacle; -1 without obstacles
  // Closest points on the vehicle and on that obstacle, world frame [m]; NaN when
  // obstacle_m is 0 or infinite.
  Eigen::Vector3d p_vehicle_W = Eigen::Vector3d::Constant(kNaN);
  Eigen::Vector3d p_obstacle_W = Eigen::Vector3d::Constant(kNaN);
  // Signed min height of the vehicle shape above any plane geom (a half-space, as
  // MuJoCo collides it) [m]; exact, negative is penetration depth; infinity without planes.
  double ground_m = std::numeric_limits<double>::infinity();
  int ground_geom = -1;  // geom id of that plane; -1 without planes
};

namespace internal {
struct GeomShape;  // one geom's description and FCL geometry (ground_truth.cc)
}  // namespace internal

// The vehicle's collision shape and the obstacle geoms of a compiled model, as
// FCL shapes built once; queries read poses from an mjData after mj_forward or
// mj_step. Vehicle geoms are all geoms whose body's root is the vehicle body;
// geoms with contype == conaffinity == 0 are visual and ignored everywhere.
class GroundTruth {
 public:
  // Copies what it needs from m, which need not outlive it; queries expect an mjData
  // of the same model. Throws InputError if vehicle_body_id is not a root body with a
  // collision geom, or a collision geom has no distance model (hfield; a vehicle plane).
  GroundTruth(const mjModel* m, int vehicle_body_id);
  ~GroundTruth();
  GroundTruth(GroundTruth&&) noexcept;
  GroundTruth& operator=(GroundTruth&&) noexcept;

  // Obstacle and ground clearance. Vehicle-obstacle pairs run through FCL in order
  // of a lower bound (world AABB and bounding-sphere gaps) until the bound exceeds
  // the best distance, so far geoms cost little.
  Clearance Compute(const mjData* d) const;

  // Distance from the point p_W [m] to the nearest non-plane obstacle surface [m];
  // 0 if the point is inside an obstacle, infinity without obstacles.
  double PointDistance(const mjData* d, const Eigen::Vector3d& p_W) const;

  // Every collision geom outside the vehicle, planes included, at the poses in d,
  // in geom id order.
  std::vector<ObstacleInfo> Obstacles(const mjData* d) const;

  // The non-plane obstacle geoms that touch or reach into the box of half-sizes
  // half_m posed at X_WBox, in geom id order.
  std::vector<int> ObstaclesInBox(const mjData* d, const Eigen::Isometry3d& X_WBox,
                                  const Eigen::Vector3d& half_m) const;

  // How far the shapes of geoms (vehicle or non-plane obstacle geoms; others are
  // skipped) reach horizontally from p_W: the largest n . (x - p_W) over their points
  // x and horizontal unit directions n, sampled every degree [m].
  double HorizontalReach(const mjData* d, const std::vector<int>& geoms, const Eigen::Vector3d& p_W) const;

  // The vehicle's collision geoms, in geom id order.
  std::vector<int> VehicleGeoms() const;

 private:
  std::vector<internal::GeomShape> vehicle_;    // the vehicle's collision geoms
  std::vector<internal::GeomShape> obstacles_;  // non-plane collision geoms outside the vehicle
  std::vector<internal::GeomShape> planes_;     // plane geoms outside the vehicle (no FCL geometry)
};

}  // namespace saa::sim
