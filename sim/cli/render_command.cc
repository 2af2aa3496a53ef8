#include "sim/cli/render_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "core/stereo/block_matcher.h"
#include "core/stereo/reproject.h"
#include "core/stereo/score.h"
#include "sim/base/errors.h"
#include "sim/base/atomic_file.h"
#include "sim/render/renderer.h"
#include "sim/world/rig_discovery.h"
#include "sim/loop/runner.h"
#include "sim/base/image_files.h"

namespace saa::sim {
namespace {

cv::Mat1w DepthMillimetres(const cv::Mat1f& depth_m) {
  cv::Mat1w mm(depth_m.size(), 0);
  for (int y = 0; y < depth_m.rows; ++y) {
    for (int x = 0; x < depth_m.cols; ++x) {
      const float z = depth_m(y, x);
      if (std::isfinite(z) && z * 1000 < 65535) mm(y, x) = static_cast<uint16_t>(std::lround(z * 1000));
    }
  }
  return mm;
}

}  // namespace

int RunRenderCommand(const RenderCommand& cmd) {
  if (cmd.out_dir.empty()) throw InputError("render: --out DIR is required");
  if (!(cmd.time_s >= 0) || !std::isfinite(cmd.time_s)) throw InputError("render: --time must be >= 0");
  const Scenario scenario = LoadScenario(cmd.scenario, cmd.sets);
  if (cmd.time_s > scenario.duration_s) {
    throw InputError("render: --time " + std::to_string(cmd.time_s) + " is past the scenario's duration_s " +
                     std::to_string(scenario.duration_s));
  }
  Simulation sim(scenario);
  Renderer renderer(sim.model());
  const std::vector<RigBinding> rigs =
      DiscoverRigs(sim.model(), sim.vehicle().body_id, renderer.width(), renderer.height());
  if (rigs.empty()) throw InputError(scenario.vehicle.model_path + ": the vehicle has no <pair>_l/<pair>_r cameras");

  const RunResult flown = sim.Run(cmd.time_s);
  if (flown.outcome == Outcome::kCrash) {
    std::fprintf(stderr, "render: the run crashed before t=%g s: %s\n", cmd.time_s, flown.reason.c_str());
    return 3;
  }
  std::filesystem::create_directories(cmd.out_dir);
  renderer.UpdateScene(sim.data());
  stereo::CensusMatcher matcher;
  nlohmann::json scores;
  for (const RigBinding& b : rigs) {
    const RenderedView l = renderer.RenderCamera(b.cam_l, true, true);
    const RenderedView r = renderer.RenderCamera(b.cam_r, true, true);
    const std::string base = cmd.out_dir + "/" + b.rig.name;
    WriteImage(base + "_l.png", RgbToBgr(l.rgb));
    WriteImage(base + "_r.png", RgbToBgr(r.rgb));
    WriteImage(base + "_l_depth.png", DepthMillimetres(l.depth_m));
    WriteImage(base + "_r_depth.png", DepthMillimetres(r.depth_m));
    const cv::Mat1f ours = matcher.Compute(l.gray, r.gray);
    const cv::Mat1f gt = stereo::DisparityFromDepth(l.depth_m, b.rig.camera.f_px, b.rig.baseline_m);
    WriteImage(base + "_panel.png", StereoPanel(l.gray, ours, gt, matcher.params().num_disparities));
    const stereo::DisparityScore s = stereo::ScoreDisparity(ours, gt);
    scores[b.rig.name] = {{"bad1_pct", s.bad1_pct}, {"bad2_pct", s.bad2_pct}, {"density_pct", s.density_pct},
                          {"epe_px", s.epe_px}, {"valid_without_ground_truth", s.num_without_gt}};
    std::printf("%s: bad1 %.1f%%  bad2 %.1f%%  density %.1f%%  epe %.2f px\n", b.rig.name.c_str(), s.bad1_pct,
                s.bad2_pct, s.density_pct, s.epe_px);
  }
  WriteFileAtomic(cmd.out_dir + "/stereo_scores.json", scores.dump(2) + "\n");
  std::printf("render: t=%g s -> %s\n", cmd.time_s, cmd.out_dir.c_str());
  return 0;
}

}  // namespace saa::sim
