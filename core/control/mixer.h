// Rotor mixer: allocates the collective thrust f and moment M of the SE(3) controller
// (Lee, Leok, McClamroch, CDC 2010, section II: [f; M] = A [f_1..f_4] for a quadrotor)
// to four rotors with thrust limits [0, f_max] (DESIGN section 5).
//
// Priority when saturated (required by the project): roll/pitch first, then collective
// thrust, then yaw.
//  1. The roll/pitch moment is scaled by the largest factor in [0, 1] for which SOME
//     collective thrust (and some fraction in [0, 1] of the requested yaw) keeps every
//     rotor within [0, f_max].
//  2. The collective thrust is the one closest to the request (a negative request counts
//     as 0) that keeps every rotor within bounds with that roll/pitch moment (and some
//     yaw fraction). So at zero or negative f (e.g. upside-down, where f = F_d . R e3 < 0)
//     collective is raised just enough to deliver the roll/pitch moment, and the vehicle
//     can right itself.
//  3. The largest fraction in [0, 1] of the yaw moment that keeps every rotor within
//     bounds is added.
// Letting a fraction of the requested yaw count in steps 1-2 never costs roll/pitch or
// collective (fraction 0 is always allowed) and is what makes every feasible request come
// out unchanged: yaw can be what keeps a rotor in bounds under a large roll demand. With
// no yaw request it is exactly the rule without yaw. Each step is an exact optimisation
// over the rotors' linear constraints, for a general (not necessarily symmetric)
// allocation. Requests that fit are reproduced exactly (A * thrusts = [f; M]).
#pragma once

#include <array>

#include <Eigen/Core>

namespace saa::control {

// One rotor; its thrust acts along +z_B.
struct Rotor {
  Eigen::Vector3d p_BR = Eigen::Vector3d::Zero();  // rotor position from the CoM, body frame [m]
  double yaw_coeff_m = 0;  // reaction torque about +z_B per newton of thrust [N m / N]; sign = spin
  double f_max_N = 0;      // upper thrust limit [N]; the lower limit is 0 (no reverse thrust)
};

// What the mixer commands and what those commands deliver.
struct MixResult {
  Eigen::Vector4d f_N = Eigen::Vector4d::Zero();           // rotor thrusts, each in [0, f_max] [N]
  double f_N_achieved = 0;                                 // collective thrust they give [N]
  Eigen::Vector3d M_B_achieved = Eigen::Vector3d::Zero();  // moment they give, body frame [N m]
  double rp_scale = 1;   // fraction of the requested roll/pitch moment kept (1 = all)
  double yaw_scale = 1;  // fraction of the requested yaw moment kept (1 = all)
};

// Allocation matrix A with [f; Mx; My; Mz] = A * thrusts; column i is
// (1, y_i, -x_i, yaw_coeff_i): the moment of thrust f_i e3 at p_BR = (x_i, y_i, z_i) is
// p_BR x f_i e3 = f_i (y_i, -x_i, 0), plus the rotor's reaction torque about z_B.
class Mixer {
 public:
  // Throws std::invalid_argument if A is singular (reciprocal condition number below
  // 1e-9) or a thrust limit is not a positive finite number.
  explicit Mixer(const std::array<Rotor, 4>& rotors);

  // Rotor thrusts for collective f [N] and moment M_B [N m] under the priority above.
  // Throws std::invalid_argument on non-finite input.
  MixResult Mix(double f_N, const Eigen::Vector3d& M_B) const;

  const Eigen::Matrix4d& allocation() const { return A_; }

 private:
  Eigen::Matrix4d A_;        // allocation matrix
  Eigen::Matrix4d A_inv_;    // its inverse: column 0 thrusts per N of f, 1..3 per N m of M
  Eigen::Vector4d f_max_N_;  // per-rotor upper limits [N]
};

}  // namespace saa::control
