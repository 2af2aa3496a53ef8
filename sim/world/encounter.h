// An encounter (sim/scenario/encounter_spec.h) solved against the compiled world and
// applied to it: a throw becomes a launch event, a placement an edit of the model.
#pragma once

#include <mujoco/mujoco.h>

#include "sim/scenario/encounter_spec.h"

namespace saa::sim {

struct Scenario;

// Solves the encounter at every corner of its drawn ranges (each end of each
// range, each choice) against the compiled world, before any run. Throws
// InputError naming the key: a body missing or not free, a launch before t = 0,
// a CPA after the run, a launch point under the ground, a lift too short, a
// placement beyond the path.
void CheckEncounter(const Scenario& sc);

// Before a run: draws what is still undrawn (a single `saa_sim run` of a file with
// ranges) from the scenario's seed as a batch's first repeat would, solves, and
// makes the result an ordinary launch event (throw, appended to sc->events) or an
// edit of m (place); fills sc->encounter.record. No-op without an encounter.
void ApplyEncounter(mjModel* m, Scenario* sc);

}  // namespace saa::sim
