#include "sim/scenario/perturb_spec.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "sim/base/errors.h"
#include "sim/base/yaml_reader.h"

namespace saa::sim {
namespace {

constexpr Bound kWindSpeed{0, 30, "[m/s] mean wind: past 30 m/s (a storm) no multirotor flies"};
constexpr Bound kWindVertical{-10, 10, "[m/s] up- and downdrafts near the ground stay within a few m/s"};
constexpr Bound kDirectionDeg{-360, 360, "[deg] at most one turn either way"};
constexpr Bound kGustSigma{0, 10, "[m/s] per axis; the Dryden model's severe low-altitude turbulence is about 3 m/s"};
constexpr Bound kTau{1e-2, 1e3, "[s] correlation time: from a few control steps to longer than any run"};
constexpr Bound kDensity{0, 2, "[kg/m^3] air: 1.225 at sea level (ISA), under 1.6 anywhere on Earth; 0 turns drag off"};
constexpr Bound kPosSigma{0, 10, "[m] per axis: uncorrected GNSS is 1-3 m; past 10 m no estimate flies near obstacles"};
constexpr Bound kVelSigma{0, 10, "[m/s] per axis: past 10 m/s the error exceeds the vehicle's speed"};
constexpr Bound kPosBias{-10, 10, "[m] per axis, as the sigma"};
constexpr Bound kVelBias{-10, 10, "[m/s] per axis, as the sigma"};
constexpr Bound kNoiseTau{0, 1e3, "[s] 0: white (a fresh error every control step), up to longer than any run"};

const DrawnKey kWindKeys[] = {{"speed_mps", 0.0, kWindSpeed},
                              {"toward_deg", 0.0, kDirectionDeg},
                              {"vertical_mps", 0.0, kWindVertical},
                              {"gust_sigma_xy_mps", 0.0, kGustSigma},
                              {"gust_sigma_z_mps", 0.0, kGustSigma},
                              {"gust_tau_s", WindValues{}.gust_tau_s, kTau},
                              {"density_kgpm3", WindValues{}.density_kgpm3, kDensity}};
const DrawnKey kStateKeys[] = {{"pos_sigma_x_m", 0.0, kPosSigma},   {"pos_sigma_y_m", 0.0, kPosSigma},
                               {"pos_sigma_z_m", 0.0, kPosSigma},   {"vel_sigma_x_mps", 0.0, kVelSigma},
                               {"vel_sigma_y_mps", 0.0, kVelSigma}, {"vel_sigma_z_mps", 0.0, kVelSigma},
                               {"pos_bias_x_m", 0.0, kPosBias},     {"pos_bias_y_m", 0.0, kPosBias},
                               {"pos_bias_z_m", 0.0, kPosBias},     {"vel_bias_x_mps", 0.0, kVelBias},
                               {"vel_bias_y_mps", 0.0, kVelBias},   {"vel_bias_z_mps", 0.0, kVelBias},
                               {"tau_s", StateErrorValues{}.tau_s, kNoiseTau}};

}  // namespace

PerturbSpec LoadPerturb(const YAML::Node& node, const std::string& file, const std::set<std::string>* overridden) {
  PerturbSpec spec;
  if (!node || node.IsNull()) return spec;
  YamlMap m(node, file, "perturb", overridden);
  if (!node.IsMap()) m.Fail("", "expected a mapping with wind: {...} and/or state_noise: {...}");
  for (const char* block : {"wind", "state_noise"}) {
    const YAML::Node n = node[block];
    if (n && !n.IsNull() && !n.IsMap()) m.Fail(block, "expected a mapping of its keys (README: Scenario files)");
  }
  spec.wind = node["wind"] && !node["wind"].IsNull();
  spec.state_noise = node["state_noise"] && !node["state_noise"].IsNull();
  if (spec.wind) {
    YamlMap w = m.Sub("wind");
    ReadDrawnBlock(w, kWindKeys, "wind.", "", &spec.params);
  }
  if (spec.state_noise) {
    YamlMap n = m.Sub("state_noise");
    ReadDrawnBlock(n, kStateKeys, "state_noise.", "", &spec.params);
  }
  (void)m.Raw("wind");
  (void)m.Raw("state_noise");
  m.Finish();  // any other key
  return spec;
}

}  // namespace saa::sim
