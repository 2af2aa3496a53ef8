// Closed-loop checks of core/control (Lee, Leok, McClamroch, CDC 2010 controller plus the
// priority mixer) on a rigid-body quadrotor of this test's own: 1 kHz RK4 physics, 500 Hz
// control, first-order rotor lag of 30 ms. It checks that the default
// normalised gains fly a 0.5 kg and a 2.4 kg vehicle, and that the mixer's roll/pitch-first
// rule lets a nearly inverted vehicle right itself (the paper allowed negative thrust;
// we do not).
#include <algorithm>
#include <cmath>
#include <functional>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "core/control/lee_controller.h"
#include "core/control/mixer.h"
#include "core/guidance/waypoint_reference.h"

namespace saa::control {
namespace {

const Eigen::Vector3d kE3 = Eigen::Vector3d::UnitZ();

struct Vehicle {
  RigidBodyParams body;
  std::array<Rotor, 4> rotors;
};

// An X quad: arm arm_m, thrust-to-weight 2 (f_max = m g / 2 per rotor), alternating spin.
Vehicle XQuad(double mass_kg, const Eigen::Vector3d& J_diag, double arm_m, double yaw_coeff_m) {
  Vehicle v;
  v.body.mass_kg = mass_kg;
  v.body.J_B = J_diag.asDiagonal();
  for (int i = 0; i < 4; ++i) {
    const double angle = M_PI / 4 + i * M_PI / 2;
    v.rotors[i].p_BR = {arm_m * std::cos(angle), arm_m * std::sin(angle), 0.0};
    v.rotors[i].yaw_coeff_m = (i % 2 == 0 ? 1.0 : -1.0) * yaw_coeff_m;
    v.rotors[i].f_max_N = 0.5 * mass_kg * kGravity;
  }
  return v;
}

// M100 class: 2.4 kg, 0.65 m diagonal wheelbase.
Vehicle M100() { return XQuad(2.4, {0.045, 0.045, 0.08}, 0.325, 0.016); }
// A small 0.5 kg quad, 0.24 m diagonal.
Vehicle Small() { return XQuad(0.5, {2.3e-3, 2.3e-3, 4.0e-3}, 0.12, 0.011); }

struct SimState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();      // p_WB [m]
  Eigen::Vector3d v = Eigen::Vector3d::Zero();      // v_WB_W [m/s]
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // R_WB
  Eigen::Vector3d W = Eigen::Vector3d::Zero();      // w_WB_B [rad/s]
  Eigen::Vector4d u = Eigen::Vector4d::Zero();      // actual rotor thrusts [N]
};

struct Log {
  double max_tilt_rad = 0;       // largest angle between z_B and z_W
  double min_f_request_N = 1e9;  // smallest controller collective request
  int steps_to_upright = -1;     // first physics step with z_B . z_W > 0.9
};

constexpr double kDt = 1e-3;         // physics step [s], the 1 kHz default rate
constexpr int kControlEvery = 2;     // control at 500 Hz
constexpr double kRotorTau = 0.030;  // rotor lag [s]

// Runs for duration_s from x; ref(t) is the reference. Returns the final state.
SimState Simulate(const Vehicle& veh, SimState x, double duration_s,
                  const std::function<FlatReference(double)>& ref, Log* log) {
  const Mixer mixer(veh.rotors);
  const Eigen::Matrix4d& A = mixer.allocation();
  const Eigen::Matrix3d& J = veh.body.J_B;
  const double m = veh.body.mass_kg;
  Eigen::Vector4d u_cmd = Eigen::Vector4d::Zero();
  const auto deriv = [&](const SimState& s) {
    SimState d;
    const Eigen::Vector4d wrench = A * s.u;
    d.p = s.v;
    d.v = s.R.col(2) * wrench(0) / m - kGravity * kE3;
    d.R = s.R * Hat(s.W);
    d.W = J.ldlt().solve(wrench.tail<3>() - s.W.cross(J * s.W));
    d.u = (u_cmd - s.u) / kRotorTau;
    return d;
  };
  const auto axpy = [](const SimState& s, double h, const SimState& d) {
    SimState r;
    r.p = s.p + h * d.p;
    r.v = s.v + h * d.v;
    r.R = s.R + h * d.R;
    r.W = s.W + h * d.W;
    r.u = s.u + h * d.u;
    return r;
  };
  const int n = static_cast<int>(std::lround(duration_s / kDt));
  for (int k = 0; k < n; ++k) {
    const double t = k * kDt;
    if (k % kControlEvery == 0) {
      BodyState st;
      st.p_WB = x.p;
      st.v_WB_W = x.v;
      st.R_WB = x.R;
      st.w_WB_B = x.W;
      const ControlOutput c = LeeControl(veh.body, LeeGains{}, st, ref(t));
      u_cmd = mixer.Mix(c.f_N, c.M_B).f_N;
      if (log) log->min_f_request_N = std::min(log->min_f_request_N, c.f_N);
    }
    const SimState k1 = deriv(x), k2 = deriv(axpy(x, kDt / 2, k1)),
                   k3 = deriv(axpy(x, kDt / 2, k2)), k4 = deriv(axpy(x, kDt, k3));
    x.p += kDt / 6 * (k1.p + 2 * k2.p + 2 * k3.p + k4.p);
    x.v += kDt / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v);
    x.R += kDt / 6 * (k1.R + 2 * k2.R + 2 * k3.R + k4.R);
    x.W += kDt / 6 * (k1.W + 2 * k2.W + 2 * k3.W + k4.W);
    x.u += kDt / 6 * (k1.u + 2 * k2.u + 2 * k3.u + k4.u);
    x.R = Eigen::Quaterniond(x.R).normalized().toRotationMatrix();  // back onto SO(3)
    if (log) {
      const double cos_tilt = std::clamp(x.R(2, 2), -1.0, 1.0);
      log->max_tilt_rad = std::max(log->max_tilt_rad, std::acos(cos_tilt));
      if (log->steps_to_upright < 0 && cos_tilt > 0.9) log->steps_to_upright = k;
    }
  }
  return x;
}

