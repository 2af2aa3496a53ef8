// Tests core/stereo/block_matcher.cc (census block matching, Godaliyadda et al.,
// "A Sense and Avoid Algorithm using Surround Stereo Vision for Drones", "Object
// Sensing Algorithm"): costs against brute force, disparities on synthetic pairs
// with known shifts, the post-processing checks, and every SIMD path against the
// scalar path bit for bit.
#include "core/stereo/block_matcher.h"

#include <gtest/gtest.h>

#include <array>
#include <bitset>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/core/stereo/synthetic_pair.h"

namespace saa::stereo {
namespace {

using testing::Layer;
using testing::RenderScene;
using testing::SceneParams;
using testing::StereoPair;

cv::Mat1b RandomImage(int w, int h, std::mt19937& rng) {
  std::uniform_int_distribution<int> u(0, 255);
  cv::Mat1b img(h, w);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img(y, x) = static_cast<uint8_t>(u(rng));
  return img;
}

// Random dots shifted by an integer d: right(x) = left(x + d), so left pixel x
// matches right pixel x - d.
StereoPair RandomDotPair(int w, int h, int d, uint32_t seed) {
  std::mt19937 rng(seed);
  const cv::Mat1b wide = RandomImage(w + d, h, rng);
  StereoPair p;
  p.left = wide(cv::Rect(0, 0, w, h)).clone();
  p.right = wide(cv::Rect(d, 0, w, h)).clone();
  p.gt_disparity = cv::Mat1f(h, w, static_cast<float>(d));
  return p;
}

int Margin(const MatcherParams& p) { return p.census_window / 2 + p.aggregation_window / 2; }

// Mean |estimate - truth| and share of valid pixels over the interior: the
// region where the matcher's windows and disparity range fit.
struct Interior {
  double mae_px = 0;
  double valid_frac = 0;
};
Interior Evaluate(const cv::Mat1f& disp, const cv::Mat1f& gt, const MatcherParams& p) {
  const int m = Margin(p);
  double sum = 0;
  int valid = 0, total = 0;
  for (int y = m; y < disp.rows - m; ++y)
    for (int x = m + p.num_disparities - 1; x < disp.cols - m; ++x) {
      ++total;
      if (!IsValidDisparity(disp(y, x))) continue;
      ++valid;
      sum += std::abs(disp(y, x) - gt(y, x));
    }
  return {valid ? sum / valid : 1e9, total ? static_cast<double>(valid) / total : 0};
}

// Naive census codes, independent of core/stereo/census.cc: bit k set where
// neighbour k (raster order, centre skipped) is darker than the centre.
std::vector<std::bitset<80>> NaiveCensus(const cv::Mat1b& img, int window) {
  const int r = window / 2;
  std::vector<std::bitset<80>> codes(img.total());
  for (int y = r; y < img.rows - r; ++y)
    for (int x = r; x < img.cols - r; ++x) {
      int k = 0;
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          if (dy == 0 && dx == 0) continue;
          codes[y * img.cols + x][k++] = img(y + dy, x + dx) < img(y, x);
        }
    }
  return codes;
}

// Brute-force aggregated cost: Hamming distances of the naive codes summed over
// the n_h x n_h window.
int BruteForceCost(const std::vector<std::bitset<80>>& left,
                   const std::vector<std::bitset<80>>& right, int w, const MatcherParams& p, int x,
                   int y, int d) {
  const int ra = p.aggregation_window / 2;
  int cost = 0;
  for (int v = -ra; v <= ra; ++v)
    for (int u = -ra; u <= ra; ++u)
      cost +=
          static_cast<int>((left[(y + v) * w + x + u] ^ right[(y + v) * w + x + u - d]).count());
  return cost;
}

void ExpectCostsMatchBruteForce(const MatcherParams& p, int w, int h, uint32_t seed) {
  const StereoPair pair = RandomDotPair(w, h, 9, seed);
  CensusMatcher matcher(p);
  const int m = Margin(p);
  const auto census_left = NaiveCensus(pair.left, p.census_window);
  const auto census_right = NaiveCensus(pair.right, p.census_window);
  for (int y : {m, h / 2, h - 1 - m}) {
    const cv::Mat costs = matcher.AggregatedCostsOfRow(pair.left, pair.right, y);
    ASSERT_EQ(costs.rows, p.num_disparities);
    ASSERT_EQ(costs.cols, w);
    int mismatches = 0;
    for (int x = 0; x < w; ++x)
      for (int d = 0; d < p.num_disparities; ++d) {
        const bool feasible = x >= m && x <= w - 1 - m && x - d >= m;
        const int expected =
            feasible ? BruteForceCost(census_left, census_right, w, p, x, y, d) : kInfeasibleCost;
        mismatches += costs.at<uint16_t>(d, x) != expected;
      }
    EXPECT_EQ(mismatches, 0) << "row " << y << " kernel " << matcher.kernel_name();
  }
}

TEST(CensusMatcher, AggregatedCostsEqualBruteForce) {
  for (SimdPath path : {SimdPath::kScalar, SimdPath::kAvx2, SimdPath::kAvx512}) {
    if (!SimdPathSupported(path)) continue;  // the per-path suite below reports the skip
    MatcherParams p;
    p.simd = path;
    ExpectCostsMatchBruteForce(p, 110, 31, 5);
    p.num_disparities = 128;
    p.census_window = 5;
    p.aggregation_window = 7;
    ExpectCostsMatchBruteForce(p, 150, 21, 6);
  }
}

// A pure integer shift of random dots: the true disparity costs exactly 0, so
// the integer winner must be it everywhere the windows fit, and every check
// must pass.
TEST(CensusMatcher, IntegerShiftOfRandomDotsIsRecoveredExactly) {
  for (int d : {0, 17, 63}) {
    const StereoPair pair = RandomDotPair(320, 240, d, 100 + d);
    MatcherParams p;
    p.subpixel = SubpixelFit::kNone;
    CensusMatcher matcher(p);
    const cv::Mat1f disp = matcher.Compute(pair.left, pair.right);
    const int m = Margin(p);
    int wrong = 0;
    for (int y = m; y < 240 - m; ++y)
      for (int x = m + p.num_disparities - 1; x < 320 - m; ++x) wrong += disp(y, x) != d;
    EXPECT_EQ(wrong, 0) << "d = " << d;
  }
}

TEST(CensusMatcher, BordersAreInvalidNeverZero) {
  const StereoPair pair = RandomDotPair(200, 60, 5, 9);
  MatcherParams p;
  p.subpixel = SubpixelFit::kNone;  // an exact integer match: exactly 5 inside
  p.border_reduced_range = false;   // the whole range's border (BorderReducedRange... below)
  CensusMatcher matcher(p);
  const cv::Mat1f disp = matcher.Compute(pair.left, pair.right);
  const int m = Margin(matcher.params());
  for (int y = 0; y < disp.rows; ++y)
    for (int x = 0; x < disp.cols; ++x) {
      const bool inside = y >= m && y < disp.rows - m && x >= m + 63 && x < disp.cols - m;
      if (!inside)
        ASSERT_EQ(disp(y, x), kInvalidDisparity) << x << "," << y;
      else
        ASSERT_EQ(disp(y, x), 5.0f) << x << "," << y;
    }
}

// Sub-pixel: smooth blob texture rendered analytically at a fractional shift.
// The spec's tolerance for the parabola is 0.1 px; parabola fits of census costs
// are pulled toward integers (worst at quarter offsets, measured 0.09 px here).
TEST(CensusMatcher, FractionalShiftParabolaWithinATenthOfAPixel) {
  for (double d : {10.0, 10.25, 10.5, 10.75, 31.4, 47.9}) {
    SceneParams s;
    s.seed = 3;
    const StereoPair pair = RenderScene(s, {Layer{d}});
    CensusMatcher matcher;
    const Interior e =
        Evaluate(matcher.Compute(pair.left, pair.right), pair.gt_disparity, matcher.params());
    EXPECT_LT(e.mae_px, 0.1) << "d = " << d;
    EXPECT_GT(e.valid_frac, 0.99) << "d = " << d;  // a textured plane: all should pass
  }
}

// The equiangular fit suits the V-shaped census cost: measured ~0.015 px, so
// 0.03 px would catch a return of the parabola's ~0.09 px bias.
TEST(CensusMatcher, FractionalShiftEquiangularWithinThreeHundredthsOfAPixel) {
  for (double d : {10.25, 10.5, 10.75, 31.4}) {
    SceneParams s;
    s.seed = 4;
    const StereoPair pair = RenderScene(s, {Layer{d}});
    MatcherParams p;
    p.subpixel = SubpixelFit::kEquiangular;
    CensusMatcher matcher(p);
    const Interior e = Evaluate(matcher.Compute(pair.left, pair.right), pair.gt_disparity, p);
    EXPECT_LT(e.mae_px, 0.03) << "d = " << d;
  }
}

// A textured plane at constant disparity under sensor noise (sigma 2 grey
// levels): the spec's 0.25 px MAE, nearly fully dense.
TEST(CensusMatcher, NoisyTexturedPlaneWithinAQuarterPixel) {
  SceneParams s;
  s.seed = 8;
  s.noise_sigma = 2.0;
  s.contrast = 30.0;  // weaker texture than the default, so the noise matters
  const StereoPair pair = RenderScene(s, {Layer{23.6}});
  CensusMatcher matcher;
  const Interior e =
      Evaluate(matcher.Compute(pair.left, pair.right), pair.gt_disparity, matcher.params());
  EXPECT_LT(e.mae_px, 0.25);
  EXPECT_GT(e.valid_frac, 0.95);
}

// Background at d = 8 and a foreground block at d = 30 over x in [150, 250):
// background pixels x in [128, 150) are hidden from the right camera.
TEST(CensusMatcher, OccludedStripFailsLeftRightCheck) {
  SceneParams s;
  s.seed = 12;
  const StereoPair pair = RenderScene(s, {Layer{8.0}, Layer{30.0, 150, 0, 250, 240}});
  auto valid_share = [&](bool lr, int x0, int x1) {
    MatcherParams p;
    p.lr_check = lr;
    p.uniqueness_check = false;  // it rejects many occluded pixels too; isolate the LR check
    p.mean_cost_check = false;   // likewise (an occluded pixel's best cost is near the mean)
    CensusMatcher matcher(p);
    const cv::Mat1f disp = matcher.Compute(pair.left, pair.right);
    int valid = 0, total = 0;
    for (int y = 20; y < 220; ++y)
      for (int x = x0; x < x1; ++x, ++total) valid += IsValidDisparity(disp(y, x));
    return static_cast<double>(valid) / total;
  };
  // The strip's core, clear of the 5 px half-window on both sides.
  EXPECT_LT(valid_share(true, 133, 145), 0.05);
  EXPECT_GT(valid_share(false, 133, 145), 0.5);  // without the check they pass as (wrong) matches
  // Visible background and foreground stay valid.
  EXPECT_GT(valid_share(true, 80, 120), 0.95);
  EXPECT_GT(valid_share(true, 160, 240), 0.95);
}

// A constant-grey square in a textured scene: no texture, so no estimate, and it
// is the texture check that removes them.
TEST(CensusMatcher, TexturelessRegionIsInvalid) {
  SceneParams s;
  s.seed = 13;
  const StereoPair pair =
      RenderScene(s, {Layer{12.0}, Layer{12.0, 140, 80, 220, 160, /*textured=*/false}});
  auto valid_in_flat = [&](bool texture_check) {
    MatcherParams p;
    p.texture_check = texture_check;
    p.uniqueness_check = false;  // flat costs are also ambiguous; isolate the texture check
    p.lr_check = false;
    CensusMatcher matcher(p);
    const cv::Mat1f disp = matcher.Compute(pair.left, pair.right);
    int valid = 0;
    // Windows (n_h = 11, gradient +-1) entirely inside the flat square.
    for (int y = 80 + 6; y < 160 - 6; ++y)
      for (int x = 140 + 6; x < 220 - 6; ++x) valid += IsValidDisparity(disp(y, x));
    return valid;
  };
  EXPECT_EQ(valid_in_flat(true), 0);
  EXPECT_GT(valid_in_flat(false), 1000);  // of 68 x 68: the check is what rejects them
}

// A texture repeating every 8 px along x gives equal costs at d and d +- 8: the
// uniqueness test must reject it.
TEST(CensusMatcher, RepetitiveTextureFailsUniqueness) {
  std::mt19937 rng(21);
  const cv::Mat1b tile = RandomImage(8, 240, rng);
  cv::Mat1b wide(240, 330);
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 330; ++x) wide(y, x) = tile(y, x % 8);
  const cv::Mat1b left = wide(cv::Rect(0, 0, 320, 240)).clone();
  const cv::Mat1b right = wide(cv::Rect(10, 0, 320, 240)).clone();
  auto valid_share = [&](bool unique) {
    MatcherParams p;
    p.uniqueness_check = unique;
    CensusMatcher matcher(p);
    const cv::Mat1f disp = matcher.Compute(left, right);
    const Interior e = Evaluate(disp, cv::Mat1f(240, 320, 10.0f), p);
    return e.valid_frac;
  };
  EXPECT_EQ(valid_share(true), 0.0);
  EXPECT_GT(valid_share(false), 0.9);
}

