// Census transform, scalar and AVX-512 paths (seed 000, "Object Sensing
// Algorithm"; DESIGN section 4, step 2). See census.h for the bit layout.
#include "core/stereo/census.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace saa::stereo {
namespace {

// Trailing zero bytes per plane row, so a 64-byte SIMD access starting at any
// column stays inside the buffer.
constexpr int kTailPad = 64;

// One census row [x_begin, x_end] at row y. Loops run over x innermost so the
// compiler can vectorise them with the baseline instruction set.
void CensusRowScalar(const cv::Mat& img, int y, int r, int x_begin, int x_end, CensusImage& out) {
  const int n = 2 * r + 1;
  const int bits = n * n - 1;
  const uint8_t* centre = img.ptr<uint8_t>(y);
  const uint8_t* neighbour[80];  // neighbour k's row, shifted by its column offset
  int k = 0;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (dy != 0 || dx != 0) neighbour[k++] = img.ptr<uint8_t>(y + dy) + dx;
  for (int p = 0; p * 8 < bits; ++p) {
    uint8_t* dst = out.Row(p, y);
    for (int x = x_begin; x <= x_end; ++x) dst[x] = 0;
    for (int k = 8 * p; k < std::min(bits, 8 * p + 8); ++k) {
      const uint8_t* q = neighbour[k];
      const int bit = k - 8 * p;
      for (int x = x_begin; x <= x_end; ++x)
        dst[x] = static_cast<uint8_t>(dst[x] | ((q[x] < centre[x] ? 1 : 0) << bit));
    }
  }
}

#if defined(__x86_64__)
// 64 pixels at a time: one unsigned byte compare per neighbour gives a 64-bit
// mask, and a masked add of the neighbour's bit value sets its bit in the byte.
__attribute__((target("avx512f,avx512bw"))) void CensusRowAvx512(const cv::Mat& img, int y, int r,
                                                                 int x_begin, int x_end,
                                                                 CensusImage& out) {
  const int n = 2 * r + 1;
  const int bits = n * n - 1;
  const uint8_t* centre_row = img.ptr<uint8_t>(y);
  const uint8_t* neighbour[80];  // neighbour k's row, shifted by its column offset
  {
    int k = 0;
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (dy != 0 || dx != 0) neighbour[k++] = img.ptr<uint8_t>(y + dy) + dx;
  }
  __m512i bit_value[8];  // 1 << i in every byte
  for (int i = 0; i < 8; ++i) bit_value[i] = _mm512_set1_epi8(static_cast<char>(1 << i));
  for (int x0 = x_begin;; x0 += 64) {
    // The last block is moved left to end at x_end; recomputing pixels is harmless.
    if (x0 + 63 > x_end) x0 = x_end - 63;
    const __m512i centre = _mm512_loadu_si512(centre_row + x0);
    for (int p = 0; p * 8 < bits; ++p) {
      const int k_last = std::min(bits, 8 * p + 8) - 1;
      __m512i b = _mm512_setzero_si512();
      for (int k = 8 * p; k <= k_last; ++k) {
        const __mmask64 darker =
            _mm512_cmplt_epu8_mask(_mm512_loadu_si512(neighbour[k] + x0), centre);
        b = _mm512_mask_add_epi8(b, darker, b, bit_value[k - 8 * p]);
      }
      _mm512_storeu_si512(out.Row(p, y) + x0, b);
    }
    if (x0 + 63 >= x_end) break;
  }
}
#endif

}  // namespace

bool CensusSimdAvailable() {
#if defined(__x86_64__)
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
         __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bitalg");
#else
  return false;
#endif
}

void CensusTransform(const cv::Mat& image, int window, CensusImage& out, int pad_left,
                     bool allow_simd) {
  if (image.empty()) throw std::invalid_argument("CensusTransform: empty image");
  if (image.type() != CV_8UC1)
    throw std::invalid_argument(
        "CensusTransform: expected an 8-bit grey image (CV_8UC1), got type " +
        std::to_string(image.type()));
  if (window < 3 || window > 9 || window % 2 == 0)
    throw std::invalid_argument("CensusTransform: window must be odd in [3, 9], got " +
                                std::to_string(window));
  if (pad_left < 0) throw std::invalid_argument("CensusTransform: negative pad_left");
  const int planes = (CensusBits(window) + 7) / 8;
  const int stride = (pad_left + image.cols + kTailPad + 63) / 64 * 64;
  if (out.width != image.cols || out.height != image.rows || out.window != window ||
      out.pad_left != pad_left || out.stride != stride) {
    out.width = image.cols;
    out.height = image.rows;
    out.window = window;
    out.num_planes = planes;
    out.pad_left = pad_left;
    out.stride = stride;
    // Borders are never written below, so zeroing once keeps them 0 across calls.
    out.data.assign(static_cast<size_t>(planes) * image.rows * stride, 0);
  }
  const int r = window / 2;
  const int x_begin = r;
  const int x_end = image.cols - 1 - r;
  if (x_end < x_begin) return;  // no pixel has a full window: all codes stay 0
#if defined(__x86_64__)
  const bool simd = allow_simd && CensusSimdAvailable() && x_end - x_begin + 1 >= 64;
#else
  (void)allow_simd;  // only the scalar path exists off x86-64
#endif
  for (int y = r; y < image.rows - r; ++y) {
#if defined(__x86_64__)
    if (simd) {
      CensusRowAvx512(image, y, r, x_begin, x_end, out);
      continue;
    }
#endif
    CensusRowScalar(image, y, r, x_begin, x_end, out);
  }
}

}  // namespace saa::stereo
