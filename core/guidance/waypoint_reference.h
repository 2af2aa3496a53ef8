// Waypoint guidance: a smooth reference through a list of waypoints, flown in
// straight legs that start and stop at rest, with cruise-speed and acceleration
// limits. Each leg's path parameter s(t) accelerates with a(t) = A sin^2(pi t/Ta),
// so acceleration and jerk are continuous and the reference carries position
// through snap, as the Lee controller's flatness feed-forward needs
// (Lee, Leok, McClamroch, CDC 2010).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/control/lee_controller.h"

namespace saa::guidance {

struct Waypoint {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // target position, world [m]
  double yaw = 0;                                 // heading on arrival [rad]
};

struct ReferenceLimits {
  double cruise_speed_mps = 2.0;  // leg top speed [m/s]; Godaliyadda et al., "A Sense and Avoid Algorithm using Surround Stereo Vision for Drones" flew at walking pace
  double max_accel_mps2 = 2.0;    // peak acceleration [m/s^2]; about 0.2 g keeps tilt near 12 deg
  double max_yaw_rate = 1.0;      // [rad/s] for turns on the spot
};

// The rest-to-rest profile of one leg of length L: s(t) and its derivatives.
struct LegProfile {
  double length = 0;     // L [m] (or [rad] for a yaw-only leg)
  double speed = 0;      // top speed reached [m/s]
  double t_accel = 0;    // Ta [s], the acceleration (and deceleration) phase
  double duration = 0;   // 2 Ta + cruise time [s]
};
// The fastest leg within the limits whose acceleration phase lasts at least 0.5 s
// (shorter ones the attitude loop cannot follow; only legs under max_accel / 8 [m] slow).
LegProfile PlanLeg(double length, double max_speed, double max_accel);
// s, ds/dt, ..., d4s/dt4 at time t: at rest at 0 before the leg and at L from its end on.
Eigen::Matrix<double, 5, 1> SampleLeg(const LegProfile& leg, double t);

class WaypointReference {
 public:
  // Legs run start -> waypoints[0] -> waypoints[1] ...; yaw turns along each leg
  // (the shortest way) in step with its path parameter.
  WaypointReference(const Eigen::Vector3d& p_start_W, double yaw_start,
                    std::vector<Waypoint> waypoints, const ReferenceLimits& limits);
  control::FlatReference Sample(double t) const;
  double duration() const { return t_end_; }  // time the last waypoint is reached [s]
  double final_leg_start() const { return t_start_.back(); }  // [s]
  // The leg flown at time t: 0 while heading for waypoints[0], and so on.
  size_t LegIndex(double t) const;
  const Waypoint& goal() const { return points_.back(); }

 private:
  std::vector<Waypoint> points_;   // start, then the waypoints
  std::vector<LegProfile> legs_;   // legs_[i] joins points_[i] and points_[i+1]
  std::vector<double> t_start_;    // start time of each leg [s]
  double t_end_ = 0;
};

}  // namespace saa::guidance
