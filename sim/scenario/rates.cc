#include "sim/scenario/rates.h"

#include <cmath>
#include <sstream>

#include "sim/scenario/scenario.h"

namespace saa::sim {
namespace {

std::string Hz(double hz) {
  std::ostringstream os;
  os << hz << " Hz";
  return os.str();
}

}  // namespace

LoopRates RatesOf(const Scenario& sc) {
  LoopRates r;
  r.physics_hz = sc.rates.physics_hz;
  r.control_hz = sc.rates.control_hz;
  r.log_hz = sc.rates.log_hz;
  r.perception_hz = sc.saa.enabled ? sc.saa.common.perception_hz : 0;
  r.depth_hz = sc.explore.enabled ? sc.explore.depth_hz : 0;
  return r;
}

std::optional<long> StepsPerTick(double physics_hz, double rate_hz) {
  const double ratio = physics_hz / rate_hz;
  if (!std::isfinite(ratio) || ratio < 1 || ratio > 1e12 || std::abs(ratio - std::round(ratio)) > 1e-9) {
    return std::nullopt;
  }
  return std::lround(ratio);
}

std::optional<RateProblem> CheckRates(const LoopRates& r) {
  const double physics = r.physics_hz;
  const auto control = StepsPerTick(physics, r.control_hz);
  if (!control) return RateProblem{"rates.control_hz", "must divide rates.physics_hz (" + Hz(physics) + ")"};
  // A rate acting in the control step: whole physics steps, and a multiple of the control step.
  auto in_control = [&](const char* key, double hz) -> std::optional<RateProblem> {
    const auto n = StepsPerTick(physics, hz);
    if (!n) return RateProblem{key, "must divide rates.physics_hz (" + Hz(physics) + ")"};
    if (*n % *control) {
      return RateProblem{key, "must divide rates.control_hz (" + Hz(r.control_hz) +
                                  "): it acts in a control step, so its ticks must land on one"};
    }
    return std::nullopt;
  };
  if (auto p = in_control("rates.log_hz", r.log_hz)) return p;
  if (r.perception_hz > 0) {
    if (auto p = in_control("saa.perception_hz", r.perception_hz)) return p;
  }
  if (r.depth_hz > 0) {
    if (auto p = in_control("explore.depth_hz", r.depth_hz)) return p;
  }
  return std::nullopt;
}

}  // namespace saa::sim
