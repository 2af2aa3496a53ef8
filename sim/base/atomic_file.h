// Output files are written atomically: a temporary file beside the target, then a
// rename, so a crash or Ctrl-C never leaves a half-written result.
#pragma once

#include <string>

namespace saa::sim {

void WriteFileAtomic(const std::string& path, const std::string& contents);

}  // namespace saa::sim
