// Tests for core/control/lee_controller: the geometric SE(3) controller of Lee, Leok,
// McClamroch, CDC 2010. Each property is checked against an independent evaluation:
// finite differences of the paper's definitions, or a rigid-body integration.
#include "core/control/lee_controller.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

namespace saa::control {
namespace {

// The default gains with the tilt limit off: the paper's law, for arbitrary attitudes.
LeeGains PaperLaw() {
  LeeGains g;
  g.max_tilt_deg = 180;
  return g;
}


const Eigen::Vector3d kE3 = Eigen::Vector3d::UnitZ();

Eigen::Matrix3d RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  // A normalised 4D Gaussian is a uniformly distributed unit quaternion.
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

Eigen::Vector3d RandomVector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

// A symmetric positive-definite, non-diagonal inertia with principal moments in
// [0.04, 0.1] kg m^2, which satisfy the triangle inequality of a real body (0.1 < 0.04 + 0.04).
Eigen::Matrix3d RandomInertia(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.04, 0.1);
  const Eigen::Matrix3d Q = RandomRotation(rng);
  return Q * Eigen::Vector3d(u(rng), u(rng), u(rng)).asDiagonal() * Q.transpose();
}

Eigen::Matrix3d Exp(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle == 0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
}

Eigen::Matrix3d RotZ(double yaw) { return Exp(yaw * kE3); }

// Psi(R) = 1/2 tr(I - R_c^T R), the paper's attitude error function, eq. (8).
double Psi(const Eigen::Matrix3d& R_c, const Eigen::Matrix3d& R) {
  return 0.5 * (3.0 - (R_c.transpose() * R).trace());
}

// A reference whose commanded attitude is R_c when the state is at the reference
// position and velocity: its flat thrust points along b3_c, and its heading b1_d is the
// horizontal direction perpendicular to b2_c, on b1_c's side.
FlatReference ReferenceCommanding(const Eigen::Matrix3d& R_c) {
  FlatReference ref;
  const double thrust_per_kg = 12.0;  // any positive |g e3 + a_d| [m/s^2]
  ref.a_W = thrust_per_kg * R_c.col(2) - kGravity * kE3;
  Eigen::Vector3d b1d = R_c.col(1).cross(kE3);
  if (b1d.dot(R_c.col(0)) < 0) b1d = -b1d;
  ref.yaw = std::atan2(b1d.y(), b1d.x());
  return ref;
}

// A polynomial flat trajectory p(t) = sum c_k t^k (k = 0..4) and yaw(t) = sum y_k t^k
// (k = 0..3), with analytic derivatives, so that jerk and snap feed-forward are non-zero.
struct PolyTrajectory {
  std::vector<Eigen::Vector3d> c;  // position coefficients [m/s^k]
  std::vector<double> y;           // yaw coefficients [rad/s^k]

  FlatReference At(double t) const {
    FlatReference ref;
    const double t2 = t * t, t3 = t2 * t, t4 = t3 * t;
    ref.p_W = c[0] + c[1] * t + c[2] * t2 + c[3] * t3 + c[4] * t4;
    ref.v_W = c[1] + 2 * c[2] * t + 3 * c[3] * t2 + 4 * c[4] * t3;
    ref.a_W = 2 * c[2] + 6 * c[3] * t + 12 * c[4] * t2;
    ref.j_W = 6 * c[3] + 24 * c[4] * t;
    ref.s_W = 24 * c[4];
    ref.yaw = y[0] + y[1] * t + y[2] * t2 + y[3] * t3;
    ref.yaw_rate = y[1] + 2 * y[2] * t + 3 * y[3] * t2;
    ref.yaw_accel = 2 * y[2] + 6 * y[3] * t;
    return ref;
  }
};

PolyTrajectory RandomTrajectory(std::mt19937& rng) {
  PolyTrajectory traj;
  // Coefficients keep |a_d| of a few m/s^2 near t = 0, well away from free fall.
  for (double scale : {1.0, 1.0, 1.5, 1.0, 0.5}) traj.c.push_back(RandomVector(rng, scale));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 4; ++k) traj.y.push_back(u(rng));
  return traj;
}

