// The closed loop's rates as a scenario sets them, and whether they can be
// scheduled: every rate a whole number of physics steps per tick, and those that act
// inside a control step (perception, the depth camera, the log) landing on one.
#pragma once

#include <optional>
#include <string>

namespace saa::sim {

struct Scenario;

// Tick rates [Hz]; 0 for one not in use.
struct LoopRates {
  double physics_hz = 1000, control_hz = 500, log_hz = 100;
  double perception_hz = 0;  // the SAA's frames (0: SAA off)
  double depth_hz = 0;       // exploration's depth frames (0: no exploration)
};
LoopRates RatesOf(const Scenario& sc);

// A rate that cannot be scheduled: the scenario key and what is wrong with it.
struct RateProblem {
  std::string key;   // e.g. "saa.perception_hz"
  std::string what;  // e.g. "must divide rates.control_hz (250 Hz)"
};

// The first rate that is not a whole number of physics steps per tick, or whose
// tick does not fall on a control step (rates not in use are not checked).
std::optional<RateProblem> CheckRates(const LoopRates& r);

// Physics steps per tick of rate_hz, or nullopt unless a whole number >= 1.
std::optional<long> StepsPerTick(double physics_hz, double rate_hz);

}  // namespace saa::sim
