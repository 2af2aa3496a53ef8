// The predictive SAA's hold on a guidance (core/predict/predictive_saa.h): wraps the
// mission or the explorer and flies
//  - an evasive setpoint on a reference the vehicle can fly (predict::EvasiveReference:
//    acceleration, tilt and jerk limited), restarted from the reference being flown, so
//    position, velocity and acceleration stay continuous when a decision takes effect;
//  - while continuing, the wrapped reference slowed by the speed governor
//    (predict::GovernVelocity, PX4 Collision Prevention's rule): the wrapped guidance runs
//    on its own clock tau, whose rate tau' in [0, 1] follows the governed share of the
//    reference speed, changed no faster than the braking deceleration allows
//    (|v_ref| |tau''| <= a_brake). A time scaling keeps the path and only slows along it:
//    v = v_ref tau', a = a_ref tau'^2 + v_ref tau'' (the tau'' term is left out of the
//    feed-forward, as are its higher derivatives: the position loop absorbs them).
// Without governing (the explorer replans on the runner's clock, which a scaled clock
// would desynchronise), tau = t.
#pragma once

#include "core/guidance/guidance.h"
#include "core/predict/evasive_reference.h"
#include "core/predict/governor.h"

namespace saa::guidance {

class PredictiveGuidance : public Guidance {
 public:
  // inner must outlive this. govern: slow the continued reference by Govern's limits.
  PredictiveGuidance(Guidance& inner, const predict::EvasiveParams& evasive,
                     const predict::GovernorParams& governor, bool govern);

  control::FlatReference Sample(double t) override;
  Eigen::Vector3d Target(double t) const override { return inner_.Target(tau_at(t)); }
  // Fly to setpoint_W on the flyable reference from the reference state now; false,
  // changing nothing, when already flying to within tolerance_m of it.
  bool Avoid(double t, const control::BodyState& s, const Eigen::Vector3d& setpoint_W, double tolerance_m) override;
  // The same toward the reference's present position.
  void Brake(double t, const control::BodyState& s) override;
  // Back to the wrapped guidance (which resumes from the vehicle's state) if evading.
  void Resume(double t, const control::BodyState& s) override;
  std::optional<Eigen::Vector3d> Goal(double t) const override { return inner_.Goal(tau_at(t)); }

  // The free distance per direction (predict::CubeDirections order, W-aligned) [m] that
  // limits the speed from now on (before the first call: no limit).
  void Govern(const predict::DirectionArray& d_free_m);

  bool evading() const { return evading_; }
  // The reference flown at the last Sample's time (p, v, a in W).
  predict::RefState flown() const;
  double clock_rate() const { return rate_; }  // tau' [1]

 private:
  double tau_at(double t) const { return started_ ? tau_ + rate_ * (t - last_t_) : t; }
  predict::RefState FlownAt(double t) const;  // the last sample carried forward to t

  Guidance& inner_;
  predict::EvasiveReference evasive_;
  predict::GovernorParams governor_;
  bool govern_;
  bool governed_ = false;            // Govern has been called
  predict::DirectionArray d_free_{};  // [m]
  bool evading_ = false;
  double yaw_ = 0;                   // heading held while evading [rad]
  bool started_ = false;
  double tau_ = 0, rate_ = 1;        // the wrapped clock at last_t_ [s], and its rate
  double last_t_ = 0;                // time of the last Sample [s]
  control::FlatReference last_;      // the last reference returned
};

}  // namespace saa::guidance