// Sensor noise on a black area (as the rendered sky) clips at 0: mostly-zero windows
// whose random cost curves, small and uneven, pass the uniqueness and left-right
// checks now and then, at random disparities. Their best cost sits near the curve's
// mean, so the mean-cost test rejects them; the textured plane keeps its estimates.
// The mean-cost test against its definition, from the aggregated costs: with the other
// checks off and integer disparities, a pixel is its lowest-d winner exactly when that
// winner costs at most ratio x the mean over the pixel's feasible disparities (d <= x - m
// on the border), and, on the border, lies below the limit x - m. Every kernel path.
TEST(CensusMatcher, MeanCostTestMatchesItsDefinitionFromTheCosts) {
  std::mt19937 rng(43);
  const int w = 200, h = 40;
  cv::Mat1b left = RandomImage(w, h, rng), right(h, w);
  // The left half a noisy shift of the left image, the right half unrelated: its
  // winners lie near the curve's random level, around the limit.
  std::uniform_int_distribution<int> noise(-25, 25), grey(0, 255);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      right(y, x) = x < w / 2 ? cv::saturate_cast<uint8_t>(left(y, x + 6) + noise(rng))
                              : static_cast<uint8_t>(grey(rng));
  for (const SimdPath path : {SimdPath::kScalar, SimdPath::kAvx2, SimdPath::kAvx512}) {
    if (!SimdPathSupported(path)) continue;
    MatcherParams p;
    p.lr_check = p.texture_check = p.uniqueness_check = false;
    p.subpixel = SubpixelFit::kNone;
    p.mean_cost_ratio = 0.8;
    p.simd = path;
    CensusMatcher matcher(p);
    const cv::Mat1f disparity = matcher.Compute(left, right);
    const int m = Margin(p), D = p.num_disparities;
    int valid = 0, rejected = 0;
    for (const int y : {m, h / 2, h - 1 - m}) {
      const cv::Mat costs = matcher.AggregatedCostsOfRow(left, right, y);
      for (int x = m; x <= w - 1 - m; ++x) {
        const int d_max = std::min(D - 1, x - m);
        int best_d = 0;
        uint32_t sum = 0;
        for (int d = 0; d <= d_max; ++d) {
          const uint16_t c = costs.at<uint16_t>(d, x);
          sum += c;
          if (c < costs.at<uint16_t>(best_d, x)) best_d = d;
        }
        const double best = costs.at<uint16_t>(best_d, x);
        const bool keep = best * (d_max + 1) <= p.mean_cost_ratio * sum &&
                          (x >= m + D - 1 || best_d != x - m);
        const float expected = keep ? static_cast<float>(best_d) : kInvalidDisparity;
        EXPECT_EQ(disparity(y, x), expected) << SimdPathName(path) << " y " << y << " x " << x;
        (keep ? valid : rejected)++;
      }
    }
    EXPECT_GT(valid, 50) << SimdPathName(path);  // both outcomes occur
    EXPECT_GT(rejected, 50) << SimdPathName(path);
  }
}

