// `saa_sim render`: the six camera images, ground-truth depth and a diagnostic
// panel per stereo pair at one moment of a scenario.
#pragma once

#include <string>
#include <vector>

namespace saa::sim {

struct RenderCommand {
  std::string scenario;
  double time_s = 0;              // --time: sim time to render at [s]
  std::string out_dir;            // --out
  std::vector<std::string> sets;  // --set
};

// Flies the scenario to time_s, then writes DIR/<camera>.png, DIR/<camera>_depth.png
// (16-bit, millimetres, 0 = nothing within range), DIR/<pair>_panel.png and
// DIR/stereo_scores.json. Bad input throws InputError before anything is written.
int RunRenderCommand(const RenderCommand& cmd);

}  // namespace saa::sim
