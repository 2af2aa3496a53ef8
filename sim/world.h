// The MuJoCo side of a scenario: the world MJCF with the vehicle MJCF added, and
// the vehicle's rotors, mass and inertia read from the compiled model.
#pragma once

#include <array>
#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "core/control/lee_controller.h"
#include "core/control/mixer.h"
#include "sim/mujoco_model.h"
#include "sim/scenario.h"

namespace saa::sim {


// Compiles world + vehicle into one model (both MJCF files are included into a
// composed document; their own relative file references are not supported, so
// worlds use builtin textures). Throws InputError with MuJoCo's message.
ModelPtr LoadComposedModel(const std::string& world_path, const std::string& vehicle_model_path);

// A quadrotor bound to a compiled model.
struct Vehicle {
  int body_id = -1;                      // the free body
  int qpos_adr = -1, qvel_adr = -1;      // its free joint's slots
  std::array<int, 4> actuator_ids{};     // rotor actuators, in config order
  std::array<double, 4> ctrl_per_n{};    // actuator control per newton of thrust (1/gear_z)
  std::array<control::Rotor, 4> rotors;  // geometry and limits, about the CoM
  control::RigidBodyParams body;         // mass and inertia of the vehicle's subtree
  double motor_tau_s = 0.03;             // rotor lag [s]
};

// Reads rotors, limits, mass and inertia from the model; the config fills in only
// what the MJCF does not state. Throws InputError naming the actuator or body.
Vehicle BindVehicle(const mjModel* m, const VehicleConfig& config);

}  // namespace saa::sim