TEST(CensusMatcher, MeanCostRejectsNoiseOnClippedBlack) {
  SceneParams s;
  s.seed = 15;
  StereoPair pair = RenderScene(s, {Layer{12.0}});
  const cv::Rect black(100, 40, 200, 160);  // at infinity: the same columns in both images
  pair.left(black).setTo(0);
  pair.right(black).setTo(0);
  std::mt19937 rng(16);
  std::normal_distribution<double> noise(0.0, 2.0);
  for (cv::Mat1b* img : {&pair.left, &pair.right})
    for (auto& v : *img) v = cv::saturate_cast<uint8_t>(v + noise(rng));
  auto counts = [&](bool mean_cost) {
    MatcherParams p;
    p.texture_min_grad = 0.5;  // clipped noise passes it (mean gradient about 1 grey level)
    p.mean_cost_check = mean_cost;
    const cv::Mat1f disp = CensusMatcher(p).Compute(pair.left, pair.right);
    // Windows (9 px census and 5 px aggregation half-widths) inside the black area;
    // the textured band left of it, clear of the black by the same.
    int in_black = 0, textured = 0, textured_right = 0, total = 0;
    for (int y = black.y + 9; y < black.y + black.height - 9; ++y)
      for (int x = black.x + 9; x < black.x + black.width - 9; ++x)
        in_black += IsValidDisparity(disp(y, x));
    for (int y = 20; y < 220; ++y)
      for (int x = Margin(p) + p.num_disparities - 1; x < black.x - 9; ++x, ++total) {
        textured += IsValidDisparity(disp(y, x));
        textured_right += std::abs(disp(y, x) - 12.0f) <= 0.5f;
      }
    return std::array<double, 3>{static_cast<double>(in_black), static_cast<double>(textured) / total,
                                 static_cast<double>(textured_right) / total};
  };
  const auto off = counts(false);
  const auto on = counts(true);
  // Measured: 1018 noise matches without the test, 16 with it; the plane stays 100 % valid.
  EXPECT_GT(off[0], 100) << "without the test noise must match here, else this proves nothing";
  EXPECT_LT(on[0], off[0] / 10) << "noise matches: " << off[0] << " without the test";
  EXPECT_GT(on[1], 0.95);
  EXPECT_GT(on[2], 0.95);
}

