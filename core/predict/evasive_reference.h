// A reference the vehicle can fly, for the predictive SAA's evasive setpoints. The
// paper's avoid command (Godaliyadda, Kwon, Moore, Cheng, "A Sense and Avoid Algorithm
// using Surround Stereo Vision for Drones", eqs. 7-8) is a position V^_{n+1}; stepping
// the controller's reference onto it asks the geometric controller (Lee, Leok,
// McClamroch, "Geometric tracking control of a quadrotor UAV on SE(3)", CDC 2010, eq. 15,
// whose thrust direction follows -k_x e_x - k_v e_v + m g e3 + m x''_d) for a tilt no
// rotor can give. Instead the reference converges on the setpoint through a third-order
// cascade, stepped at a fixed h with piecewise-constant jerk (so p, v, a are continuous):
//   v_cmd = e^ min(k_p |e|, sqrt(2 a_dec |e|), v_max),   e = V - p,
//           (a_dec = brake_fraction min(a_max, a_down / e^_z) when e points up)
//   a_cmd = cone(sat_{a_max}(k_v (v_cmd - v))),           |a_cmd| <= a_max,
//   j     = sat_{j_max}(k_a (a_cmd - a)),                 |j| <= j_max,
// with a_max = c g tan(theta_max) (c < 1 keeps thrust for the attitude loop), and cone()
// scaling a into |a_xy| <= (g + a_z) a_max / g, so the thrust direction g e3 + a tilts no
// more than a level a_max would (a braked climb has less thrust to tilt with), and a_z
// raised to at least -a_down (thrust stays at least g - a_down). Because
// k_a h <= 1 and the saturations only shorten j, a + j h lies between a and a_cmd, so
// both convex bounds hold at every instant once they hold at the start. Near the setpoint the
// loop is linear, s^3 + k_a s^2 + k_a k_v s + k_a k_v k_p, with the gains placed on three
// real poles (no zeros, so its step response does not overshoot). The square-root
// braking curve is the time-optimal one for a deceleration a_dec < a_max.
// A restart from the current reference state (not the measured one) keeps p, v and a
// continuous, so the controller never sees a step.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/control/lee_controller.h"

namespace saa::predict {

struct EvasiveParams {
  double max_tilt_deg = 45.0;  // theta_max: the controller's tilt limit
  double accel_fraction =
      0.8;  // c: a_max = 0.8 g tan 45 = 7.8 m/s^2, a fifth left for attitude control
  double max_jerk_mps3 = 30.0;  // j_max: tilt rate ~ j / g = 3 rad/s, well inside the attitude loop
  double max_speed_mps = 5.0;   // v_max: a 3 m dodge at 5 m/s is about 0.6 s of cruise
  // a_dec = 0.35 a_max: the jerk ramp and loop lag need the rest; at 0.5 a 3 m move
  // from rest overshoots by 0.13 m, at 0.35 no move up to 3 m overshoots.
  double brake_fraction = 0.35;
  // a_down: the largest downward acceleration [m/s^2], as PX4's position controller
  // bounds it (MPC_ACC_DOWN_MAX, 3 m/s^2 by default). The cone alone lets a reach -a_max
  // down, leaving 0.2 g of thrust: the rotors then sit at their lower limit, the attitude
  // loop has no differential thrust left, and a dodge downward rolled the vehicle to 59 deg
  // in the throw campaign. 3 m/s^2 keeps 0.7 g. An upward move brakes downward, so its
  // braking curve takes brake_fraction of a_down (of a_down / e_z along a slanted e).
  double max_descent_accel_mps2 = 3.0;
  // Real poles of the linear tail [rad/s]: the slowest sets the final approach (1/3 s
  // time constant; 90 % of a 1.5 m side-step in 1.1 s, near the 1.0 s a 30 m/s^3 jerk
  // allows); faster inner poles (9, 18) overshoot 0.2 m under the jerk limit.
  double pole1 = 3.0, pole2 = 6.0, pole3 = 12.0;
  double step_s = 0.01;  // h: k_a h = 0.21 < 1; a 2 s rollout is 200 steps

  bool operator==(const EvasiveParams&) const = default;
};

// Position, velocity and acceleration of the reference, W [m, m/s, m/s^2].
struct RefState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
};

// a_max = c g tan(theta_max) [m/s^2].
double MaxAcceleration(const EvasiveParams& params);

// The jerk of one step from s toward setpoint [m/s^3], and the state after h with it.
Eigen::Vector3d StepJerk(const RefState& s, const Eigen::Vector3d& setpoint_W,
                         const EvasiveParams& params);
RefState Advance(const RefState& s, const Eigen::Vector3d& jerk, double dt_s);

// Positions of the reference at t0 + k sample_s, k = 0 .. floor(horizon / sample_s), from
// s0 toward setpoint_W (sample_s a whole number of steps; throws std::invalid_argument
// otherwise). The same steps as EvasiveReference, so this is the path it will fly.
std::vector<Eigen::Vector3d> Rollout(const RefState& s0, const Eigen::Vector3d& setpoint_W,
                                     double horizon_s, double sample_s,
                                     const EvasiveParams& params = {});
// The same into path (cleared, storage kept).
void Rollout(const RefState& s0, const Eigen::Vector3d& setpoint_W, double horizon_s, double sample_s,
             const EvasiveParams& params, std::vector<Eigen::Vector3d>& path);

class EvasiveReference {
 public:
  // Throws std::invalid_argument for bad params (non-positive limits, k_a h > 1, ...).
  explicit EvasiveReference(const EvasiveParams& params = {});

  // Start at time t0_s from state s0 toward setpoint_W. To replan, pass StateAt(t).
  void Restart(double t0_s, const RefState& s0, const Eigen::Vector3d& setpoint_W);
  // The state at t_s >= t0 (earlier: the start state). Forward queries are incremental.
  RefState StateAt(double t_s);
  // The same with its jerk, as the controller's flat reference (snap 0, yaw given).
  control::FlatReference Sample(double t_s, double yaw_rad = 0);

  const Eigen::Vector3d& setpoint_W() const { return setpoint_W_; }
  double t0_s() const { return t0_s_; }
  const EvasiveParams& params() const { return params_; }

 private:
  void StepTo(long step);

  EvasiveParams params_;
  double t0_s_ = 0;
  RefState s0_;
  Eigen::Vector3d setpoint_W_ = Eigen::Vector3d::Zero();
  long step_ = 0;                                // steps integrated so far
  RefState s_;                                   // state at t0 + step_ h
  Eigen::Vector3d j_ = Eigen::Vector3d::Zero();  // jerk of step step_
};

}  // namespace saa::predict