BodyState StateOnReference(const FlatReference& ref, const Eigen::Matrix3d& R,
                           const Eigen::Vector3d& W) {
  BodyState s;
  s.p_WB = ref.p_W;
  s.v_WB_W = ref.v_W;
  s.R_WB = R;
  s.w_WB_B = W;
  return s;
}

TEST(HatVeeTest, HatIsCrossProductAndVeeInvertsIt) {
  std::mt19937 rng(1);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d a = RandomVector(rng, 2.0), b = RandomVector(rng, 2.0);
    // Both sides are a handful of products of O(1) numbers: rounding only.
    EXPECT_LT((Hat(a) * b - a.cross(b)).norm(), 1e-14);
    EXPECT_LT((Vee(Hat(a)) - a).norm(), 1e-15);
    EXPECT_LT((Hat(a) + Hat(a).transpose()).norm(), 1e-15);
  }
}

TEST(LeeControlTest, HoverEquilibriumGivesWeightAndNoMoment) {
  struct Vehicle {
    double m;
    Eigen::Vector3d J;
  };
  const Vehicle vehicles[] = {{0.5, {2.3e-3, 2.3e-3, 4.0e-3}},
                              {2.4, {0.045, 0.045, 0.08}},
                              {4.34, {0.0820, 0.0845, 0.1377}}};
  for (const Vehicle& v : vehicles) {
    for (double yaw : {0.0, 1.0, -2.5}) {
      RigidBodyParams body;
      body.mass_kg = v.m;
      body.J_B = v.J.asDiagonal();
      FlatReference ref;
      ref.p_W = {1.0, -2.0, 3.0};
      ref.yaw = yaw;
      BodyState state;
      state.p_WB = ref.p_W;
      state.R_WB = RotZ(yaw);
      const ControlOutput out = LeeControl(body, PaperLaw(), state, ref);
      // Exact equilibrium up to rounding of O(m g) and O(1) quantities.
      EXPECT_NEAR(out.f_N, v.m * kGravity, 1e-12 * v.m * kGravity);
      EXPECT_LT(out.M_B.norm(), 1e-12);
      EXPECT_LT((out.R_WC - RotZ(yaw)).norm(), 1e-12);
      EXPECT_LT(out.e_R.norm() + out.e_W.norm() + out.e_x.norm() + out.e_v.norm(), 1e-12);
    }
  }
}