void ExpectIdentical(const cv::Mat1f& a, const cv::Mat1f& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  int differ = 0;
  for (int y = 0; y < a.rows; ++y)
    differ += std::memcmp(a.ptr<float>(y), b.ptr<float>(y), a.cols * sizeof(float)) != 0;
  EXPECT_EQ(differ, 0) << what << ": rows differing";
}

// The SIMD paths, each skipped (naming the instruction set) where the CPU lacks it.
class MatcherPath : public ::testing::TestWithParam<SimdPath> {
 protected:
  void SetUp() override {
    if (!SimdPathSupported(GetParam()))
      GTEST_SKIP() << "this CPU lacks " << SimdPathRequirement(GetParam());
  }
};

TEST_P(MatcherPath, EqualsScalarPathBitForBitOnRandomImages) {
  std::mt19937 rng(31);
  struct Case {
    cv::Size size;
    int num_disparities;
    SubpixelFit fit;
  };
  for (const Case& c :
       {Case{{320, 240}, 64, SubpixelFit::kParabola},
        Case{{203, 57}, 64, SubpixelFit::kEquiangular},
        Case{{82, 19}, 64, SubpixelFit::kParabola},  // the minimum size
        Case{{400, 90}, 128, SubpixelFit::kParabola}, Case{{530, 40}, 256, SubpixelFit::kNone}}) {
    for (int kind = 0; kind < 2; ++kind) {
      // Unrelated random images (many ties and rejections), and a noisy shifted pair.
      cv::Mat1b left = RandomImage(c.size.width, c.size.height, rng), right;
      if (kind == 0) {
        right = RandomImage(c.size.width, c.size.height, rng);
      } else {
        right = cv::Mat1b(left.size());
        std::uniform_int_distribution<int> noise(-6, 6);
        for (int y = 0; y < left.rows; ++y)
          for (int x = 0; x < left.cols; ++x)
            right(y, x) =
                cv::saturate_cast<uint8_t>(left(y, std::min(left.cols - 1, x + 7)) + noise(rng));
      }
      MatcherParams p;
      p.num_disparities = c.num_disparities;
      p.subpixel = c.fit;
      p.simd = SimdPath::kScalar;
      CensusMatcher scalar(p);
      p.simd = GetParam();
      CensusMatcher simd(p);
      ASSERT_EQ(simd.kernel_name(), SimdPathName(GetParam()));
      ASSERT_EQ(scalar.kernel_name(), "scalar");
      const std::string what = std::to_string(c.size.width) + "x" + std::to_string(c.size.height) +
                               " D" + std::to_string(c.num_disparities) + " kind " +
                               std::to_string(kind);
      ExpectIdentical(scalar.Compute(left, right), simd.Compute(left, right), what);
      for (int y : {Margin(p), c.size.height / 2}) {
        const cv::Mat a = scalar.AggregatedCostsOfRow(left, right, y);
        const cv::Mat b = simd.AggregatedCostsOfRow(left, right, y);
        EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << what << " row " << y;
      }
      // Each post-processing step off on its own takes other code paths.
      for (int off = 0; off < 4; ++off) {
        MatcherParams q = p;
        q.lr_check = off != 0;
        q.uniqueness_check = off != 1;
        q.texture_check = off != 2;
        q.mean_cost_check = off != 3;
        q.simd = SimdPath::kScalar;
        CensusMatcher s2(q);
        q.simd = GetParam();
        CensusMatcher v2(q);
        ExpectIdentical(s2.Compute(left, right), v2.Compute(left, right),
                        what + " off " + std::to_string(off));
      }
    }
  }
}

