#include "sim/loop/flight_stack.h"

#include <cmath>

namespace saa::sim {

FlightStack::FlightStack(const Vehicle& vehicle, const control::LeeGains& gains, double dt)
    : vehicle_(vehicle),
      gains_(gains),
      mixer_(vehicle.rotors),
      lag_alpha_(1.0 - std::exp(-dt / vehicle.motor_tau_s)) {
  thrust_ = mixer_.Mix(vehicle.body.mass_kg * control::kGravity, Eigen::Vector3d::Zero()).f_N;
  thrust_cmd_ = thrust_;
}

void FlightStack::Control(const control::BodyState& s, const control::FlatReference& ref) {
  const control::ControlOutput out = control::LeeControl(vehicle_.body, gains_, s, ref);
  thrust_cmd_ = mixer_.Mix(out.f_N, out.M_B).f_N;
}

void FlightStack::Actuate(mjData* d) {
  thrust_ += lag_alpha_ * (thrust_cmd_ - thrust_);
  for (int i = 0; i < thrust_.size(); ++i) d->ctrl[vehicle_.actuator_ids[i]] = thrust_(i) * vehicle_.ctrl_per_n[i];
}

}  // namespace saa::sim
