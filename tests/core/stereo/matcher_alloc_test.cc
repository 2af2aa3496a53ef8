// Tests that the census block matcher allocates nothing per frame once its
// buffers exist: operator new is replaced in this program by a counting one,
// and the output image keeps its storage.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "core/stereo/block_matcher.h"
#include "tests/core/counting_new.h"

namespace saa::stereo {
namespace {

cv::Mat1b RandomImage(int w, int h, std::mt19937& rng) {
  std::uniform_int_distribution<int> u(0, 255);
  cv::Mat1b img(h, w);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img(y, x) = static_cast<uint8_t>(u(rng));
  return img;
}

class MatcherAllocation : public ::testing::TestWithParam<SimdPath> {};

TEST_P(MatcherAllocation, NoAllocationAfterTheFirstFrame) {
  if (!SimdPathSupported(GetParam()))
    GTEST_SKIP() << "this CPU lacks " << SimdPathRequirement(GetParam());
  std::mt19937 rng(3);
  // Frames with different content (a blurred shifted pair, unrelated noise).
  cv::Mat1b a = RandomImage(320, 240, rng), b = RandomImage(320, 240, rng);
  cv::Mat1b c = RandomImage(320, 240, rng), d = a.clone();
  d(cv::Rect(0, 0, 300, 240)).copyTo(c(cv::Rect(20, 0, 300, 240)));
  for (const bool lr : {true, false}) {
    MatcherParams p;
    p.simd = GetParam();
    p.lr_check = lr;
    CensusMatcher matcher(p);
    cv::Mat1f disparity;
    matcher.Compute(a, b, disparity);  // the first frame sizes every buffer
    const void* storage = disparity.data;
    const long before = saa::alloc_count::g_allocations.load();
    for (int frame = 0; frame < 4; ++frame) {
      matcher.Compute(frame % 2 ? a : c, frame % 2 ? b : d, disparity);
      EXPECT_EQ(disparity.data, storage) << "frame " << frame;
    }
    EXPECT_EQ(saa::alloc_count::g_allocations.load() - before, 0) << "lr " << lr;
    // The counter does count: a new matcher allocates its buffers.
    const long fresh = saa::alloc_count::g_allocations.load();
    CensusMatcher(p).Compute(a, b, disparity);
    EXPECT_GT(saa::alloc_count::g_allocations.load() - fresh, 5);
  }
}

INSTANTIATE_TEST_SUITE_P(Paths, MatcherAllocation,
                         ::testing::Values(SimdPath::kScalar, SimdPath::kAvx2, SimdPath::kAvx512),
                         [](const auto& info) { return std::string(SimdPathName(info.param)); });

}  // namespace
}  // namespace saa::stereo
