#include "core/saa/algorithm.h"

namespace saa {

const char* ActionName(Action a) {
  switch (a) {
    case Action::kContinue: return "continue";
    case Action::kAvoid: return "avoid";
    case Action::kBrake: return "brake";
  }
  return "continue";
}

}  // namespace saa
