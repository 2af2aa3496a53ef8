#include "core/guidance/predictive_guidance.h"

#include <algorithm>
#include <cmath>

namespace saa::guidance {
namespace {

// Below this reference speed the clock rate is free to change [m/s]: a rate change of a
// resting reference moves nothing.
constexpr double kRestSpeed_mps = 1e-3;

}  // namespace

PredictiveGuidance::PredictiveGuidance(Guidance& inner, const predict::EvasiveParams& evasive,
                                       const predict::GovernorParams& governor, bool govern)
    : inner_(inner), evasive_(evasive), governor_(governor), govern_(govern) {}

control::FlatReference PredictiveGuidance::Sample(double t) {
  if (!started_) {
    started_ = true;
    tau_ = last_t_ = t;
  }
  tau_ += rate_ * (t - last_t_);
  const double dt = t - last_t_;
  last_t_ = t;
  if (evading_) {
    last_ = evasive_.Sample(t, yaw_);
    return last_;
  }
  control::FlatReference r = inner_.Sample(tau_);
  if (govern_ && governed_) {
    const double speed = r.v_W.norm();
    double want = 1;
    if (speed > kRestSpeed_mps) {
      want = std::min(1.0, predict::GovernVelocity(r.v_W, d_free_, governor_).norm() / speed);
    }
    const double step = speed > kRestSpeed_mps ? governor_.brake_accel_mps2 / speed * dt : 1.0;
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

predict::RefState PredictiveGuidance::FlownAt(double t) const {
  const double dt = started_ ? std::max(0.0, t - last_t_) : 0.0;
  predict::RefState s;
  s.p = last_.p_W + last_.v_W * dt + 0.5 * last_.a_W * dt * dt;
  s.v = last_.v_W + last_.a_W * dt;
  s.a = last_.a_W;
  return s;
}

predict::RefState PredictiveGuidance::flown() const { return FlownAt(last_t_); }

bool PredictiveGuidance::Avoid(double t, const control::BodyState& s, const Eigen::Vector3d& setpoint_W,
                               double tolerance_m) {
  if (evading_ && (evasive_.setpoint_W() - setpoint_W).norm() <= tolerance_m) return false;
  if (evading_) {
    evasive_.Restart(t, evasive_.StateAt(t), setpoint_W);
    return true;
  }
  if (!started_) {  // nothing flown yet: start from the vehicle at rest acceleration
    last_.p_W = s.p_WB;
    last_.v_W = s.v_WB_W;
    last_.a_W.setZero();
  }
  const predict::RefState start = FlownAt(t);
  yaw_ = last_.yaw;
  inner_.Brake(tau_at(t), s);  // suspends the plan; Resume goes back to it from the vehicle's state
  evasive_.Restart(t, start, setpoint_W);
  evading_ = true;
  return true;
}

void PredictiveGuidance::Brake(double t, const control::BodyState& s) {
  const Eigen::Vector3d here = evading_ ? evasive_.StateAt(t).p : FlownAt(t).p;
  Avoid(t, s, here, 0);
}

void PredictiveGuidance::Resume(double t, const control::BodyState& s) {
  if (!evading_) return;
  evading_ = false;
  inner_.Resume(tau_at(t), s);
}

void PredictiveGuidance::Govern(const predict::DirectionArray& d_free_m) {
  d_free_ = d_free_m;
  governed_ = true;
}

}  // namespace saa::guidance
