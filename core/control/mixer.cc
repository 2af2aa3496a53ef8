// Rotor mixer for the SE(3) controller of Lee, Leok, McClamroch, CDC 2010: inverts
// the allocation of their section II, [f; M] = A [f_1..f_4], with the project's saturation
// priority (roll/pitch, then collective, then yaw; see mixer.h).
//
// With a = thrusts per N of collective, r = thrusts of the requested roll/pitch moment
// and y = thrusts of the requested yaw moment, the rotors get a f + s r + t y, and every
// rotor bound is a linear inequality in (s, f, t). Each priority step is an exact
// optimisation of one variable over that small polytope, done by Fourier-Motzkin
// elimination of the others (a dozen inequalities, so a few hundred flops).
#include "core/control/mixer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/LU>
#include <Eigen/SVD>

namespace saa::control {
namespace {

// Below this reciprocal condition number A cannot be trusted to allocate moments.
constexpr double kMinRcond = 1e-9;

// Variables of the allocation polytope: roll/pitch scale, collective [N], yaw scale.
constexpr int kS = 0, kF = 1, kT = 2;

// One half-space k . (s, f, t) <= e.
struct HalfSpace {
  Eigen::Vector3d k;
  double e;
};
using System = std::vector<HalfSpace>;

// Fourier-Motzkin: the half-spaces whose intersection is the projection of the
// system's solution set along variable var.
System Eliminate(const System& in, int var) {
  System out;
  for (const HalfSpace& h : in) {
    if (h.k(var) == 0) out.push_back(h);
  }
  for (const HalfSpace& p : in) {
    if (p.k(var) <= 0) continue;
    for (const HalfSpace& n : in) {
      if (n.k(var) >= 0) continue;
      // (-n_var) p + p_var n has no var term.
      HalfSpace c{-n.k(var) * p.k + p.k(var) * n.k, -n.k(var) * p.e + p.k(var) * n.e};
      c.k(var) = 0;
      out.push_back(c);
    }
  }
  return out;
}

// The system with var fixed at value.
System Substitute(System sys, int var, double value) {
  for (HalfSpace& h : sys) {
    h.e -= h.k(var) * value;
    h.k(var) = 0;
  }
  return sys;
}

// The value closest to x that var may take in a system where var is the only variable
// left. At an optimum of an earlier step the interval may be a single point that
// rounding has turned inside out; its midpoint is then the answer.
double ClosestFeasible(const System& sys, int var, double x) {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (const HalfSpace& h : sys) {
    if (h.k(var) > 0) hi = std::min(hi, h.e / h.k(var));
    if (h.k(var) < 0) lo = std::max(lo, h.e / h.k(var));
  }
  return lo <= hi ? std::clamp(x, lo, hi) : 0.5 * (lo + hi);
}

}  // namespace

Mixer::Mixer(const std::array<Rotor, 4>& rotors) {
  for (int i = 0; i < 4; ++i) {
    const Rotor& r = rotors[i];
    if (!(std::isfinite(r.f_max_N) && r.f_max_N > 0)) {
      throw std::invalid_argument("Mixer: rotor " + std::to_string(i) +
                                  " needs a positive finite f_max_N, got " +
                                  std::to_string(r.f_max_N));
    }
    A_.col(i) << 1.0, r.p_BR.y(), -r.p_BR.x(), r.yaw_coeff_m;
    f_max_N_(i) = r.f_max_N;
  }
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(A_);
  const Eigen::Vector4d sigma = svd.singularValues();
  const double rcond = sigma(3) / sigma(0);
  // Written so that a NaN rcond (non-finite geometry) throws too.
  if (!(rcond >= kMinRcond)) {
    throw std::invalid_argument(
        "Mixer: allocation matrix is singular (rotor positions and yaw coefficients "
        "cannot produce independent thrust, roll, pitch and yaw); reciprocal condition " +
        std::to_string(rcond));
  }
  A_inv_ = A_.inverse();
}

MixResult Mixer::Mix(double f_N, const Eigen::Vector3d& M_B) const {
  if (!std::isfinite(f_N) || !M_B.allFinite()) {
    throw std::invalid_argument("Mixer::Mix: non-finite thrust or moment request");
  }
  const Eigen::Vector4d a = A_inv_.col(0);
  const Eigen::Vector4d r = A_inv_.col(1) * M_B.x() + A_inv_.col(2) * M_B.y();
  const Eigen::Vector4d y = A_inv_.col(3) * M_B.z();

  // 0 <= a_i f + s r_i + t y_i <= f_max_i, and s, t in [0, 1].
  System sys;
  for (int i = 0; i < 4; ++i) {
    sys.push_back({{r(i), a(i), y(i)}, f_max_N_(i)});
    sys.push_back({{-r(i), -a(i), -y(i)}, 0.0});
  }
  for (int var : {kS, kT}) {
    sys.push_back({Eigen::Vector3d::Unit(var), 1.0});
    sys.push_back({-Eigen::Vector3d::Unit(var), 0.0});
  }
  // The scales are clamped against the rounding of a crossed interval's midpoint.
  // 1. Largest roll/pitch scale for which some collective and yaw fraction fit.
  const double s =
      std::clamp(ClosestFeasible(Eliminate(Eliminate(sys, kF), kT), kS, 1.0), 0.0, 1.0);
  // 2. Collective closest to the request with that roll/pitch. The collective is the sum
  // of non-negative thrusts, so a negative request clamps up to at least 0 by itself.
  const System ft = Substitute(sys, kS, s);
  const double f = ClosestFeasible(Eliminate(ft, kT), kF, f_N);
  // 3. Largest yaw fraction on top.
  const double t = std::clamp(ClosestFeasible(Substitute(ft, kF, f), kT, 1.0), 0.0, 1.0);

  MixResult out;
  // The clamp only removes rounding at active bounds.
  out.f_N = (a * f + r * s + y * t).cwiseMax(0.0).cwiseMin(f_max_N_);
  const Eigen::Vector4d wrench = A_ * out.f_N;
  out.f_N_achieved = wrench(0);
  out.M_B_achieved = wrench.tail<3>();
  out.rp_scale = s;
  out.yaw_scale = t;
  return out;
}

}  // namespace saa::control
