// Owning handles for MuJoCo models and data, and compiling MJCF held in memory.
// Header-only, so the renderer's tests can use it without the simulator library.
#pragma once

#include <cstring>
#include <memory>
#include <string>

#include <mujoco/mujoco.h>

namespace saa::sim {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Compiles an MJCF document given as text. It lives in a VFS with no directory,
// so include paths must be absolute. Null on failure, with MuJoCo's message
// (newlines folded) in *error.
inline ModelPtr CompileMjcf(const std::string& xml, std::string* error) {
  auto vfs = std::make_unique<mjVFS>();  // about 2 MB of file-name slots: not for the stack
  mj_defaultVFS(vfs.get());
  const char* kName = "document.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(xml.size())) != 0) {
    *error = "cannot allocate the in-memory model file";
    return nullptr;
  }
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), kName)], xml.data(), xml.size());
  char buf[1024] = "";
  mjModel* m = mj_loadXML(kName, vfs.get(), buf, sizeof(buf));
  mj_deleteVFS(vfs.get());
  *error = buf;
  for (char& c : *error) {
    if (c == '\n') c = ' ';
  }
  return ModelPtr(m);
}

}  // namespace saa::sim
