// OpenCV's block matchers behind the pipeline's stereo seam (core/stereo/matcher.h),
// so a scenario can fly the SAA on StereoBM or StereoSGBM instead of the census
// matcher (saa.stereo.matcher) and the three be compared in closed loop. They live
// in sim/ because they need OpenCV's calib3d module, which core/ does not use.
#pragma once

#include <memory>
#include <string>

#include "core/stereo/block_matcher.h"
#include "core/stereo/matcher.h"

namespace saa::sim {

// The matcher a scenario names: "census" (params as given), "opencv_bm" (StereoBM,
// params' D and aggregation window) or "opencv_sgbm" (StereoSGBM, D, 5x5 blocks,
// OpenCV's documented P1/P2). Throws std::invalid_argument for another name.
std::unique_ptr<stereo::StereoMatcher> MakeMatcher(const std::string& name, const stereo::MatcherParams& params);

}  // namespace saa::sim
