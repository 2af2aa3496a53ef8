#include "sim/scenario/encounter_spec.h"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "sim/base/errors.h"
#include "sim/base/yaml_reader.h"

namespace saa::sim {
namespace {

// Every parameter's physical bound, so no draw can ask for what no encounter is.
constexpr Bound kAngle{-360, 360, "[deg] at most one turn either way"};
constexpr Bound kElevation{-90, 90, "[deg] from straight below to straight above"};
constexpr Bound kSpeed{0.01, 100, "[m/s] closing speed: from 1 cm/s to 100 m/s, beyond any object a multirotor meets"};
constexpr Bound kMiss{0, 100, "[m] miss distance at the CPA: beyond 100 m nothing is an encounter"};
constexpr Bound kRange{0.01, 1000, "[m] from the launch to the CPA: up to 1 km"};
constexpr Bound kTime{0, 1e6, "[s] within the longest run"};
constexpr Bound kLift{0.01, 1e6, "[s] the weight is cancelled from 10 ms to the longest run"};
constexpr Bound kAlong{0, 1e5, "[m] arc length along the nominal path, within the 100 km world"};
constexpr Bound kCross{-1000, 1000, "[m] to the left of the path, within 1 km"};
constexpr Bound kScale{0.01, 100, "scale of the placed body's primitive geoms, 1/100 to 100"};

const DrawnKey kThrowKeys[] = {{"object", std::nullopt, {}, DrawnKey::kName},
                               {"bearing_deg", 0.0, kAngle},
                               {"elevation_deg", 0.0, kElevation},
                               {"speed_mps", std::nullopt, kSpeed},
                               {"miss_m", 0.0, kMiss},
                               {"miss_dir_deg", 0.0, kAngle},
                               {"range_m", std::nullopt, kRange},
                               {"t_cpa_s", std::nullopt, kTime},
                               {"lift_s", std::nullopt, kLift, DrawnKey::kNumber, true}};  // absent: flight + 1 s
const DrawnKey kPlaceKeys[] = {{"object", std::nullopt, {}, DrawnKey::kName},
                               {"along_m", std::nullopt, kAlong},
                               {"cross_m", 0.0, kCross},
                               {"yaw_deg", 0.0, kAngle},
                               {"scale", 1.0, kScale}};

}  // namespace

EncounterSpec LoadEncounter(const YAML::Node& node, const std::string& file, const std::set<std::string>* overridden) {
  EncounterSpec spec;
  if (!node || node.IsNull()) return spec;
  YamlMap m(node, file, "encounter", overridden);
  spec.where = m.Where("");
  const std::string kind = m.RequireString("kind");
  if (kind != "throw" && kind != "place") m.Fail("kind", "expected 'throw' or 'place', got '" + kind + "'");
  spec.kind = kind == "throw" ? EncounterSpec::Kind::kThrow : EncounterSpec::Kind::kPlace;
  if (spec.kind == EncounterSpec::Kind::kThrow) {
    ReadDrawnBlock(m, kThrowKeys, "", " for kind throw", &spec.params);
  } else {
    ReadDrawnBlock(m, kPlaceKeys, "", " for kind place", &spec.params);
  }
  return spec;
}

}  // namespace saa::sim
