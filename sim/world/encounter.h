// An encounter (sim/scenario/encounter_spec.h) solved against the compiled world and
// applied to it: a throw becomes a launch event, a placement an edit of the model.
#pragma once

#include <mujoco/mujoco.h>

#include <optional>

#include <nlohmann/json.hpp>

#include "sim/scenario/encounter_spec.h"
#include "sim/scenario/event.h"

namespace saa::sim {

struct Scenario;

// Solves the encounter at every corner of its drawn ranges (each end of each
// range, each choice) against the compiled world, before any run. Throws
// InputError naming the key: a body missing or not free, a launch before t = 0,
// a CPA after the run, a launch point under the ground, a lift too short, a
// placement beyond the path.
void CheckEncounter(const Scenario& sc);

// A resolved encounter (nothing left drawn: sim/scenario/draws.h Resolve) solved for a
// run: a throw becomes a launch event to add after the scenario's own, a placement an
// edit of m; record: metrics.json's `encounter`. Nothing without an encounter.
struct AppliedEncounter {
  std::optional<Event> launch;
  nlohmann::json record;  // null without an encounter
};
AppliedEncounter ApplyEncounter(mjModel* m, const Scenario& sc);

}  // namespace saa::sim
