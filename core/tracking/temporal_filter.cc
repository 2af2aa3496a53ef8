// Temporal filter of Godaliyadda et al., "A Sense and Avoid Algorithm using Surround Stereo Vision for Drones": nearest-object displacement (Algorithm 1 step 4), the
// erfc probability and threshold (eqs. 3-4), d^max (eq. 5) and sigma (eq. 6).
#include "core/tracking/temporal_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace saa::tracking {
namespace {

// Exact nearest-neighbour distance over a fixed point set, by a uniform bucket grid
// over the points' bounding box (counting-sorted, so two flat arrays). A query visits
// cubic shells of buckets around its own until no unvisited bucket can hold a closer
// point. Objects are ROI cell centres, so buckets of about D_grid hold ~1 point each.
class NearestIndex {
 public:
  // Indexes points in the buffers of b (their storage reused), which must outlive it.
  template <typename Buffers>
  NearestIndex(std::span<const Eigen::Vector3d> points, double bucket_m, Buffers& b)
      : points_(points), start_(b.start), order_(b.order) {
    if (points.empty()) return;
    lo_ = points[0];
    Eigen::Vector3d hi = points[0];
    for (const Eigen::Vector3d& p : points) {
      lo_ = lo_.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    // Bound the bucket count (points may be spread far apart) by growing the buckets.
    constexpr double kMaxBuckets = 1 << 18;
    const Eigen::Vector3d extent = hi - lo_;
    const double volume = ((extent.array() / bucket_m).floor() + 1).prod();
    if (volume > kMaxBuckets) bucket_m *= std::cbrt(volume / kMaxBuckets) * 1.01;
    bucket_m_ = bucket_m;
    dims_ = ((extent.array() / bucket_m_).floor() + 1).cast<int>();
    start_.assign(static_cast<std::size_t>(dims_.prod()) + 1, 0);
    std::vector<int>& bucket_of = b.bucket_of;
    bucket_of.resize(points.size());
    for (std::size_t n = 0; n < points.size(); ++n) {
      bucket_of[n] = Linear(BucketOf(points[n]));
      ++start_[bucket_of[n] + 1];
    }
    for (std::size_t k = 1; k < start_.size(); ++k) start_[k] += start_[k - 1];
    order_.resize(points.size());
    std::vector<int>& fill = b.fill;
    fill.assign(start_.begin(), start_.end() - 1);
    for (std::size_t n = 0; n < points.size(); ++n)
      order_[fill[bucket_of[n]]++] = static_cast<int>(n);
  }

  // Distance from q to the nearest point [m]; +inf for an empty set.
  double NearestDistance(const Eigen::Vector3d& q) const {
    if (points_.empty()) return std::numeric_limits<double>::infinity();
    const Eigen::Vector3i c = BucketOf(q);  // clamped into the grid
    double best2 = std::numeric_limits<double>::infinity();
    const int max_ring = dims_.maxCoeff();
    for (int r = 0; r <= max_ring; ++r) {
      const Eigen::Vector3i a = (c.array() - r).max(0), b = (c.array() + r).min(dims_.array() - 1);
      for (int k = a.z(); k <= b.z(); ++k) {
        for (int j = a.y(); j <= b.y(); ++j) {
          const bool jk_inner = std::abs(k - c.z()) < r && std::abs(j - c.y()) < r;
          for (int i = a.x(); i <= b.x(); ++i) {
            if (jk_inner && std::abs(i - c.x()) < r) {
              i = c.x() + r - 1;  // skip the inner cube, visited by earlier rings
              continue;
            }
            const int bucket = Linear({i, j, k});
            for (int s = start_[bucket]; s < start_[bucket + 1]; ++s) {
              best2 = std::min(best2, (points_[order_[s]] - q).squaredNorm());
            }
          }
        }
      }
      // Any unvisited point lies outside buckets [c - r, c + r] on some axis, so at
      // least this far from q (0 on an axis where q lies outside that box).
      double bound = std::numeric_limits<double>::infinity();
      for (int ax = 0; ax < 3; ++ax) {
        const double box_lo = lo_[ax] + (c[ax] - r) * bucket_m_;
        const double box_hi = lo_[ax] + (c[ax] + r + 1) * bucket_m_;
        bound = std::min(bound, std::max(0.0, std::min(q[ax] - box_lo, box_hi - q[ax])));
      }
      if (best2 <= bound * bound) break;
    }
    return std::sqrt(best2);
  }

 private:
  Eigen::Vector3i BucketOf(const Eigen::Vector3d& p) const {
    const Eigen::Array3d f = ((p - lo_).array() / bucket_m_).floor();
    return f.max(0).min((dims_ - 1).cast<double>()).cast<int>();
  }
  int Linear(const Eigen::Vector3i& ijk) const {
    return ijk.x() + dims_.x() * (ijk.y() + dims_.y() * ijk.z());
  }

  std::span<const Eigen::Vector3d> points_;
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();  // lower corner of bucket (0, 0, 0) [m]
  double bucket_m_ = 1;
  Eigen::Array3i dims_ = Eigen::Array3i::Ones();  // buckets per axis
  std::vector<int>& start_;  // points of bucket b are order_[start_[b] .. start_[b + 1])
  std::vector<int>& order_;  // point indices sorted by bucket
};

}  // namespace

TemporalFilter::TemporalFilter(const TemporalParams& params)
    : params_(params), sigma_m_(params.grid_cell_m) {
  if (!(params.grid_cell_m > 0) ||
      !(params.probability_threshold > 0 && params.probability_threshold <= 1) ||
      params.history_frames < 1 || !(params.quantile > 0 && params.quantile <= 1)) {
    throw std::invalid_argument(
        "tracking: need grid_cell_m > 0, 0 < probability_threshold <= 1, history_frames >= 1, "
        "0 < quantile <= 1");
  }
  // Small L: the window's slots are reserved; a large one grows once to L + 1.
  d_max_history_.reserve(std::min(params.history_frames, 64) + 1);
}

TemporalFrame TemporalFilter::Update(std::span<const Eigen::Vector3d> objects_G,
                                     const Eigen::Isometry3d& X_GnGp) {
  TemporalFrame out;
  Update(objects_G, X_GnGp, out);
  return out;
}

void TemporalFilter::Update(std::span<const Eigen::Vector3d> objects_G, const Eigen::Isometry3d& X_GnGp,
                            TemporalFrame& out) {
  for (const Eigen::Vector3d& o : objects_G) {
    if (!o.allFinite()) throw std::invalid_argument("tracking: an object position is not finite");
  }
  out.probable_objects_G.clear();
  out.d_max_m.reset();
  out.sigma_m = sigma_m_;
  if (params_.ego_motion_compensation) {
    if (!X_GnGp.matrix().allFinite()) {
      throw std::invalid_argument("tracking: the ego-motion transform is not finite");
    }
    for (Eigen::Vector3d& p : previous_objects_G_) p = X_GnGp * p;
  }
  const NearestIndex previous(previous_objects_G_, params_.grid_cell_m, nearest_);
  const double inv = 1.0 / (sigma_m_ * std::sqrt(2.0));
  const std::size_t n = objects_G.size();
  out.displacement_m.resize(n);
  out.probability.resize(n);
  out.probable.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = previous.NearestDistance(objects_G[i]);  // step 4
    const double p = std::erfc(d * inv);                      // eq. 3; erfc(+inf) = 0
    out.displacement_m[i] = d;
    out.probability[i] = p;
    out.probable[i] = p >= params_.probability_threshold;  // eq. 4
    if (out.probable[i]) out.probable_objects_G.push_back(objects_G[i]);
  }

