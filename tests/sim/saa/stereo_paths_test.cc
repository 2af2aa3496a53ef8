// The census matcher's kernel paths on rendered frames (the tree-approach world
// through the M100's three pairs, tests/bench/tree_frames.h): every path the CPU
// runs gives the scalar path's disparities bit for bit, with today's defaults, the
// former ones and the density options. And the `saa.stereo.simd` key and SAA_SIMD: a bad
// name, or a path the CPU lacks, is bad input (exit 2, one line).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/stereo/block_matcher.h"
#include "tests/bench/tree_frames.h"
#include "tests/sim/temp_dir.h"
#include "tests/sim/saa_sim_cli.h"

namespace saa::stereo {
namespace {

const std::vector<bench::StereoFrame>& Frames() {
  static const std::vector<bench::StereoFrame> frames = bench::RenderTreeFrames();
  return frames;
}

class RenderedPath : public ::testing::TestWithParam<SimdPath> {
 protected:
  void SetUp() override {
    if (!SimdPathSupported(GetParam()))
      GTEST_SKIP() << "this CPU lacks " << SimdPathRequirement(GetParam());
  }
};

TEST_P(RenderedPath, EqualsScalarPathBitForBit) {
  ASSERT_EQ(Frames().size(), 9u);
  for (const std::string variant : {"defaults", "former", "dense"}) {
    MatcherParams p;
    if (variant == "dense") {  // every density option on, lower texture, looser mean-cost test
      p.texture_min_grad = 0.25;
      p.mean_cost_ratio = 0.8;
      p.uniqueness_basin = true;
      p.fill_max_gap_px = 4;
    } else if (variant == "former") {  // the border invalid, texture 2.0, no mean-cost test
      p.border_reduced_range = false;
      p.texture_min_grad = 2.0;
      p.mean_cost_check = false;
    }
    p.simd = SimdPath::kScalar;
    CensusMatcher scalar(p);
    p.simd = GetParam();
    CensusMatcher simd(p);
    for (const auto& f : Frames()) {
      const cv::Mat1f a = scalar.Compute(f.left, f.right);
      const cv::Mat1f b = simd.Compute(f.left, f.right);
      int differ = 0;
      for (int y = 0; y < a.rows; ++y)
        differ += std::memcmp(a.ptr<float>(y), b.ptr<float>(y), a.cols * sizeof(float)) != 0;
      EXPECT_EQ(differ, 0) << f.name << " " << variant << ": rows differing";
      EXPECT_GT(cv::countNonZero(a >= 0), a.total() / 4) << f.name;  // not vacuous
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Paths, RenderedPath, ::testing::Values(SimdPath::kAvx2, SimdPath::kAvx512),
                         [](const auto& info) { return std::string(SimdPathName(info.param)); });

namespace fs = std::filesystem;

struct Outcome {
  int code;
  std::string err;  // stderr
};

// saa_sim with `env` before it, stderr captured.
Outcome Exec(const std::string& env, const std::string& args) {
  auto [code, err] = saa::testing::RunSaaSim(args, saa::testing::Capture::kStderr, env);
  return {code, err};
}

class SimdKey : public saa::testing::TempDirTest {
 protected:
  std::string Scenario(const std::string& simd) {
    const std::string src = SAA_SOURCE_DIR;
    const std::string path = (dir_ / "s.yaml").string();
    std::ofstream(path) << "name: t\nworld: " << src << "/models/worlds/empty.xml\nvehicle: " << src
                        << "/models/m100.yaml\nstart: {position: [0, 0, 2]}\nduration_s: 0.1\n"
                        << "saa: {stereo: {simd: " << simd << "}}\n";
    return path;
  }
  void ExpectRejected(const std::string& env, const std::string& simd,
                      std::initializer_list<std::string> needles) {
    const std::string out = (dir_ / "out").string();
    const Outcome o = Exec(env, "run " + Scenario(simd) + " --out " + out);
    EXPECT_EQ(o.code, 2) << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    for (const auto& n : needles)
      EXPECT_NE(o.err.find(n), std::string::npos) << "'" << n << "' not in: " << o.err;
    EXPECT_FALSE(fs::exists(out)) << "partial output left behind";
  }
};

TEST_F(SimdKey, BadNameIsRejected) {
  ExpectRejected("", "avx3", {"simd", "auto, avx512, avx2 or scalar"});
}

TEST_F(SimdKey, BadEnvironmentValueIsRejected) {
  ExpectRejected("SAA_SIMD=fast", "auto", {"SAA_SIMD=fast", "auto, avx512, avx2 or scalar"});
}

TEST_F(SimdKey, NamedPathsRunOrAreRejectedWithTheMissingIsa) {
  for (SimdPath p : {SimdPath::kScalar, SimdPath::kAvx2, SimdPath::kAvx512}) {
    const std::string name(SimdPathName(p));
    if (SimdPathSupported(p)) {
      const std::string out = (dir_ / ("out_" + name)).string();
      const Outcome o = Exec("", "run " + Scenario(name) + " --out " + out);
      EXPECT_NE(o.code, 2) << name << ": " << o.err;
      EXPECT_TRUE(fs::exists(out + "/metrics.json")) << name;
    } else {
      ExpectRejected("", name, {"simd", SimdPathRequirement(p)});
    }
  }
}

}  // namespace
}  // namespace saa::stereo
