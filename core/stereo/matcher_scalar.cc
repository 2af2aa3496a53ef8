// Portable kernels of the census block matcher (Godaliyadda, Kwon, Moore and
// Cheng, "A Sense and Avoid Algorithm using Surround Stereo Vision for Drones",
// "Object Sensing Algorithm"; Hamming cost of census codes summed over an
// n_h x n_h window, winner-take-all). The reference the SIMD kernels must match
// bit for bit. Written so the compiler vectorises the loops over disparities;
// each kernel is cloned for x86-64-v2 (POPCNT, SSE4.2) and the baseline, picked
// when the program loads.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "core/stereo/matcher_kernels.h"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SAA_SCALAR_CLONES __attribute__((target_clones("arch=x86-64-v2", "default")))
#else
#define SAA_SCALAR_CLONES
#endif

namespace saa::stereo::internal {

// Bits set in a 16-bit word, in plain arithmetic so that loops of it vectorise
// (8 lanes per SSE register) on any target.
inline uint16_t Popcount16(uint16_t v) {
  v = static_cast<uint16_t>(v - ((v >> 1) & 0x5555));
  v = static_cast<uint16_t>((v & 0x3333) + ((v >> 2) & 0x3333));
  v = static_cast<uint16_t>((v + (v >> 4)) & 0x0F0F);
  return static_cast<uint16_t>((v + (v >> 8)) & 0x001F);
}

// The codes of one census row as a 64-bit word (planes 0-7) and a 16-bit word
// (planes 8-9) per column: the Hamming distance of a pixel pair is one POPCNT of
// the first and a vectorised arithmetic popcount of the second.
SAA_SCALAR_CLONES void AddCostRowScalar(const RowJob& job, int yy) {
  const int D = job.num_disparities;
  const int planes = job.left->num_planes;
  const int c0 = job.x_begin - job.radius;
  const int c1 = job.x_end + job.radius;
  const int ws = ScratchStride(job);
  uint64_t* r0 = job.packed;       // right, column c0 - D + 1 + i
  uint64_t* l0 = job.packed + ws;  // left, column c0 + i
  uint16_t* r1 = reinterpret_cast<uint16_t*>(job.packed + 2 * ws);
  uint16_t* l1 = reinterpret_cast<uint16_t*>(job.packed + 3 * ws);
  const int n_right = c1 - c0 + D;
  for (int i = 0; i < n_right; ++i) r0[i] = r1[i] = 0;
  for (int i = 0; i <= c1 - c0; ++i) l0[i] = l1[i] = 0;
  for (int p = 0; p < planes; ++p) {
    const uint8_t* lrow = job.left->Row(p, yy) + c0;
    const uint8_t* rrow = job.right->Row(p, yy) + c0 - D + 1;
    if (p < 8) {
      const int shift = 8 * p;
      for (int i = 0; i < n_right; ++i) r0[i] |= static_cast<uint64_t>(rrow[i]) << shift;
      for (int i = 0; i <= c1 - c0; ++i) l0[i] |= static_cast<uint64_t>(lrow[i]) << shift;
    } else {
      const int shift = 8 * (p - 8);
      for (int i = 0; i < n_right; ++i) r1[i] = static_cast<uint16_t>(r1[i] | rrow[i] << shift);
      for (int i = 0; i <= c1 - c0; ++i) l1[i] = static_cast<uint16_t>(l1[i] | lrow[i] << shift);
    }
  }
  uint16_t* slot = RingSlot(job, yy);
  const bool has_old = yy - job.ring_rows >= job.first_row;  // else the slot is stale
  uint16_t cost[256];  // lane j, D <= 256; at most 80 bits differ
  for (int c = c0; c <= c1; ++c) {
    const uint64_t a0 = l0[c - c0];
    const uint16_t a1 = l1[c - c0];
    const uint64_t* b0 = r0 + (c - c0);  // lane j reads right column c - D + 1 + j
    const uint16_t* b1 = r1 + (c - c0);
    for (int j = 0; j < D; ++j) cost[j] = static_cast<uint16_t>(__builtin_popcountll(a0 ^ b0[j]));
    if (planes > 8)
      for (int j = 0; j < D; ++j)
        cost[j] = static_cast<uint16_t>(cost[j] + Popcount16(static_cast<uint16_t>(a1 ^ b1[j])));
    uint16_t* s = slot + static_cast<size_t>(c) * D;
    uint16_t* cs = job.col_sums + static_cast<size_t>(c) * D;
    if (has_old) {
      for (int j = 0; j < D; ++j) cs[j] = static_cast<uint16_t>(cs[j] + cost[j] - s[j]);
    } else {
      for (int j = 0; j < D; ++j) cs[j] = static_cast<uint16_t>(cs[j] + cost[j]);
    }
    for (int j = 0; j < D; ++j) s[j] = cost[j];
  }
}

// The running sum over columns, the left winner with reductions over lanes, and
// the right winners along the diagonal: right pixel x_r's candidates are
// (x_r + d, d), so column x offers lane j to x_r = x - D + 1 + j, and a running
// minimum per right pixel (strictly lower replaces: ties keep the lower d) needs
// no strided search.
SAA_SCALAR_CLONES void WinnersScalar(const RowJob& job) {
  const int D = job.num_disparities;
  const int r = job.radius;
  uint16_t agg[256] = {};  // running sum over columns x - r .. x + r, lane j (D <= 256)
  if (job.lr) {
    for (int i = job.x_begin - D + 1; i <= job.x_end; ++i) {
      job.right_min[i + D] = kInfeasibleCost;
      job.right_arg[i + D] = -1;
    }
  }
  for (int x = job.x_begin; x <= job.x_end; ++x) {
    if (x == job.x_begin) {
      for (int c = x - r; c <= x + r; ++c)
        for (int j = 0; j < D; ++j)
          agg[j] = static_cast<uint16_t>(agg[j] + job.col_sums[c * D + j]);
    } else {
      const uint16_t* add = job.col_sums + static_cast<size_t>(x + r) * D;
      const uint16_t* sub = job.col_sums + static_cast<size_t>(x - r - 1) * D;
      for (int j = 0; j < D; ++j) agg[j] = static_cast<uint16_t>(agg[j] + add[j] - sub[j]);
    }
    uint16_t* a = job.row_costs + static_cast<size_t>(x) * D;
    const int j_feasible = D - 1 - (x - job.margin);  // lanes below are d > x - m
    // One pass: the masked costs, the right winners' running minima (lane j <->
    // x_r = x - D + 1 + j, stored at x_r + D) and the least cost.
    uint16_t* mn = job.right_min + x + 1;
    int16_t* arg = job.right_arg + x + 1;
    uint16_t best = kInfeasibleCost;
    if (job.lr) {
      for (int j = 0; j < D; ++j) {
        const uint16_t v = j < j_feasible ? kInfeasibleCost : agg[j];
        a[j] = v;
        best = std::min(best, v);
        const bool lower = v < mn[j];
        mn[j] = lower ? v : mn[j];
        arg[j] = lower ? static_cast<int16_t>(D - 1 - j) : arg[j];
      }
    } else {
      for (int j = 0; j < D; ++j) {
        const uint16_t v = j < j_feasible ? kInfeasibleCost : agg[j];
        a[j] = v;
        best = std::min(best, v);
      }
    }
    if (x < job.x_win) continue;
    // Reductions in 16-bit lanes, without branches, so that they vectorise.
    int16_t top = -1;  // highest lane at the minimum: lowest d
    for (int j = 0; j < D; ++j)
      top = std::max(top, a[j] == best ? static_cast<int16_t>(j) : static_cast<int16_t>(-1));
    const int jbest = top;
    job.best_d[x] = static_cast<int16_t>(D - 1 - jbest);
    job.best_cost[x] = best;
    if (job.mean_cost) {
      uint32_t sum = 0;  // infeasible lanes included: MeanCostOfColumn takes them off
      for (int j = 0; j < D; ++j) sum += a[j];
      job.mean_ok[x] = MeanCostOfColumn(job, x, best, sum);
    }
    job.cost_minus[x] = jbest + 1 < D ? a[jbest + 1] : kInfeasibleCost;
    job.cost_plus[x] = jbest >= 1 ? a[jbest - 1] : kInfeasibleCost;
    if (job.unique) {
      // For an integer cost, second > f * best <=> no lane outside jbest-1 ..
      // jbest+1 costs <= floor(f * best) = thr: count the lanes at or under thr,
      // less those of the three excluded (the winner always is).
      const double limit = std::floor(job.unique_factor * best);
      const uint16_t thr = static_cast<uint16_t>(std::min(limit, kInfeasibleCost - 1.0));
      int16_t under = 0;
      for (int j = 0; j < D; ++j) under = static_cast<int16_t>(under + (a[j] <= thr));
      int inside = 1;
      inside += jbest + 1 < D && a[jbest + 1] <= thr;
      inside += jbest >= 1 && a[jbest - 1] <= thr;
      job.unique_ok[x] = under == inside;
    }
  }
  if (!job.lr) return;
  for (int xr = job.margin; xr <= job.x_end; ++xr) job.right_d[xr] = job.right_arg[xr + D];
}

// Branch-free per pixel: the accept decisions are data-dependent and would
// mispredict.
SAA_SCALAR_CLONES void FinishRowScalar(const RowJob& job) {
  for (int x = job.x_win; x <= job.x_end; ++x) job.out[x] = FinishPixel(job, x);
}

}  // namespace saa::stereo::internal
