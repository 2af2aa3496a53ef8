// Tests that a perception frame reuses the pipeline's large buffers: after the first
// frame, Process makes no allocation the size of an image or a point cloud
// (operator new is replaced in this program by one that counts large requests),
// and the disparity images keep their storage. The decision's own small vectors
// (cells, objects, verdicts) are still made per frame.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/saa/pipeline.h"
#include "tests/core/counting_new.h"

namespace saa {
namespace {

// A pair looking along body direction (cos a, sin a, 0).
geometry::StereoRig Rig(double azimuth) {
  geometry::StereoRig rig;
  rig.camera = geometry::CameraFromFovy(320, 240, 60.0);
  rig.baseline_m = 0.15;
  const Eigen::Vector3d z_B(std::cos(azimuth), std::sin(azimuth), 0), y_B(0, 0, -1);
  rig.X_BL.linear() << y_B.cross(z_B), y_B, z_B;
  return rig;
}

// Random texture on the left; the right is it shifted by `shift` px, so every pair
// matches (a plane at f b / shift) and the cloud has tens of thousands of points.
std::vector<StereoImages> Pairs(int shift, std::mt19937& rng) {
  std::uniform_int_distribution<int> grey(0, 255);
  std::vector<StereoImages> pairs(3);
  for (StereoImages& p : pairs) {
    p.left.create(240, 320);
    for (auto& v : p.left) v = static_cast<uint8_t>(grey(rng));
    p.right.create(240, 320);
    for (int y = 0; y < 240; ++y)
      for (int x = 0; x < 320; ++x) p.right(y, x) = p.left(y, std::min(x + shift, 319));
  }
  return pairs;
}

TEST(PipelineAllocation, NoImageOrCloudSizedAllocationAfterTheFirstFrame) {
  std::mt19937 rng(5);
  Pipeline pipe({Rig(0), Rig(M_PI / 2), Rig(-M_PI / 2)}, SaaParams{});
  FrameInput in;
  in.p_WB = Eigen::Vector3d(0, 0, 2);
  in.altitude_m = 2;
  in.waypoint_W = Eigen::Vector3d(10, 0, 2);
  // Frames of different content. A first pass over them all lets every buffer meet
  // its largest frame; the second, in another order, must reuse them.
  std::vector<std::vector<StereoImages>> frames;
  for (int shift : {20, 12, 16, 8}) frames.push_back(Pairs(shift, rng));
  for (const auto& f : frames) {
    in.pairs = f;
    ASSERT_GT(pipe.Process(in).num_points, 20000);
  }
  std::vector<const void*> storage;
  for (const cv::Mat1f& d : pipe.Match(in.pairs, nullptr)) storage.push_back(d.data);
  const long before = alloc_count::g_large_allocations.load();
  for (int k : {2, 0, 3, 1}) {
    in.pairs = frames[k];
    const Decision dec = pipe.Process(in);
    EXPECT_GT(dec.num_points, 20000) << "frame " << k;
  }
  EXPECT_EQ(alloc_count::g_large_allocations.load() - before, 0);
  const std::vector<cv::Mat1f>& last = pipe.Match(in.pairs, nullptr);
  for (size_t i = 0; i < last.size(); ++i) EXPECT_EQ(last[i].data, storage[i]) << "pair " << i;
  // The counter does count: a fresh pipeline's first frame makes its buffers.
  const long fresh = alloc_count::g_large_allocations.load();
  Pipeline(pipe.rigs(), SaaParams{}).Process(in);
  EXPECT_GT(alloc_count::g_large_allocations.load() - fresh, 3);
}

}  // namespace
}  // namespace saa
