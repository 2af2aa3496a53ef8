// AVX2 kernels of the census block matcher (Godaliyadda, Kwon, Moore and Cheng,
// "A Sense and Avoid Algorithm using Surround Stereo Vision for Drones", "Object
// Sensing Algorithm"). AVX2 has no vector popcount: the Hamming distance of 16
// code bits for 16 disparities comes from two 16-entry nibble table lookups
// (vpshufb) per byte, summed as bytes over the code's words and widened once.
// Bit-identical to the scalar kernels (matcher_scalar.cc); see matcher_kernels.h.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/stereo/matcher_kernels.h"

#if defined(__x86_64__)
#include <immintrin.h>

namespace saa::stereo::internal {
namespace {

#define SAA_AVX2 __attribute__((target("avx2,popcnt,lzcnt")))

SAA_AVX2 inline __m256i Load(const void* p) {
  return _mm256_loadu_si256(static_cast<const __m256i*>(p));
}
SAA_AVX2 inline void Store(void* p, __m256i v) { _mm256_storeu_si256(static_cast<__m256i*>(p), v); }

// AddCostRowScalar for D = 64 K and Q 16-bit code words: 4K registers of 16 lanes.
template <int K, int Q>
SAA_AVX2 void AddCostRowAvx2K(const RowJob& job_ref, int yy) {
  // A copy the stores cannot alias (they are bytes and words, which may alias anything):
  // through the reference, the compiler reloads the job's fields after every store.
  const RowJob job = job_ref;
  constexpr int D = 64 * K;
  constexpr int N = 4 * K;  // registers of 16 x uint16
  const int planes = job.left->num_planes;
  const int c0 = job.x_begin - job.radius;
  const int c1 = job.x_end + job.radius;
  const int ws = ScratchStride(job);
  // The nibbles of a xor are the xors of the nibbles, so each right word's low and
  // high nibbles (one per byte) are split once per row, not once per disparity.
  const auto lo_nibbles = [](unsigned w) { return w & 0x0F0Fu; };
  const auto hi_nibbles = [](unsigned w) { return (w >> 4) & 0x0F0Fu; };
  for (int q = 0; q < Q; ++q) {
    const uint8_t* llo = job.left->Row(2 * q, yy);
    const uint8_t* rlo = job.right->Row(2 * q, yy);
    const bool has_hi = 2 * q + 1 < planes;
    const uint8_t* lhi = has_hi ? job.left->Row(2 * q + 1, yy) : nullptr;
    const uint8_t* rhi = has_hi ? job.right->Row(2 * q + 1, yy) : nullptr;
    uint16_t* rw_lo = job.right_words + static_cast<size_t>(q) * ws;
    uint16_t* rw_hi = job.right_words + static_cast<size_t>(Q + q) * ws;
    uint32_t* ls_lo = job.left_splat + static_cast<size_t>(q) * ws;
    uint32_t* ls_hi = job.left_splat + static_cast<size_t>(Q + q) * ws;
    for (int i = 0; i < c1 - c0 + D; ++i) {
      const int col = c0 - D + 1 + i;
      const unsigned w = rlo[col] | (has_hi ? rhi[col] << 8 : 0);
      rw_lo[i] = static_cast<uint16_t>(lo_nibbles(w));
      rw_hi[i] = static_cast<uint16_t>(hi_nibbles(w));
    }
    for (int c = c0; c <= c1; ++c) {
      const unsigned w = llo[c] | (has_hi ? lhi[c] << 8 : 0);
      ls_lo[c - c0] = lo_nibbles(w) * 0x10001u;
      ls_hi[c - c0] = hi_nibbles(w) * 0x10001u;
    }
  }
  // Bits set in each nibble value 0 .. 15, in both 128-bit halves (vpshufb is per half).
  const __m256i lut = _mm256_setr_epi8(0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4, 0, 1, 1, 2,
                                       1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4);
  const __m256i ones = _mm256_set1_epi8(1);
  uint16_t* slot = RingSlot(job, yy);
  const bool has_old = yy - job.ring_rows >= job.first_row;  // else the slot is stale
  for (int c = c0; c <= c1; ++c) {
    __m256i acc[N];  // per byte: bits set so far (<= 8 Q <= 40)
    for (int g = 0; g < N; ++g) acc[g] = _mm256_setzero_si256();
    for (int q = 0; q < Q; ++q) {
      const size_t at = static_cast<size_t>(q) * ws + (c - c0);
      const size_t at_hi = static_cast<size_t>(Q + q) * ws + (c - c0);
      const __m256i l_lo = _mm256_set1_epi32(static_cast<int>(job.left_splat[at]));
      const __m256i l_hi = _mm256_set1_epi32(static_cast<int>(job.left_splat[at_hi]));
      const uint16_t* r_lo = job.right_words + at;
      const uint16_t* r_hi = job.right_words + at_hi;
      for (int g = 0; g < N; ++g) {
        const __m256i lo = _mm256_xor_si256(l_lo, Load(r_lo + 16 * g));
        const __m256i hi = _mm256_xor_si256(l_hi, Load(r_hi + 16 * g));
        acc[g] = _mm256_add_epi8(
            acc[g], _mm256_add_epi8(_mm256_shuffle_epi8(lut, lo), _mm256_shuffle_epi8(lut, hi)));
      }
    }
    uint16_t* s = slot + static_cast<size_t>(c) * D;
    uint16_t* cs = job.col_sums + static_cast<size_t>(c) * D;
    for (int g = 0; g < N; ++g) {
      const __m256i cost = _mm256_maddubs_epi16(acc[g], ones);  // low + high byte: 16-bit lanes
      const __m256i old = has_old ? Load(s + 16 * g) : _mm256_setzero_si256();
      Store(s + 16 * g, cost);
      Store(cs + 16 * g, _mm256_add_epi16(Load(cs + 16 * g), _mm256_sub_epi16(cost, old)));
    }
  }
}

// v moved down by one 16-bit lane across the register pair (v, next): lane i
// takes v's lane i + 1, lane 15 takes next's lane 0.
SAA_AVX2 inline __m256i ShiftInLane(__m256i v, __m256i next) {
  return _mm256_alignr_epi8(_mm256_permute2x128_si256(v, next, 0x21), v, 2);
}

// Minimum over the 16 N unsigned 16-bit lanes of v.
template <int N>
SAA_AVX2 inline uint16_t MinLane(const __m256i* v) {
  __m256i mn = v[0];
  for (int g = 1; g < N; ++g) mn = _mm256_min_epu16(mn, v[g]);
  const __m128i m128 = _mm_min_epu16(_mm256_castsi256_si128(mn), _mm256_extracti128_si256(mn, 1));
  return static_cast<uint16_t>(_mm_cvtsi128_si32(_mm_minpos_epu16(m128)) & 0xFFFF);
}

// Helpers of WinnersAvx2K, always inlined: they run in its column loop on its
// registers, not behind a call.
#define SAA_AVX2_INLINE SAA_AVX2 inline __attribute__((always_inline))

// Left winner of column x from its masked costs Am (lowest d among equal minima), and
// the mean-cost test.
template <int K>
SAA_AVX2_INLINE void LeftWinnerAvx2(const RowJob& job, int x, const __m256i* Am) {
  constexpr int D = 64 * K;
  constexpr int N = 4 * K;
  const uint16_t best = MinLane<N>(Am);
  const __m256i bvec = _mm256_set1_epi16(static_cast<short>(best));
  // Highest lane equal to the minimum = lowest d; two mask bits per lane,
  // 32 lanes per mask. No data-dependent branch: the highest non-empty mask
  // is picked by conditional moves.
  int jbest = 0;
  for (int g = 0; g < N; g += 2) {
    const uint64_t eq =
        static_cast<uint64_t>(
            static_cast<uint32_t>(_mm256_movemask_epi8(_mm256_cmpeq_epi16(Am[g + 1], bvec))))
            << 32 |
        static_cast<uint32_t>(_mm256_movemask_epi8(_mm256_cmpeq_epi16(Am[g], bvec)));
    const int top = 16 * g + (63 - static_cast<int>(_lzcnt_u64(eq))) / 2;
    jbest = eq != 0 ? top : jbest;
  }
  job.best_d[x] = static_cast<int16_t>(D - 1 - jbest);
  job.best_cost[x] = best;
  if (job.mean_cost) {
    // Costs (kInfeasibleCost included) are below 0x8000, so vpmaddwd's signed pair
    // sums are exact; 32-bit lanes hold the curve's sum (< D x 0x8000).
    const __m256i ones = _mm256_set1_epi16(1);
    __m256i sum = _mm256_madd_epi16(Am[0], ones);
    for (int g = 1; g < N; ++g) sum = _mm256_add_epi32(sum, _mm256_madd_epi16(Am[g], ones));
    __m128i s4 = _mm_add_epi32(_mm256_castsi256_si128(sum), _mm256_extracti128_si256(sum, 1));
    s4 = _mm_add_epi32(s4, _mm_unpackhi_epi64(s4, s4));
    s4 = _mm_add_epi32(s4, _mm_shuffle_epi32(s4, 1));
    job.mean_ok[x] = MeanCostOfColumn(job, x, best, static_cast<uint32_t>(_mm_cvtsi128_si32(s4)));
  }
}

// Right winners: the running minima M (and their disparities I) of the diagonal
// candidates, shifted by one lane and met with column x's costs Am.
template <int K>
SAA_AVX2_INLINE void RightWinnersAvx2(const RowJob& job, int x, const __m256i* Am, const __m256i* dvec,
                                      __m256i* M, __m256i* I) {
  constexpr int D = 64 * K;
  constexpr int N = 4 * K;
  const __m256i inf = _mm256_set1_epi16(static_cast<short>(kInfeasibleCost));
  const __m256i none = _mm256_set1_epi16(-1);
  // M_x[j] = min(M_{x-1}[j + 1], A_x[j]); ties keep the older, lower d.
  __m256i Ms[N], Is[N];
  for (int g = 0; g < N; ++g) {
    Ms[g] = ShiftInLane(M[g], g + 1 < N ? M[g + 1] : inf);
    Is[g] = ShiftInLane(I[g], g + 1 < N ? I[g + 1] : none);
  }
  for (int g = 0; g < N; ++g) {
    M[g] = _mm256_min_epu16(Ms[g], Am[g]);
    I[g] = _mm256_blendv_epi8(dvec[g], Is[g], _mm256_cmpeq_epi16(M[g], Ms[g]));
  }
  // Lane 0 (d = D - 1) of right pixel x - D + 1 has seen all its candidates.
  const int xr = x - D + 1;
  if (xr >= job.margin) job.right_d[xr] = static_cast<int16_t>(_mm256_cvtsi256_si32(I[0]) & 0xFFFF);
}

// Second pass, from the stored costs: neighbours of the winner and the
// second-best cost (columns independent, so their reductions overlap).
template <int K>
SAA_AVX2_INLINE void NeighboursAvx2(const RowJob& job) {
  constexpr int D = 64 * K;
  constexpr int N = 4 * K;
  for (int x = job.x_win; x <= job.x_end; ++x) {
    const uint16_t* a = job.row_costs + static_cast<size_t>(x) * D;
    const int jbest = D - 1 - job.best_d[x];
    job.cost_minus[x] = jbest + 1 < D ? a[jbest + 1] : kInfeasibleCost;
    job.cost_plus[x] = jbest >= 1 ? a[jbest - 1] : kInfeasibleCost;
    if (job.unique) {
      // For an integer cost, second > f * best <=> no lane outside jbest-1 ..
      // jbest+1 costs <= floor(f * best) = thr. Costs are below 0x8000, so a
      // signed compare with thr + 1 tests it; the lanes at or under thr are
      // counted, and those inside the excluded three taken off. Infeasible lanes
      // (border columns) are above thr.
      const double limit = std::floor(job.unique_factor * job.best_cost[x]);
      const int thr = static_cast<int>(std::min(limit, kInfeasibleCost - 1.0));
      const __m256i thr1 = _mm256_set1_epi16(static_cast<short>(thr + 1));
      int under = 0;
      for (int g = 0; g < N; g += 2) {
        const __m256i lo = _mm256_cmpgt_epi16(thr1, Load(a + 16 * g));
        const __m256i hi = _mm256_cmpgt_epi16(thr1, Load(a + 16 * g + 16));
        under +=
            _mm_popcnt_u32(static_cast<uint32_t>(_mm256_movemask_epi8(_mm256_packs_epi16(lo, hi))));
      }
      int inside = 1;  // the winner itself: best <= thr
      inside += jbest + 1 < D && a[jbest + 1] <= thr;
      inside += jbest >= 1 && a[jbest - 1] <= thr;
      job.unique_ok[x] = under == inside;
    }
  }
}

// The right pixels whose candidates ended with the row: lanes 1 .. D - 1 of I.
template <int K>
SAA_AVX2_INLINE void LastRightWinnersAvx2(const RowJob& job, const __m256i* I) {
  constexpr int D = 64 * K;
  alignas(32) int16_t idx[D];
  for (int g = 0; g < 4 * K; ++g) _mm256_store_si256(reinterpret_cast<__m256i*>(idx + 16 * g), I[g]);
  for (int j = 1; j < D; ++j) {
    const int xr = job.x_end - D + 1 + j;
    if (xr >= job.margin) job.right_d[xr] = idx[j];
  }
}

// WinnersScalar with the aggregated costs of column x in 4K registers, and the
// right winners as a vector of running minima shifted by one lane per column.
template <int K>
SAA_AVX2 void WinnersAvx2K(const RowJob& job_ref) {
  const RowJob job = job_ref;  // a copy the stores cannot alias (see AddCostRowAvx2K)
  constexpr int D = 64 * K;
  constexpr int N = 4 * K;  // registers of 16 x uint16
  const int r = job.radius;
  const int m = job.margin;
  const uint16_t* cs = job.col_sums;
  const __m256i inf = _mm256_set1_epi16(static_cast<short>(kInfeasibleCost));
  const __m256i lane = _mm256_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  __m256i dvec[N], A[N], M[N], I[N];
  for (int g = 0; g < N; ++g) {
    dvec[g] = _mm256_sub_epi16(_mm256_set1_epi16(D - 1),
                               _mm256_add_epi16(lane, _mm256_set1_epi16(static_cast<short>(16 * g))));
    A[g] = _mm256_setzero_si256();
    M[g] = inf;
    I[g] = _mm256_set1_epi16(-1);
  }
  for (int c = job.x_begin - r; c <= job.x_begin + r; ++c)
    for (int g = 0; g < N; ++g)
      A[g] = _mm256_add_epi16(A[g], Load(cs + static_cast<size_t>(c) * D + 16 * g));
  for (int x = job.x_begin; x <= job.x_end; ++x) {
    if (x > job.x_begin) {
      const uint16_t* add = cs + static_cast<size_t>(x + r) * D;
      const uint16_t* sub = cs + static_cast<size_t>(x - r - 1) * D;
      for (int g = 0; g < N; ++g)
        A[g] = _mm256_add_epi16(A[g], _mm256_sub_epi16(Load(add + 16 * g), Load(sub + 16 * g)));
    }
    __m256i Am[N];  // A with infeasible lanes (d > x - m) set to kInfeasibleCost
    if (x - m < D - 1) {
      const __m256i lim = _mm256_set1_epi16(static_cast<short>(x - m));
      for (int g = 0; g < N; ++g)
        Am[g] = _mm256_blendv_epi8(A[g], inf, _mm256_cmpgt_epi16(dvec[g], lim));
    } else {
      for (int g = 0; g < N; ++g) Am[g] = A[g];
    }
    for (int g = 0; g < N; ++g) Store(job.row_costs + static_cast<size_t>(x) * D + 16 * g, Am[g]);
    if (x >= job.x_win) LeftWinnerAvx2<K>(job, x, Am);
    if (job.lr) RightWinnersAvx2<K>(job, x, Am, dvec, M, I);
  }
  NeighboursAvx2<K>(job);
  if (job.lr) LastRightWinnersAvx2<K>(job, I);
}

// Census windows 3, 5, 7, 9 have codes of 1, 2, 3, 5 words.
template <int K>
void AddCostRowAvx2Q(const RowJob& job, int yy) {
  switch ((job.left->num_planes + 1) / 2) {
    case 1:
      return AddCostRowAvx2K<K, 1>(job, yy);
    case 2:
      return AddCostRowAvx2K<K, 2>(job, yy);
    case 3:
      return AddCostRowAvx2K<K, 3>(job, yy);
    default:
      return AddCostRowAvx2K<K, 5>(job, yy);
  }
}

}  // namespace

void AddCostRowAvx2(const RowJob& job, int yy) {
  switch (job.num_disparities / 64) {
    case 1:
      return AddCostRowAvx2Q<1>(job, yy);
    case 2:
      return AddCostRowAvx2Q<2>(job, yy);
    case 3:
      return AddCostRowAvx2Q<3>(job, yy);
    default:
      return AddCostRowAvx2Q<4>(job, yy);
  }
}

void WinnersAvx2(const RowJob& job) {
  switch (job.num_disparities / 64) {
    case 1:
      return WinnersAvx2K<1>(job);
    case 2:
      return WinnersAvx2K<2>(job);
    case 3:
      return WinnersAvx2K<3>(job);
    default:
      return WinnersAvx2K<4>(job);
  }
}

// FinishRowScalar, 8 pixels at a time with the same integer and float
// operations, so the results are bit-identical; the last partial block by
// FinishPixel itself.
SAA_AVX2 void FinishRowAvx2(const RowJob& job_ref) {
  const RowJob job = job_ref;  // a copy the stores cannot alias (see AddCostRowAvx2K)
  const int r = job.radius;
  const __m256i none = _mm256_set1_epi32(kInfeasibleCost);
  const __m256i zero = _mm256_setzero_si256();
  const __m256i iota = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256 invalid = _mm256_set1_ps(kInvalidDisparity);
  const __m256i min_sum = _mm256_set1_epi32(job.texture_min_sum - 1);  // sum > min - 1
  const __m256i max_diff = _mm256_set1_epi32(job.lr_max_diff + 1);     // |diff| < max + 1
  int x = job.x_win;
  for (; x + 7 <= job.x_end; x += 8) {
    const auto load8x16 = [](const void* p) {
      return _mm_loadu_si128(static_cast<const __m128i*>(p));
    };
    const __m256i d = _mm256_cvtepi16_epi32(load8x16(job.best_d + x));
    const __m256i c = _mm256_cvtepu16_epi32(load8x16(job.best_cost + x));
    const __m256i cm = _mm256_cvtepu16_epi32(load8x16(job.cost_minus + x));
    const __m256i cp = _mm256_cvtepu16_epi32(load8x16(job.cost_plus + x));
    __m256i ok = _mm256_set1_epi32(-1);
    if (job.texture) {
      const __m256i sum =
          _mm256_sub_epi32(Load(job.texture_prefix + x + r + 1), Load(job.texture_prefix + x - r));
      ok = _mm256_and_si256(ok, _mm256_cmpgt_epi32(sum, min_sum));
    }
    if (job.unique) {
      const __m256i u = _mm256_cvtepu8_epi32(
          _mm_loadl_epi64(reinterpret_cast<const __m128i*>(job.unique_ok + x)));
      ok = _mm256_andnot_si256(_mm256_cmpeq_epi32(u, zero), ok);
    }
    if (job.mean_cost) {
      const __m256i u = _mm256_cvtepu8_epi32(
          _mm_loadl_epi64(reinterpret_cast<const __m128i*>(job.mean_ok + x)));
      ok = _mm256_andnot_si256(_mm256_cmpeq_epi32(u, zero), ok);
    }
    const __m256i xs = _mm256_add_epi32(_mm256_set1_epi32(x), iota);
    if (x < job.x_out) {  // border winners at the limit d = x - m
      const __m256i border = _mm256_cmpgt_epi32(_mm256_set1_epi32(job.x_out), xs);
      const __m256i limit = _mm256_cmpeq_epi32(d, _mm256_sub_epi32(xs, _mm256_set1_epi32(job.margin)));
      ok = _mm256_andnot_si256(_mm256_and_si256(border, limit), ok);
    }
    if (job.lr_check) {
      // right_d[x - d] as 32 bits at 2-byte steps, sign-extended from the low half.
      const __m256i at = _mm256_sub_epi32(xs, d);
      __m256i dr = _mm256_i32gather_epi32(reinterpret_cast<const int*>(job.right_d), at, 2);
      dr = _mm256_srai_epi32(_mm256_slli_epi32(dr, 16), 16);
      ok = _mm256_andnot_si256(_mm256_cmpgt_epi32(zero, dr), ok);  // dr >= 0
      ok = _mm256_and_si256(
          ok, _mm256_cmpgt_epi32(max_diff, _mm256_abs_epi32(_mm256_sub_epi32(d, dr))));
    }
    __m256 offset = _mm256_setzero_ps();
    if (job.fit == SubpixelFit::kParabola) {
      const __m256i den =
          _mm256_slli_epi32(_mm256_add_epi32(_mm256_sub_epi32(cm, _mm256_slli_epi32(c, 1)), cp), 1);
      offset = _mm256_div_ps(_mm256_cvtepi32_ps(_mm256_sub_epi32(cm, cp)), _mm256_cvtepi32_ps(den));
    } else if (job.fit == SubpixelFit::kEquiangular) {
      const __m256i den = _mm256_slli_epi32(_mm256_sub_epi32(_mm256_max_epi32(cm, cp), c), 1);
      offset = _mm256_div_ps(_mm256_cvtepi32_ps(_mm256_sub_epi32(cm, cp)), _mm256_cvtepi32_ps(den));
    }
    const __m256i edge =
        _mm256_or_si256(_mm256_cmpeq_epi32(cm, none), _mm256_cmpeq_epi32(cp, none));
    offset = _mm256_andnot_ps(_mm256_castsi256_ps(edge), offset);
    _mm256_storeu_ps(job.out + x,
                     _mm256_blendv_ps(invalid, _mm256_add_ps(_mm256_cvtepi32_ps(d), offset),
                                      _mm256_castsi256_ps(ok)));
  }
  for (; x <= job.x_end; ++x) job.out[x] = FinishPixel(job, x);
}

}  // namespace saa::stereo::internal
#endif
