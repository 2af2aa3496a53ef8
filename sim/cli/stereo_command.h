// `saa_sim stereo`: the census matcher on any rectified pair of image files.
#pragma once

#include <optional>
#include <string>

namespace saa::sim {

struct StereoCommand {
  std::string left, right;   // rectified 8-bit images (colour is converted to gray)
  std::string out;           // disparity, KITTI 16-bit PNG (x256, 0 = invalid)
  int max_disp = 64;         // D
  std::optional<double> focal_px, baseline_m, cx, cy;  // for --points
  std::string points;        // PLY of points in the left camera frame C [m]
  std::string color;         // colourised disparity PNG
};

// Returns 0; bad or mismatched inputs throw InputError.
int RunStereoCommand(const StereoCommand& cmd);

}  // namespace saa::sim
