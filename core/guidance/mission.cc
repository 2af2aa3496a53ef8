#include "core/guidance/mission.h"

namespace saa::guidance {

MissionGuidance::MissionGuidance(const Eigen::Vector3d& p_start_W, double yaw_start,
                                 std::vector<Waypoint> waypoints, const ReferenceLimits& cruise,
                                 const ReferenceLimits& evasive)
    : waypoints_(std::move(waypoints)),
      cruise_(cruise),
      evasive_limits_(evasive),
      active_(p_start_W, yaw_start, waypoints_, cruise) {}

control::FlatReference MissionGuidance::Sample(double t) const { return active_.Sample(t - t0_); }

const Waypoint& MissionGuidance::target(double t) const {
  if (evasive_) return waypoints_[suspended_target_];
  return waypoints_[first_ + active_.LegIndex(t - t0_)];
}

bool MissionGuidance::on_final_leg(double t) const {
  return !evasive_ && &target(t) == &waypoints_.back();
}

bool MissionGuidance::Avoid(double t, const Eigen::Vector3d& p_W, double yaw,
                            const Eigen::Vector3d& setpoint_W, double tolerance_m) {
  if (evasive_ && (active_.goal().p_W - setpoint_W).norm() <= tolerance_m) return false;
  if (!evasive_) suspended_target_ = first_ + active_.LegIndex(t - t0_);
  active_ = WaypointReference(p_W, yaw, {Waypoint{setpoint_W, yaw}}, evasive_limits_);
  t0_ = t;
  evasive_ = true;
  return true;
}

void MissionGuidance::Brake(double t, const Eigen::Vector3d& p_W, double yaw) {
  if (!evasive_) suspended_target_ = first_ + active_.LegIndex(t - t0_);
  active_ = WaypointReference(p_W, yaw, {Waypoint{p_W, yaw}}, evasive_limits_);
  t0_ = t;
  evasive_ = true;
}

bool MissionGuidance::Resume(double t, const Eigen::Vector3d& p_W, double yaw) {
  if (!evasive_) return false;
  first_ = suspended_target_;
  std::vector<Waypoint> rest(waypoints_.begin() + static_cast<long>(first_), waypoints_.end());
  active_ = WaypointReference(p_W, yaw, rest, cruise_);
  t0_ = t;
  evasive_ = false;
  return true;
}

}  // namespace saa::guidance
