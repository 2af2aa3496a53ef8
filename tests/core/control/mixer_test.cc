// Tests for core/control/mixer: allocation of the SE(3) controller's (f, M) (Lee, Leok,
// McClamroch, CDC 2010, section II) to four rotors with the project's saturation priority.
// The independent model is the rigid-body wrench sum_i (p_i x f_i e3 + k_i f_i e3), solved
// with a separate LU, and closed forms for a symmetric X quad.
#include "core/control/mixer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/LU>

namespace saa::control {
namespace {

using Rotors = std::array<Rotor, 4>;

// A symmetric X quad: rotor i at 45 + 90 i deg, arm arm_m, spins alternating.
Rotors XQuad(double arm_m, double f_max_N, double yaw_coeff_m) {
  Rotors r;
  for (int i = 0; i < 4; ++i) {
    const double angle = M_PI / 4 + i * M_PI / 2;
    r[i].p_BR = {arm_m * std::cos(angle), arm_m * std::sin(angle), 0.05};
    r[i].yaw_coeff_m = (i % 2 == 0 ? 1.0 : -1.0) * yaw_coeff_m;
    r[i].f_max_N = f_max_N;
  }
  return r;
}

// An X quad with rotors moved by up to 20% of the arm (CoM off centre), unequal limits
// and unequal yaw coefficients: nothing symmetric to rely on.
Rotors RandomQuad(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Rotors r = XQuad(0.2, 10.0, 0.015);
  for (Rotor& rotor : r) {
    rotor.p_BR += 0.04 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    rotor.yaw_coeff_m *= 1.0 + 0.3 * u(rng);
    rotor.f_max_N *= 1.0 + 0.3 * u(rng);
  }
  return r;
}

// Collective thrust and body moment of rotor thrusts u, from the rigid-body model.
Eigen::Vector4d Wrench(const Rotors& rotors, const Eigen::Vector4d& u) {
  Eigen::Vector3d M = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d F = u(i) * Eigen::Vector3d::UnitZ();
    M += rotors[i].p_BR.cross(F) + rotors[i].yaw_coeff_m * F;
  }
  return {u.sum(), M.x(), M.y(), M.z()};
}

Eigen::Matrix4d ModelMatrix(const Rotors& rotors) {
  Eigen::Matrix4d A;
  for (int i = 0; i < 4; ++i) A.col(i) = Wrench(rotors, Eigen::Vector4d::Unit(i));
  return A;
}

// Rotor thrusts that give exactly wrench w (no limits), by the model's LU.
Eigen::Vector4d Thrusts(const Rotors& rotors, const Eigen::Vector4d& w) {
  return ModelMatrix(rotors).fullPivLu().solve(w);
}

bool WithinLimits(const Rotors& rotors, const Eigen::Vector4d& u, double slack) {
  for (int i = 0; i < 4; ++i) {
    if (u(i) < -slack || u(i) > rotors[i].f_max_N + slack) return false;
  }
  return true;
}

// The allocation polytope in x = (s, f, t) as half-spaces k . x <= e: rotor thrusts
// u = A^-1 [f; s Mx; s My; t Mz] within [0, f_max] (A from the rigid-body model), and
// s, t in [0, 1]; plus extra equalities x_var = value.
struct Lin {
  Eigen::Vector3d k;
  double e;
};
std::vector<Lin> Polytope(const Rotors& rotors, const Eigen::Vector3d& M,
                          const std::vector<std::pair<int, double>>& fixed) {
  const Eigen::Matrix4d Ainv = ModelMatrix(rotors).inverse();
  std::vector<Lin> c;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d k(Ainv(i, 1) * M.x() + Ainv(i, 2) * M.y(), Ainv(i, 0),
                            Ainv(i, 3) * M.z());
    c.push_back({k, rotors[i].f_max_N});
    c.push_back({-k, 0.0});
  }
  for (int var : {0, 2}) {
    c.push_back({Eigen::Vector3d::Unit(var), 1.0});
    c.push_back({-Eigen::Vector3d::Unit(var), 0.0});
  }
  for (const auto& [var, value] : fixed) {
    c.push_back({Eigen::Vector3d::Unit(var), value});
    c.push_back({-Eigen::Vector3d::Unit(var), -value});
  }
  return c;
}

