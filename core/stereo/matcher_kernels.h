// Internal to the census block matcher (block_matcher.cc): the data one image row's
// kernels read and write, and the kernels of each instruction set. Every path
// computes the same integer costs and the same float operations in the same
// order, so their outputs are bit-identical (tests/core/stereo/).
//
// Layout: disparities are stored reversed within a column, lane j <-> d = D - 1 - j,
// so lane j of column c reads right column c - D + 1 + j (contiguous loads).
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/stereo/block_matcher.h"
#include "core/stereo/census.h"

namespace saa::stereo::internal {

// Everything the row kernels read and write for one image row.
struct RowJob {
  const CensusImage* left = nullptr;
  const CensusImage* right = nullptr;
  int num_disparities = 0;          // D
  int radius = 0;                   // n_h / 2 [px]
  int margin = 0;                   // m = n_c/2 + n_h/2 [px]
  int x_begin = 0;                  // first column with aggregated costs
  int x_end = 0;                    // last column with aggregated costs
  int x_out = 0;                    // first column with the whole disparity range, m + D - 1
  // First column with a left winner: x_out, or m with MatcherParams::border_reduced_range,
  // whose columns [m, x_out) search their feasible lanes (d <= x - m) only.
  int x_win = 0;
  bool lr = false;                  // compute right winners
  bool unique = false;              // run the uniqueness test
  double unique_factor = 1;         // 1 + uniqueness_ratio
  uint16_t* ring = nullptr;         // [n_h][W][D] raw costs
  uint16_t* right_words = nullptr;  // SIMD scratch: [code word][column], one census row
  uint32_t* left_splat = nullptr;   // SIMD scratch: [code word][column], word in both halves
  uint64_t* packed = nullptr;       // scalar scratch: [4][ScratchStride] 64-bit code words
  uint16_t* right_min = nullptr;    // scalar: [W + D] right pixel's least cost so far, at xr + D
  int16_t* right_arg = nullptr;     // scalar: [W + D] its disparity (-1: none), at xr + D
  uint16_t* col_sums = nullptr;     // [W][D]
  uint16_t* row_costs = nullptr;    // [W][D] aggregated costs of the row, lane j
  int width = 0;
  int ring_rows = 0;  // n_h
  int first_row = 0;  // first census row added; slots hold no older row before it
  int16_t* best_d = nullptr;
  uint16_t* best_cost = nullptr;
  uint16_t* cost_minus = nullptr;
  uint16_t* cost_plus = nullptr;
  uint8_t* unique_ok = nullptr;  // second-best (|d - best| > 1) > unique_factor * best
  int16_t* right_d = nullptr;
  bool mean_cost = false;       // run the mean-cost test
  double mean_cost_ratio = 1;   // valid only if best <= ratio x mean cost of the curve
  uint8_t* mean_ok = nullptr;   // passed it
  // Post-processing of the row (FinishRow*).
  bool texture = false;                     // run the texture check
  const int32_t* texture_prefix = nullptr;  // [W + 1] prefix sums of the texture column sums
  int32_t texture_min_sum = 0;              // least texture sum over the window (integer ceiling)
  bool lr_check = false;                    // run the left-right check
  int lr_max_diff = 1;                      // [px]
  SubpixelFit fit = SubpixelFit::kParabola;
  float* out = nullptr;  // disparity row
};

inline uint16_t* RingSlot(const RowJob& job, int image_row) {
  return job.ring +
         static_cast<size_t>(image_row % job.ring_rows) * job.width * job.num_disparities;
}

// Columns of the scratch rows: right columns c0 - D + 1 .. c1, rounded up.
inline int ScratchStride(const RowJob& job) {
  return (job.x_end - job.x_begin + 2 * job.radius + 1 + job.num_disparities + 31) / 32 * 32;
}

// Texture, uniqueness and left-right checks and the sub-pixel fit of pixel x: the
// reference every FinishRow kernel matches bit for bit.
inline float FinishPixel(const RowJob& job, int x) {
  const int r = job.radius;
  const int d = job.best_d[x];
  const int c = job.best_cost[x];
  bool ok = true;
  if (job.texture)
    ok &= job.texture_prefix[x + r + 1] - job.texture_prefix[x - r] >= job.texture_min_sum;
  if (job.unique) ok &= job.unique_ok[x] != 0;
  if (job.mean_cost) ok &= job.mean_ok[x] != 0;
  // A border winner at the limit of its range: the cost may fall beyond it.
  if (x < job.x_out) ok &= d != x - job.margin;
  if (job.lr_check) {
    const int dr = job.right_d[x - d];
    ok &= dr >= 0 && (d - dr <= job.lr_max_diff && dr - d <= job.lr_max_diff);
  }
  const int cm = job.cost_minus[x];
  const int cp = job.cost_plus[x];
  float offset = 0;
  // c is the lowest of the three (ties went to the lower d), so both
  // denominators are > 0.
  if (job.fit == SubpixelFit::kParabola)
    offset = static_cast<float>(cm - cp) / static_cast<float>(2 * (cm - 2 * c + cp));
  else if (job.fit == SubpixelFit::kEquiangular)
    offset = static_cast<float>(cm - cp) / static_cast<float>(2 * ((cm > cp ? cm : cp) - c));
  // No fit at the ends of the range (d = 0 or D - 1): a neighbour is missing.
  if (cm == kInfeasibleCost || cp == kInfeasibleCost) offset = 0;
  return ok ? static_cast<float>(d) + offset : kInvalidDisparity;
}

// The mean-cost test of a curve of n feasible lanes summing to sum, whose least cost is
// best: best <= ratio x sum / n, as best x n <= ratio x sum (no division).
inline bool MeanCostPasses(uint16_t best, uint32_t n, uint32_t sum, double ratio) {
  return static_cast<double>(best) * n <= ratio * sum;
}

// The mean-cost test of column x from sum_all, the sum over all D lanes of its masked
// curve: lanes j < D - 1 - (x - m) are infeasible (d > x - m) and hold kInfeasibleCost,
// which no feasible cost reaches, so they are taken off exactly.
inline bool MeanCostOfColumn(const RowJob& job, int x, uint16_t best, uint32_t sum_all) {
  const int D = job.num_disparities;
  const int infeasible = x < job.x_out ? D - 1 - (x - job.margin) : 0;
  return MeanCostPasses(best, static_cast<uint32_t>(D - infeasible),
                        sum_all - static_cast<uint32_t>(infeasible) * kInfeasibleCost,
                        job.mean_cost_ratio);
}

// Raw Hamming costs of census row yy for columns [x_begin - r, x_end + r], added to
// the column sums while the ring slot's previous row (yy - n_h) is subtracted.
void AddCostRowScalar(const RowJob& job, int yy);
// Left winners (lowest d among equal minima), their neighbours' and second-best
// costs, the mean-cost test, and right winners, from the column sums of the current row.
void WinnersScalar(const RowJob& job);
// Texture, uniqueness, mean-cost and left-right checks, then the sub-pixel fit;
// writes columns [x_win, x_end] of job.out.
void FinishRowScalar(const RowJob& job);

#if defined(__x86_64__)
void AddCostRowAvx2(const RowJob& job, int yy);
void WinnersAvx2(const RowJob& job);
void FinishRowAvx2(const RowJob& job);

void AddCostRowAvx512(const RowJob& job, int yy);
void WinnersAvx512(const RowJob& job);
void FinishRowAvx512(const RowJob& job);
#endif

}  // namespace saa::stereo::internal
