// Census block matcher (seed 000, "Object Sensing Algorithm"; DESIGN section 4,
// step 3). Streaming layout: for each output row y the raw Hamming costs of image
// row y + n_h/2 are computed for all columns and disparities, kept in a ring of
// n_h rows, and folded into per-column running sums over rows; a running sum over
// columns then gives the n_h x n_h aggregated cost of every (x, d) of row y.
//
// Disparities are stored reversed within a column, lane j <-> d = D - 1 - j, so
// lane j of column c reads right column c - D + 1 + j: contiguous SIMD loads.
//
// Right-image winners for the left-right check come from the same costs: right
// pixel x_r's candidates are (x_r + d, d). A vector M of D lanes, shifted by one
// lane per column, holds each x_r's running minimum, so the diagonal search costs
// one shift per column instead of a gather.
#include "core/stereo/block_matcher.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace saa::stereo {
namespace {

// Everything the row kernels read and write for one image row.
struct RowJob {
  const CensusImage* left = nullptr;
  const CensusImage* right = nullptr;
  int num_disparities = 0;          // D
  int radius = 0;                   // n_h / 2 [px]
  int margin = 0;                   // m = n_c/2 + n_h/2 [px]
  int x_begin = 0;                  // first column with aggregated costs
  int x_end = 0;                    // last column with aggregated costs
  int x_out = 0;                    // first column with a left winner, m + D - 1
  bool lr = false;                  // compute right winners
  bool unique = false;              // run the uniqueness test
  double unique_factor = 1;         // 1 + uniqueness_ratio
  uint16_t* ring = nullptr;         // [n_h][W][D] raw costs
  uint16_t* right_words = nullptr;  // SIMD scratch: [code word][column], one census row
  uint32_t* left_splat = nullptr;   // SIMD scratch: [code word][column], word in both halves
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
  // Post-processing of the row (FinishRow*).
  bool texture = false;                     // run the texture check
  const int32_t* texture_prefix = nullptr;  // [W + 1] prefix sums of the texture column sums
  int32_t texture_min_sum = 0;              // least texture sum over the window (integer ceiling)
  bool lr_check = false;                    // run the left-right check
  int lr_max_diff = 1;                      // [px]
  SubpixelFit fit = SubpixelFit::kParabola;
  float* out = nullptr;  // disparity row
};

uint16_t* RingSlot(const RowJob& job, int image_row) {
  return job.ring +
         static_cast<size_t>(image_row % job.ring_rows) * job.width * job.num_disparities;
}

// Bits set in a byte, in plain arithmetic so loops of it vectorise on any target.
inline uint8_t Popcount8(uint8_t v) {
  v = static_cast<uint8_t>(v - ((v >> 1) & 0x55));
  v = static_cast<uint8_t>((v & 0x33) + ((v >> 2) & 0x33));
  return static_cast<uint8_t>((v + (v >> 4)) & 0x0F);
}

// Raw Hamming costs of census row yy for columns [x_begin - r, x_end + r], added to
// the column sums while the ring slot's previous row (yy - n_h) is subtracted.
void AddCostRowScalar(const RowJob& job, int yy) {
  const int D = job.num_disparities;
  const int planes = job.left->num_planes;
  const uint8_t* lrow[10];  // left plane rows at yy
  const uint8_t* rrow[10];  // right plane rows at yy
  for (int p = 0; p < planes; ++p) {
    lrow[p] = job.left->Row(p, yy);
    rrow[p] = job.right->Row(p, yy);
  }
  uint16_t* slot = RingSlot(job, yy);
  const bool has_old = yy - job.ring_rows >= job.first_row;  // else the slot is stale
  for (int c = job.x_begin - job.radius; c <= job.x_end + job.radius; ++c) {
    uint16_t* s = slot + static_cast<size_t>(c) * D;
    uint16_t* cs = job.col_sums + static_cast<size_t>(c) * D;
    uint8_t cost[256];  // lane j, D <= 256; at most 80 bits differ
    for (int j = 0; j < D; ++j) cost[j] = 0;
    for (int p = 0; p < planes; ++p) {
      const uint8_t l = lrow[p][c];
      const uint8_t* rr = rrow[p] + c - D + 1;  // lane j reads right column c - D + 1 + j
      for (int j = 0; j < D; ++j)
        cost[j] = static_cast<uint8_t>(cost[j] + Popcount8(static_cast<uint8_t>(l ^ rr[j])));
    }
    for (int j = 0; j < D; ++j) {
      cs[j] = static_cast<uint16_t>(cs[j] + cost[j] - (has_old ? s[j] : 0));
      s[j] = cost[j];
    }
  }
}

// Left winners (lowest d among equal minima), their neighbours' and second-best
// costs, and right winners, from the column sums of the current row.
void WinnersScalar(const RowJob& job) {
  const int D = job.num_disparities;
  const int r = job.radius;
  uint16_t agg[256] = {};  // running sum over columns x - r .. x + r, lane j (D <= 256)
  for (int x = job.x_begin; x <= job.x_end; ++x) {
    if (x == job.x_begin) {
      for (int c = x - r; c <= x + r; ++c)
        for (int j = 0; j < D; ++j)
          agg[j] = static_cast<uint16_t>(agg[j] + job.col_sums[c * D + j]);
    } else {
      for (int j = 0; j < D; ++j)
        agg[j] = static_cast<uint16_t>(agg[j] + job.col_sums[(x + r) * D + j] -
                                       job.col_sums[(x - r - 1) * D + j]);
    }
    uint16_t* a = job.row_costs + static_cast<size_t>(x) * D;
    for (int j = 0; j < D; ++j) a[j] = (D - 1 - j > x - job.margin) ? kInfeasibleCost : agg[j];
    if (x < job.x_out) continue;
    int jbest = D - 1;
    for (int j = D - 1; j >= 0; --j)
      if (a[j] < a[jbest]) jbest = j;
    job.best_d[x] = static_cast<int16_t>(D - 1 - jbest);
    job.best_cost[x] = a[jbest];
    job.cost_minus[x] = jbest + 1 < D ? a[jbest + 1] : kInfeasibleCost;
    job.cost_plus[x] = jbest >= 1 ? a[jbest - 1] : kInfeasibleCost;
    if (job.unique) {
      uint16_t second = kInfeasibleCost;
      for (int j = 0; j < D; ++j)
        if (std::abs(j - jbest) > 1) second = std::min(second, a[j]);
      job.unique_ok[x] = second > job.unique_factor * a[jbest];
    }
  }
  if (!job.lr) return;
  for (int xr = job.margin; xr <= job.x_end; ++xr) {
    uint16_t best = kInfeasibleCost;
    int16_t bd = -1;
    for (int d = 0; d < D && xr + d <= job.x_end; ++d) {
      const uint16_t cost = job.row_costs[static_cast<size_t>(xr + d) * D + (D - 1 - d)];
      if (xr + d >= job.x_begin && cost < best) {
        best = cost;
        bd = static_cast<int16_t>(d);
      }
    }
    job.right_d[xr] = bd;
  }
}

// Post-processing of one row: texture, uniqueness and left-right checks, then
// the sub-pixel fit; writes columns [x_out, x_end]. Branch-free per pixel: the
// accept decisions are data-dependent and would mispredict.
void FinishRowScalar(const RowJob& job) {
  const int r = job.radius;
  for (int x = job.x_out; x <= job.x_end; ++x) {
    const int d = job.best_d[x];
    const int c = job.best_cost[x];
    bool ok = true;
    if (job.texture)
      ok &= job.texture_prefix[x + r + 1] - job.texture_prefix[x - r] >= job.texture_min_sum;
    if (job.unique) ok &= job.unique_ok[x] != 0;
    if (job.lr_check) {
      const int dr = job.right_d[x - d];
      ok &= dr >= 0 && std::abs(d - dr) <= job.lr_max_diff;
    }
    const int cm = job.cost_minus[x];
    const int cp = job.cost_plus[x];
    float offset = 0;
    // c is the lowest of the three (ties went to the lower d), so both
    // denominators are > 0.
    if (job.fit == SubpixelFit::kParabola)
      offset = static_cast<float>(cm - cp) / static_cast<float>(2 * (cm - 2 * c + cp));
    else if (job.fit == SubpixelFit::kEquiangular)
      offset = static_cast<float>(cm - cp) / static_cast<float>(2 * (std::max(cm, cp) - c));
    // No fit at the ends of the range (d = 0 or D - 1): a neighbour is missing.
    if (cm == kInfeasibleCost || cp == kInfeasibleCost) offset = 0;
    job.out[x] = ok ? static_cast<float>(d) + offset : kInvalidDisparity;
  }
}

#if defined(__x86_64__)
#define SAA_AVX512 __attribute__((target("avx512f,avx512bw,avx512vl,avx512bitalg,lzcnt")))

// Lane indices 0 .. 15 of a 16 x int32 register.
alignas(64) constexpr int32_t kIota32[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};

// 256-bit halves of v. The zero-masked forms avoid GCC 12's false
// -Wmaybe-uninitialized in the plain cast/extract intrinsics.
SAA_AVX512 inline __m256i Lo256(__m512i v) { return _mm512_maskz_extracti64x4_epi64(0xFF, v, 0); }
SAA_AVX512 inline __m256i Hi256(__m512i v) { return _mm512_maskz_extracti64x4_epi64(0xFF, v, 1); }

// Columns of the SIMD scratch rows: right columns c0 - D + 1 .. c1, rounded up.
int ScratchStride(const RowJob& job) {
  return (job.x_end - job.x_begin + 2 * job.radius + 1 + job.num_disparities + 31) / 32 * 32;
}

// AVX-512 AddCostRowScalar. Two code bytes make one 16-bit word, so one
// vpopcntw (BITALG) counts 16 bits of 32 disparities and the sums need no
// widening; the left word is splatted to 32 bits so the broadcast folds into
// the xor's memory operand.
template <int K, int Q>
SAA_AVX512 void AddCostRowAvx512(const RowJob& job, int yy) {
  constexpr int D = 64 * K;
  constexpr int N = 2 * K;  // registers of 32 x uint16
  constexpr int words = Q;  // 16-bit words per census code
  const int planes = job.left->num_planes;
  const int c0 = job.x_begin - job.radius;
  const int c1 = job.x_end + job.radius;
  const int ws = ScratchStride(job);
  for (int q = 0; q < words; ++q) {
    const uint8_t* llo = job.left->Row(2 * q, yy);
    const uint8_t* rlo = job.right->Row(2 * q, yy);
    const bool has_hi = 2 * q + 1 < planes;
    const uint8_t* lhi = has_hi ? job.left->Row(2 * q + 1, yy) : nullptr;
    const uint8_t* rhi = has_hi ? job.right->Row(2 * q + 1, yy) : nullptr;
    uint16_t* rw = job.right_words + static_cast<size_t>(q) * ws;
    uint32_t* ls = job.left_splat + static_cast<size_t>(q) * ws;
    for (int i = 0; i < c1 - c0 + D; ++i) {
      const int col = c0 - D + 1 + i;
      rw[i] = static_cast<uint16_t>(rlo[col] | (has_hi ? rhi[col] << 8 : 0));
    }
    for (int c = c0; c <= c1; ++c)
      ls[c - c0] = static_cast<uint32_t>(llo[c] | (has_hi ? lhi[c] << 8 : 0)) * 0x10001u;
  }
  uint16_t* slot = RingSlot(job, yy);
  const bool has_old = yy - job.ring_rows >= job.first_row;  // else the slot is stale
  for (int c = c0; c <= c1; ++c) {
    __m512i acc[N];
    for (int g = 0; g < N; ++g) acc[g] = _mm512_setzero_si512();
    for (int q = 0; q < words; ++q) {
      const __m512i l = _mm512_set1_epi32(
          static_cast<int>(job.left_splat[static_cast<size_t>(q) * ws + (c - c0)]));
      const uint16_t* rq = job.right_words + static_cast<size_t>(q) * ws + (c - c0);
      for (int g = 0; g < N; ++g)
        acc[g] = _mm512_add_epi16(
            acc[g], _mm512_popcnt_epi16(_mm512_xor_si512(l, _mm512_loadu_si512(rq + 32 * g))));
    }
    uint16_t* s = slot + static_cast<size_t>(c) * D;
    uint16_t* cs = job.col_sums + static_cast<size_t>(c) * D;
    for (int g = 0; g < N; ++g) {
      const __m512i old = has_old ? _mm512_loadu_si512(s + 32 * g) : _mm512_setzero_si512();
      _mm512_storeu_si512(s + 32 * g, acc[g]);
      _mm512_storeu_si512(cs + 32 * g, _mm512_add_epi16(_mm512_loadu_si512(cs + 32 * g),
                                                        _mm512_sub_epi16(acc[g], old)));
    }
  }
}

// Minimum over the 32 * N unsigned 16-bit lanes of v.
template <int N>
SAA_AVX512 inline uint16_t MinLane(const __m512i* v) {
  __m512i mn = v[0];
  for (int g = 1; g < N; ++g) mn = _mm512_min_epu16(mn, v[g]);
  const __m256i m256 = _mm256_min_epu16(Lo256(mn), Hi256(mn));
  const __m128i m128 =
      _mm_min_epu16(_mm256_castsi256_si128(m256), _mm256_extracti128_si256(m256, 1));
  return static_cast<uint16_t>(_mm_cvtsi128_si32(_mm_minpos_epu16(m128)) & 0xFFFF);
}

// Lane j of the 32 * N lanes of v, moved in registers: reading it back from a
// just-stored array stalls on store forwarding.
template <int N>
SAA_AVX512 inline uint16_t LaneOf(const __m512i* v, int j) {
  __m512i lane;
  if constexpr (N == 2) {  // D = 64: one two-source permute, no memory
    lane = _mm512_permutex2var_epi16(v[0], _mm512_set1_epi16(static_cast<short>(j)), v[1]);
  } else {
    lane = _mm512_permutexvar_epi16(_mm512_set1_epi16(static_cast<short>(j & 31)), v[j >> 5]);
  }
  return static_cast<uint16_t>(_mm512_cvtsi512_si32(lane) & 0xFFFF);
}

// AVX-512 WinnersScalar: the aggregated costs of column x live in 2K registers.
template <int K>
SAA_AVX512 void WinnersAvx512(const RowJob& job) {
  constexpr int D = 64 * K;
  constexpr int N = 2 * K;  // registers of 32 x uint16
  const int r = job.radius;
  const int m = job.margin;
  const uint16_t* cs = job.col_sums;
  const __m512i inf = _mm512_set1_epi16(static_cast<short>(kInfeasibleCost));
  const __m512i none = _mm512_set1_epi16(-1);
  const __m512i two = _mm512_set1_epi16(2);  // exclusion half-width + 1
  alignas(64) uint16_t lanes[32];
  for (int i = 0; i < 32; ++i) lanes[i] = static_cast<uint16_t>(i);
  const __m512i lane = _mm512_load_si512(lanes);
  const __m512i next = _mm512_add_epi16(lane, _mm512_set1_epi16(1));  // lane i <- i + 1
  __m512i jvec[N], dvec[N], A[N], M[N], I[N];
  for (int g = 0; g < N; ++g) {
    jvec[g] = _mm512_add_epi16(lane, _mm512_set1_epi16(static_cast<short>(32 * g)));
    dvec[g] = _mm512_sub_epi16(_mm512_set1_epi16(D - 1), jvec[g]);
    A[g] = _mm512_setzero_si512();
    M[g] = inf;
    I[g] = none;
  }
  for (int c = job.x_begin - r; c <= job.x_begin + r; ++c)
    for (int g = 0; g < N; ++g)
      A[g] = _mm512_add_epi16(A[g], _mm512_loadu_si512(cs + static_cast<size_t>(c) * D + 32 * g));
  for (int x = job.x_begin; x <= job.x_end; ++x) {
    if (x > job.x_begin) {
      const uint16_t* add = cs + static_cast<size_t>(x + r) * D;
      const uint16_t* sub = cs + static_cast<size_t>(x - r - 1) * D;
      for (int g = 0; g < N; ++g)
        A[g] = _mm512_add_epi16(A[g], _mm512_sub_epi16(_mm512_loadu_si512(add + 32 * g),
                                                       _mm512_loadu_si512(sub + 32 * g)));
    }
    __m512i Am[N];  // A with infeasible lanes (d > x - m) set to kInfeasibleCost
    if (x - m < D - 1) {
      const __m512i lim = _mm512_set1_epi16(static_cast<short>(x - m));
      for (int g = 0; g < N; ++g)
        Am[g] = _mm512_mask_mov_epi16(A[g], _mm512_cmpgt_epi16_mask(dvec[g], lim), inf);
    } else {
      for (int g = 0; g < N; ++g) Am[g] = A[g];
    }
    for (int g = 0; g < N; ++g)
      _mm512_storeu_si512(job.row_costs + static_cast<size_t>(x) * D + 32 * g, Am[g]);
    if (x >= job.x_out) {
      const uint16_t best = MinLane<N>(Am);
      const __m512i bvec = _mm512_set1_epi16(static_cast<short>(best));
      // Highest lane equal to the minimum = lowest d; 64 lanes per step, so for
      // D = 64 there is no data-dependent branch.
      int jbest = 0;
      for (int g = N - 2; g >= 0; g -= 2) {
        const uint64_t eq = static_cast<uint64_t>(_mm512_cmpeq_epi16_mask(Am[g + 1], bvec)) << 32 |
                            _mm512_cmpeq_epi16_mask(Am[g], bvec);
        if (eq != 0) {
          jbest = 32 * g + 63 - __builtin_clzll(eq);
          break;
        }
      }
      job.best_d[x] = static_cast<int16_t>(D - 1 - jbest);
      job.best_cost[x] = best;
    }
    if (job.lr) {
      // M_x[j] = min(M_{x-1}[j + 1], A_x[j]); ties keep the older, lower d.
      __m512i Ms[N], Is[N];
      for (int g = 0; g < N; ++g) {
        Ms[g] = _mm512_permutex2var_epi16(M[g], next, g + 1 < N ? M[g + 1] : inf);
        Is[g] = _mm512_permutex2var_epi16(I[g], next, g + 1 < N ? I[g + 1] : none);
      }
      for (int g = 0; g < N; ++g) {
        M[g] = _mm512_min_epu16(Ms[g], Am[g]);
        const __mmask32 keep = _mm512_cmpeq_epi16_mask(M[g], Ms[g]);
        I[g] = _mm512_mask_mov_epi16(dvec[g], keep, Is[g]);
      }
      // Lane 0 (d = D - 1) of right pixel x - D + 1 has seen all its candidates.
      const int xr = x - D + 1;
      if (xr >= m) job.right_d[xr] = static_cast<int16_t>(_mm512_cvtsi512_si32(I[0]) & 0xFFFF);
    }
  }
  // Second pass, from the stored costs: neighbours of the winner and the
  // second-best cost. Apart from the running sum above, columns are independent
  // here, so the out-of-order core overlaps their long reduction chains.
  for (int x = job.x_out; x <= job.x_end; ++x) {
    __m512i Am[N];
    for (int g = 0; g < N; ++g)
      Am[g] = _mm512_loadu_si512(job.row_costs + static_cast<size_t>(x) * D + 32 * g);
    const int jbest = D - 1 - job.best_d[x];
    job.cost_minus[x] = jbest + 1 < D ? LaneOf<N>(Am, jbest + 1) : kInfeasibleCost;
    job.cost_plus[x] = jbest >= 1 ? LaneOf<N>(Am, jbest - 1) : kInfeasibleCost;
    if (job.unique) {
      // For an integer cost, second > f * best <=> no lane outside jbest-1 ..
      // jbest+1 costs <= floor(f * best): a compare, no second reduction. The
      // cap keeps infeasible lanes out (none exist for x >= x_out).
      const double limit = std::floor(job.unique_factor * job.best_cost[x]);
      const __m512i thr =
          _mm512_set1_epi16(static_cast<short>(std::min(limit, kInfeasibleCost - 1.0)));
      // Lanes jbest-1 .. jbest+1 excluded: (j - (jbest - 1)) <= 2 unsigned.
      const __m512i base = _mm512_set1_epi16(static_cast<short>(jbest - 1));
      bool rival = false;
      for (int g = 0; g < N; ++g)
        rival |=
            _mm512_mask_cmple_epu16_mask(
                _mm512_cmpgt_epu16_mask(_mm512_sub_epi16(jvec[g], base), two), Am[g], thr) != 0;
      job.unique_ok[x] = !rival;
    }
  }
  if (job.lr) {
    alignas(64) int16_t idx[D];
    for (int g = 0; g < N; ++g) _mm512_store_si512(idx + 32 * g, I[g]);
    for (int j = 1; j < D; ++j) {
      const int xr = job.x_end - D + 1 + j;
      if (xr >= m) job.right_d[xr] = idx[j];
    }
  }
}

// AVX-512 FinishRowScalar, 16 pixels at a time with the same integer and
// float operations, so the results are bit-identical.
SAA_AVX512 void FinishRowAvx512(const RowJob& job) {
  const int r = job.radius;
  // All lanes: the zero-masked intrinsics avoid GCC 12's false -Wmaybe-uninitialized.
  constexpr __mmask16 kAll = 0xFFFF;
  const __m512i none = _mm512_set1_epi32(kInfeasibleCost);
  const __m512 invalid = _mm512_set1_ps(kInvalidDisparity);
  for (int x = job.x_out; x <= job.x_end; x += 16) {
    const __mmask16 lanes =
        static_cast<__mmask16>(job.x_end - x >= 15 ? 0xFFFF : (1u << (job.x_end - x + 1)) - 1);
    const __m512i d =
        _mm512_maskz_cvtepi16_epi32(kAll, _mm256_maskz_loadu_epi16(lanes, job.best_d + x));
    const __m512i c =
        _mm512_maskz_cvtepu16_epi32(kAll, _mm256_maskz_loadu_epi16(lanes, job.best_cost + x));
    const __m512i cm =
        _mm512_maskz_cvtepu16_epi32(kAll, _mm256_maskz_loadu_epi16(lanes, job.cost_minus + x));
    const __m512i cp =
        _mm512_maskz_cvtepu16_epi32(kAll, _mm256_maskz_loadu_epi16(lanes, job.cost_plus + x));
    __mmask16 ok = lanes;
    if (job.texture) {
      const __m512i sum =
          _mm512_sub_epi32(_mm512_maskz_loadu_epi32(lanes, job.texture_prefix + x + r + 1),
                           _mm512_maskz_loadu_epi32(lanes, job.texture_prefix + x - r));
      ok &= _mm512_cmpge_epi32_mask(sum, _mm512_set1_epi32(job.texture_min_sum));
    }
    if (job.unique)
      ok &= _mm512_test_epi32_mask(
          _mm512_maskz_cvtepu8_epi32(kAll, _mm_maskz_loadu_epi8(lanes, job.unique_ok + x)),
          _mm512_set1_epi32(0xFF));
    if (job.lr_check) {
      // right_d[x - d], read as 32 bits at 2-byte steps and sign-extended.
      const __m512i at =
          _mm512_sub_epi32(_mm512_add_epi32(_mm512_set1_epi32(x), _mm512_load_si512(kIota32)), d);
      __m512i dr = _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), lanes, at, job.right_d, 2);
      dr = _mm512_maskz_srai_epi32(kAll, _mm512_maskz_slli_epi32(kAll, dr, 16), 16);
      ok &= _mm512_cmpge_epi32_mask(dr, _mm512_setzero_si512());
      ok &= _mm512_cmple_epi32_mask(_mm512_maskz_abs_epi32(kAll, _mm512_sub_epi32(d, dr)),
                                    _mm512_set1_epi32(job.lr_max_diff));
    }
    __m512 offset = _mm512_setzero_ps();
    if (job.fit == SubpixelFit::kParabola) {
      const __m512i den = _mm512_maskz_slli_epi32(
          kAll, _mm512_add_epi32(_mm512_sub_epi32(cm, _mm512_maskz_slli_epi32(kAll, c, 1)), cp), 1);
      offset = _mm512_div_ps(_mm512_maskz_cvtepi32_ps(kAll, _mm512_sub_epi32(cm, cp)),
                             _mm512_maskz_cvtepi32_ps(kAll, den));
    } else if (job.fit == SubpixelFit::kEquiangular) {
      const __m512i den = _mm512_maskz_slli_epi32(
          kAll, _mm512_sub_epi32(_mm512_maskz_max_epi32(kAll, cm, cp), c), 1);
      offset = _mm512_div_ps(_mm512_maskz_cvtepi32_ps(kAll, _mm512_sub_epi32(cm, cp)),
                             _mm512_maskz_cvtepi32_ps(kAll, den));
    }
    const __mmask16 edge = _mm512_cmpeq_epi32_mask(cm, none) | _mm512_cmpeq_epi32_mask(cp, none);
    offset = _mm512_mask_mov_ps(offset, edge, _mm512_setzero_ps());
    const __m512 value =
        _mm512_mask_mov_ps(invalid, ok, _mm512_add_ps(_mm512_maskz_cvtepi32_ps(kAll, d), offset));
    _mm512_mask_storeu_ps(job.out + x, lanes, value);
  }
}

