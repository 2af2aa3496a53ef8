#include "sim/loop/provenance.h"

#include <fstream>
#include <string>

#include <mujoco/mujoco.h>

#include "sim/render/gl_context.h"

namespace saa::sim {
namespace {

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) == 0) {
      const auto c = line.find(':');
      if (c != std::string::npos && c + 2 <= line.size()) return line.substr(c + 2);
    }
  }
  return "unknown";
}

}  // namespace

nlohmann::json Provenance() {
  return {{"git_commit", GitCommit()},
          {"mujoco_version", mj_versionString()},
          {"gl_renderer", GlRendererString()},
          {"cpu_model", CpuModel()}};
}

}  // namespace saa::sim
