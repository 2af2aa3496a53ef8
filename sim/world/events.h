// Scripted events (sim/scenario/event.h) bound to a compiled model and applied as
// simulated time reaches them.
#pragma once

#include <optional>
#include <utility>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "sim/scenario/event.h"

namespace saa::sim {

// An event bound to a compiled model.
struct BoundEvent {
  Event event;
  int body_id = -1;
  int qpos_adr = -1, qvel_adr = -1;  // free joint slots, or -1
  int mocap_id = -1;                 // mocap index, or -1
  double weight_n = 0;               // the body subtree's weight [N]
};

// Checks that each event's body exists and can be moved (a free joint for launch;
// a free joint or mocap for teleport). Throws InputError naming the scenario key.
std::vector<BoundEvent> BindEvents(const mjModel* m, const std::vector<Event>& events,
                                   const std::string& where);

// Applies e to d (positions and velocities; call mj_forward after if needed). A launch
// with lift_s > 0 also sets an upward applied force equal to the body's weight;
// EndLift removes it.
void ApplyEvent(mjData* d, const BoundEvent& e);
void EndLift(mjData* d, const BoundEvent& e);

// The scenario's events in time order, applied as simulated time reaches them.
class EventTimeline {
 public:
  explicit EventTimeline(std::vector<BoundEvent> events);  // any order; ties keep theirs
  // Applies what is due by time t (within half a physics step dt) to d: events, each
  // followed by mj_forward, and the ends of lifts.
  void Advance(const mjModel* m, mjData* d, double t, double dt);

 private:
  std::vector<BoundEvent> events_;  // by time
  size_t next_ = 0;                 // the first not applied
  std::vector<std::pair<double, const BoundEvent*>> lifts_;  // (when the lift ends [s], its launch)
};

}  // namespace saa::sim
