// The renderer tests' inline MJCF, compiled with sim/world/mujoco_model.h.
#pragma once

#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

#include "sim/world/mujoco_model.h"

namespace saa::sim::testing {

using sim::DataPtr;
using sim::ModelPtr;

// The compiled model; throws std::runtime_error with MuJoCo's message on failure.
inline ModelPtr LoadModel(const std::string& xml) {
  std::string error;
  ModelPtr m = sim::CompileMjcf(xml, &error);
  if (!m) throw std::runtime_error("mj_loadXML: " + error);
  return m;
}

// Data at the model's initial pose, with kinematics and camera poses computed.
inline DataPtr MakeData(const mjModel* m) {
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  return DataPtr(d);
}

}  // namespace saa::sim::testing
