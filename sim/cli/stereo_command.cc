#include "sim/cli/stereo_command.h"

#include <unistd.h>

#include <climits>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "core/geometry/camera.h"
#include "core/stereo/block_matcher.h"
#include "core/stereo/disparity.h"
#include "core/stereo/reproject.h"
#include "sim/base/errors.h"
#include "sim/base/atomic_file.h"
#include "sim/base/image_files.h"

namespace saa::sim {
namespace {

// Throws InputError unless path can be written: an existing, writable folder, a
// name the file system takes, and (for images) an extension OpenCV encodes.
void CheckOutput(const std::string& path, const std::string& option, bool image, bool png_only = false) {
  namespace fs = std::filesystem;
  const std::string where = "stereo: " + option + " " + path;
  const fs::path p(path);
  if (p.filename().empty()) throw InputError(where + ": expected a file name, not a folder");
  if (p.filename().string().size() > NAME_MAX) throw InputError(where + ": file name longer than " + std::to_string(NAME_MAX) + " bytes");
  const fs::path parent = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) throw InputError(where + ": folder " + parent.string() + " does not exist");
  if (access(parent.c_str(), W_OK | X_OK) != 0) throw InputError(where + ": folder " + parent.string() + " is not writable");
  if (fs::is_directory(p, ec)) throw InputError(where + ": is a folder");
  const std::string ext = p.extension().string();
  if (png_only && ext != ".png" && ext != ".PNG") throw InputError(where + ": expected a .png file (16-bit KITTI disparity)");
  if (image) {
    bool ok = false;
    try {
      ok = !ext.empty() && cv::haveImageWriter(path);
    } catch (const cv::Exception&) {
    }
    if (!ok) throw InputError(where + ": no image format for the extension '" + ext + "' (use .png)");
  }
}

}  // namespace

int RunStereoCommand(const StereoCommand& cmd) {
  if (!cmd.points.empty() && !(cmd.focal_px && cmd.baseline_m)) {
    throw InputError("stereo: --points needs --focal-px and --baseline-m (and optionally --cx, --cy)");
  }
  if (cmd.focal_px && !(*cmd.focal_px > 0 && std::isfinite(*cmd.focal_px))) {
    throw InputError("stereo: --focal-px must be positive and finite");
  }
  if (cmd.baseline_m && !(*cmd.baseline_m > 0 && std::isfinite(*cmd.baseline_m))) {
    throw InputError("stereo: --baseline-m must be positive and finite");
  }
  for (const auto& c : {cmd.cx, cmd.cy}) {
    if (c && !std::isfinite(*c)) throw InputError("stereo: --cx and --cy must be finite");
  }
  if (cmd.max_disp <= 0 || cmd.max_disp % 64 != 0 || cmd.max_disp > 256) {
    throw InputError("stereo: --max-disp must be 64, 128, 192 or 256, got " + std::to_string(cmd.max_disp));
  }
  // Every output is checked before anything is computed or written.
  CheckOutput(cmd.out, "--out", true, true);
  if (!cmd.color.empty()) CheckOutput(cmd.color, "--color", true);
  if (!cmd.points.empty()) CheckOutput(cmd.points, "--points", false);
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
  // All outputs in memory first, then written; a failed write removes those before it.
  std::vector<std::pair<std::string, std::string>> files = {{cmd.out, EncodeImage(cmd.out, KittiDisparity(disparity))}};
  if (!cmd.color.empty()) files.emplace_back(cmd.color, EncodeImage(cmd.color, ColorizeDisparity(disparity, cmd.max_disp)));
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
    files.emplace_back(cmd.points, PlyText(pts));
  }
  for (size_t i = 0; i < files.size(); ++i) {
    try {
      WriteFileAtomic(files[i].first, files[i].second);
    } catch (const std::exception&) {
      for (size_t j = 0; j < i; ++j) std::remove(files[j].first.c_str());
      throw;
    }
  }
  const auto t = matcher.last_times();
  std::printf("%dx%d, %.1f%% valid, census %.2f ms + match %.2f ms -> %s\n", left.cols, left.rows,
              100.0 * valid / disparity.total(), t.census_ms, t.match_ms, cmd.out.c_str());
  return 0;
}

}  // namespace saa::sim
