#include "sim/loop/schedule.h"

#include <cmath>
#include <stdexcept>

namespace saa::sim {

Schedule::Schedule(const LoopRates& r, double t_stop_s) {
  if (const auto p = CheckRates(r)) throw std::invalid_argument(p->key + " " + p->what);
  const double physics = r.physics_hz;
  per_control_ = *StepsPerTick(physics, r.control_hz);
  per_log_ = *StepsPerTick(physics, r.log_hz);
  if (r.perception_hz > 0) per_frame_ = *StepsPerTick(physics, r.perception_hz);
  if (r.depth_hz > 0) per_depth_ = *StepsPerTick(physics, r.depth_hz);
  steps_ = std::lround(t_stop_s * physics);
}

}  // namespace saa::sim