TEST(LeeControlTest, CommandedAttitudeFollowsDesiredForceAndHeading) {
  std::mt19937 rng(2);
  const LeeGains gains = PaperLaw();
  RigidBodyParams body;
  body.mass_kg = 1.7;
  for (int i = 0; i < 50; ++i) {
    FlatReference ref;
    ref.p_W = RandomVector(rng, 3.0);
    ref.v_W = RandomVector(rng, 2.0);
    ref.a_W = RandomVector(rng, 3.0);
    ref.yaw = std::uniform_real_distribution<double>(-M_PI, M_PI)(rng);
    BodyState state;
    state.p_WB = ref.p_W + RandomVector(rng, 0.3);
    state.v_WB_W = ref.v_W + RandomVector(rng, 0.3);
    state.R_WB = RandomRotation(rng);
    const ControlOutput out = LeeControl(body, gains, state, ref);

    // Independent evaluation of the paper's F_d (z-up).
    const Eigen::Vector3d F_d = -body.mass_kg * gains.kx.cwiseProduct(out.e_x) -
                                body.mass_kg * gains.kv.cwiseProduct(out.e_v) +
                                body.mass_kg * (kGravity * kE3 + ref.a_W);
    const Eigen::Vector3d b1d(std::cos(ref.yaw), std::sin(ref.yaw), 0.0);
    const Eigen::Matrix3d& Rc = out.R_WC;
    // All tolerances: rounding on O(1)..O(50) quantities.
    EXPECT_LT((out.e_x - (state.p_WB - ref.p_W)).norm(), 1e-14);
    EXPECT_NEAR(out.f_N, F_d.dot(state.R_WB.col(2)), 1e-12 * F_d.norm());
    EXPECT_LT((Rc.col(2) - F_d.normalized()).norm(), 1e-12);
    EXPECT_NEAR(Rc.col(1).dot(b1d), 0.0, 1e-12);  // b2_c is perpendicular to b1_d
    EXPECT_GT(Rc.col(0).dot(b1d), 0.0);           // b1_c is b1_d's projection, same side
    EXPECT_LT((Rc.transpose() * Rc - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(Rc.determinant(), 1.0, 1e-12);
  }
}

TEST(LeeControlTest, ReferenceHelperCommandsTheGivenAttitude) {
  // Validates ReferenceCommanding, which the gradient test below relies on.
  std::mt19937 rng(3);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Matrix3d R_c = RandomRotation(rng);
    const FlatReference ref = ReferenceCommanding(R_c);
    const ControlOutput out =
        LeeControl(RigidBodyParams{}, PaperLaw(),
                   StateOnReference(ref, RandomRotation(rng), Eigen::Vector3d::Zero()), ref);
    // Rounding through atan2, cos, sin and two normalisations of unit vectors.
    EXPECT_LT((out.R_WC - R_c).norm(), 1e-12);
  }
}

TEST(LeeControlTest, AttitudeErrorIsLeftTrivialisedGradientOfPsi) {
  // Paper, Prop. 1: d/de Psi(R exp(e eta^)) at e = 0 equals e_R . eta.
  std::mt19937 rng(4);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Matrix3d R_c = RandomRotation(rng);
    const Eigen::Matrix3d R = RandomRotation(rng);
    const Eigen::Vector3d eta = RandomVector(rng, 1.0);
    const FlatReference ref = ReferenceCommanding(R_c);
    const ControlOutput out = LeeControl(RigidBodyParams{}, PaperLaw(),
                                         StateOnReference(ref, R, Eigen::Vector3d::Zero()), ref);

    const double h = 1e-5;
    const double dpsi =
        (Psi(out.R_WC, R * Exp(h * eta)) - Psi(out.R_WC, R * Exp(-h * eta))) / (2 * h);
    // Central difference: truncation h^2/6 |Psi'''| <= 1e-10 (Psi is a trace of rotations,
    // its derivatives along |eta| <= 1.7 are O(1)); rounding eps/h ~ 1e-11. 1e-8 covers both.
    EXPECT_NEAR(out.e_R.dot(eta), dpsi, 1e-8);
  }
}

TEST(LeeControlTest, AngularVelocityErrorIsRateOfRelativeAttitude) {
  // With E = R_c^T R, E^T dE/dt = (W - R^T R_c W_c)^ = e_W^ exactly, when R_c(t) is
  // the commanded attitude along the trajectory. With the state on the reference
  // position and velocity, R_c(t) is the flat attitude and W_c its exact rate.
  std::mt19937 rng(5);
  for (int i = 0; i < 30; ++i) {
    const PolyTrajectory traj = RandomTrajectory(rng);
    const Eigen::Matrix3d R0 = RandomRotation(rng);
    const Eigen::Vector3d W0 = RandomVector(rng, 2.0);  // constant body rate: R(t) = R0 exp(t W0^)
    RigidBodyParams body;
    body.mass_kg = 1.3;
    const auto E = [&](double t) {
      const FlatReference ref = traj.At(t);
      const Eigen::Matrix3d R = R0 * Exp(t * W0);
      return Eigen::Matrix3d(
          LeeControl(body, PaperLaw(), StateOnReference(ref, R, W0), ref).R_WC.transpose() * R);
    };
    const double t0 = 0.2, h = 1e-4;
    const ControlOutput out = LeeControl(
        body, PaperLaw(), StateOnReference(traj.At(t0), R0 * Exp(t0 * W0), W0), traj.At(t0));
    const Eigen::Matrix3d Edot = (E(t0 + h) - E(t0 - h)) / (2 * h);
    // Truncation h^2/6 |E'''| with rates of a few rad/s: ~1e-8 * 100; rounding eps/h ~ 1e-12.
    EXPECT_LT((Vee(E(t0).transpose() * Edot) - out.e_W).norm(), 1e-6);
  }
}

