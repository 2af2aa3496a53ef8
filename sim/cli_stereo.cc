#include "sim/cli_stereo.h"

#include <cstdio>
#include <vector>

#include "core/geometry/camera.h"
#include "core/stereo/block_matcher.h"
#include "core/stereo/disparity.h"
#include "core/stereo/reproject.h"
#include "sim/errors.h"
#include "sim/stereo_images.h"

namespace saa::sim {

int RunStereoCommand(const StereoCommand& cmd) {
  if (!cmd.points.empty() && !(cmd.focal_px && cmd.baseline_m)) {
    throw InputError("stereo: --points needs --focal-px and --baseline-m (and optionally --cx, --cy)");
  }
  if (cmd.focal_px && !(*cmd.focal_px > 0)) throw InputError("stereo: --focal-px must be positive");
  if (cmd.baseline_m && !(*cmd.baseline_m > 0)) throw InputError("stereo: --baseline-m must be positive");
  if (cmd.max_disp <= 0 || cmd.max_disp % 64 != 0 || cmd.max_disp > 256) {
    throw InputError("stereo: --max-disp must be 64, 128, 192 or 256, got " + std::to_string(cmd.max_disp));
  }
  const cv::Mat1b left = ReadGray(cmd.left, "--left");
  const cv::Mat1b right = ReadGray(cmd.right, "--right");
  if (left.size() != right.size()) {
    throw InputError("stereo: --left is " + std::to_string(left.cols) + "x" + std::to_string(left.rows) +
                     " but --right is " + std::to_string(right.cols) + "x" + std::to_string(right.rows) +
                     "; a rectified pair has one size");
  }
  stereo::MatcherParams params;
  params.num_disparities = cmd.max_disp;
  stereo::CensusMatcher matcher(params);
  if (left.cols < matcher.MinWidth() || left.rows < matcher.MinHeight()) {
    throw InputError("stereo: images of " + std::to_string(left.cols) + "x" + std::to_string(left.rows) +
                     " are too small for the windows and --max-disp (need at least " +
                     std::to_string(matcher.MinWidth()) + "x" + std::to_string(matcher.MinHeight()) + ")");
  }
  const cv::Mat1f disparity = matcher.Compute(left, right);
  WriteKittiDisparity(cmd.out, disparity);
  if (!cmd.color.empty()) WriteImage(cmd.color, ColorizeDisparity(disparity, cmd.max_disp));
  int valid = 0;
  for (const float d : disparity) valid += stereo::IsValidDisparity(d);
  if (!cmd.points.empty()) {
    geometry::PinholeCamera cam;
    cam.width = left.cols;
    cam.height = left.rows;
    cam.f_px = *cmd.focal_px;
    cam.cx = cmd.cx.value_or(0.5 * (left.cols - 1));
    cam.cy = cmd.cy.value_or(0.5 * (left.rows - 1));
    std::vector<Eigen::Vector3d> pts;
    stereo::AppendPointsInCamera(disparity, cam, *cmd.baseline_m, pts);
    WritePly(cmd.points, pts);
  }
  const auto t = matcher.last_times();
  std::printf("%dx%d, %.1f%% valid, census %.2f ms + match %.2f ms -> %s\n", left.cols, left.rows,
              100.0 * valid / disparity.total(), t.census_ms, t.match_ms, cmd.out.c_str());
  return 0;
}

}  // namespace saa::sim
