// The `saa:` blocks of the paper's front end (core/saa/front_end.h) that both built-in
// algorithms read: saa.cc (the connected-component filter), saa.temporal (the temporal
// filter) and saa.min_altitude_m (the setpoints' floor above the ground).
#pragma once

#include "core/saa/front_end.h"
#include "sim/algorithms/registry.h"
#include "sim/base/yaml_reader.h"

namespace saa::sim {

// The keys these blocks take in `saa:`.
inline std::vector<std::string> FrontEndKeys() { return {"cc", "temporal", "min_altitude_m"}; }

// The front end's parameters: the common grid, saa.cc and saa.temporal.
FrontEndParams LoadFrontEnd(YamlMap& saa, const SaaCommon& common);
// saa.min_altitude_m [m].
double LoadMinAltitude(YamlMap& saa, double fallback);

}  // namespace saa::sim
