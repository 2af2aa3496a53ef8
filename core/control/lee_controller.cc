// Lee, Leok, McClamroch, "Geometric tracking control of a quadrotor UAV on SE(3)",
// CDC 2010: eqs. (10)-(11) (attitude errors), (15)-(18) (thrust, moment, commanded
// attitude; numbering of arXiv:1003.2005), in a z-up world. The commanded-attitude rates follow
// from differentiating b3 = F/|F|, b2 = normalize(b3 x b1d), b1 = b2 x b3 twice (the paper leaves
// them to the reader); here that is done analytically on value/first/second-derivative triples.
#include "core/control/lee_controller.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace saa::control {
namespace {

// Below this |F| there is no thrust direction to follow [N]; far under any real command.
constexpr double kMinThrust_N = 1e-9;
// Below this sin(angle(b3, b1d)) the heading projection is ill-conditioned (its rates grow
// as 1/sin), so the attitude is built from b2d instead; 1e-3 is about 0.06 deg.
constexpr double kMinHeadingSin = 1e-3;
// Below this fraction of m g, F_d is a free-fall command and b3_c keeps the current axis.
constexpr double kMinThrustFraction = 1e-6;
// The least up-force LimitTilt keeps, as a fraction of m g: rotors cannot pull down,
// so a downward F_d still points b3_c up and its tilt stays defined.
constexpr double kMinUpFraction = 0.1;

// A vector-valued function of time at one instant: value, first and second derivative.
struct Jet3 {
  Eigen::Vector3d v;
  Eigen::Vector3d d;
  Eigen::Vector3d dd;
};

Jet3 Cross(const Jet3& a, const Jet3& b) {
  return {a.v.cross(b.v), a.d.cross(b.v) + a.v.cross(b.d),
          a.dd.cross(b.v) + 2.0 * a.d.cross(b.d) + a.v.cross(b.dd)};
}

// u = x/|x|: from u n = x with n = |x|, n' = u.x', n'' = u'.x' + u.x''.
Jet3 Normalize(const Jet3& x) {
  const double n = x.v.norm();
  const Eigen::Vector3d u = x.v / n;
  const double ndot = u.dot(x.d);
  const Eigen::Vector3d udot = (x.d - ndot * u) / n;
  const double nddot = udot.dot(x.d) + u.dot(x.dd);
  const Eigen::Vector3d uddot = (x.dd - 2.0 * ndot * udot - nddot * u) / n;
  return {u, udot, uddot};
}

}  // namespace

Eigen::Vector3d Vee(const Eigen::Matrix3d& S) {
  return 0.5 * Eigen::Vector3d(S(2, 1) - S(1, 2), S(0, 2) - S(2, 0), S(1, 0) - S(0, 1));
}

Eigen::Matrix3d Hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0, -w.z(), w.y(),  //
      w.z(), 0, -w.x(),   //
      -w.y(), w.x(), 0;
  return S;
}

AttitudeReference AttitudeFromThrust(const Eigen::Vector3d& F_W, const Eigen::Vector3d& Fdot_W,
                                     const Eigen::Vector3d& Fddot_W, double yaw, double yaw_rate,
                                     double yaw_accel) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const Jet3 e3{Eigen::Vector3d::UnitZ(), zero, zero};
  const Jet3 b3 = F_W.norm() < kMinThrust_N ? e3 : Normalize({F_W, Fdot_W, Fddot_W});

  // b1d = (cos yaw, sin yaw, 0) and its derivatives; t is its horizontal normal e3 x b1d.
  const Eigen::Vector3d r(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d t(-std::sin(yaw), std::cos(yaw), 0.0);
  const Jet3 b1d{r, yaw_rate * t, yaw_accel * t - yaw_rate * yaw_rate * r};

  Jet3 b1, b2;
  const Jet3 b3_x_b1d = Cross(b3, b1d);
  if (b3_x_b1d.v.norm() >= kMinHeadingSin) {
    b2 = Normalize(b3_x_b1d);
    b1 = Cross(b2, b3);
  } else {
    // b2d = e3 x b1d is perpendicular to b3 here, so b2d x b3 has norm ~1.
    b1 = Normalize(Cross(Cross(e3, b1d), b3));
    b2 = Cross(b3, b1);
  }

  AttitudeReference out;
  Eigen::Matrix3d Rdot, Rddot;
  out.R_WC << b1.v, b2.v, b3.v;
  Rdot << b1.d, b2.d, b3.d;
  Rddot << b1.dd, b2.dd, b3.dd;
  out.w_WC_C = Vee(out.R_WC.transpose() * Rdot);
  // Omegadot^ = R^T R'' - Omega^ Omega^; the last term is symmetric, so Vee (which takes
  // the skew part) drops it.
  out.wdot_WC_C = Vee(out.R_WC.transpose() * Rddot);
  return out;
}