// d/dt of AttitudeFromThrust's R(t) at t0 by central differences, compared with its
// analytic rates. F(t) is a cubic, yaw(t) a cubic.
struct ThrustCurve {
  Eigen::Vector3d F0, F1, F2, F3;  // F(t) = F0 + F1 t + F2 t^2 + F3 t^3 [N/s^k]
  double y0, y1, y2, y3;           // yaw(t) [rad/s^k]

  AttitudeReference At(double t) const {
    const Eigen::Vector3d F = F0 + F1 * t + F2 * t * t + F3 * t * t * t;
    const Eigen::Vector3d Fd = F1 + 2 * F2 * t + 3 * F3 * t * t;
    const Eigen::Vector3d Fdd = 2 * F2 + 6 * F3 * t;
    return AttitudeFromThrust(F, Fd, Fdd, y0 + y1 * t + y2 * t * t + y3 * t * t * t,
                              y1 + 2 * y2 * t + 3 * y3 * t * t, 2 * y2 + 6 * y3 * t);
  }
};

// Returns {|w - w_fd|, |wdot - wdot_fd|}.
std::pair<double, double> RateErrors(const ThrustCurve& c, double t0, double h) {
  const Eigen::Matrix3d Rm = c.At(t0 - h).R_WC, Rp = c.At(t0 + h).R_WC;
  const AttitudeReference a = c.At(t0);
  const Eigen::Matrix3d Rdot = (Rp - Rm) / (2 * h);
  const Eigen::Matrix3d Rddot = (Rp - 2 * a.R_WC + Rm) / (h * h);
  const Eigen::Vector3d w_fd = Vee(a.R_WC.transpose() * Rdot);
  const Eigen::Matrix3d Wh = Hat(w_fd);
  const Eigen::Vector3d wdot_fd = Vee(a.R_WC.transpose() * Rddot - Wh * Wh);
  return {(a.w_WC_C - w_fd).norm(), (a.wdot_WC_C - wdot_fd).norm()};
}

TEST(AttitudeFromThrustTest, RatesMatchFiniteDifferences) {
  std::mt19937 rng(6);
  for (int i = 0; i < 50; ++i) {
    ThrustCurve c;
    c.F0 = RandomVector(rng, 5.0) + Eigen::Vector3d(0, 0, 15.0);  // mostly upward [N]
    c.F1 = RandomVector(rng, 10.0);
    c.F2 = RandomVector(rng, 10.0);
    c.F3 = RandomVector(rng, 10.0);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    c.y0 = 3 * u(rng), c.y1 = u(rng), c.y2 = u(rng), c.y3 = u(rng);
    const auto [ew, ewdot] = RateErrors(c, 0.1, 1e-4);
    // h = 1e-4: w truncation h^2/6 |R'''| ~ 1e-9 * O(100); wdot truncation h^2/12 |R''''|
    // ~ 1e-9 * O(1000) plus rounding 4 eps/h^2 ~ 1e-7. Rates here are O(1) rad/s.
    EXPECT_LT(ew, 1e-6);
    EXPECT_LT(ewdot, 1e-5);
  }
}

TEST(AttitudeFromThrustTest, FallbackRatesNearHeadingSingularityMatchFiniteDifferences) {
  // b3 along b1_d at t0: the b2d-based construction takes over; its rates must be right
  // too. b3 turns at ~1 rad/s and b1_d at 0.5 rad/s, so with h = 2e-5 all three samples
  // stay inside the fallback region (angle < 1e-3 rad).
  ThrustCurve c;
  c.y0 = 0.4, c.y1 = 0.5, c.y2 = 0.3, c.y3 = 0.0;
  const Eigen::Vector3d b1d(std::cos(c.y0), std::sin(c.y0), 0.0);
  const Eigen::Vector3d b2d(-std::sin(c.y0), std::cos(c.y0), 0.0);
  c.F0 = 10.0 * b1d;                      // [N]
  c.F1 = 10.0 * (0.8 * b2d + 0.6 * kE3);  // [N/s], turns b3 at 1 rad/s
  c.F2 = {1.0, -2.0, 3.0};                // [N/s^2]
  c.F3 = {0.0, 0.0, 0.0};
  const AttitudeReference a = c.At(0.0);
  EXPECT_LT((a.R_WC.col(0) + kE3).norm(), 1e-12);  // nose down: the limit of pitching forward
  EXPECT_NEAR(a.R_WC.determinant(), 1.0, 1e-12);
  EXPECT_GT(a.w_WC_C.norm(), 0.5);  // the frame really turns
  const auto [ew, ewdot] = RateErrors(c, 0.0, 2e-5);
  // Rates O(1): truncation h^2/6 |R'''| ~ 1e-10; wdot rounding 4 eps/h^2 ~ 2e-6.
  EXPECT_LT(ew, 1e-8);
  EXPECT_LT(ewdot, 1e-5);
}

