// The guidance that flies an SAA's decisions (core/saa/algorithm.h) over a planned
// guidance (the waypoint mission or the explorer). It is handed each decision when
// it takes effect (after the latency); it neither owns nor feeds the algorithm.
//  - Manoeuvre kDamped: the planned guidance's own Avoid, Brake and Resume (the mission's
//    critically damped evasive reference, core/guidance/mission.h).
//  - Manoeuvre kFlyable: the setpoint is flown on a reference the vehicle can fly
//    (predict::EvasiveReference: acceleration, tilt and jerk limited), restarted from the
//    reference being flown, so position, velocity and acceleration stay continuous.
//  - A speed cap, while continuing, slows the planned reference (PX4 Collision
//    Prevention's rule): the planned guidance runs on its own clock tau, whose rate tau'
//    in [0, 1] follows the capped share of the reference speed, changed no faster than
//    the cap's deceleration allows (|v_ref| |tau''| <= a). A time scaling keeps the path
//    and only slows along it: v = v_ref tau', a = a_ref tau'^2 + v_ref tau'' (the tau''
//    term is left out of the feed-forward, as are its higher derivatives: the position
//    loop absorbs them). Until a cap arrives, and when governing is off (the explorer
//    replans on the loop's clock, which a scaled clock would desynchronise), tau = t.
#pragma once

#include <optional>

#include "core/guidance/guidance.h"
#include "core/predict/evasive_reference.h"
#include "core/saa/algorithm.h"

namespace saa {

class DecisionGuidance : public guidance::Guidance {
 public:
  // planned must outlive this. governable: whether speed caps slow the planned reference.
  DecisionGuidance(guidance::Guidance& planned, bool governable);

  // Applies a decision taking effect at t (s: the vehicle's state as the loop knows it).
  // Returns the action when it changed the reference (a command that took effect: an
  // avoid setpoint not within same_setpoint_m of the one flown, or a brake), else nothing.
  std::optional<Action> Apply(double t, const control::BodyState& s, const Decision& d);

  control::FlatReference Sample(double t) override;
  Eigen::Vector3d Target(double t) const override { return planned_.Target(tau_at(t)); }
  bool Avoid(double t, const control::BodyState& s, const Eigen::Vector3d& setpoint_W, double tolerance_m) override;
  void Brake(double t, const control::BodyState& s) override;
  void Resume(double t, const control::BodyState& s) override;
  std::optional<Eigen::Vector3d> Goal(double t) const override { return planned_.Goal(tau_at(t)); }

  bool evading() const { return flyable_; }
  // The reference flown at the last Sample's time (p, v, a in W).
  predict::RefState flown() const { return FlownAt(last_t_); }
  double clock_rate() const { return rate_; }  // tau' [1]

 private:
  double tau_at(double t) const { return governed_ ? tau_ + rate_ * (t - last_t_) : t; }
  predict::RefState FlownAt(double t) const;  // the last sample carried forward to t
  // The flyable reference to setpoint_W; false, changing nothing, when already flying to
  // within tolerance_m of it.
  bool FlyTo(double t, const control::BodyState& s, const Eigen::Vector3d& setpoint_W, double tolerance_m,
             const predict::EvasiveParams& limits);

  guidance::Guidance& planned_;
  bool governable_;
  std::optional<predict::EvasiveReference> evasive_;  // the flyable reference, once used
  bool flyable_ = false;             // flying the flyable reference now
  double yaw_ = 0;                   // heading held while on it [rad]
  bool governed_ = false;            // a speed cap has arrived
  SpeedCap cap_;
  bool started_ = false;
  double tau_ = 0, rate_ = 1;        // the planned clock at last_t_ [s], and its rate
  double last_t_ = 0;                // time of the last Sample [s]
  control::FlatReference last_;      // the last reference returned
};

}  // namespace saa
