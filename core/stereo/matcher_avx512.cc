// AVX-512 kernels of the census block matcher (Godaliyadda, Kwon, Moore and
// Cheng, "A Sense and Avoid Algorithm using Surround Stereo Vision for Drones",
// "Object Sensing Algorithm"): F, BW, VL and BITALG, whose vpopcntw counts the
// Hamming distance of 16 code bits for 32 disparities at once. Bit-identical to
// the scalar kernels (matcher_scalar.cc); see matcher_kernels.h for the layout.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/stereo/matcher_kernels.h"

#if defined(__x86_64__)
#include <immintrin.h>

namespace saa::stereo::internal {
namespace {

#define SAA_AVX512 __attribute__((target("avx512f,avx512bw,avx512vl,avx512bitalg,lzcnt")))

// Lane indices 0 .. 15 of a 16 x int32 register.
alignas(64) constexpr int32_t kIota32[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};

// 256-bit halves of v. The zero-masked forms avoid GCC 12's false
// -Wmaybe-uninitialized in the plain cast/extract intrinsics.
SAA_AVX512 inline __m256i Lo256(__m512i v) { return _mm512_maskz_extracti64x4_epi64(0xFF, v, 0); }
SAA_AVX512 inline __m256i Hi256(__m512i v) { return _mm512_maskz_extracti64x4_epi64(0xFF, v, 1); }

// The column loop of AddCostRowAvx512K, the old row's subtraction (kOld) decided per
// row. The pointers come as arguments: read through the job, the compiler reloads
// them after every store (they might alias).
template <int K, int Q, bool kOld>
SAA_AVX512 void CostColumnsAvx512(const uint32_t* left_splat, const uint16_t* right_words,
                                  uint16_t* col_sums, uint16_t* slot, int c0, int c1, int ws) {
  constexpr int D = 64 * K;
  constexpr int N = 2 * K;  // registers of 32 x uint16
  for (int c = c0; c <= c1; ++c) {
    __m512i acc[N];
    for (int g = 0; g < N; ++g) acc[g] = _mm512_setzero_si512();
    for (int q = 0; q < Q; ++q) {
      const __m512i l =
          _mm512_set1_epi32(static_cast<int>(left_splat[static_cast<size_t>(q) * ws + (c - c0)]));
      const uint16_t* rq = right_words + static_cast<size_t>(q) * ws + (c - c0);
      for (int g = 0; g < N; ++g)
        acc[g] = _mm512_add_epi16(
            acc[g], _mm512_popcnt_epi16(_mm512_xor_si512(l, _mm512_loadu_si512(rq + 32 * g))));
    }
    uint16_t* s = slot + static_cast<size_t>(c) * D;
    uint16_t* cs = col_sums + static_cast<size_t>(c) * D;
    for (int g = 0; g < N; ++g) {
      const __m512i old = kOld ? _mm512_loadu_si512(s + 32 * g) : _mm512_setzero_si512();
      _mm512_storeu_si512(s + 32 * g, acc[g]);
      _mm512_storeu_si512(cs + 32 * g, _mm512_add_epi16(_mm512_loadu_si512(cs + 32 * g),
                                                        _mm512_sub_epi16(acc[g], old)));
    }
  }
}

// AVX-512 AddCostRowScalar. Two code bytes make one 16-bit word, so one
// vpopcntw (BITALG) counts 16 bits of 32 disparities and the sums need no
// widening; the left word is splatted to 32 bits so the broadcast folds into
// the xor's memory operand.
template <int K, int Q>
SAA_AVX512 void AddCostRowAvx512K(const RowJob& job, int yy) {
  constexpr int D = 64 * K;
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
  if (has_old)
    CostColumnsAvx512<K, Q, true>(job.left_splat, job.right_words, job.col_sums, slot, c0, c1, ws);
  else
    CostColumnsAvx512<K, Q, false>(job.left_splat, job.right_words, job.col_sums, slot, c0, c1, ws);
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

// Sum of the 16 32-bit lanes of v (_mm512_reduce_add_epi32 trips the warning above).
SAA_AVX512 inline uint32_t SumLanes32(__m512i v) {
  const __m256i s256 = _mm256_add_epi32(Lo256(v), Hi256(v));
  __m128i s = _mm_add_epi32(_mm256_castsi256_si128(s256), _mm256_extracti128_si256(s256, 1));
  s = _mm_add_epi32(s, _mm_unpackhi_epi64(s, s));
  s = _mm_add_epi32(s, _mm_shuffle_epi32(s, 1));
  return static_cast<uint32_t>(_mm_cvtsi128_si32(s));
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

// Helpers of WinnersAvx512K, always inlined: they run in its column loop on its
// registers, not behind a call.
#define SAA_AVX512_INLINE SAA_AVX512 inline __attribute__((always_inline))

// Left winner of column x from its masked costs Am (lowest d among equal minima), and
// the mean-cost test.
template <int K>
SAA_AVX512_INLINE void LeftWinnerAvx512(const RowJob& job, int x, const __m512i* Am, __m512i ones) {
  constexpr int D = 64 * K;
  constexpr int N = 2 * K;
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
  if (job.mean_cost) {
    // Costs (kInfeasibleCost included) are below 0x8000, so vpmaddwd's signed pair
    // sums are exact; 32-bit lanes hold the curve's sum (< D x 0x8000).
    __m512i sum = _mm512_madd_epi16(Am[0], ones);
    for (int g = 1; g < N; ++g) sum = _mm512_add_epi32(sum, _mm512_madd_epi16(Am[g], ones));
    job.mean_ok[x] = MeanCostOfColumn(job, x, best, SumLanes32(sum));
  }
}

// Right winners: the running minima M (and their disparities I) of the diagonal
// candidates, moved one lane on (lane i <- next[i]) and met with column x's costs Am;
// inf and none fill the last lane.
template <int K>
SAA_AVX512_INLINE void RightWinnersAvx512(const RowJob& job, int x, const __m512i* Am, const __m512i* dvec,
                                          __m512i next, __m512i inf, __m512i none, __m512i* M, __m512i* I) {
  constexpr int D = 64 * K;
  constexpr int N = 2 * K;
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
  if (xr >= job.margin) job.right_d[xr] = static_cast<int16_t>(_mm512_cvtsi512_si32(I[0]) & 0xFFFF);
}

// Second pass, from the stored costs: neighbours of the winner and the
// second-best cost. Apart from the running sum of the first, columns are independent
// here, so the out-of-order core overlaps their long reduction chains.
template <int K>
SAA_AVX512_INLINE void NeighboursAvx512(const RowJob& job, const __m512i* jvec, __m512i two) {
  constexpr int D = 64 * K;
  constexpr int N = 2 * K;
  for (int x = job.x_win; x <= job.x_end; ++x) {
    __m512i Am[N];
    for (int g = 0; g < N; ++g)
      Am[g] = _mm512_loadu_si512(job.row_costs + static_cast<size_t>(x) * D + 32 * g);
    const int jbest = D - 1 - job.best_d[x];
    job.cost_minus[x] = jbest + 1 < D ? LaneOf<N>(Am, jbest + 1) : kInfeasibleCost;
    job.cost_plus[x] = jbest >= 1 ? LaneOf<N>(Am, jbest - 1) : kInfeasibleCost;
    if (job.unique) {
      // For an integer cost, second > f * best <=> no lane outside jbest-1 ..
      // jbest+1 costs <= floor(f * best): a compare, no second reduction. The
      // cap keeps infeasible lanes (border columns) out.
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
}

// The right pixels whose candidates ended with the row: lanes 1 .. D - 1 of I.
template <int K>
SAA_AVX512_INLINE void LastRightWinnersAvx512(const RowJob& job, const __m512i* I) {
  constexpr int D = 64 * K;
  alignas(64) int16_t idx[D];
  for (int g = 0; g < 2 * K; ++g) _mm512_store_si512(idx + 32 * g, I[g]);
  for (int j = 1; j < D; ++j) {
    const int xr = job.x_end - D + 1 + j;
    if (xr >= job.margin) job.right_d[xr] = idx[j];
  }
}

// AVX-512 WinnersScalar: the aggregated costs of column x live in 2K registers.
template <int K>
SAA_AVX512 void WinnersAvx512K(const RowJob& job_ref) {
  // A copy the stores cannot alias (they are bytes and words, which may alias anything):
  // through the reference, the compiler reloads the job's fields after every store.
  const RowJob job = job_ref;
  constexpr int D = 64 * K;
  constexpr int N = 2 * K;  // registers of 32 x uint16
  const int r = job.radius;
  const int m = job.margin;
  const uint16_t* cs = job.col_sums;
  const __m512i inf = _mm512_set1_epi16(static_cast<short>(kInfeasibleCost));
  const __m512i none = _mm512_set1_epi16(-1);
  const __m512i two = _mm512_set1_epi16(2);  // exclusion half-width + 1
  const __m512i ones = _mm512_set1_epi16(1);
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
    if (x >= job.x_win) LeftWinnerAvx512<K>(job, x, Am, ones);
    if (job.lr) RightWinnersAvx512<K>(job, x, Am, dvec, next, inf, none, M, I);
  }
  NeighboursAvx512<K>(job, jvec, two);
  if (job.lr) LastRightWinnersAvx512<K>(job, I);
}

}  // namespace

// AVX-512 FinishRowScalar, 16 pixels at a time with the same integer and
// float operations, so the results are bit-identical.
SAA_AVX512 void FinishRowAvx512(const RowJob& job_ref) {
  const RowJob job = job_ref;  // a copy the stores cannot alias (see WinnersAvx512K)
  const int r = job.radius;
  // All lanes: the zero-masked intrinsics avoid GCC 12's false -Wmaybe-uninitialized.
  constexpr __mmask16 kAll = 0xFFFF;
  const __m512i none = _mm512_set1_epi32(kInfeasibleCost);
  const __m512 invalid = _mm512_set1_ps(kInvalidDisparity);
  const __m512i iota = _mm512_load_si512(kIota32);
  for (int x = job.x_win; x <= job.x_end; x += 16) {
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
    if (job.mean_cost)
      ok &= _mm512_test_epi32_mask(
          _mm512_maskz_cvtepu8_epi32(kAll, _mm_maskz_loadu_epi8(lanes, job.mean_ok + x)),
          _mm512_set1_epi32(0xFF));
    const __m512i xs = _mm512_add_epi32(_mm512_set1_epi32(x), iota);
    if (x < job.x_out)  // border winners at the limit d = x - m
      ok &= ~(_mm512_cmplt_epi32_mask(xs, _mm512_set1_epi32(job.x_out)) &
              _mm512_cmpeq_epi32_mask(d, _mm512_sub_epi32(xs, _mm512_set1_epi32(job.margin))));
    if (job.lr_check) {
      // right_d[x - d], read as 32 bits at 2-byte steps and sign-extended.
      const __m512i at = _mm512_sub_epi32(xs, d);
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

namespace {

// Census windows 3, 5, 7, 9 have codes of 1, 2, 3, 5 words.
template <int K>
void AddCostRowSimdK(const RowJob& job, int yy) {
  switch ((job.left->num_planes + 1) / 2) {
    case 1:
      return AddCostRowAvx512K<K, 1>(job, yy);
    case 2:
      return AddCostRowAvx512K<K, 2>(job, yy);
    case 3:
      return AddCostRowAvx512K<K, 3>(job, yy);
    default:
      return AddCostRowAvx512K<K, 5>(job, yy);
  }
}

}  // namespace

void AddCostRowAvx512(const RowJob& job, int yy) {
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

void WinnersAvx512(const RowJob& job) {
  switch (job.num_disparities / 64) {
    case 1:
      return WinnersAvx512K<1>(job);
    case 2:
      return WinnersAvx512K<2>(job);
    case 3:
      return WinnersAvx512K<3>(job);
    default:
      return WinnersAvx512K<4>(job);
  }
}

}  // namespace saa::stereo::internal
#endif
