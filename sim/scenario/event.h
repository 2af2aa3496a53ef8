// A scripted event as a scenario declares it (`events:`): at time t, launch a free
// body with a velocity and spin, or teleport a body (free or mocap) to a pose.
// sim/world/events.h binds events to a compiled model and applies them.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

namespace saa::sim {

struct Event {
  enum class Kind { kLaunch, kTeleport };
  Kind kind = Kind::kLaunch;
  double t = 0;                              // when [s]
  std::string body;                          // the body acted on
  std::optional<Eigen::Vector3d> p_W;        // new position [m] (teleport; optional for launch)
  std::optional<double> yaw;                 // new heading [rad]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // launch velocity, world [m/s]
  Eigen::Vector3d w_W = Eigen::Vector3d::Zero();  // launch spin, world [rad/s]
  double lift_s = 0;  // launch: the body's weight is cancelled this long [s] (0: ballistic)
};

}  // namespace saa::sim
