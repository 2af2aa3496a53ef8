#include "core/saa/decision_guidance.h"

#include <algorithm>
#include <cmath>

namespace saa {
namespace {

// Below this reference speed the clock rate is free to change [m/s]: a rate change of a
// resting reference moves nothing.
constexpr double kRestSpeed_mps = 1e-3;

}  // namespace

DecisionGuidance::DecisionGuidance(guidance::Guidance& planned, bool governable)
    : planned_(planned), governable_(governable) {}

std::optional<Action> DecisionGuidance::Apply(double t, const control::BodyState& s, const Decision& d) {
  std::optional<Action> taken;
  const Manoeuvre& m = d.manoeuvre;
  if (d.action == Action::kContinue) {
    Resume(t, s);
  } else if (m.reference == Manoeuvre::Reference::kFlyable) {
    // A brake is a setpoint too: its stop.
    if (FlyTo(t, s, d.setpoint_W, m.same_setpoint_m, m.limits)) taken = d.action;
  } else if (d.action == Action::kAvoid) {
    if (Avoid(t, s, d.setpoint_W, m.same_setpoint_m)) taken = d.action;
  } else {
    Brake(t, s);
    taken = d.action;
  }
  if (d.speed_cap.enabled && governable_) {
    cap_ = d.speed_cap;
    governed_ = true;
  }
  return taken;
}

control::FlatReference DecisionGuidance::Sample(double t) {
  const double dt = started_ ? t - last_t_ : 0.0;
  started_ = true;
  if (governed_) {
    tau_ += rate_ * dt;
  } else {
    tau_ = t;
  }
  last_t_ = t;
  if (flyable_) {
    last_ = evasive_->Sample(t, yaw_);
    return last_;
  }
  control::FlatReference r = planned_.Sample(tau_);
  if (governed_) {
    const double speed = r.v_W.norm();
    double want = 1;
    if (speed > kRestSpeed_mps) want = std::min(1.0, predict::CapVelocity(r.v_W, cap_.v_max_mps).norm() / speed);
    const double step = speed > kRestSpeed_mps ? cap_.decel_mps2 / speed * dt : 1.0;
    rate_ = std::clamp(want, rate_ - step, rate_ + step);
  }
  const double k = rate_;
  r.v_W *= k;
  r.a_W *= k * k;
  r.j_W *= k * k * k;
  r.s_W *= k * k * k * k;
  r.yaw_rate *= k;
  r.yaw_accel *= k * k;
  last_ = r;
  return r;
}

predict::RefState DecisionGuidance::FlownAt(double t) const {
  const double dt = started_ ? std::max(0.0, t - last_t_) : 0.0;
  predict::RefState s;
  s.p = last_.p_W + last_.v_W * dt + 0.5 * last_.a_W * dt * dt;
  s.v = last_.v_W + last_.a_W * dt;
  s.a = last_.a_W;
  return s;
}

bool DecisionGuidance::FlyTo(double t, const control::BodyState& s, const Eigen::Vector3d& setpoint_W,
                             double tolerance_m, const predict::EvasiveParams& limits) {
  const bool same_limits = evasive_ && evasive_->params() == limits;
  if (flyable_ && same_limits && (evasive_->setpoint_W() - setpoint_W).norm() <= tolerance_m) return false;
  if (flyable_) {
    const predict::RefState now = evasive_->StateAt(t);
    if (!same_limits) evasive_.emplace(limits);
    evasive_->Restart(t, now, setpoint_W);
    return true;
  }
  if (!started_) {  // nothing flown yet: start from the vehicle at rest acceleration
    last_.p_W = s.p_WB;
    last_.v_W = s.v_WB_W;
    last_.a_W.setZero();
  }
  const predict::RefState start = FlownAt(t);
  yaw_ = last_.yaw;
  planned_.Brake(tau_at(t), s);  // suspends the plan; Resume goes back to it from the vehicle's state
  if (!same_limits) evasive_.emplace(limits);
  evasive_->Restart(t, start, setpoint_W);
  flyable_ = true;
  return true;
}

bool DecisionGuidance::Avoid(double t, const control::BodyState& s, const Eigen::Vector3d& setpoint_W,
                             double tolerance_m) {
  flyable_ = false;
  return planned_.Avoid(tau_at(t), s, setpoint_W, tolerance_m);
}

void DecisionGuidance::Brake(double t, const control::BodyState& s) {
  flyable_ = false;
  planned_.Brake(tau_at(t), s);
}

void DecisionGuidance::Resume(double t, const control::BodyState& s) {
  flyable_ = false;
  planned_.Resume(tau_at(t), s);  // a no-op unless the plan is suspended
}

}  // namespace saa
