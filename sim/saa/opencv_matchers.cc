#include "sim/saa/opencv_matchers.h"

#include <stdexcept>

#include <opencv2/calib3d.hpp>

#include "core/stereo/score.h"
#include "core/util/stopwatch.h"

namespace saa::sim {
namespace {

// cv::StereoMatcher's 16x fixed-point output, converted to the project's convention.
class OpenCvMatcher : public stereo::StereoMatcher {
 public:
  explicit OpenCvMatcher(cv::Ptr<cv::StereoMatcher> m) : m_(std::move(m)) {}
  void Compute(const cv::Mat& left, const cv::Mat& right, cv::Mat1f& disparity) override {
    if (left.empty() || left.type() != CV_8UC1 || right.type() != CV_8UC1 || left.size() != right.size()) {
      throw std::invalid_argument("OpenCV matcher: expected two 8-bit grey images of one size");
    }
    const Stopwatch clock;
    m_->compute(left, right, disp16_);
    disparity = stereo::DisparityFromFixedPoint16(disp16_);
    times_.match_ms = clock.ms();
  }
  stereo::StageTimes last_times() const override { return times_; }

 private:
  cv::Ptr<cv::StereoMatcher> m_;
  cv::Mat disp16_;  // reused between frames
  stereo::StageTimes times_;
};

}  // namespace

std::unique_ptr<stereo::StereoMatcher> MakeMatcher(const std::string& name, const stereo::MatcherParams& p) {
  if (name == "census") return std::make_unique<stereo::CensusMatcher>(p);
  if (name == "opencv_bm") {
    return std::make_unique<OpenCvMatcher>(cv::StereoBM::create(p.num_disparities, p.aggregation_window));
  }
  if (name == "opencv_sgbm") {
    const int block = 5;  // small window: the smoothness terms do the aggregation
    // OpenCV's documented choice: P1 = 8 * channels * block^2, P2 = 32 * channels * block^2.
    return std::make_unique<OpenCvMatcher>(cv::StereoSGBM::create(0, p.num_disparities, block, 8 * block * block,
                                                                  32 * block * block, /*disp12MaxDiff=*/1,
                                                                  /*preFilterCap=*/63, /*uniquenessRatio=*/10));
  }
  throw std::invalid_argument("unknown stereo matcher '" + name + "' (expected census, opencv_bm or opencv_sgbm)");
}

}  // namespace saa::sim
