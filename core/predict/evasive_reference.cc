// Jerk-limited, acceleration-bounded evasive reference (see evasive_reference.h).
#include "core/predict/evasive_reference.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace saa::predict {
namespace {

struct Gains {
  double kp, kv, ka;
};

Gains GainsOf(const EvasiveParams& p) {
  // (s + w1)(s + w2)(s + w3) = s^3 + k_a s^2 + k_a k_v s + k_a k_v k_p.
  const double ka = p.pole1 + p.pole2 + p.pole3;
  const double kv = (p.pole1 * p.pole2 + p.pole1 * p.pole3 + p.pole2 * p.pole3) / ka;
  const double kp = p.pole1 * p.pole2 * p.pole3 / (ka * kv);
  return {kp, kv, ka};
}

void Check(const EvasiveParams& p) {
  if (!(p.max_tilt_deg > 0 && p.max_tilt_deg < 90 && p.accel_fraction > 0 && p.max_jerk_mps3 > 0 &&
        p.max_speed_mps > 0 && p.brake_fraction > 0 && p.brake_fraction <= 1 &&
        p.max_descent_accel_mps2 > 0 && p.max_descent_accel_mps2 < control::kGravity && p.pole1 > 0 &&
        p.pole2 > 0 && p.pole3 > 0 && p.step_s > 0)) {
    throw std::invalid_argument(
        "EvasiveParams: limits, poles and step must be positive, 0 < theta < 90, a_down < g");
  }
  if (GainsOf(p).ka * p.step_s > 1)
    throw std::invalid_argument("EvasiveParams: k_a h must be <= 1");
}

Eigen::Vector3d Saturate(const Eigen::Vector3d& x, double limit) {
  const double n = x.norm();
  return n > limit ? Eigen::Vector3d(x * (limit / n)) : x;
}

// Scales a into the cone of thrust directions tilted at most atan(tan_lim) from the
// vertical, |a_xy| <= (g + a_z) tan_lim: a deceleration of a climb takes thrust away and
// would tilt the vehicle past theta_max at the same |a|. The cone is convex and holds 0.
Eigen::Vector3d LimitTilt(const Eigen::Vector3d& a, double tan_lim) {
  const double d = a.head<2>().norm() - a.z() * tan_lim, cap = control::kGravity * tan_lim;
  return d > cap ? Eigen::Vector3d(a * (cap / d)) : a;
}

}  // namespace

double MaxAcceleration(const EvasiveParams& p) {
  return p.accel_fraction * control::kGravity * std::tan(p.max_tilt_deg * M_PI / 180.0);
}

Eigen::Vector3d StepJerk(const RefState& s, const Eigen::Vector3d& g, const EvasiveParams& p) {
  const Gains k = GainsOf(p);
  const double a_max = MaxAcceleration(p);
  const Eigen::Vector3d e = g - s.p;
  const double en = e.norm();
  Eigen::Vector3d v_cmd = Eigen::Vector3d::Zero();
  if (en > 0) {
    // Braking toward the setpoint accelerates along -e: upward moves brake downward, with
    // at most a_down (-e_z a <= a_down), so their curve uses that share of it instead.
    const double up = e.z() / en;
    const double a_avail = up > 0 ? std::min(a_max, p.max_descent_accel_mps2 / up) : a_max;
    const double speed =
        std::min({k.kp * en, std::sqrt(2 * p.brake_fraction * a_avail * en), p.max_speed_mps});
    v_cmd = e * (speed / en);
  }
  Eigen::Vector3d a_cmd = LimitTilt(Saturate(k.kv * (v_cmd - s.v), a_max), a_max / control::kGravity);
  // Raising a_z shrinks |a| and widens the cone, so a_cmd stays inside both bounds.
  a_cmd.z() = std::max(a_cmd.z(), -p.max_descent_accel_mps2);
  return Saturate(k.ka * (a_cmd - s.a), p.max_jerk_mps3);
}

RefState Advance(const RefState& s, const Eigen::Vector3d& j, double h) {
  RefState n;
  n.p = s.p + h * s.v + (h * h / 2) * s.a + (h * h * h / 6) * j;
  n.v = s.v + h * s.a + (h * h / 2) * j;
  n.a = s.a + h * j;
  return n;
}

std::vector<Eigen::Vector3d> Rollout(const RefState& s0, const Eigen::Vector3d& g, double horizon_s,
                                     double sample_s, const EvasiveParams& p) {
  std::vector<Eigen::Vector3d> out;
  Rollout(s0, g, horizon_s, sample_s, p, out);
  return out;
}

void Rollout(const RefState& s0, const Eigen::Vector3d& g, double horizon_s, double sample_s,
             const EvasiveParams& p, std::vector<Eigen::Vector3d>& out) {
  Check(p);
  const double ratio = sample_s / p.step_s;
  const long every = std::lround(ratio);
  if (every < 1 || std::abs(ratio - every) > 1e-9 * ratio) {
    throw std::invalid_argument("Rollout: sample_s must be a whole number of steps");
  }
  const long samples = static_cast<long>(std::floor(horizon_s / sample_s + 1e-9));
  out.clear();
  out.reserve(samples + 1);
  RefState s = s0;
  out.push_back(s.p);
  for (long k = 1; k <= samples; ++k) {
    for (long i = 0; i < every; ++i) s = Advance(s, StepJerk(s, g, p), p.step_s);
    out.push_back(s.p);
  }
}

EvasiveReference::EvasiveReference(const EvasiveParams& params) : params_(params) {
  Check(params_);
}

void EvasiveReference::Restart(double t0_s, const RefState& s0, const Eigen::Vector3d& setpoint_W) {
  t0_s_ = t0_s;
  s0_ = s0;
  setpoint_W_ = setpoint_W;
  step_ = 0;
  s_ = s0;
  j_ = StepJerk(s_, setpoint_W_, params_);
}

void EvasiveReference::StepTo(long step) {
  if (step < step_) {
    step_ = 0;
    s_ = s0_;
    j_ = StepJerk(s_, setpoint_W_, params_);
  }
  while (step_ < step) {
    s_ = Advance(s_, j_, params_.step_s);
    ++step_;
    j_ = StepJerk(s_, setpoint_W_, params_);
  }
}

RefState EvasiveReference::StateAt(double t_s) {
  const double tau = std::max(0.0, t_s - t0_s_);
  const long step = static_cast<long>(std::floor(tau / params_.step_s));
  StepTo(step);
  return Advance(s_, j_, tau - step * params_.step_s);
}

control::FlatReference EvasiveReference::Sample(double t_s, double yaw_rad) {
  const RefState s = StateAt(t_s);
  control::FlatReference r;
  r.p_W = s.p;
  r.v_W = s.v;
  r.a_W = s.a;
  r.j_W = j_;
  r.yaw = yaw_rad;
  return r;
}

}  // namespace saa::predict