  if (n > 0 && !previous_objects_G_.empty()) {  // eq. 5: otherwise there is no d_i to take
    if (params_.use_quantile) {
      std::vector<double>& d = quantile_scratch_;
      d.assign(out.displacement_m.begin(), out.displacement_m.end());
      const std::size_t rank = std::clamp<std::size_t>(
          // 1e-9: so that e.g. 0.28 x 25 = 7.000000000000001 in double gives rank 7, not 8.
          static_cast<std::size_t>(std::ceil(params_.quantile * static_cast<double>(n) - 1e-9)), 1,
          n);
      std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(rank - 1), d.end());
      out.d_max_m = d[rank - 1];
    } else {
      out.d_max_m = *std::max_element(out.displacement_m.begin(), out.displacement_m.end());
    }
  }
  previous_objects_G_.assign(objects_G.begin(), objects_G.end());
  PushSlot(out.d_max_m);
}

void TemporalFilter::SkipFrame() { PushSlot(std::nullopt); }

void TemporalFilter::PushSlot(std::optional<double> d_max_m) {
  d_max_history_.push_back(d_max_m);
  while (static_cast<int>(d_max_history_.size()) > params_.history_frames)
    d_max_history_.erase(d_max_history_.begin());  // L is a few slots
  // Eq. 6 over the slots that have a d^max; D_grid when none has.
  double sum = 0;
  int count = 0;
  for (const std::optional<double>& d : d_max_history_) {
    if (!d) continue;
    sum += std::max(*d, params_.grid_cell_m);
    ++count;
  }
  sigma_m_ = count > 0 ? sum / count : params_.grid_cell_m;
}

}  // namespace saa::tracking
