// Encounter generators: a scenario's `encounter:` block makes each run a different
// encounter, its ranges and choices drawn with the run's other draws
// (sim/scenario/draws.h).
//
// kind: throw  A free world body is thrown so that, were the drone to fly its
//   mission unperturbed, the two would pass at miss_m at t_cpa_s. The encounter
//   is given at the closest point of approach (CPA) and solved backwards along
//   the object's straight path (its weight is cancelled for lift_s, as `launch`
//   events do), so every draw is a real encounter whatever the mission:
//     u      = Rz(yaw_D) (cos e cos b, cos e sin b, sin e)  where the object comes from
//     v_rel  = -speed u,  v_obj = v_rel + v_D(t_cpa)
//     r_cpa  = miss (cos phi e1 + sin phi e2),  e1 = z x u / |z x u|, e2 = u x e1
//     t_launch = t_cpa - sqrt(range^2 - miss^2) / speed
//     p_launch = p_D(t_cpa) + r_cpa - v_obj (t_cpa - t_launch)
//   with (b, e) = (bearing_deg, elevation_deg) in the drone's heading frame at the
//   CPA (0 ahead, +90 left, elevation up), phi = miss_dir_deg (0: the offset lies
//   horizontal, to the left of the line of approach), and p_D, v_D, yaw_D the
//   nominal mission reference (the same guidance the run flies, without SAA).
//   This is the encounter-model practice of aviation's detect-and-avoid
//   evaluation (Kochenderfer, Edwards, Espindle, Kuchar, Griffith, "Airspace
//   Encounter Models for Estimating Collision Risk", J. Guidance, Control, and
//   Dynamics 2010: encounters specified at the CPA by miss distance and geometry).
// kind: place  A world body (a trunk, a pole, a wall with a gap) is put on the
//   nominal path at arc length along_m, cross_m to its left, turned yaw_deg from
//   the path's direction and scaled by scale (primitive geom sizes and offsets),
//   in the compiled model before the run.
//
// Every parameter is a number, a range [lo, hi] drawn uniformly, or
// {choices: [...]}; `object` is a body name or {choices: [names]}.
#pragma once

#include <map>
#include <set>
#include <string>

#include "sim/scenario/draws.h"

namespace YAML {
class Node;
}

namespace saa::sim {

struct Scenario;

using EncounterParam = DrawnParam;

struct EncounterSpec {
  enum class Kind { kNone, kThrow, kPlace };
  Kind kind = Kind::kNone;
  std::string where;                             // the block, for messages
  std::map<std::string, EncounterParam> params;  // by key: object, bearing_deg, ...
  bool enabled() const { return kind != Kind::kNone; }
};

// Reads the `encounter:` block (absent or null: kind kNone). Throws InputError
// naming the file, line and key.
EncounterSpec LoadEncounter(const YAML::Node& node, const std::string& file, const std::set<std::string>* overridden);

}  // namespace saa::sim
