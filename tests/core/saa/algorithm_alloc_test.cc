// Tests that a perception frame reuses every buffer: after the frames that size them,
// the stereo stage's Match and the algorithm's Step make no allocation at all (operator
// new is replaced in this program by one that counts every call), for the paper's and
// the predictive algorithm, with the stereo in the calling thread and in three
// threads; and the disparity images keep their storage.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <tuple>

#include "core/saa/paper.h"
#include "core/saa/predictive.h"
#include "core/saa/stereo_stage.h"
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

enum class Which { kPaper, kPredictive };

std::unique_ptr<Algorithm> Make(Which which, const std::vector<geometry::StereoRig>& rigs) {
  if (which == Which::kPaper) return std::make_unique<PaperAlgorithm>(rigs, PaperParams{});
  return std::make_unique<PredictiveAlgorithm>(rigs, PredictiveAlgorithmParams{});
}

// Frames of the avoid search (paper) or with a chosen evasion (predictive).
bool Searched(Which which, const Algorithm& a) {
  if (which == Which::kPaper) return static_cast<const PaperAlgorithm&>(a).last_avoid().search_case > 0;
  return static_cast<const PredictiveAlgorithm&>(a).last().evasion.rollouts > 0;
}

int Points(Which which, const Algorithm& a) {
  if (which == Which::kPaper) return static_cast<const PaperAlgorithm&>(a).last_front_frame().num_points;
  return static_cast<const PredictiveAlgorithm&>(a).last_front_frame().num_points;
}

using WhichThreads = std::tuple<Which, int>;

class AlgorithmAllocation : public ::testing::TestWithParam<WhichThreads> {};

TEST_P(AlgorithmAllocation, NoAllocationAfterTheFramesThatSizeTheBuffers) {
  const auto [which, threads] = GetParam();
  std::mt19937 rng(5);
  const std::vector<geometry::StereoRig> rigs = {Rig(0), Rig(M_PI / 2), Rig(-M_PI / 2)};
  const stereo::MatcherParams mp;
  StereoStage stereo([&] { return std::make_unique<stereo::CensusMatcher>(mp); }, threads, 3);
  std::unique_ptr<Algorithm> algorithm = Make(which, rigs);
  Frame in;
  in.rigs = rigs;
  in.p_WB = Eigen::Vector3d(0, 0, 2);
  in.altitude_m = 2;
  in.waypoint_W = Eigen::Vector3d(10, 0, 2);
  in.flown.p = in.p_WB;
  // Walls at four distances: the nearest ones are threats (the paper's avoid search,
  // the predictive evasion with its rollouts and way-around lattice), and for the
  // predictive algorithm the wall tracks are matched, lost and born again.
  std::vector<std::vector<StereoImages>> frames;
  for (int shift : {28, 12, 24, 8}) frames.push_back(Pairs(shift, rng));
  auto step = [&](const std::vector<StereoImages>& pairs) -> const Decision& {
    in.pairs = pairs;
    in.disparities = stereo.Match(pairs, nullptr);
    return algorithm->Step(in);
  };
  // Four passes let every buffer meet its largest frame (the predictive tracks need
  // three to fill their pool of births and deaths); the next, in another order, must
  // reuse them all.
  int t = 0;
  for (int pass = 0; pass < 4; ++pass) {
    for (const auto& f : frames) {
      in.t_s = 0.1 * t++;
      step(f);
      ASSERT_GT(Points(which, *algorithm), 20000);
    }
  }
  std::vector<const void*> storage;
  for (const cv::Mat1f& d : in.disparities) storage.push_back(d.data);
  int searches = 0;  // frames that ran the avoid search or chose an evasion
  const long before = alloc_count::g_allocations.load();
  for (int k : {2, 0, 3, 1}) {
    in.t_s = 0.1 * t++;
    step(frames[k]);
    EXPECT_GT(Points(which, *algorithm), 20000) << "frame " << k;
    searches += Searched(which, *algorithm);
  }
  EXPECT_EQ(alloc_count::g_allocations.load() - before, 0);
  EXPECT_GE(searches, 2);
  for (size_t i = 0; i < in.disparities.size(); ++i) EXPECT_EQ(in.disparities[i].data, storage[i]) << "pair " << i;
  // The counter does count: a fresh algorithm's first frame makes its buffers.
  const long fresh = alloc_count::g_large_allocations.load();
  Make(which, rigs)->Step(in);
  EXPECT_GT(alloc_count::g_large_allocations.load() - fresh, 3);
}

INSTANTIATE_TEST_SUITE_P(AlgorithmsAndThreads, AlgorithmAllocation,
                         ::testing::Combine(::testing::Values(Which::kPaper, Which::kPredictive),
                                            ::testing::Values(1, 3)),
                         [](const ::testing::TestParamInfo<WhichThreads>& info) {
                           return std::string(std::get<0>(info.param) == Which::kPaper ? "Paper" : "Predictive") +
                                  "Threads" + std::to_string(std::get<1>(info.param));
                         });

}  // namespace
}  // namespace saa
