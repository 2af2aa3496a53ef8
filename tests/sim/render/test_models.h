// Compiles the renderer tests' inline MJCF through a MuJoCo virtual file system.
#pragma once

#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

namespace saa::sim::testing {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// The compiled model; throws std::runtime_error with MuJoCo's message on failure.
inline ModelPtr LoadModel(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();  // about 2 MB of file-name slots: not for the stack
  mj_defaultVFS(vfs.get());
  const char* file = "model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("mj_makeEmptyFileVFS failed");
  }
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), file)], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(file, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (m == nullptr) {
    throw std::runtime_error(std::string("mj_loadXML: ") + error);
  }
  return ModelPtr(m);
}

// Data at the model's initial pose, with kinematics and camera poses computed.
inline DataPtr MakeData(const mjModel* m) {
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  return DataPtr(d);
}

}  // namespace saa::sim::testing
