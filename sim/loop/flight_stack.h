// The vehicle between the reference and MuJoCo: the geometric SE(3) controller (Lee,
// Leok, McClamroch, CDC 2010) and the mixer at the control rate, and each rotor's
// first-order thrust lag at the physics rate.
#pragma once

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "core/control/lee_controller.h"
#include "core/control/mixer.h"
#include "sim/world/world.h"

namespace saa::sim {

class FlightStack {
 public:
  // Rotors start trimmed for hover, as if the vehicle had been flying. dt: physics step [s].
  FlightStack(const Vehicle& vehicle, const control::LeeGains& gains, double dt);

  // A control tick: the rotor thrusts commanded for the state and reference.
  void Control(const control::BodyState& s, const control::FlatReference& ref);
  // A physics step: the rotors lag toward the command; their thrust goes to d->ctrl.
  void Actuate(mjData* d);

  const Eigen::VectorXd& thrust_N() const { return thrust_; }  // actual rotor thrusts, config order [N]

 private:
  const Vehicle& vehicle_;
  control::LeeGains gains_;
  control::Mixer mixer_;
  double lag_alpha_;                 // exact discretisation of the lag over one step: 1 - e^(-dt/tau)
  Eigen::VectorXd thrust_, thrust_cmd_;  // actual and commanded rotor thrusts [N]
};

}  // namespace saa::sim
