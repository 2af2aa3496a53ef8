// The stereo stage's seam: a rectified grey pair to a disparity image of the left
// view (core/stereo/disparity.h). The census block matcher (block_matcher.h) is the
// pipeline's own; the simulator adds OpenCV's StereoBM and StereoSGBM behind the
// same interface (sim/saa/opencv_matchers.h) for side-by-side closed-loop comparisons.
#pragma once

#include <opencv2/core.hpp>

namespace saa::stereo {

// Wall-clock time of the stages of the last Compute call [ms].
struct StageTimes {
  double census_ms = 0;  // census transform of both images (0 for a matcher without one)
  double match_ms = 0;   // cost, aggregation, winner-take-all and post-processing
};

class StereoMatcher {
 public:
  virtual ~StereoMatcher() = default;
  // Disparity of the rectified 8-bit grey pair [px], kInvalidDisparity where none;
  // `disparity` is reused if it has the right size. Throws std::invalid_argument for
  // images it cannot match.
  virtual void Compute(const cv::Mat& left, const cv::Mat& right, cv::Mat1f& disparity) = 0;
  virtual StageTimes last_times() const = 0;
};

}  // namespace saa::stereo
