// Census block matcher (Godaliyadda, Kwon, Moore and Cheng, "A Sense and Avoid
// Algorithm using Surround Stereo Vision for Drones", "Object Sensing
// Algorithm"). Streaming layout: for each output row y the raw Hamming costs of
// image row y + n_h/2 are computed for all columns and disparities, kept in a ring
// of n_h rows, and folded into per-column running sums over rows; a running sum
// over columns then gives the n_h x n_h aggregated cost of every (x, d) of row y.
// The row kernels (one set per instruction set) are in matcher_*.cc.
//
// Right-image winners for the left-right check come from the same costs: right
// pixel x_r's candidates are (x_r + d, d), found along the diagonal as each
// column's costs are made, so the search needs no strided pass.
#include "core/stereo/block_matcher.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "core/stereo/matcher_kernels.h"
#include "core/util/stopwatch.h"

namespace saa::stereo {
namespace {

using internal::RowJob;

void CheckImages(const cv::Mat& left, const cv::Mat& right, int min_w, int min_h) {
  if (left.empty() || right.empty()) throw std::invalid_argument("CensusMatcher: empty image");
  if (left.type() != CV_8UC1 || right.type() != CV_8UC1)
    throw std::invalid_argument("CensusMatcher: expected 8-bit grey images (CV_8UC1)");
  if (left.size() != right.size())
    throw std::invalid_argument("CensusMatcher: left and right images differ in size");
  if (left.cols < min_w || left.rows < min_h)
    throw std::invalid_argument("CensusMatcher: image " + std::to_string(left.cols) + "x" +
                                std::to_string(left.rows) + " is smaller than the windows need (" +
                                std::to_string(min_w) + "x" + std::to_string(min_h) + ")");
}

// Whether the least cost among lanes outside [lo, hi] beats f * best.
bool UniqueOutside(const uint16_t* a, int D, int lo, int hi, double f, uint16_t best) {
  uint16_t rival = kInfeasibleCost;
  for (int j = 0; j < lo; ++j) rival = std::min(rival, a[j]);
  for (int j = hi + 1; j < D; ++j) rival = std::min(rival, a[j]);
  return rival > f * best;
}

// The winner's basin: the run of lanes around jbest over which the cost curve
// does not fall (infeasible lanes cost kInfeasibleCost, so they end no basin).
void Basin(const uint16_t* a, int D, int jbest, int& lo, int& hi) {
  lo = hi = jbest;
  while (lo > 0 && a[lo - 1] >= a[lo]) --lo;
  while (hi + 1 < D && a[hi + 1] >= a[hi]) ++hi;
}

// The uniqueness test on the cost curve's shape (MatcherParams::uniqueness_basin):
// the rival is the least cost outside the winner's basin. Shared by every kernel
// path, from the stored row costs (infeasible border lanes end no basin and are no rival).
void BasinUniqueness(const RowJob& job) {
  const int D = job.num_disparities;
  for (int x = job.x_win; x <= job.x_end; ++x) {
    const uint16_t* a = job.row_costs + static_cast<size_t>(x) * D;
    int lo, hi;
    Basin(a, D, D - 1 - job.best_d[x], lo, hi);
    job.unique_ok[x] = UniqueOutside(a, D, lo, hi, job.unique_factor, job.best_cost[x]);
  }
}

// Fills invalid runs of at most max_gap pixels in [x0, x1] between two valid
// pixels within max_step of each other, linearly between them.
void FillRow(float* row, int x0, int x1, int max_gap, float max_step) {
  int last = -1;  // last valid column seen
  for (int x = x0; x <= x1; ++x) {
    if (!IsValidDisparity(row[x])) continue;
    const int gap = x - last - 1;
    if (last >= 0 && gap > 0 && gap <= max_gap && std::abs(row[x] - row[last]) <= max_step) {
      const float step = (row[x] - row[last]) / static_cast<float>(x - last);
      for (int i = last + 1; i < x; ++i) row[i] = row[last] + step * static_cast<float>(i - last);
    }
    last = x;
  }
}

// One instruction set's row kernels (matcher_kernels.h).
struct RowKernels {
  void (*add_row)(const RowJob& job, int yy) = internal::AddCostRowScalar;
  void (*winners)(const RowJob& job) = internal::WinnersScalar;
  void (*finish)(const RowJob& job) = internal::FinishRowScalar;
};

RowKernels KernelsOf(SimdPath path) {
  RowKernels k;
#if defined(__x86_64__)
  if (path == SimdPath::kAvx512) {
    k.add_row = internal::AddCostRowAvx512;
    k.winners = internal::WinnersAvx512;
    k.finish = internal::FinishRowAvx512;
  } else if (path == SimdPath::kAvx2) {
    k.add_row = internal::AddCostRowAvx2;
    k.winners = internal::WinnersAvx2;
    k.finish = internal::FinishRowAvx2;
  }
#else
  (void)path;
#endif
  return k;
}

}  // namespace

CensusMatcher::CensusMatcher(const MatcherParams& params) : params_(params) {
  const MatcherParams& p = params_;
  if (p.census_window < 3 || p.census_window > 9 || p.census_window % 2 == 0)
    throw std::invalid_argument("MatcherParams.census_window must be odd in [3, 9]");
  if (p.aggregation_window < 1 || p.aggregation_window % 2 == 0)
    throw std::invalid_argument("MatcherParams.aggregation_window must be odd and >= 1");
  if (p.aggregation_window * p.aggregation_window * CensusBits(p.census_window) >= kInfeasibleCost)
    throw std::invalid_argument(
        "MatcherParams.aggregation_window too large: costs would overflow 15 bits");
  if (p.num_disparities < 64 || p.num_disparities > 256 || p.num_disparities % 64 != 0)
    throw std::invalid_argument("MatcherParams.num_disparities must be 64, 128, 192 or 256");
  if (p.lr_max_diff_px < 0)
    throw std::invalid_argument("MatcherParams.lr_max_diff_px must be >= 0");
  if (!(p.texture_min_grad >= 0))
    throw std::invalid_argument("MatcherParams.texture_min_grad must be >= 0");
  if (!(p.uniqueness_ratio >= 0))
    throw std::invalid_argument("MatcherParams.uniqueness_ratio must be >= 0");
  if (!(p.mean_cost_ratio >= 0))
    throw std::invalid_argument("MatcherParams.mean_cost_ratio must be >= 0");
  if (p.fill_max_gap_px < 0)
    throw std::invalid_argument("MatcherParams.fill_max_gap_px must be >= 0");
  if (!(p.fill_max_step_px >= 0))
    throw std::invalid_argument("MatcherParams.fill_max_step_px must be >= 0");
  path_ = ResolveSimdPath(p.simd);
}

std::string_view CensusMatcher::kernel_name() const { return SimdPathName(path_); }

int CensusMatcher::MinWidth() const {
  const int m = params_.census_window / 2 + params_.aggregation_window / 2;
  return 2 * m + params_.num_disparities;
}

int CensusMatcher::MinHeight() const {
  const int m = params_.census_window / 2 + params_.aggregation_window / 2;
  return 2 * m + 1;
}

cv::Mat1f CensusMatcher::Compute(const cv::Mat& left, const cv::Mat& right) {
  cv::Mat1f out;
  Compute(left, right, out);
  return out;
}

void CensusMatcher::Compute(const cv::Mat& left, const cv::Mat& right, cv::Mat1f& disparity) {
  Run(left, right, &disparity, -1, nullptr);
}

cv::Mat CensusMatcher::AggregatedCostsOfRow(const cv::Mat& left, const cv::Mat& right, int y) {
  cv::Mat costs;
  Run(left, right, nullptr, y, &costs);
  return costs;
}

void CensusMatcher::Run(const cv::Mat& left, const cv::Mat& right, cv::Mat1f* disparity,
                        int debug_row, cv::Mat* debug_costs) {
  CheckImages(left, right, MinWidth(), MinHeight());
  const MatcherParams& p = params_;
  const Stopwatch t0;
  const int D = p.num_disparities;
  CensusTransform(left, p.census_window, census_left_, D, path_);
  CensusTransform(right, p.census_window, census_right_, D, path_);
  times_.census_ms = t0.ms();

  const Stopwatch t1;
  const int W = left.cols;
  const int H = left.rows;
  SizeBuffers(W);
  RowJob job = MakeRowJob(W, debug_costs != nullptr);
  if (disparity != nullptr) {
    disparity->create(H, W);
    // Row by row: cv::Mat::setTo allocates a scratch buffer on every call.
    for (int y = 0; y < H; ++y) std::fill_n(disparity->ptr<float>(y), W, kInvalidDisparity);
  }
  if (debug_costs != nullptr) {
    debug_costs->create(D, W, CV_16U);
    debug_costs->setTo(kInfeasibleCost);
  }
  MatchRows(left, job, disparity, debug_row, debug_costs);
  times_.match_ms = t1.ms();
}

void CensusMatcher::SizeBuffers(int W) {
  const int D = params_.num_disparities;
  const size_t wd = static_cast<size_t>(W) * D;
  cost_ring_.resize(params_.aggregation_window * wd);   // no zeroing: see RowJob::first_row
  const size_t stride = static_cast<size_t>(W) + 2 * D;  // >= ScratchStride
  if (path_ == SimdPath::kScalar) {
    packed_.resize(4 * stride);
    right_min_.resize(W + D);
    right_arg_.resize(W + D);
  } else {
    // Twice the code words: AVX2 keeps their low and high nibbles apart.
    const size_t words = (census_left_.num_planes + 1) / 2;
    right_words_.resize(2 * words * stride);
    left_splat_.resize(2 * words * stride);
  }
  col_sums_.assign(wd, 0);
  row_costs_.resize(wd);
  texture_cols_.assign(W, 0);
  texture_prefix_.resize(W + 1);
  best_d_.resize(W);
  best_cost_.resize(W);
  cost_minus_.resize(W);
  cost_plus_.resize(W);
  unique_ok_.resize(W);
  mean_ok_.resize(W);
  right_d_.assign(W, -1);
}

RowJob CensusMatcher::MakeRowJob(int W, bool debug) {
  const MatcherParams& p = params_;
  const int n_h = p.aggregation_window;
  const int r = n_h / 2;
  const int m = p.census_window / 2 + r;
  RowJob job;
  job.left = &census_left_;
  job.right = &census_right_;
  job.num_disparities = p.num_disparities;
  job.radius = r;
  job.margin = m;
  job.x_out = m + p.num_disparities - 1;
  job.x_win = p.border_reduced_range ? m : job.x_out;
  // Right winners need left columns from m on; otherwise only from the first
  // column with the whole disparity range.
  job.lr = p.lr_check || debug || p.border_reduced_range;
  job.x_begin = job.lr ? m : job.x_out;
  job.x_end = W - 1 - m;
  job.unique = p.uniqueness_check;
  job.unique_factor = 1.0 + p.uniqueness_ratio;
  job.texture = p.texture_check;
  job.texture_prefix = texture_prefix_.data();
  // An integer sum s satisfies s >= t exactly when s >= ceil(t).
  job.texture_min_sum =
      static_cast<int32_t>(std::min(std::ceil(p.texture_min_grad * n_h * n_h), 2e9));
  job.lr_check = p.lr_check;
  job.lr_max_diff = p.lr_max_diff_px;
  job.fit = p.subpixel;
  job.ring = cost_ring_.data();
  job.right_words = right_words_.data();
  job.left_splat = left_splat_.data();
  job.packed = packed_.data();
  job.right_min = right_min_.data();
  job.right_arg = right_arg_.data();
  job.col_sums = col_sums_.data();
  job.row_costs = row_costs_.data();
  job.width = W;
  job.ring_rows = n_h;
  job.best_d = best_d_.data();
  job.best_cost = best_cost_.data();
  job.cost_minus = cost_minus_.data();
  job.cost_plus = cost_plus_.data();
  job.unique_ok = unique_ok_.data();
  job.right_d = right_d_.data();
  job.mean_cost = p.mean_cost_check;
  job.mean_cost_ratio = p.mean_cost_ratio;
  job.mean_ok = mean_ok_.data();
  return job;
}

void CensusMatcher::AddTextureRow(const cv::Mat& left, int yy, int sign) {
  const uint8_t* row = left.ptr<uint8_t>(yy);
  for (int x = 1; x + 1 < left.cols; ++x) texture_cols_[x] += sign * std::abs(row[x + 1] - row[x - 1]);
}

void CensusMatcher::MatchRows(const cv::Mat& left, RowJob& job, cv::Mat1f* disparity, int debug_row,
                              cv::Mat* debug_costs) {
  const MatcherParams& p = params_;
  const RowKernels k = KernelsOf(path_);
  const int D = p.num_disparities;
  const int W = left.cols;
  const int r = job.radius;
  const int y_first = job.margin;
  const int y_last = left.rows - 1 - job.margin;
  job.first_row = y_first - r;
  for (int yy = y_first - r; yy < y_first + r; ++yy) {
    k.add_row(job, yy);
    if (p.texture_check) AddTextureRow(left, yy, +1);
  }
  for (int y = y_first; y <= y_last; ++y) {
    k.add_row(job, y + r);
    k.winners(job);
    if (debug_costs != nullptr && y == debug_row) {
      for (int x = job.x_begin; x <= job.x_end; ++x)
        for (int d = 0; d < D; ++d)
          debug_costs->at<uint16_t>(d, x) = row_costs_[static_cast<size_t>(x) * D + (D - 1 - d)];
      break;  // the rows below are not wanted
    }
    if (p.texture_check) {
      AddTextureRow(left, y + r, +1);
      if (y > y_first) AddTextureRow(left, y - r - 1, -1);
    }
    if (disparity == nullptr) continue;
    if (p.texture_check) {
      texture_prefix_[0] = 0;
      for (int x = 0; x < W; ++x) texture_prefix_[x + 1] = texture_prefix_[x] + texture_cols_[x];
    }
    if (p.uniqueness_check && p.uniqueness_basin) BasinUniqueness(job);
    job.out = disparity->ptr<float>(y);
    k.finish(job);
    if (p.fill_max_gap_px > 0)
      FillRow(job.out, job.x_win, job.x_end, p.fill_max_gap_px, static_cast<float>(p.fill_max_step_px));
  }
}

}  // namespace saa::stereo