Eigen::Vector3d LimitTilt(const Eigen::Vector3d& F_W, double max_tilt_rad, double min_up_N) {
  if (max_tilt_rad >= M_PI / 2) return F_W;  // off: the paper's law
  Eigen::Vector3d F = F_W;
  F.z() = std::max(F.z(), min_up_N);
  const double h = F.head<2>().norm();
  const double h_max = F.z() * std::tan(max_tilt_rad);
  if (h > h_max) F.head<2>() *= h_max / h;
  return F;
}

ControlOutput LeeControl(const RigidBodyParams& body, const LeeGains& gains, const BodyState& state,
                         const FlatReference& ref) {
  const double m = body.mass_kg;
  const Eigen::Matrix3d& J = body.J_B;
  const Eigen::Matrix3d& R = state.R_WB;
  const Eigen::Vector3d& W = state.w_WB_B;
  const Eigen::Vector3d e3 = Eigen::Vector3d::UnitZ();

  ControlOutput out;
  out.e_x = state.p_WB - ref.p_W;
  out.e_v = state.v_WB_W - ref.v_W;

  // Eq. (15) in z-up form: F_d is the desired total force, its axis the commanded b3.
  const Eigen::Vector3d F_ref = m * (kGravity * e3 + ref.a_W);  // flat (feedback-free) thrust [N]
  const Eigen::Vector3d F_d = LimitTilt(
      F_ref - m * gains.kx.cwiseProduct(out.e_x) - m * gains.kv.cwiseProduct(out.e_v),
      gains.max_tilt_deg * M_PI / 180.0, kMinUpFraction * m * kGravity);
  const Eigen::Vector3d Re3 = R.col(2);
  out.f_N = F_d.dot(Re3);
  const Eigen::Vector3d b3_c =
      F_d.norm() < kMinThrustFraction * m * kGravity ? Re3 : Eigen::Vector3d(F_d.normalized());

  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  out.R_WC = AttitudeFromThrust(b3_c, zero, zero, ref.yaw, 0.0, 0.0).R_WC;
  const Eigen::Matrix3d& R_c = out.R_WC;

  // Flatness feed-forward: rates of the reference attitude, carried into C.
  const AttitudeReference r =
      AttitudeFromThrust(F_ref, m * ref.j_W, m * ref.s_W, ref.yaw, ref.yaw_rate, ref.yaw_accel);
  const Eigen::Matrix3d R_cr = R_c.transpose() * r.R_WC;  // reference frame in C
  const Eigen::Vector3d W_c = R_cr * r.w_WC_C;
  const Eigen::Vector3d Wdot_c = R_cr * r.wdot_WC_C;

  // Eqs. (10)-(11) and (16).
  const Eigen::Matrix3d R_BC = R.transpose() * R_c;
  out.e_R = Vee(0.5 * (R_BC.transpose() - R_BC));
  out.e_W = W - R_BC * W_c;
  out.M_B = -J * gains.kR.cwiseProduct(out.e_R) - J * gains.kW.cwiseProduct(out.e_W) +
            W.cross(J * W) - J * (Hat(W) * R_BC * W_c - R_BC * Wdot_c);
  return out;
}

}  // namespace saa::control
