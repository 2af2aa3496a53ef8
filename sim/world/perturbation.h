// The perturbations of one run (sim/scenario/perturb_spec.h) applied to the world:
// wind through MuJoCo's fluid model, and the error in the state the vehicle's
// guidance, controller and SAA receive.
#pragma once

#include <mujoco/mujoco.h>

#include <map>
#include <random>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/control/lee_controller.h"
#include "sim/scenario/perturb_spec.h"

namespace saa::sim {

struct Scenario;

// A first-order Gauss-Markov process per axis, stationary from its first sample.
class GaussMarkov3 {
 public:
  GaussMarkov3() = default;
  GaussMarkov3(const Eigen::Vector3d& sigma, double tau_s, std::mt19937_64* rng);
  // Advances by dt [s] and returns the new value.
  const Eigen::Vector3d& Step(double dt, std::mt19937_64* rng);
  const Eigen::Vector3d& value() const { return x_; }

 private:
  Eigen::Vector3d sigma_ = Eigen::Vector3d::Zero(), x_ = Eigen::Vector3d::Zero();
  double tau_s_ = 0;
};

// The perturbations of one run. Inert (and touching nothing) when the scenario has no `perturb:`.
class Perturbation {
 public:
  // Takes the resolved values (nothing left drawn: sim/scenario/draws.h Resolve), sets
  // m's density and wind and shields the world bodies.
  Perturbation(mjModel* m, int vehicle_body_id, const Scenario& sc);

  bool enabled() const { return spec_enabled_; }
  // At a control tick: advances the gusts by dt [s] and sets m->opt.wind.
  void Wind(mjModel* m, double dt);
  // At a control tick: the state the guidance, controller and SAA receive; dt [s] since the last.
  control::BodyState Sense(const control::BodyState& truth, double dt);
  // metrics.json `perturb`: the values flown and what the run saw of them.
  nlohmann::json Record() const;

  const WindValues& wind() const { return wind_; }
  const StateErrorValues& state_error() const { return state_; }

 private:
  bool spec_enabled_ = false, wind_on_ = false, state_on_ = false;
  std::map<std::string, double> values_;  // by key, as flown
  WindValues wind_;
  StateErrorValues state_;
  std::mt19937_64 wind_rng_, state_rng_;  // separate, so one block does not move the other's draws
  GaussMarkov3 gust_, pos_noise_, vel_noise_;
  // What the run saw: sums for RMS and extremes.
  long wind_samples_ = 0, state_samples_ = 0;
  Eigen::Vector3d gust_sq_ = Eigen::Vector3d::Zero(), pos_err_sq_ = Eigen::Vector3d::Zero(),
                  vel_err_sq_ = Eigen::Vector3d::Zero();
  double max_wind_mps_ = 0;
};

}  // namespace saa::sim
