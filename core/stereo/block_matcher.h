// Census block matcher (Godaliyadda, Kwon, Moore and Cheng, "A Sense and Avoid
// Algorithm using Surround Stereo Vision for Drones", "Object Sensing
// Algorithm"): census codes of both images, the Hamming distance summed over an
// n_h x n_h window for every disparity d in [0, D), winner-take-all, a parabola
// through the costs at d-1, d, d+1 for sub-pixel, then switchable post-processing.
//
// Output: a disparity image (core/stereo/disparity.h) in the left image's grid;
// kInvalidDisparity marks rejected pixels and the borders where the windows or
// the disparity range do not fit: x < m + D - 1 (x < m with
// MatcherParams::border_reduced_range), x > W - 1 - m, y < m or y > H - 1 - m,
// with margin m = n_c/2 + n_h/2.
//
// Kernels: AVX-512 (BW, VL, BITALG), AVX2 or portable scalar loops, chosen at run
// time (MatcherParams::simd, the SAA_SIMD environment variable, else the best the
// CPU has); all give bit-identical disparities (tested).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string_view>
#include <vector>

#include "core/stereo/census.h"
#include "core/stereo/disparity.h"
#include "core/stereo/matcher.h"
#include "core/stereo/simd.h"

namespace saa::stereo {
namespace internal {
struct RowJob;  // matcher_kernels.h
}  // namespace internal

// How the integer winner is refined to sub-pixel from C(d-1), C(d), C(d+1).
enum class SubpixelFit {
  kNone,         // integer disparities
  kParabola,     // vertex of the parabola through the three costs (the spec)
  kEquiangular,  // vertex of two lines of opposite slope: fits the V-shaped
                 // census cost better (less pull toward integers)
};

struct MatcherParams {
  int census_window = 9;           // n_c, odd in [3, 9]: the paper's 9x9 gives 80 bits
  int aggregation_window = 11;     // n_h, odd: the paper's 11x11 Hamming window
  int num_disparities = 64;        // D, searched d in [0, D); multiple of 64 up to 256 (SIMD lanes)
  bool lr_check = true;            // reject where left and right winners disagree (occlusions)
  int lr_max_diff_px = 1;          // |d_L(x) - d_R(x - d_L)| allowed, integer winners [px]
  bool texture_check = true;       // reject windows too flat to match
  double texture_min_grad = 0.5;   // min mean |I(x+1) - I(x-1)| over the n_h window [grey
                                   // levels]: a flat surface has 0. On the rendered tree frames
                                   // 0.5 gives 78.2 % density (70.0 % at 2.0 without the mean-cost
                                   // test); the sensor noise it lets match, that test rejects
  bool uniqueness_check = true;    // reject ambiguous minima (repetitive texture)
  double uniqueness_ratio = 0.10;  // valid only if second-best > (1 + ratio) * best, the
                                   // best's neighbours d+-1 excluded; on the benchmark scene
                                   // 10% cuts bad1 from 1.6% to 1.0% for 0.8% of density
  // Confidence of the cost curve: valid only if best <= mean_cost_ratio x the mean cost over
  // the searched disparities. Sensor noise on flat or clipped areas (the black sky) wins
  // near the curve's random level (about 0.8 of its mean), a real match far below it. With
  // 2-level noise on the rendered tree frames and texture_min_grad 0.5, 0.65 cuts the valid
  // estimates in the sky from 1880 to 370 per frame (740 with 2.0 and no test); noisy_tree
  // passes 8 repeats in 8 at 0.65 and 0.7 and fails 8 in 8 at 0.75.
  bool mean_cost_check = true;
  double mean_cost_ratio = 0.65;  // [0, 1]: 1 passes every curve
  SubpixelFit subpixel = SubpixelFit::kParabola;  // the spec's sub-pixel step
  // Density options. The border estimate is on: on the rendered tree frames it took
  // density from 59.4 % to 70.0 % and bad1 from 0.72 % to 0.62 % (with 2-level sensor
  // noise, 62.1 % -> 73.5 %, 1.45 % -> 1.34 %); the other two are off (with today's texture and
  // mean-cost tests each adds at most 0.1 % there).
  bool uniqueness_basin = false;      // rival = least cost outside the winner's basin (the lanes
                                      // around it over which the cost curve keeps rising) instead
                                      // of outside d +- 1: a broad minimum on weak texture is not
                                      // its own rival, a second minimum still is
  bool border_reduced_range = true;   // also estimate the left border m <= x < m + D - 1 over
                                      // the disparities its windows allow (d <= x - m),
                                      // rejecting winners at that limit (the cost may fall
                                      // beyond it); else the border is invalid
  int fill_max_gap_px = 0;            // fill invalid runs of at most this many pixels along a row
                                      // between two valid ones [px]; 0 = off
  double fill_max_step_px = 1.0;      // ... only where those two differ by at most this [px], so
                                      // depth edges (occlusions) stay unfilled
  SimdPath simd = SimdPath::kAuto;    // kernels: auto = SAA_SIMD, else the CPU's best; all
                                      // paths give identical output, so only speed differs
};

// Aggregated cost of a (pixel, disparity) that was not computed or cannot exist
// (its right window would leave the image).
inline constexpr uint16_t kInfeasibleCost = 0x7FFF;

// The matcher keeps its buffers (census codes, a rolling window of n_h cost rows,
// column sums, one row of results) between calls, so steady-state calls do not
// allocate. It never holds a W x H x D cost volume. Not thread-safe; use one per
// thread.
class CensusMatcher : public StereoMatcher {
 public:
  // Throws std::invalid_argument for out-of-range parameters.
  explicit CensusMatcher(const MatcherParams& params = {});

