// Every rate of the closed loop (sim/scenario/rates.h), as whole numbers of physics
// steps. The loop runs physics each step and the controller every control tick;
// perception, the depth camera and the log act inside a control step.
#pragma once

#include "sim/scenario/rates.h"

namespace saa::sim {

class Schedule {
 public:
  // Throws std::invalid_argument with CheckRates' message for a bad rate (the loader
  // has already turned those into InputError).
  Schedule(const LoopRates& rates, double t_stop_s);

  long steps() const { return steps_; }                    // physics steps to run
  long steps_per_control() const { return per_control_; }  // physics steps per control tick
  bool control(long k) const { return k % per_control_ == 0; }
  bool perception(long k) const { return per_frame_ > 0 && k % per_frame_ == 0; }
  bool depth(long k) const { return per_depth_ > 0 && k % per_depth_ == 0; }
  bool log(long k) const { return k % per_log_ == 0; }

 private:
  long steps_ = 0;
  long per_control_ = 1, per_log_ = 1;
  long per_frame_ = 0, per_depth_ = 0;  // 0: not in use
};

}  // namespace saa::sim