TEST(AttitudeFromThrustTest, GeometryOfThrustAxisAndHeading) {
  std::mt19937 rng(7);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d F = RandomVector(rng, 10.0);
    const double yaw = std::uniform_real_distribution<double>(-M_PI, M_PI)(rng);
    const AttitudeReference a =
        AttitudeFromThrust(F, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), yaw, 0, 0);
    const Eigen::Vector3d b1d(std::cos(yaw), std::sin(yaw), 0.0);
    // Rounding on unit vectors.
    EXPECT_LT((a.R_WC.col(2) - F.normalized()).norm(), 1e-12);
    EXPECT_NEAR(a.R_WC.col(1).dot(b1d), 0.0, 1e-12);
    EXPECT_LT((a.R_WC.transpose() * a.R_WC - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(a.R_WC.determinant(), 1.0, 1e-12);
    // Constant F and heading: no rotation.
    EXPECT_LT(a.w_WC_C.norm() + a.wdot_WC_C.norm(), 1e-12);
  }
}

TEST(AttitudeFromThrustTest, DegenerateInputsGiveFiniteRotations) {
  const Eigen::Vector3d rate(1.0, -2.0, 3.0);
  // No thrust: b3 = e3.
  const AttitudeReference zero = AttitudeFromThrust({0, 0, 0}, rate, rate, 0.7, 0.2, 0.1);
  EXPECT_TRUE(zero.R_WC.allFinite() && zero.w_WC_C.allFinite() && zero.wdot_WC_C.allFinite());
  EXPECT_LT((zero.R_WC.col(2) - kE3).norm(), 1e-15);
  EXPECT_NEAR(zero.w_WC_C.z(), 0.2, 1e-12);  // only the heading turns
  // Thrust exactly along b1_d.
  const AttitudeReference par = AttitudeFromThrust({4, 0, 0}, rate, rate, 0.0, 0.2, 0.1);
  EXPECT_TRUE(par.R_WC.allFinite() && par.w_WC_C.allFinite() && par.wdot_WC_C.allFinite());
  EXPECT_LT((par.R_WC.col(2) - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LT((par.R_WC.transpose() * par.R_WC - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(par.R_WC.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(zero.R_WC.determinant(), 1.0, 1e-12);
}

TEST(LeeControlTest, FreeFallCommandKeepsCurrentThrustAxis) {
  std::mt19937 rng(8);
  for (int i = 0; i < 10; ++i) {
    FlatReference ref;
    ref.a_W = -kGravity * kE3;  // the reference itself is in free fall
    ref.j_W = RandomVector(rng, 1.0);
    const Eigen::Matrix3d R = RandomRotation(rng);
    const ControlOutput out = LeeControl(RigidBodyParams{}, PaperLaw(),
                                         StateOnReference(ref, R, RandomVector(rng, 1.0)), ref);
    EXPECT_TRUE(out.M_B.allFinite() && out.R_WC.allFinite() && std::isfinite(out.f_N));
    EXPECT_NEAR(out.f_N, 0.0, 1e-12);
    EXPECT_LT((out.R_WC.col(2) - R.col(2)).norm(), 1e-12);  // no tilt demanded
  }
}

TEST(LeeControlTest, TranslationalErrorDynamicsIndependentOfMass) {
  // With R = R_c, the closed loop gives e_x'' = f R e3 / m - g e3 - a_d = -kx e_x - kv e_v,
  // the same for every mass.
  std::mt19937 rng(9);
  const LeeGains gains = PaperLaw();
  for (double m : {0.5, 2.4, 7.0}) {
    for (int i = 0; i < 20; ++i) {
      RigidBodyParams body;
      body.mass_kg = m;
      FlatReference ref;
      ref.a_W = RandomVector(rng, 3.0);
      ref.yaw = 0.3;
      BodyState state;
      state.p_WB = RandomVector(rng, 0.3);
      state.v_WB_W = RandomVector(rng, 0.3);
      state.R_WB = LeeControl(body, gains, state, ref).R_WC;
      const ControlOutput out = LeeControl(body, gains, state, ref);
      const Eigen::Vector3d edd = out.f_N * state.R_WB.col(2) / m - kGravity * kE3 - ref.a_W;
      const Eigen::Vector3d expected =
          -gains.kx.cwiseProduct(out.e_x) - gains.kv.cwiseProduct(out.e_v);
      // Rounding on O(10) m/s^2 accelerations.
      EXPECT_LT((edd - expected).norm(), 1e-12);
    }
  }
}

TEST(LeeControlTest, AttitudeErrorDynamicsIndependentOfInertia) {
  // The paper's moment makes J e_W' = -k_R e_R - k_W e_W; with normalised gains,
  // e_W' = -kR e_R - kW e_W per axis for any J. Checked by differencing e_W along the
  // body's motion under that moment, on a trajectory with jerk and snap (so W_c,
  // Wdot_c are non-zero) and the state on the reference position and velocity (so the
  // feed-forward is exact). The paper's kinematics e_R' = 1/2 (tr(R^T R_c) I - R^T R_c) e_W
  // is checked on the way.
  std::mt19937 rng(10);
  LeeGains gains = PaperLaw();
  gains.kR = {90.0, 60.0, 40.0};  // anisotropic, so an axis mix-up would show
  gains.kW = {20.0, 15.0, 10.0};
  for (int i = 0; i < 30; ++i) {
    RigidBodyParams body;
    body.mass_kg = 1.1;
    body.J_B = RandomInertia(rng);
    const PolyTrajectory traj = RandomTrajectory(rng);
    const Eigen::Matrix3d R0 = RandomRotation(rng);
    const Eigen::Vector3d W0 = RandomVector(rng, 2.0);
    const double t0 = 0.3;
    const ControlOutput out0 =
        LeeControl(body, gains, StateOnReference(traj.At(t0), R0, W0), traj.At(t0));
    // Rigid-body dynamics J W' = M - W x J W.
    const Eigen::Vector3d Wdot = body.J_B.ldlt().solve(out0.M_B - W0.cross(body.J_B * W0));
    const auto at = [&](double t) {
      const double dt = t - t0;
      return LeeControl(
          body, gains, StateOnReference(traj.At(t), R0 * Exp(dt * W0), W0 + dt * Wdot), traj.At(t));
    };
    const double h = 1e-4;
    const ControlOutput p = at(t0 + h), m = at(t0 - h);
    const Eigen::Vector3d eWdot_fd = (p.e_W - m.e_W) / (2 * h);
    const Eigen::Vector3d eRdot_fd = (p.e_R - m.e_R) / (2 * h);
    const Eigen::Matrix3d R_BC = R0.transpose() * out0.R_WC;
    const Eigen::Vector3d eRdot =
        0.5 * (R_BC.trace() * Eigen::Matrix3d::Identity() - R_BC) * out0.e_W;
    // Truncation h^2/6 |e'''| with rates O(10): ~1e-9 * 1e3; rounding eps * 100 / h ~ 1e-10.
    EXPECT_LT(
        (eWdot_fd - (-gains.kR.cwiseProduct(out0.e_R) - gains.kW.cwiseProduct(out0.e_W))).norm(),
        1e-5);
    EXPECT_LT((eRdot_fd - eRdot).norm(), 1e-6);
  }
}

TEST(LeeControlTest, FeedForwardRateIsReferenceRateInWorldFrame) {
  // The documented feed-forward choice: with position error, R_c differs from the flat
  // attitude R_r, and W_c is R_r's angular velocity, the same vector in W. Read W_c
  // back from e_W = W - R^T R_c W_c and compare with AttitudeFromThrust on the flat thrust.
  std::mt19937 rng(13);
  for (int i = 0; i < 30; ++i) {
    RigidBodyParams body;
    body.mass_kg = 2.0;
    const PolyTrajectory traj = RandomTrajectory(rng);
    const FlatReference ref = traj.At(0.2);
    BodyState state = StateOnReference(ref, RandomRotation(rng), RandomVector(rng, 2.0));
    state.p_WB += RandomVector(rng, 0.5);
    const ControlOutput out = LeeControl(body, PaperLaw(), state, ref);
    const AttitudeReference r =
        AttitudeFromThrust(body.mass_kg * (kGravity * kE3 + ref.a_W), body.mass_kg * ref.j_W,
                           body.mass_kg * ref.s_W, ref.yaw, ref.yaw_rate, ref.yaw_accel);
    ASSERT_GT((out.R_WC - r.R_WC).norm(), 1e-2);  // the feedback does tilt R_c away from R_r
    // Rounding on O(1) rad/s rates.
    EXPECT_LT((state.R_WB * (state.w_WB_B - out.e_W) - r.R_WC * r.w_WC_C).norm(), 1e-12);
  }
}

TEST(LeeControlTest, NormalisedMomentScalesWithInertia) {
  // Same attitude state, inertia scaled by 10: the moment scales by 10 (gains follow J).
  std::mt19937 rng(11);
  for (int i = 0; i < 20; ++i) {
    RigidBodyParams small, large;
    small.J_B = RandomInertia(rng);
    large.J_B = 10.0 * small.J_B;
    small.mass_kg = 0.5;
    large.mass_kg = 5.0;
    const PolyTrajectory traj = RandomTrajectory(rng);
    BodyState state = StateOnReference(traj.At(0.1), RandomRotation(rng), RandomVector(rng, 2.0));
    state.p_WB += RandomVector(rng, 0.5);
    const ControlOutput a = LeeControl(small, PaperLaw(), state, traj.At(0.1));
    const ControlOutput b = LeeControl(large, PaperLaw(), state, traj.At(0.1));
    // Rounding on O(1) N m moments and O(50) N thrusts.
    EXPECT_LT((b.M_B - 10.0 * a.M_B).norm(), 1e-11);
    EXPECT_NEAR(b.f_N, 10.0 * a.f_N, 1e-11);
    EXPECT_LT((b.R_WC - a.R_WC).norm(), 1e-14);
  }
}

// Attitude-only rigid body: J W' = M - W x J W, R' = R W^, and q' = W . k_W W, the
// dissipation the paper's Lyapunov function predicts.
struct AttitudeState {
  Eigen::Matrix3d R;
  Eigen::Vector3d W;
  double q;
};

TEST(LeeControlTest, LyapunovFunctionDecreasesAtThePapersRate) {
  // Paper Prop. 1 with its own example: J = diag(0.0820, 0.0845, 0.1377), k_R = 8.81 I,
  // k_W = 2.54 I. With a hover reference (W_c = 0), V = 1/2 W.J W + k_R Psi(R) has
  // V' = -k_W |W|^2. So V + q is conserved and V decreases.
  RigidBodyParams body;
  body.mass_kg = 4.34;
  const Eigen::Vector3d J(0.0820, 0.0845, 0.1377);
  body.J_B = J.asDiagonal();
  const double kR = 8.81, kW = 2.54;
  LeeGains gains = PaperLaw();
  gains.kR = kR * J.cwiseInverse();  // normalised so that J diag(kR) = 8.81 I
  gains.kW = kW * J.cwiseInverse();
  FlatReference ref;
  ref.yaw = 0.5;
  std::mt19937 rng(12);
  const Eigen::Vector3d axis = RandomVector(rng, 1.0).normalized();
  AttitudeState x{Exp(2.5 * axis), RandomVector(rng, 1.0), 0.0};  // Psi = 1 - cos(2.5) ~ 1.8 < 2

  const auto V = [&](const AttitudeState& s) {
    return 0.5 * s.W.dot(body.J_B * s.W) + kR * Psi(RotZ(ref.yaw), s.R);
  };
  const auto f = [&](const AttitudeState& s) {
    BodyState st;
    st.R_WB = s.R;
    st.w_WB_B = s.W;
    const Eigen::Vector3d M = LeeControl(body, gains, st, ref).M_B;
    return AttitudeState{s.R * Hat(s.W), body.J_B.ldlt().solve(M - s.W.cross(body.J_B * s.W)),
                         kW * s.W.squaredNorm()};
  };
  const auto axpy = [](const AttitudeState& s, double h, const AttitudeState& d) {
    return AttitudeState{s.R + h * d.R, s.W + h * d.W, s.q + h * d.q};
  };
  const double V0 = V(x), dt = 1e-3;
  double V_prev = V0;
  for (int k = 0; k < 8000; ++k) {  // RK4, 8 s
    const AttitudeState k1 = f(x), k2 = f(axpy(x, dt / 2, k1)), k3 = f(axpy(x, dt / 2, k2)),
                        k4 = f(axpy(x, dt, k3));
    x.R += dt / 6 * (k1.R + 2 * k2.R + 2 * k3.R + k4.R);
    x.W += dt / 6 * (k1.W + 2 * k2.W + 2 * k3.W + k4.W);
    x.q += dt / 6 * (k1.q + 2 * k2.q + 2 * k3.q + k4.q);
    const double Vk = V(x);
    // RK4 local error at dt = 1e-3 and these rates is ~1e-13; a real increase would be
    // of order dt * k_W |W|^2.
    ASSERT_LE(Vk, V_prev + 1e-10) << "step " << k;
    V_prev = Vk;
  }
  // Global RK4 error O(dt^4) ~ 1e-12 per unit time, and R drifts off SO(3) by a
  // similar amount: 1e-8 relative is far above both and far below V0.
  EXPECT_NEAR(V(x) + x.q, V0, 1e-8 * V0);
  EXPECT_LT(V(x), 1e-4 * V0);  // slowest linear mode ~4 1/s: V ~ exp(-8 t) near the end
}

}  // namespace
}  // namespace saa::control

namespace saa::control {
namespace {

TEST(LimitTiltTest, ShrinksOnlyTheHorizontalPartBeyondTheLimit) {
  const double lim = 45.0 * M_PI / 180.0;
  // Inside the cone: unchanged.
  EXPECT_EQ(LimitTilt(Eigen::Vector3d(1, 2, 10), lim, 0.5), Eigen::Vector3d(1, 2, 10));
  // Outside: vertical kept, horizontal direction kept, tilt exactly the limit.
  const Eigen::Vector3d F = LimitTilt(Eigen::Vector3d(30, 40, 10), lim, 0.5);
  EXPECT_DOUBLE_EQ(F.z(), 10);
  EXPECT_NEAR(F.head<2>().norm(), 10.0, 1e-12);               // tan 45 = 1
  EXPECT_NEAR(F.x() / F.y(), 30.0 / 40.0, 1e-12);
  // Pointing down: raised to the minimum up-force, then limited.
  const Eigen::Vector3d D = LimitTilt(Eigen::Vector3d(3, 0, -20), lim, 0.5);
  EXPECT_DOUBLE_EQ(D.z(), 0.5);
  EXPECT_NEAR(D.x(), 0.5, 1e-12);
  // 90 deg or more: off.
  EXPECT_EQ(LimitTilt(Eigen::Vector3d(3, 0, -20), M_PI / 2, 0.5), Eigen::Vector3d(3, 0, -20));
}

TEST(LimitTiltTest, LeeControlNeverCommandsMoreThanTheLimit) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 5.0);
  LeeGains gains;  // default limit
  for (int i = 0; i < 200; ++i) {
    BodyState state;
    state.p_WB = Eigen::Vector3d(n(rng), n(rng), n(rng));
    state.v_WB_W = Eigen::Vector3d(n(rng), n(rng), n(rng));
    const ControlOutput out = LeeControl(RigidBodyParams{}, gains, state, FlatReference{});
    const double tilt_deg = std::acos(std::clamp(out.R_WC(2, 2), -1.0, 1.0)) * 180 / M_PI;
    EXPECT_LE(tilt_deg, gains.max_tilt_deg + 1e-9);
  }
}

}  // namespace
}  // namespace saa::control