// Census windows 3, 5, 7, 9 have codes of 1, 2, 3, 5 words.
template <int K>
void AddCostRowSimdK(const RowJob& job, int yy) {
  switch ((job.left->num_planes + 1) / 2) {
    case 1:
      return AddCostRowAvx512<K, 1>(job, yy);
    case 2:
      return AddCostRowAvx512<K, 2>(job, yy);
    case 3:
      return AddCostRowAvx512<K, 3>(job, yy);
    default:
      return AddCostRowAvx512<K, 5>(job, yy);
  }
}

void AddCostRowSimd(const RowJob& job, int yy) {
  switch (job.num_disparities / 64) {
    case 1:
      return AddCostRowSimdK<1>(job, yy);
    case 2:
      return AddCostRowSimdK<2>(job, yy);
    case 3:
      return AddCostRowSimdK<3>(job, yy);
    default:
      return AddCostRowSimdK<4>(job, yy);
  }
}

void WinnersSimd(const RowJob& job) {
  switch (job.num_disparities / 64) {
    case 1:
      return WinnersAvx512<1>(job);
    case 2:
      return WinnersAvx512<2>(job);
    case 3:
      return WinnersAvx512<3>(job);
    default:
      return WinnersAvx512<4>(job);
  }
}
#endif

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

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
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
  simd_ = p.allow_simd && CensusSimdAvailable();
}

