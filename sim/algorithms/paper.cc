// `saa.algorithm: paper` (core/saa/paper.h): Godaliyadda, Kwon, Moore, Cheng's
// Algorithm 1 as written. Its keys: the front end's (cc, temporal, min_altitude_m) and
// saa.avoid (the bubble and the search lattice).
#include "core/saa/paper.h"

#include "sim/algorithms/front_end_blocks.h"
#include "sim/algorithms/registry.h"

namespace saa::sim {
namespace {

PaperParams LoadPaper(YamlMap& saa, const SaaCommon& common) {
  constexpr Bound kBubbleM{1e-2, 100, "[m] a safety bubble from 1 cm to 100 m"};
  constexpr Bound kSpacingM{1e-3, 10, "[m] lattice spacing from 1 mm to 10 m"};
  PaperParams p;
  p.front = LoadFrontEnd(saa, common);
  p.min_altitude_m = LoadMinAltitude(saa, p.min_altitude_m);
  p.stereo = common.stereo;
  p.threads = common.threads;
  YamlMap a = saa.Sub("avoid");
  p.avoid.bubble_radius_m = a.GetInRange("bubble_radius_m", p.avoid.bubble_radius_m, kBubbleM);
  p.avoid.lattice_spacing_m = a.GetInRange("lattice_spacing_m", common.grid.roi_cell_m / 2, kSpacingM);
  p.avoid.min_radius_m = a.GetInRange("min_radius_m", common.grid.roi_cell_m / 2, kSpacingM);
  try {
    // The largest search lattice a frame builds: the bubble's, at this spacing.
    (void)avoid::SearchLatticeSize(p.avoid.bubble_radius_m, p.avoid.lattice_spacing_m);
  } catch (const std::invalid_argument& e) {
    a.Fail(a.Has("lattice_spacing_m") ? "lattice_spacing_m" : "bubble_radius_m", e.what());
  }
  a.Finish();
  return p;
}

std::vector<std::string> PaperKeys() {
  std::vector<std::string> k = FrontEndKeys();
  k.push_back("avoid");
  return k;
}

const bool kRegistered = RegisterAlgorithm({
    "paper",
    PaperKeys(),
    "",
    "",
    [](YamlMap& saa, const SaaCommon& common) -> std::any { return LoadPaper(saa, common); },
    [](const std::any& p) { return std::any_cast<const PaperParams&>(p).avoid.bubble_radius_m; },
    [](const AlgorithmSetup& s) -> std::unique_ptr<Algorithm> {
      return std::make_unique<PaperAlgorithm>(s.rigs, std::any_cast<const PaperParams&>(s.params));
    },
});

}  // namespace
}  // namespace saa::sim
