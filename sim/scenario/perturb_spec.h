// Perturbations a real flight has, drawn per run like `vary:` and `encounter:`
// (a scenario's `perturb:` block; README "Scenario files"). Both are off unless
// their block is given, so runs without one are unchanged.
//
// wind: a mean wind and gusts, applied through MuJoCo's own fluid model. MuJoCo
//   2.2.2 (mj_passive, inertia-box model) pushes every body with mass by
//     F_i = -1/2 rho A_i |u_i| u_i,  u = v_body - wind, per axis i of the body's
//     inertial frame, A_i the face of the box with the body's mass and inertia
//     (sides b_x = sqrt(6 (I_yy + I_zz - I_xx) / m), ...): drag with C_d = 1,
//   only when opt.density > 0, so the block sets opt.density (air) and opt.wind.
//   World bodies outside the vehicle are shielded (their geoms switched to the
//   ellipsoid fluid model with every coefficient zero): a thrown object keeps
//   the straight line its launch or encounter gave it, and the wind acts on the
//   vehicle only. Gusts are a first-order Gauss-Markov process per world axis,
//     g(t+dt) = a g(t) + sigma sqrt(1 - a^2) n,  a = exp(-dt / tau),  n ~ N(0, 1),
//   started stationary (g(0) ~ N(0, sigma^2)): the spectrum of the Dryden model's
//   longitudinal component (U.S. Department of Defense, MIL-F-8785C, "Flying
//   Qualities of Piloted Airplanes", 1980) with tau = L/V, here one tau for all
//   axes.
// state_noise: error in the state the guidance, the controller and the SAA
//   receive (the recorder keeps the truth): position and velocity each get a
//   bias fixed for the run plus a Gauss-Markov error with the same update
//   (tau 0: white, a fresh draw every control step), per world axis.
#pragma once

#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "sim/scenario/draws.h"

namespace YAML {
class Node;
}

namespace saa::sim {

struct Scenario;

using PerturbParam = DrawnParam;  // a number, a range [lo, hi] drawn uniformly, or {choices: [...]}

struct PerturbSpec {
  bool wind = false;         // a `wind:` block was given
  bool state_noise = false;  // a `state_noise:` block was given
  std::map<std::string, PerturbParam> params;  // "wind.speed_mps", "state_noise.tau_s", ...: every key of a given block
  bool enabled() const { return wind || state_noise; }
};

// Reads the `perturb:` block (absent or null: nothing enabled). Every number, range
// end and choice is checked against its bound. Throws InputError naming the key.
PerturbSpec LoadPerturb(const YAML::Node& node, const std::string& file, const std::set<std::string>* overridden);

// The values of one run, every parameter fixed.
struct WindValues {
  Eigen::Vector3d mean_W = Eigen::Vector3d::Zero();  // mean wind, world [m/s]
  double gust_sigma_xy_mps = 0;  // gust standard deviation, x and y [m/s]
  double gust_sigma_z_mps = 0;   // the same, z [m/s]
  double gust_tau_s = 2;         // gust correlation time [s]
  double density_kgpm3 = 1.204;  // air density [kg/m^3]
};
struct StateErrorValues {
  Eigen::Vector3d pos_sigma_m = Eigen::Vector3d::Zero();    // per world axis [m]
  Eigen::Vector3d vel_sigma_mps = Eigen::Vector3d::Zero();  // [m/s]
  Eigen::Vector3d pos_bias_m = Eigen::Vector3d::Zero();     // [m]
  Eigen::Vector3d vel_bias_mps = Eigen::Vector3d::Zero();   // [m/s]
  double tau_s = 1;  // correlation time of the noise [s]; 0: white per control step
};

}  // namespace saa::sim
