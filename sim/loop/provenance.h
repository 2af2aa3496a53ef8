// Where a result came from: code, library versions and machine.
#pragma once

#include <nlohmann/json.hpp>

namespace saa::sim {

const char* GitCommit();  // generated at build time (cmake/version.cmake)
// {git_commit, mujoco_version, gl_renderer, cpu_model}; the GL renderer is
// queried from the off-screen context, which this creates if needed.
nlohmann::json Provenance();

}  // namespace saa::sim
