// The error type for bad user input: a scenario, model or command-line problem.
// saa_sim prints what() as one line and exits with code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace saa::sim {

struct InputError : std::runtime_error {
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace saa::sim
