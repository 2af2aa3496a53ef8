// Mission guidance with the SAA in the loop: flies the waypoints, and when the SAA
// issues an avoid setpoint (seed 000 Algorithm 1, steps 13/17) flies there on an
// evasive reference that may use the vehicle's full acceleration; "brake" holds
// position; when threats clear, resumes toward the waypoint it was heading for.
#pragma once

#include <vector>

#include "core/guidance/waypoint_reference.h"

namespace saa::guidance {

class MissionGuidance {
 public:
  MissionGuidance(const Eigen::Vector3d& p_start_W, double yaw_start, std::vector<Waypoint> waypoints,
                  const ReferenceLimits& cruise, const ReferenceLimits& evasive);

  control::FlatReference Sample(double t) const;

  // Fly to setpoint_W now, from p_W (heading kept). Returns false, changing nothing,
  // when already flying evasively to within tolerance_m of the same setpoint.
  bool Avoid(double t, const Eigen::Vector3d& p_W, double yaw, const Eigen::Vector3d& setpoint_W,
             double tolerance_m);
  void Brake(double t, const Eigen::Vector3d& p_W, double yaw);  // hold p_W
  // Back to the mission from p_W if evasive; returns whether it was.
  bool Resume(double t, const Eigen::Vector3d& p_W, double yaw);

  bool evasive() const { return evasive_; }
  // The mission waypoint currently headed for (W_n for the SAA).
  const Waypoint& target(double t) const;
  const Waypoint& goal() const { return waypoints_.back(); }
  // Whether the last waypoint is the current target and the mission is not suspended.
  bool on_final_leg(double t) const;

 private:
  std::vector<Waypoint> waypoints_;
  ReferenceLimits cruise_, evasive_limits_;
  WaypointReference active_;   // the reference being flown
  double t0_ = 0;              // when active_ started [s]
  size_t first_ = 0;           // mission index of active_'s first waypoint
  bool evasive_ = false;       // active_ is an avoid or brake reference
  size_t suspended_target_ = 0;  // mission target when the evasive manoeuvre began
};

}  // namespace saa::guidance