double Yaw(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

TEST(ClosedLoopTest, StepResponseSettlesForSmallAndLargeVehicle) {
  for (const Vehicle& veh : {Small(), M100()}) {
    SimState x;
    x.u.setConstant(veh.body.mass_kg * kGravity / 4);  // rotors spun up to hover
    FlatReference target;
    target.p_W = {2.0, -1.0, 1.0};  // [m]
    target.yaw = 0.5;               // [rad]
    Log log;
    const SimState end = Simulate(
        veh, x, 8.0, [&](double) { return target; }, &log);
    // The slowest closed-loop pole is at -3.1 1/s with the default gains and the lag (see
    // LeeGains); after ~1.5 s of saturation the remaining 6.5 s shrink the error by e^-20,
    // to ~1e-8 m. 1e-6 is above that and far below any real miss.
    EXPECT_LT((end.p - target.p_W).norm(), 1e-6) << veh.body.mass_kg;
    EXPECT_LT(end.v.norm(), 1e-6) << veh.body.mass_kg;
    EXPECT_NEAR(Yaw(end.R), target.yaw, 1e-6) << veh.body.mass_kg;
    // The 2.4 m step asks for k_x |e_x| = 38 m/s^2 sideways at first, about 70 deg of
    // tilt with the mixer's limits; it must never pass 90 deg (thrust pointing down).
    EXPECT_LT(log.max_tilt_rad, M_PI / 2) << veh.body.mass_kg;
  }
}

TEST(ClosedLoopTest, TracksCircleAfterTransient) {
  // 1 m radius at 1 rad/s, heading along the circle; starts on it at rest.
  const double r = 1.0, w = 1.0;
  const auto circle = [&](double t) {
    FlatReference ref;
    const double c = std::cos(w * t), s = std::sin(w * t);
    ref.p_W = {r * c, r * s, 1.0};
    ref.v_W = {-r * w * s, r * w * c, 0.0};
    ref.a_W = {-r * w * w * c, -r * w * w * s, 0.0};
    ref.j_W = {r * w * w * w * s, -r * w * w * w * c, 0.0};
    ref.s_W = {r * w * w * w * w * c, r * w * w * w * w * s, 0.0};
    ref.yaw = w * t + M_PI / 2;
    ref.yaw_rate = w;
    return ref;
  };
  for (const Vehicle& veh : {Small(), M100()}) {
    SimState x;
    x.p = circle(0).p_W;
    x.R = Eigen::AngleAxisd(M_PI / 2, kE3).toRotationMatrix();
    x.u.setConstant(veh.body.mass_kg * kGravity / 4);
    x = Simulate(veh, x, 6.0, circle, nullptr);  // transient
    double max_err = 0;
    for (int k = 0; k < 20; ++k) {  // then 2 s more, checked every 0.1 s
      const double t = 6.0 + 0.1 * k;
      x = Simulate(
          veh, x, 0.1, [&](double tau) { return circle(t + tau); }, nullptr);
      max_err = std::max(max_err, (x.p - circle(t + 0.1).p_W).norm());
    }
    // On a steady circle the flatness feed-forward asks for constant collective and a
    // constant body rate, so the rotor commands are constant and the 30 ms lag the
    // controller does not model costs nothing; the start-up error has decayed by e^-18.
    // What is left is the 500 Hz zero-order hold's ripple, ~1e-7 m; 1e-5 allows for it.
    EXPECT_LT(max_err, 1e-5) << veh.body.mass_kg;
  }
}

TEST(ClosedLoopTest, ShortLegEndsInAStillHover) {
  // A leg of a few millimetres or centimetres, as a resume next to the waypoint plans.
  // Planned at the acceleration limit alone its phases last tens of ms (4 mm: a snap
  // near 1e4 m/s^4; 5 cm: a 17 deg tilt), and a reference that holds the last phase's
  // snap after the leg asks for a constant ~1e3 rad/s^2 and flips the M100. The
  // vehicle must come to rest at the waypoint, level.
  for (const double L : {0.004, 0.05}) {
    const guidance::WaypointReference leg(Eigen::Vector3d(0, 0, 2), 0,
                                          {{Eigen::Vector3d(L, 0, 2), 0}}, guidance::ReferenceLimits{});
    SimState x;
    x.p = {0, 0, 2};
    x.u.setConstant(M100().body.mass_kg * kGravity / 4);
    Log log;
    const SimState end = Simulate(
        M100(), x, 3.0, [&](double t) { return leg.Sample(t); }, &log);
    // With 0.5 s phases a 5 cm leg asks for at most 0.4 m/s^2 (2.3 deg of tilt): 5 deg
    // is above what the leg asks and far below a flip.
    EXPECT_LT(log.max_tilt_rad, 5 * M_PI / 180) << L;
    // 2 s after the 1 s leg, settled as in the step test.
    EXPECT_LT((end.p - Eigen::Vector3d(L, 0, 2)).norm(), 1e-5) << L;
  }
}

TEST(ClosedLoopTest, NearlyInvertedVehicleRightsItself) {
  // Upside-down, f = F_d . R e3 < 0: a thrust-first mixer would clamp every rotor to 0 and
  // leave no moment. Roll/pitch first raises collective just enough to roll upright.
  for (const Vehicle& veh : {Small(), M100()}) {
    SimState x;
    x.R = Eigen::AngleAxisd(3.0, Eigen::Vector3d(1.0, 0.3, 0.0).normalized()).toRotationMatrix();
    Log log;
    FlatReference hover;
    const SimState end = Simulate(
        veh, x, 10.0, [&](double) { return hover; }, &log);
    EXPECT_LT(log.min_f_request_N, 0.0);  // the controller did ask for negative thrust
    ASSERT_GE(log.steps_to_upright, 0) << veh.body.mass_kg;
    // 2.55 rad to turn through (to within acos 0.9 = 0.45 rad of upright) with a 14 rad/s
    // attitude loop, slowed by roll saturation: a few tenths of a second (~0.55 s here).
    // 1 s fails a mixer that delivers no moment at f <= 0, which never rights itself.
    EXPECT_LT(log.steps_to_upright * kDt, 1.0) << veh.body.mass_kg;
    // Settled as in the step test: e^-29 of the fall distance left after 9.5 s upright.
    EXPECT_LT((end.p - hover.p_W).norm(), 1e-6) << veh.body.mass_kg;
    EXPECT_GT(end.R(2, 2), 1.0 - 1e-9) << veh.body.mass_kg;
  }
}

}  // namespace
}  // namespace saa::control
