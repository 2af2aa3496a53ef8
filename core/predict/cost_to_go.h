// Cost-to-go around static obstacles, the predictive evasion's objective when static cells
// are near. The SAA paper's avoid search (Godaliyadda, Kwon, Moore, Cheng, "A Sense and
// Avoid Algorithm using Surround Stereo Vision for Drones", eq. 7) ranks candidates by
// their straight-line distance to the waypoint, |V - W_n|. With a trunk between the drone
// and the waypoint that ranking has its minimum on the trunk's bubble, straight ahead: the
// drone steps up to the bubble, stops, is no longer threatened (a static object threatens
// only a drone closing on it), continues, is threatened again a few centimetres on, and
// never goes around. Here a candidate costs the length of the shortest path from it to the
// waypoint that keeps the clearance from every static cell: a navigation function on a
// grid (Latombe, "Robot Motion Planning", ch. 7: a wavefront from the goal over the free
// cells), computed by Dijkstra's algorithm.
//  - Nodes: a world-aligned lattice of spacing h around the drone, over the ROI's half
//    extents (static cells exist only inside the ROI), 26-connected (edges h, h sqrt 2,
//    h sqrt 3). A node is blocked nearer than the clearance to a static cell centre, or
//    below the floor (the minimum altitude: the ground is dropped from the grid).
//  - Seeds: with the waypoint inside the lattice, the free nodes next to it at their
//    distance to it; else every free node on the lattice's faces at its straight-line
//    distance to the waypoint (outside the ROI nothing is known to be in the way).
//  - A point's cost: its straight-line distance to the waypoint when that segment keeps
//    the clearance from every static cell (exact where the way is open, so an unobstructed
//    choice is the paper's); else the least D(n) + |x - n| over the free reached nodes n
//    of the 3x3x3 block around it; none: unreachable (|x - W| plus a penalty larger than
//    any path in the lattice, so reachable candidates always rank first).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace saa::predict {

struct CostToGoParams {
  double cell_m = 0.5;  // h: D_grid, the paper's ROI cells
  // The lattice's half extents around the drone [m]: the ROI's (+-6 m x +-6 m x +-3 m).
  Eigen::Vector3d half_extent_m = Eigen::Vector3d(6, 6, 3);
  // Nodes and segments nearer than this to a static cell centre are blocked [m]: the
  // bubble s plus the static cells' pad (1.5 + 0.25), the clearance the evasion needs.
  double clearance_m = 1.75;
  // Nodes below this height are blocked [m] (the floor of the candidates; -inf: none).
  double floor_z_W = -std::numeric_limits<double>::infinity();
};

class CostToGo {
 public:
  // The lattice around centre_W toward goal_W. Throws std::invalid_argument for a
  // non-positive cell or extent, or a negative clearance.
  CostToGo(const Eigen::Vector3d& centre_W, const Eigen::Vector3d& goal_W,
           std::span<const Eigen::Vector3d> static_cells_W, const CostToGoParams& params = {});
  // An empty lattice, for Build.
  CostToGo() = default;
  // Remakes the lattice as the constructor does, in this object's storage: no allocation
  // once it has met the lattice's size and the cell count.
  void Build(const Eigen::Vector3d& centre_W, const Eigen::Vector3d& goal_W,
             std::span<const Eigen::Vector3d> static_cells_W, const CostToGoParams& params = {});

  // The cost of x_W [m] (see above); always finite.
  double At(const Eigen::Vector3d& x_W) const;
  // x_W's straight segment to the goal keeps the clearance from every static cell.
  bool LineOfSight(const Eigen::Vector3d& x_W) const;
  // Geodesic D of node ijk [m] (+inf: blocked or not reached).
  double Node(const Eigen::Vector3i& ijk) const;
  bool Blocked(const Eigen::Vector3i& ijk) const;
  const Eigen::Vector3i& dims() const { return dims_; }
  Eigen::Vector3d NodePosition(const Eigen::Vector3i& ijk) const {
    return origin_ + params_.cell_m * ijk.cast<double>();
  }
  // Added to an unreachable point's straight-line distance [m].
  double unreachable_penalty_m() const { return penalty_m_; }

 private:
  int Index(const Eigen::Vector3i& ijk) const { return (ijk.z() * dims_.y() + ijk.y()) * dims_.x() + ijk.x(); }
  bool Inside(const Eigen::Vector3i& ijk) const {
    return (ijk.array() >= 0).all() && (ijk.array() < dims_.array()).all();
  }
  // Build's stages, in order.
  void BlockNodes();  // below the floor, or within the clearance of a static cell centre
  // Seeds: the free nodes next to a goal inside the lattice, else the faces it lies beyond.
  void SeedAroundGoal();
  void SeedExitFaces();
  void Seed(const Eigen::Vector3i& ijk);  // a free node at its distance to the goal
  // open_ works as std::priority_queue with std::greater, in storage kept.
  void Push(double d, int id);
  void Propagate();  // Dijkstra over the 26 neighbours

  CostToGoParams params_;
  Eigen::Vector3d goal_W_ = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> cells_W_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();  // node (0, 0, 0) [m]
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  std::vector<char> blocked_;
  std::vector<double> dist_;
  std::vector<std::pair<double, int>> open_;  // Dijkstra's heap: (distance, node), least on top
  double penalty_m_ = 0;
};

}  // namespace saa::predict