// Vertex enumeration: every point where three independent constraints are active and
// all hold within slack. A linear objective over a bounded polytope is extreme at one.
std::vector<Eigen::Vector3d> Vertices(const std::vector<Lin>& c, double slack) {
  std::vector<Eigen::Vector3d> v;
  const int n = static_cast<int>(c.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      for (int k = j + 1; k < n; ++k) {
        Eigen::Matrix3d K;
        K << c[i].k.transpose(), c[j].k.transpose(), c[k].k.transpose();
        if (std::abs(K.determinant()) < 1e-12) continue;
        const Eigen::Vector3d x = K.partialPivLu().solve(Eigen::Vector3d(c[i].e, c[j].e, c[k].e));
        bool ok = true;
        for (const Lin& h : c) ok = ok && h.k.dot(x) <= h.e + slack;
        if (ok) v.push_back(x);
      }
    }
  }
  return v;
}

TEST(MixerTest, AllocationMatchesRigidBodyWrench) {
  std::mt19937 rng(1);
  for (int i = 0; i < 10; ++i) {
    const Rotors rotors = RandomQuad(rng);
    // The model builds the same matrix by cross products: rounding only.
    EXPECT_LT((Mixer(rotors).allocation() - ModelMatrix(rotors)).norm(), 1e-15);
  }
}

TEST(MixerTest, RoundTripsUnsaturatedRequests) {
  std::mt19937 rng(2);
  for (int i = 0; i < 200; ++i) {
    const Rotors rotors = RandomQuad(rng);
    const Mixer mixer(rotors);
    // Thrusts strictly inside [0, f_max], and the wrench they make.
    Eigen::Vector4d u;
    for (int k = 0; k < 4; ++k) {
      u(k) = std::uniform_real_distribution<double>(0.05, 0.95)(rng) * rotors[k].f_max_N;
    }
    const Eigen::Vector4d w = Wrench(rotors, u);
    const MixResult r = mixer.Mix(w(0), w.tail<3>());
    // Rounding in a 4x4 inverse with condition number ~1e2 on O(10) N thrusts.
    EXPECT_LT((r.f_N - u).norm(), 1e-12);
    EXPECT_NEAR(r.f_N_achieved, w(0), 1e-12);
    EXPECT_LT((r.M_B_achieved - w.tail<3>()).norm(), 1e-13);
    EXPECT_EQ(r.rp_scale, 1.0);
    EXPECT_EQ(r.yaw_scale, 1.0);
  }
}

TEST(MixerTest, FeasibleRequestThatNeedsItsYawIsReproduced) {
  // One rotor near its limit, the others near 0: the request's yaw is what keeps the
  // rotors in bounds, since without it the same f, Mx, My does not fit. Priority must
  // not cost anything when the whole request fits.
  const Rotors rotors = XQuad(0.23, 12.0, 0.016);
  const Eigen::Vector4d u(11.0, 0.5, 0.5, 0.5);  // [N]
  const Eigen::Vector4d w = Wrench(rotors, u);
  ASSERT_FALSE(WithinLimits(rotors, Thrusts(rotors, {w(0), w(1), w(2), 0.0}), 0.0));
  const MixResult r = Mixer(rotors).Mix(w(0), w.tail<3>());
  // Rounding on O(10) N thrusts.
  EXPECT_LT((r.f_N - u).norm(), 1e-12);
  EXPECT_EQ(r.rp_scale, 1.0);
  EXPECT_EQ(r.yaw_scale, 1.0);
}

TEST(MixerTest, LargeYawIsReducedKeepingThrustAndRollPitch) {
  std::mt19937 rng(3);
  for (int i = 0; i < 50; ++i) {
    const Rotors rotors = i == 0 ? XQuad(0.23, 12.0, 0.016) : RandomQuad(rng);
    const Mixer mixer(rotors);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    const double f = 20.0;                                        // [N], mid-range collective
    const Eigen::Vector3d M(u(rng), u(rng), i % 2 ? 5.0 : -5.0);  // yaw far beyond reach
    const MixResult r = mixer.Mix(f, M);
    // Rounding on O(10) N and O(1) N m quantities.
    EXPECT_NEAR(r.f_N_achieved, f, 1e-12);
    EXPECT_NEAR(r.M_B_achieved.x(), M.x(), 1e-12);
    EXPECT_NEAR(r.M_B_achieved.y(), M.y(), 1e-12);
    EXPECT_EQ(r.rp_scale, 1.0);
    EXPECT_GT(r.yaw_scale, 0.0);
    EXPECT_LT(r.yaw_scale, 1.0);
    EXPECT_NEAR(r.M_B_achieved.z(), r.yaw_scale * M.z(), 1e-12);
    // Largest fraction: a little more yaw puts a rotor out of bounds.
    const Eigen::Vector4d more = Thrusts(rotors, {f, M.x(), M.y(), (r.yaw_scale + 1e-6) * M.z()});
    EXPECT_FALSE(WithinLimits(rotors, more, 0.0));
  }
}