// The synthetic scenes of the tests above (occlusion, a flat square, noise,
// fractional shifts): smooth texture, so many near-ties in the sub-pixel fit and
// every check rejecting something.
TEST_P(MatcherPath, EqualsScalarPathBitForBitOnSyntheticScenes) {
  std::vector<StereoPair> pairs;
  SceneParams s;
  s.seed = 12;
  pairs.push_back(RenderScene(s, {Layer{8.0}, Layer{30.0, 150, 0, 250, 240}}));
  s.seed = 13;
  pairs.push_back(RenderScene(s, {Layer{12.0}, Layer{12.0, 140, 80, 220, 160, false}}));
  s.seed = 8;
  s.noise_sigma = 2.0;
  s.contrast = 30.0;
  pairs.push_back(RenderScene(s, {Layer{23.6}, Layer{47.25, 200, 40, 300, 200}}));
  for (size_t i = 0; i < pairs.size(); ++i) {
    for (const SubpixelFit fit :
         {SubpixelFit::kParabola, SubpixelFit::kEquiangular, SubpixelFit::kNone}) {
      for (int lr_max : {0, 1, 3}) {
        MatcherParams p;
        p.subpixel = fit;
        p.lr_max_diff_px = lr_max;
        p.border_reduced_range = false;  // the former default: the border invalid
        p.simd = SimdPath::kScalar;
        CensusMatcher scalar(p);
        p.simd = GetParam();
        CensusMatcher simd(p);
        const std::string what = "scene " + std::to_string(i) + " fit " +
                                 std::to_string(static_cast<int>(fit)) + " lr " +
                                 std::to_string(lr_max);
        const cv::Mat1f a = scalar.Compute(pairs[i].left, pairs[i].right);
        ExpectIdentical(a, simd.Compute(pairs[i].left, pairs[i].right), what);
        EXPECT_GT(cv::countNonZero(a > 0), 10000) << what;  // not vacuous: most are valid
        // The density options, which read the kernels' stored costs and winners.
        p.border_reduced_range = true;
        p.uniqueness_basin = lr_max != 1;
        p.fill_max_gap_px = 6;
        p.texture_min_grad = 0.25;
        p.mean_cost_ratio = lr_max == 0 ? 0.8 : 0.65;  // more pixels near its limit
        p.simd = SimdPath::kScalar;
        CensusMatcher scalar_dense(p);
        p.simd = GetParam();
        CensusMatcher simd_dense(p);
        ExpectIdentical(scalar_dense.Compute(pairs[i].left, pairs[i].right),
                        simd_dense.Compute(pairs[i].left, pairs[i].right), what + " dense");
      }
    }
  }
}