  // Disparity of the rectified 8-bit grey pair; `disparity` is reused if it has
  // the right size. Throws std::invalid_argument for empty, non-CV_8UC1 or
  // differently sized images, or images smaller than MinWidth() x MinHeight().
  void Compute(const cv::Mat& left, const cv::Mat& right, cv::Mat1f& disparity) override;
  cv::Mat1f Compute(const cv::Mat& left, const cv::Mat& right);

  // The fast path's aggregated Hamming costs of image row y, for testing:
  // a D x W CV_16U matrix, element (d, x) = the cost of left pixel x at disparity
  // d; kInfeasibleCost where not computed (rows and columns within m of the
  // border, and x - d < m). Runs the same kernels as Compute, with the columns
  // the left-right check needs (x >= m) whatever lr_check says.
  cv::Mat AggregatedCostsOfRow(const cv::Mat& left, const cv::Mat& right, int y);

  StageTimes last_times() const override { return times_; }
  const MatcherParams& params() const { return params_; }
  // "avx512", "avx2" or "scalar": the kernels Compute runs.
  std::string_view kernel_name() const;
  // Smallest image accepted: one valid output pixel.
  int MinWidth() const;
  int MinHeight() const;

 private:
  void Run(const cv::Mat& left, const cv::Mat& right, cv::Mat1f* disparity, int debug_row,
           cv::Mat* debug_costs);
  // Run's stages after the census codes.
  void SizeBuffers(int width);  // the buffers below for rows of width pixels
  // The row kernels' job over them (debug: the right winners' columns for AggregatedCostsOfRow).
  internal::RowJob MakeRowJob(int width, bool debug);
  // The streaming pass over the rows: costs, winners and each row's post-processing into
  // disparity, or debug_row's aggregated costs into debug_costs.
  void MatchRows(const cv::Mat& left, internal::RowJob& job, cv::Mat1f* disparity, int debug_row,
                 cv::Mat* debug_costs);
  // Texture: |I(x+1) - I(x-1)| of image row yy, added (sign +1) to or taken (-1) from texture_cols_.
  void AddTextureRow(const cv::Mat& left, int yy, int sign);

  MatcherParams params_;
  SimdPath path_ = SimdPath::kScalar;  // kernels in use, never kAuto
  StageTimes times_;
  CensusImage census_left_;
  CensusImage census_right_;
  std::vector<uint16_t> cost_ring_;  // [n_h][W][D] raw Hamming costs of the last n_h rows
  std::vector<uint16_t>
      right_words_;  // SIMD: right codes of one row as 16-bit words (AVX2: nibbles)
  std::vector<uint32_t> left_splat_;     // SIMD: left code words of one row, splatted
  std::vector<uint64_t> packed_;         // scalar: both rows' codes as 64-bit words
  std::vector<uint16_t> right_min_;      // scalar: [W + D] least cost of each right pixel
  std::vector<int16_t> right_arg_;       // scalar: [W + D] its disparity
  std::vector<uint16_t> col_sums_;       // [W][D] costs summed over the n_h rows around y
  std::vector<uint16_t> row_costs_;      // [W][D] aggregated costs of one row
  std::vector<int32_t> texture_cols_;    // [W] |I(x+1) - I(x-1)| summed over n_h rows
  std::vector<int32_t> texture_prefix_;  // [W + 1] prefix sums of texture_cols_
  // Per-row winner-take-all results, indexed by x.
  std::vector<int16_t> best_d_;       // winning integer disparity of left pixel x
  std::vector<uint16_t> best_cost_;   // its cost
  std::vector<uint16_t> cost_minus_;  // cost at best - 1 (kInfeasibleCost if none)
  std::vector<uint16_t> cost_plus_;   // cost at best + 1 (kInfeasibleCost if none)
  std::vector<uint8_t> unique_ok_;    // passed the uniqueness test
  std::vector<uint8_t> mean_ok_;      // passed the mean-cost test
  std::vector<int16_t> right_d_;      // winning disparity of right pixel x (-1 if none)
};

}  // namespace saa::stereo