TEST(MixerTest, LowThrustRollIsDeliveredByRaisingCollective) {
  // Symmetric X, arm 0.23 m, so every rotor has lateral offset |y_i| = d = 0.23/sqrt(2).
  // Roll Mx alone gives u_i = f/4 + Mx sign(y_i)/(4 d), so the least collective keeping
  // every u_i >= 0 is f = |Mx| / d: upside-down (f <= 0) the roll is still delivered.
  const double arm = 0.23, d = arm / std::sqrt(2.0);
  const Rotors rotors = XQuad(arm, 12.0, 0.016);
  const Mixer mixer(rotors);
  for (double f : {0.0, -5.0, -100.0}) {
    for (double Mx : {0.5, -0.8}) {
      const MixResult r = mixer.Mix(f, {Mx, 0.0, 0.0});
      // Rounding on O(1) quantities.
      EXPECT_EQ(r.rp_scale, 1.0);
      EXPECT_LT((r.M_B_achieved - Eigen::Vector3d(Mx, 0.0, 0.0)).norm(), 1e-12);
      EXPECT_NEAR(r.f_N_achieved, std::abs(Mx) / d, 1e-12);
      EXPECT_GE(r.f_N.minCoeff(), 0.0);
    }
  }
  // No moment and no (or negative) thrust: everything off.
  EXPECT_EQ(mixer.Mix(-3.0, Eigen::Vector3d::Zero()).f_N, Eigen::Vector4d::Zero());
}

TEST(MixerTest, RollPitchScaleAndCollectiveMatchSymmetricClosedForm) {
  // Symmetric X with equal limits: thrusts per N of collective are all 1/4, so with
  // roll/pitch thrusts r_i the rotors fit some collective iff s (max r - min r) <= f_max,
  // and the collective interval is [-4 s min r, 4 (f_max - s max r)].
  const double arm = 0.2, f_max = 8.0;
  const Rotors rotors = XQuad(arm, f_max, 0.015);
  const Mixer mixer(rotors);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> uf(-10.0, 40.0), um(-3.0, 3.0);
  int saturated = 0;
  for (int i = 0; i < 500; ++i) {
    const double f = uf(rng);
    const Eigen::Vector3d M(um(rng), um(rng), 0.0);
    Eigen::Vector4d rp;
    for (int k = 0; k < 4; ++k) {
      rp(k) = M.x() / (4 * rotors[k].p_BR.y()) - M.y() / (4 * rotors[k].p_BR.x());
    }
    const double spread = rp.maxCoeff() - rp.minCoeff();
    const double s = spread > f_max ? f_max / spread : 1.0;
    const double f_expected =
        std::clamp(std::max(f, 0.0), -4 * s * rp.minCoeff(), 4 * (f_max - s * rp.maxCoeff()));
    const MixResult r = mixer.Mix(f, M);
    saturated += s < 1.0;
    // Rounding on O(1) scales and O(10) N thrusts.
    EXPECT_NEAR(r.rp_scale, s, 1e-12);
    EXPECT_NEAR(r.f_N_achieved, f_expected, 1e-11);
    EXPECT_LT((r.M_B_achieved.head<2>() - s * M.head<2>()).norm(), 1e-12);
  }
  EXPECT_GT(saturated, 50);  // the draw does exercise the saturated branch
}

TEST(MixerTest, SaturatedRequestsStayInBoundsAndScalePerPriorityClass) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uf(-50.0, 100.0), um(-20.0, 20.0);
  for (int i = 0; i < 200; ++i) {
    const Rotors rotors = RandomQuad(rng);
    const Mixer mixer(rotors);
    const double f = uf(rng);
    const Eigen::Vector3d M(um(rng), um(rng), 0.1 * um(rng));
    const MixResult r = mixer.Mix(f, M);
    for (int k = 0; k < 4; ++k) {
      EXPECT_GE(r.f_N(k), 0.0);
      EXPECT_LE(r.f_N(k), rotors[k].f_max_N);
    }
    EXPECT_GE(r.rp_scale, 0.0);
    EXPECT_LE(r.rp_scale, 1.0);
    EXPECT_GE(r.yaw_scale, 0.0);
    EXPECT_LE(r.yaw_scale, 1.0);
    // Delivered moment is the requested one scaled per priority class; rounding only
    // (rotor clamps remove at most ~1e-15 N).
    EXPECT_LT((r.M_B_achieved.head<2>() - r.rp_scale * M.head<2>()).norm(), 1e-12);
    EXPECT_NEAR(r.M_B_achieved.z(), r.yaw_scale * M.z(), 1e-12);
    EXPECT_NEAR(r.f_N_achieved, Wrench(rotors, r.f_N)(0), 1e-12);
  }
}

