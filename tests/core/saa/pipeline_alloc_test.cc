// Tests that a perception frame reuses the pipeline's buffers: after the frames that
// size them, Process makes no allocation at all (operator new is replaced in this
// program by one that counts every call), in the paper and the predictive mode, with
// the stereo in the calling thread and in the pipeline's three threads; and the
// disparity images keep their storage.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <tuple>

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
// matches (a plane at f b / shift: 1.1 m at 28 px, 3.9 m at 8) and the cloud has tens
// of thousands of points.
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

SaaParams Params(SaaMode mode, int threads) {
  SaaParams p;
  p.mode = mode;
  p.threads = threads;
  return p;
}

using ModeThreads = std::tuple<SaaMode, int>;

class PipelineAllocation : public ::testing::TestWithParam<ModeThreads> {};

TEST_P(PipelineAllocation, NoAllocationAfterTheFramesThatSizeTheBuffers) {
  const auto [mode, threads] = GetParam();
  std::mt19937 rng(5);
  Pipeline pipe({Rig(0), Rig(M_PI / 2), Rig(-M_PI / 2)}, Params(mode, threads));
  FrameInput in;
  in.p_WB = Eigen::Vector3d(0, 0, 2);
  in.altitude_m = 2;
  in.waypoint_W = Eigen::Vector3d(10, 0, 2);
  // Walls at four distances: the nearest ones are threats (the paper's avoid search,
  // the predictive evasion with its rollouts and way-around lattice), and in the
  // predictive mode the wall tracks are matched, lost and born again.
  std::vector<std::vector<StereoImages>> frames;
  for (int shift : {28, 12, 24, 8}) frames.push_back(Pairs(shift, rng));
  // Four passes let every buffer meet its largest frame (the predictive tracks need
  // three to fill their pool of births and deaths); the next, in another order, must
  // reuse them all.
  int t = 0;
  for (int pass = 0; pass < 4; ++pass) {
    for (const auto& f : frames) {
      in.pairs = f;
      in.t_s = 0.1 * t++;
      ASSERT_GT(pipe.Process(in).num_points, 20000);
    }
  }
  std::vector<const void*> storage;
  for (const cv::Mat1f& d : pipe.Match(in.pairs, nullptr)) storage.push_back(d.data);
  int searches = 0;  // frames that ran the avoid search or chose an evasion
  const long before = alloc_count::g_allocations.load();
  for (int k : {2, 0, 3, 1}) {
    in.pairs = frames[k];  // the same size: the vector keeps its storage
    in.t_s = 0.1 * t++;
    const Decision& dec = pipe.Process(in);
    EXPECT_GT(dec.num_points, 20000) << "frame " << k;
    searches += dec.predictive ? dec.predictive->evasion.rollouts > 0 : dec.avoid.search_case > 0;
  }
  EXPECT_EQ(alloc_count::g_allocations.load() - before, 0);
  EXPECT_GE(searches, 2);
  const std::vector<cv::Mat1f>& last = pipe.Match(in.pairs, nullptr);
  for (size_t i = 0; i < last.size(); ++i) EXPECT_EQ(last[i].data, storage[i]) << "pair " << i;
  // The counter does count: a fresh pipeline's first frame makes its buffers.
  const long fresh = alloc_count::g_large_allocations.load();
  Pipeline(pipe.rigs(), Params(mode, threads)).Process(in);
  EXPECT_GT(alloc_count::g_large_allocations.load() - fresh, 3);
}

INSTANTIATE_TEST_SUITE_P(ModesAndThreads, PipelineAllocation,
                         ::testing::Combine(::testing::Values(SaaMode::kPaper, SaaMode::kPredictive),
                                            ::testing::Values(1, 3)),
                         [](const ::testing::TestParamInfo<ModeThreads>& info) {
                           return std::string(std::get<0>(info.param) == SaaMode::kPaper ? "Paper"
                                                                                          : "Predictive") +
                                  "Threads" + std::to_string(std::get<1>(info.param));
                         });

}  // namespace
}  // namespace saa
