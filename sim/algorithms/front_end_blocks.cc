#include "sim/algorithms/front_end_blocks.h"

namespace saa::sim {

FrontEndParams LoadFrontEnd(YamlMap& saa, const SaaCommon& common) {
  FrontEndParams p;
  p.grid = common.grid;
  YamlMap cc = saa.Sub("cc");
  p.cc.enabled = cc.GetBool("enabled", p.cc.enabled);
  p.cc.connectivity = cc.GetWholeNumber("connectivity", p.cc.connectivity, 6, 26);
  if (p.cc.connectivity != 6 && p.cc.connectivity != 18 && p.cc.connectivity != 26) {
    cc.Fail("connectivity", "expected 6, 18 or 26");
  }
  p.cc.min_cells = cc.GetWholeNumber("min_cells", p.cc.min_cells, 1, 100000);
  cc.Finish();
  YamlMap t = saa.Sub("temporal");
  p.temporal.grid_cell_m = p.grid.roi_cell_m;  // D_grid is one number
  p.temporal.probability_threshold = t.GetPositive("probability_threshold", p.temporal.probability_threshold);
  if (p.temporal.probability_threshold > 1) t.Fail("probability_threshold", "expected T in (0, 1]");
  p.temporal.history_frames = t.GetWholeNumber("history_frames", p.temporal.history_frames, 1, 1000);
  p.temporal.use_quantile = t.GetBool("use_quantile", p.temporal.use_quantile);
  p.temporal.quantile = t.GetPositive("quantile", p.temporal.quantile);
  if (p.temporal.quantile > 1) t.Fail("quantile", "expected a quantile in (0, 1]");
  p.temporal.ego_motion_compensation = t.GetBool("ego_motion_compensation", p.temporal.ego_motion_compensation);
  t.Finish();
  return p;
}

double LoadMinAltitude(YamlMap& saa, double fallback) {
  constexpr Bound kAltitude{0, 1e4, "[m] up to 10 km"};
  return saa.GetInRange("min_altitude_m", fallback, kAltitude);
}

}  // namespace saa::sim
