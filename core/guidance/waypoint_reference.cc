#include "core/guidance/waypoint_reference.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace saa::guidance {
namespace {

// The shortest acceleration (and deceleration) phase of a leg [s]. The attitude loop
// settles in about 0.3 s (LeeGains: 14 rad/s, damping 0.75); a phase much shorter
// than that asks for a tilt the vehicle cannot follow: a 5 cm resume leg planned at
// the acceleration limit alone has Ta = 0.22 s and a snap of 800 m/s^4, and tilts the
// M100 17 deg. Legs longer than max_accel / 8 (0.25 m at 2 m/s^2) are not affected.
constexpr double kMinAccelPhase_s = 0.5;

// Wraps an angle to (-pi, pi].
double WrapAngle(double a) { return std::remainder(a, 2 * M_PI); }

// The acceleration phase of a leg: a = (A/2)(1 - cos wt), w = 2 pi / Ta.
Eigen::Matrix<double, 5, 1> AccelPhase(double A, double Ta, double t) {
  const double w = 2 * M_PI / Ta;
  const double c = std::cos(w * t), s = std::sin(w * t);
  Eigen::Matrix<double, 5, 1> out;
  out << 0.5 * A * (0.5 * t * t + (c - 1) / (w * w)), 0.5 * A * (t - s / w), 0.5 * A * (1 - c),
      0.5 * A * w * s, 0.5 * A * w * w * c;
  return out;
}

}  // namespace

LegProfile PlanLeg(double length, double max_speed, double max_accel) {
  if (!(max_speed > 0) || !(max_accel > 0)) {
    throw std::invalid_argument("PlanLeg: speed and acceleration limits must be positive");
  }
  LegProfile leg;
  leg.length = std::max(length, 0.0);
  if (leg.length == 0) return leg;
  // Peak acceleration A = 2 v / Ta; both phases cover v Ta. A short leg keeps
  // Ta >= kMinAccelPhase_s at a lower speed (v = L / Ta) and acceleration.
  leg.speed = std::min(max_speed, std::sqrt(0.5 * leg.length * max_accel));
  leg.t_accel = 2 * leg.speed / max_accel;
  if (leg.t_accel < kMinAccelPhase_s) {
    leg.t_accel = kMinAccelPhase_s;
    leg.speed = std::min(leg.speed, leg.length / kMinAccelPhase_s);
  }
  leg.duration = 2 * leg.t_accel + (leg.length - leg.speed * leg.t_accel) / leg.speed;
  return leg;
}

Eigen::Matrix<double, 5, 1> SampleLeg(const LegProfile& leg, double t) {
  Eigen::Matrix<double, 5, 1> out = Eigen::Matrix<double, 5, 1>::Zero();
  if (leg.length == 0 || t < 0) return out;
  // At and after the end, at rest: every derivative 0. The profile's snap jumps at its
  // phase boundaries (the acceleration is 1 - cos), so evaluating the last phase at its
  // end would hold a snap of A w^2 / 2 for ever; the flatness feed-forward turns that
  // into a constant angular acceleration of about snap / g (w = 2 pi / Ta: a 4 mm leg
  // at the acceleration limit alone, Ta = 63 ms, flipped the vehicle so).
  if (t >= leg.duration) {
    out(0) = leg.length;
    return out;
  }
  const double A = 2 * leg.speed / leg.t_accel;
  const double t_decel = leg.duration - leg.t_accel;
  if (t <= leg.t_accel) return AccelPhase(A, leg.t_accel, t);
  if (t < t_decel) {
    out << 0.5 * leg.speed * leg.t_accel + leg.speed * (t - leg.t_accel), leg.speed, 0, 0, 0;
    return out;
  }
  // Mirror image of the acceleration phase: s(t) = L - s_acc(T - t).
  const Eigen::Matrix<double, 5, 1> m = AccelPhase(A, leg.t_accel, leg.duration - t);
  out << leg.length - m(0), m(1), -m(2), m(3), -m(4);
  return out;
}

WaypointReference::WaypointReference(const Eigen::Vector3d& p_start_W, double yaw_start,
                                     std::vector<Waypoint> waypoints,
                                     const ReferenceLimits& limits) {
  if (waypoints.empty()) throw std::invalid_argument("WaypointReference: no waypoints");
  points_.push_back({p_start_W, yaw_start});
  points_.insert(points_.end(), waypoints.begin(), waypoints.end());
  double t = 0;
  for (size_t i = 0; i + 1 < points_.size(); ++i) {
    const double dist = (points_[i + 1].p_W - points_[i].p_W).norm();
    const double dyaw = std::abs(WrapAngle(points_[i + 1].yaw - points_[i].yaw));
    // A turn on the spot gets its own profile in radians; otherwise yaw rides along.
    LegProfile leg = dist > 1e-9 ? PlanLeg(dist, limits.cruise_speed_mps, limits.max_accel_mps2)
                                 : PlanLeg(dyaw, limits.max_yaw_rate, limits.max_yaw_rate);
    legs_.push_back(leg);
    t_start_.push_back(t);
    t += leg.duration;
  }
  t_end_ = t;
}

size_t WaypointReference::LegIndex(double t) const {
  size_t i = 0;
  while (i + 1 < legs_.size() && t >= t_start_[i + 1]) ++i;
  return i;
}

control::FlatReference WaypointReference::Sample(double t) const {
  const size_t i = LegIndex(t);
  const Waypoint& a = points_[i];
  const Waypoint& b = points_[i + 1];
  const LegProfile& leg = legs_[i];
  control::FlatReference ref;
  const double dyaw = WrapAngle(b.yaw - a.yaw);
  if (leg.length == 0) {  // nothing to fly: hold
    ref.p_W = b.p_W;
    ref.yaw = b.yaw;
    return ref;
  }
  const Eigen::Matrix<double, 5, 1> s = SampleLeg(leg, t - t_start_[i]);
  const Eigen::Vector3d delta = b.p_W - a.p_W;
  const double dist = delta.norm();
  // Path fraction and its derivatives: sigma = s / L.
  const Eigen::Matrix<double, 5, 1> sigma = s / leg.length;
  if (dist > 1e-9) {
    ref.p_W = a.p_W + sigma(0) * delta;
    ref.v_W = sigma(1) * delta;
    ref.a_W = sigma(2) * delta;
    ref.j_W = sigma(3) * delta;
    ref.s_W = sigma(4) * delta;
  } else {
    ref.p_W = b.p_W;
  }
  ref.yaw = WrapAngle(a.yaw + sigma(0) * dyaw);
  ref.yaw_rate = sigma(1) * dyaw;
  ref.yaw_accel = sigma(2) * dyaw;
  return ref;
}

}  // namespace saa::guidance