std::string_view CensusMatcher::kernel_name() const { return simd_ ? "avx512" : "scalar"; }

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
  const auto t0 = std::chrono::steady_clock::now();
  const int D = p.num_disparities;
  CensusTransform(left, p.census_window, census_left_, D, simd_);
  CensusTransform(right, p.census_window, census_right_, D, simd_);
  times_.census_ms = MsSince(t0);

  const auto t1 = std::chrono::steady_clock::now();
  const int W = left.cols;
  const int H = left.rows;
  const int n_h = p.aggregation_window;
  const int r = n_h / 2;
  const int m = p.census_window / 2 + r;
  const size_t wd = static_cast<size_t>(W) * D;
  cost_ring_.resize(n_h * wd);  // no zeroing: see RowJob::first_row
  if (simd_) {
    const int words = (census_left_.num_planes + 1) / 2;
    const size_t scratch = static_cast<size_t>(words) * (W + 2 * D);  // >= ScratchStride
    right_words_.resize(scratch);
    left_splat_.resize(scratch);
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
  right_d_.assign(W, -1);

  RowJob job;
  job.left = &census_left_;
  job.right = &census_right_;
  job.num_disparities = D;
  job.radius = r;
  job.margin = m;
  job.x_out = m + D - 1;
  // Right winners need left columns from m on; otherwise only from the first
  // column with the whole disparity range.
  job.lr = p.lr_check || debug_costs != nullptr;
  job.x_begin = job.lr ? m : job.x_out;
  job.x_end = W - 1 - m;
  job.unique = p.uniqueness_check;
  job.unique_factor = 1.0 + p.uniqueness_ratio;
  job.texture = p.texture_check;
  job.texture_prefix = texture_prefix_.data();
  job.lr_check = p.lr_check;
  job.lr_max_diff = p.lr_max_diff_px;
  job.fit = p.subpixel;
  job.ring = cost_ring_.data();
  job.right_words = right_words_.data();
  job.left_splat = left_splat_.data();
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
#if defined(__x86_64__)
  auto add_row = simd_ ? AddCostRowSimd : AddCostRowScalar;
  auto winners = simd_ ? WinnersSimd : WinnersScalar;
  auto finish = simd_ ? FinishRowAvx512 : FinishRowScalar;
#else
  auto add_row = AddCostRowScalar;
  auto winners = WinnersScalar;
  auto finish = FinishRowScalar;
#endif

  if (disparity != nullptr) {
    disparity->create(H, W);
    disparity->setTo(kInvalidDisparity);
  }
  if (debug_costs != nullptr) {
    debug_costs->create(D, W, CV_16U);
    debug_costs->setTo(kInfeasibleCost);
  }
  // Texture: |I(x+1) - I(x-1)| summed over rows y - r .. y + r, per column.
  auto add_texture_row = [&](int yy, int sign) {
    const uint8_t* row = left.ptr<uint8_t>(yy);
    for (int x = 1; x + 1 < W; ++x) texture_cols_[x] += sign * std::abs(row[x + 1] - row[x - 1]);
  };
  // An integer sum s satisfies s >= t exactly when s >= ceil(t).
  job.texture_min_sum =
      static_cast<int32_t>(std::min(std::ceil(p.texture_min_grad * n_h * n_h), 2e9));

  const int y_first = m;
  const int y_last = H - 1 - m;
  job.first_row = y_first - r;
  for (int yy = y_first - r; yy < y_first + r; ++yy) {
    add_row(job, yy);
    if (p.texture_check) add_texture_row(yy, +1);
  }
  for (int y = y_first; y <= y_last; ++y) {
    add_row(job, y + r);
    winners(job);
    if (debug_costs != nullptr && y == debug_row) {
      for (int x = job.x_begin; x <= job.x_end; ++x)
        for (int d = 0; d < D; ++d)
          debug_costs->at<uint16_t>(d, x) = row_costs_[static_cast<size_t>(x) * D + (D - 1 - d)];
      break;  // the rows below are not wanted
    }
    if (p.texture_check) {
      add_texture_row(y + r, +1);
      if (y > y_first) add_texture_row(y - r - 1, -1);
    }
    if (disparity == nullptr) continue;
    if (p.texture_check) {
      texture_prefix_[0] = 0;
      for (int x = 0; x < W; ++x) texture_prefix_[x + 1] = texture_prefix_[x] + texture_cols_[x];
    }
    job.out = disparity->ptr<float>(y);
    finish(job);
  }
  times_.match_ms = MsSince(t1);
}

}  // namespace saa::stereo