// The mean-cost test and the border columns' reduced range, which the kernels fold into
// their winner passes (the border's curve sum less its infeasible lanes): ratios that put
// many pixels at the limit, on a noisy shifted pair, at each D, with the border estimated
// or not and each uniqueness rival.
TEST_P(MatcherPath, EqualsScalarPathBitForBitAroundTheMeanCostLimit) {
  std::mt19937 rng(41);
  for (const int num_disparities : {64, 128, 256}) {
    const int w = num_disparities + 120, h = 48;
    cv::Mat1b left = RandomImage(w, h, rng), right(h, w);
    std::uniform_int_distribution<int> noise(-20, 20);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        right(y, x) = cv::saturate_cast<uint8_t>(left(y, std::min(w - 1, x + 5)) + noise(rng));
    for (const double ratio : {0.5, 0.7, 0.8, 0.9, 1.0}) {
      for (int variant = 0; variant < 3; ++variant) {
        MatcherParams p;
        p.num_disparities = num_disparities;
        p.mean_cost_ratio = ratio;
        p.border_reduced_range = variant != 0;
        p.uniqueness_basin = variant == 2;
        p.simd = SimdPath::kScalar;
        CensusMatcher scalar(p);
        p.simd = GetParam();
        CensusMatcher simd(p);
        const cv::Mat1f a = scalar.Compute(left, right);
        std::string what = std::to_string(num_disparities);
        what += " disparities, ratio " + std::to_string(ratio);
        what += ", variant " + std::to_string(variant);
        ExpectIdentical(a, simd.Compute(left, right), what);
        if (ratio == 0.8) {
          EXPECT_GT(cv::countNonZero(a > 0), 100) << what;  // not vacuous
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Paths, MatcherPath, ::testing::Values(SimdPath::kAvx2, SimdPath::kAvx512),
                         [](const auto& info) { return std::string(SimdPathName(info.param)); });

TEST(CensusMatcher, ReusedMatcherMatchesAFreshOneAndReportsTimes) {
  const StereoPair a = RandomDotPair(320, 240, 20, 41);
  const StereoPair b = RandomDotPair(160, 100, 4, 42);
  CensusMatcher reused;
  reused.Compute(a.left, a.right);
  const cv::Mat1f second = reused.Compute(b.left, b.right);  // a different size
  reused.Compute(a.left, a.right);
  cv::Mat1f third;
  reused.Compute(a.left, a.right, third);
  CensusMatcher fresh_b, fresh_a;
  ExpectIdentical(second, fresh_b.Compute(b.left, b.right), "second call");
  ExpectIdentical(third, fresh_a.Compute(a.left, a.right), "fourth call");
  EXPECT_GT(reused.last_times().census_ms, 0.0);
  EXPECT_GT(reused.last_times().match_ms, 0.0);
}

// A view into a larger image (row stride != width) must give what its copy gives.
TEST(CensusMatcher, ImageViewsMatchTheirCopies) {
  const StereoPair wide = RandomDotPair(400, 300, 11, 51);
  const cv::Rect roi(37, 21, 301, 203);
  const cv::Mat1b left_view = wide.left(roi), right_view = wide.right(roi);
  ASSERT_FALSE(left_view.isContinuous());
  CensusMatcher a, b;
  ExpectIdentical(a.Compute(left_view, right_view),
                  b.Compute(left_view.clone(), right_view.clone()), "view");
}

// The left border over its reduced range: where the true shift fits (d < x - m)
// it is found exactly; at the limit (d = x - m) the winner is rejected, and with
// the option off the border stays invalid. The interior is unchanged.
TEST(CensusMatcher, BorderReducedRangeFindsShiftsThatFit) {
  const int d = 17;
  const StereoPair pair = RandomDotPair(320, 120, d, 77);
  MatcherParams p;
  p.subpixel = SubpixelFit::kNone;
  p.border_reduced_range = false;
  const cv::Mat1f plain = CensusMatcher(p).Compute(pair.left, pair.right);
  p.border_reduced_range = true;
  const cv::Mat1f border = CensusMatcher(p).Compute(pair.left, pair.right);
  const int m = Margin(p);
  int fit = 0, fit_right = 0, limit_valid = 0, plain_valid = 0, interior_differ = 0;
  for (int y = m; y < 120 - m; ++y) {
    for (int x = m; x < m + p.num_disparities - 1; ++x) {
      plain_valid += IsValidDisparity(plain(y, x));
      if (x - m > d) {
        ++fit;
        fit_right += border(y, x) == d;
      }
      if (x - m == d) limit_valid += IsValidDisparity(border(y, x));
    }
    for (int x = m + p.num_disparities - 1; x < 320 - m; ++x)
      interior_differ += border(y, x) != plain(y, x);
  }
  EXPECT_GT(fit, 1000);
  EXPECT_EQ(fit_right, fit);
  EXPECT_EQ(limit_valid, 0);
  EXPECT_EQ(plain_valid, 0);
  EXPECT_EQ(interior_differ, 0);
  // Left of the margin nothing is ever estimated.
  EXPECT_EQ(cv::countNonZero(border(cv::Rect(0, 0, m, 120)) >= 0), 0);
}

// Scanline filling: a narrow flat strip in a textured plane leaves a short
// invalid run, filled at the plane's disparity; the occluded strip next to a
// 22 px depth step stays invalid.
TEST(CensusMatcher, FillClosesShortRunsButNotDepthEdges) {
  SceneParams s;
  s.seed = 14;
  const StereoPair flat =
      RenderScene(s, {Layer{12.0}, Layer{12.0, 180, 0, 196, 240, /*textured=*/false}});
  MatcherParams p;
  p.uniqueness_check = false;  // isolate the texture check and the fill
  p.lr_check = false;
  const cv::Mat1f holes = CensusMatcher(p).Compute(flat.left, flat.right);
  p.fill_max_gap_px = 12;
  const cv::Mat1f filled = CensusMatcher(p).Compute(flat.left, flat.right);
  const cv::Rect strip(180, 20, 16, 200);
  const int invalid_before = cv::countNonZero(holes(strip) < 0);
  EXPECT_GT(invalid_before, 200) << "the strip must leave holes to fill";
  EXPECT_EQ(cv::countNonZero(filled(strip) < 0), 0);
  double worst = 0;
  for (int y = strip.y; y < strip.y + strip.height; ++y)
    for (int x = strip.x; x < strip.x + strip.width; ++x)
      worst = std::max(worst, std::abs(filled(y, x) - 12.0));
  EXPECT_LT(worst, 0.5);

  s.seed = 12;
  const StereoPair occl = RenderScene(s, {Layer{8.0}, Layer{30.0, 150, 0, 250, 240}});
  MatcherParams q;
  q.uniqueness_check = false;
  q.fill_max_gap_px = 30;
  const cv::Mat1f d = CensusMatcher(q).Compute(occl.left, occl.right);
  int valid = 0;
  for (int y = 20; y < 220; ++y)
    for (int x = 133; x < 145; ++x) valid += IsValidDisparity(d(y, x));
  EXPECT_LT(valid, 0.05 * 200 * 12);
}

// The basin test still rejects a repetitive texture's second minimum, and on
// smooth texture (broad cost minima) is at least as dense as the ratio test with
// d +- 1 excluded, with accurate matches.
TEST(CensusMatcher, BasinUniquenessStillRejectsRepetitiveTexture) {
  std::mt19937 rng(21);
  const cv::Mat1b tile = RandomImage(8, 240, rng);
  cv::Mat1b wide(240, 330);
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 330; ++x) wide(y, x) = tile(y, x % 8);
  MatcherParams p;
  p.uniqueness_basin = true;
  const cv::Mat1f disp = CensusMatcher(p).Compute(wide(cv::Rect(0, 0, 320, 240)).clone(),
                                                  wide(cv::Rect(10, 0, 320, 240)).clone());
  EXPECT_EQ(Evaluate(disp, cv::Mat1f(240, 320, 10.0f), p).valid_frac, 0.0);
  // Smooth texture (broad cost minima): at least as dense as the ratio test.
  SceneParams s;
  s.seed = 9;
  s.blob_sigma_px = 2.5;
  s.blob_spacing_px = 3.0;
  s.contrast = 12.0;
  const StereoPair smooth = RenderScene(s, {Layer{20.3}});
  MatcherParams q;
  const double ratio =
      Evaluate(CensusMatcher(q).Compute(smooth.left, smooth.right), smooth.gt_disparity, q)
          .valid_frac;
  q.uniqueness_basin = true;
  const Interior basin =
      Evaluate(CensusMatcher(q).Compute(smooth.left, smooth.right), smooth.gt_disparity, q);
  EXPECT_GE(basin.valid_frac, ratio);
  EXPECT_LT(basin.mae_px, 0.25);
}

TEST(CensusMatcher, RejectsBadInput) {
  CensusMatcher matcher;
  const cv::Mat1b ok(240, 320, uint8_t{0});
  EXPECT_THROW(matcher.Compute(cv::Mat(), ok), std::invalid_argument);
  EXPECT_THROW(matcher.Compute(ok, cv::Mat1b(240, 321, uint8_t{0})), std::invalid_argument);
  EXPECT_THROW(matcher.Compute(cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(0)),
                               cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(0))),
               std::invalid_argument);
  EXPECT_THROW(matcher.Compute(cv::Mat(240, 320, CV_16UC1, cv::Scalar::all(0)),
                               cv::Mat(240, 320, CV_16UC1, cv::Scalar::all(0))),
               std::invalid_argument);
  const cv::Mat1b narrow(240, matcher.MinWidth() - 1, uint8_t{0});
  EXPECT_THROW(matcher.Compute(narrow, narrow), std::invalid_argument);
  const cv::Mat1b low(matcher.MinHeight() - 1, 320, uint8_t{0});
  EXPECT_THROW(matcher.Compute(low, low), std::invalid_argument);
  const cv::Mat1b smallest(matcher.MinHeight(), matcher.MinWidth(), uint8_t{0});
  EXPECT_NO_THROW(matcher.Compute(smallest, smallest));

  auto bad = [](auto edit) {
    MatcherParams p;
    edit(p);
    return p;
  };
  EXPECT_THROW(CensusMatcher(bad([](MatcherParams& p) { p.census_window = 8; })),
               std::invalid_argument);
  EXPECT_THROW(CensusMatcher(bad([](MatcherParams& p) { p.census_window = 11; })),
               std::invalid_argument);
  EXPECT_THROW(CensusMatcher(bad([](MatcherParams& p) { p.aggregation_window = 10; })),
               std::invalid_argument);
  EXPECT_THROW(CensusMatcher(bad([](MatcherParams& p) { p.aggregation_window = 21; })),
               std::invalid_argument);
  EXPECT_THROW(CensusMatcher(bad([](MatcherParams& p) { p.num_disparities = 48; })),
               std::invalid_argument);
  EXPECT_THROW(CensusMatcher(bad([](MatcherParams& p) { p.lr_max_diff_px = -1; })),
               std::invalid_argument);
  EXPECT_THROW(CensusMatcher(bad([](MatcherParams& p) { p.uniqueness_ratio = -0.1; })),
               std::invalid_argument);
  EXPECT_THROW(CensusMatcher(bad([](MatcherParams& p) { p.texture_min_grad = -1; })),
               std::invalid_argument);
  EXPECT_THROW(CensusMatcher(bad([](MatcherParams& p) { p.mean_cost_ratio = -0.1; })),
               std::invalid_argument);
  EXPECT_THROW(CensusMatcher(bad([](MatcherParams& p) { p.fill_max_gap_px = -1; })),
               std::invalid_argument);
  EXPECT_THROW(CensusMatcher(bad([](MatcherParams& p) { p.fill_max_step_px = -0.5; })),
               std::invalid_argument);
}

}  // namespace
}  // namespace saa::stereo