TEST(MixerTest, PriorityStepsMatchVertexEnumeration) {
  // Each priority step is a linear programme over the allocation polytope in (s, f, t);
  // solve each by brute-force vertex enumeration, independently of the mixer's method.
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> uf(-20.0, 60.0), um(-6.0, 6.0);
  int rp_saturated = 0, yaw_saturated = 0;
  for (int i = 0; i < 100; ++i) {
    const Rotors rotors = RandomQuad(rng);
    const double f = uf(rng);
    const Eigen::Vector3d M(um(rng), um(rng), 0.2 * um(rng));
    const MixResult r = Mixer(rotors).Mix(f, M);
    // Slack 1e-10 on O(10) N constraints: rounding in the 3x3 solves is ~1e-14.
    const double slack = 1e-10;

    // 1. Largest s over the polytope.
    double s_max = 0;
    for (const Eigen::Vector3d& x : Vertices(Polytope(rotors, M, {}), slack))
      s_max = std::max(s_max, x(0));
    // The slack lets vertices exceed the optimum by ~slack / |k|, |k| ~ 0.1..10.
    EXPECT_NEAR(r.rp_scale, s_max, 1e-8);

    // 2. At that s, the collective range; the mixer's f is the request clamped into it.
    double f_lo = std::numeric_limits<double>::infinity(), f_hi = -f_lo;
    for (const Eigen::Vector3d& x : Vertices(Polytope(rotors, M, {{0, r.rp_scale}}), slack)) {
      f_lo = std::min(f_lo, x(1));
      f_hi = std::max(f_hi, x(1));
    }
    ASSERT_LE(f_lo, f_hi);
    // At an optimal s the slice is thin and its ends move ~slack / |k_f| ~ 1e-9 N.
    EXPECT_NEAR(r.f_N_achieved, std::clamp(std::max(f, 0.0), f_lo, f_hi), 1e-7);

    // 3. With s and f fixed, the largest t.
    double t_max = 0;
    for (const Eigen::Vector3d& x :
         Vertices(Polytope(rotors, M, {{0, r.rp_scale}, {1, r.f_N_achieved}}), slack)) {
      t_max = std::max(t_max, x(2));
    }
    EXPECT_NEAR(r.yaw_scale, t_max, 1e-6);  // as above, through two fixed variables
    rp_saturated += r.rp_scale < 1.0;
    yaw_saturated += r.yaw_scale < 1.0;
  }
  // The draw exercises both saturated branches.
  EXPECT_GT(rp_saturated, 10);
  EXPECT_GT(yaw_saturated, 10);
}

TEST(MixerTest, RejectsSingularGeometryAndBadLimits) {
  Rotors collinear = XQuad(0.2, 10.0, 0.015);
  for (Rotor& r : collinear) r.p_BR.y() = 0.0;  // all on the x axis: no roll authority
  EXPECT_THROW(Mixer{collinear}, std::invalid_argument);

  Rotors same_spin = XQuad(0.2, 10.0, 0.015);
  for (Rotor& r : same_spin) r.yaw_coeff_m = 0.015;  // yaw row equals 0.015 x thrust row
  EXPECT_THROW(Mixer{same_spin}, std::invalid_argument);

  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    Rotors r = XQuad(0.2, 10.0, 0.015);
    r[2].f_max_N = bad;
    EXPECT_THROW(Mixer{r}, std::invalid_argument) << bad;
  }
  Rotors nan_position = XQuad(0.2, 10.0, 0.015);
  nan_position[1].p_BR.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Mixer{nan_position}, std::invalid_argument);

  const Mixer ok(XQuad(0.2, 10.0, 0.015));
  EXPECT_THROW(ok.Mix(std::numeric_limits<double>::quiet_NaN(), Eigen::Vector3d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(ok.Mix(1.0, Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0)),
               std::invalid_argument);
}

}  // namespace
}  // namespace saa::control
