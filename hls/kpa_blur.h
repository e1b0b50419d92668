// Stage 5, blur: the 7x7 Gaussian (sigma 2) that ORB applies to each level before BRIEF.
//
// What ORB computes: GaussianBlur(Size(7, 7), 2, 2, BORDER_REFLECT_101) on a submatrix of its
// pyramid buffer. On a submatrix OpenCV 4.6 does not take its Q8 fixed-point path (that one is
// only for whole images); it runs the separable float filter with the float kernel
// f = (float)getGaussianKernel(7, 2) and, on this x86-64 machine (AVX2/FMA dispatch), fused
// multiply-adds in this order:
//   row:    r = 0; for i = 0..6: r = fl(r + p[x+i-3] * f_i)
//   column: s = fl(r_0 * f_3); for k = 1..3: s = fl(s + fl(r_k + r_-k) * f_(3+k))
//   out:    round half to even, saturate to u8
// (fl = round to IEEE single, nearest-even). The Q8 kernel [18,34,48,56,...] reproduces the
// whole-image call only and differs from ORB by 1 on some pixels (testbench/golden counts them).
//
// The unit does this float arithmetic exactly in integers: every value is non-negative and
// lies on a fixed grid finer than its float ulp, so fl() is "keep the 24 leading bits, round
// half to even". Row values use the grid 2^-27 (f_i = F_i * 2^-27, F_i < 2^25 from the table
// generator; r < 2^35); column products and sums the grid 2^-54 (< 2^62). Hardware: one
// 8x25-bit product, a 36-bit adder and a leading-one detector + rounder per tap. The row pass
// runs on each line as it arrives; the unit keeps 6 lines of row values (28 bits each) for the
// column pass. Borders are reflected (REFLECT_101); only the interior matters to BRIEF, whose
// samples stay >= 12 px from a level border.
#pragma once

#include <cstdint>

#include "generated/kpa_tables.h"
#include "hls/kpa_config.h"
#include "hls/kpa_window.h"

namespace kpa::hls {

// Number of significant bits of v > 0 (a leading-one detector in hardware).
inline int BitLength(uint64_t v) {
#ifndef __SYNTHESIS__
  return v == 0 ? 0 : 64 - __builtin_clzll(v);
#else
  int n = 0;
bit_length:
  for (int b = 63; b >= 0; --b) {
#pragma HLS UNROLL
    if (n == 0 && ((v >> b) & 1)) n = b + 1;
  }
  return n;
#endif
}

// fl(v): v >= 0 on a fixed grid, rounded to 24 significant bits, half to even.
inline uint64_t RoundToSingle(uint64_t v) {
#pragma HLS INLINE
  const int len = BitLength(v);
  if (len <= 24) return v;
  const int shift = len - 24;
  uint64_t q = v >> shift;
  const uint64_t rem = v & ((uint64_t(1) << shift) - 1);
  const uint64_t half = uint64_t(1) << (shift - 1);
  if (rem > half || (rem == half && (q & 1))) ++q;
  return q << shift;
}

// Row pass of one line as it arrives: r[x] on the grid 2^-27 (u35; stored in hardware as a
// float of 24 mantissa and 4 exponent bits, exact, since 2^-5 < r < 2^8 or r = 0).
inline void BlurRowPass(const uint8_t* line, int w, uint64_t* out) {
blur_row_pass:
  for (int x = 0; x < kMaxWidth; ++x) {
#pragma HLS PIPELINE II = 1
    if (x < w) {
      uint64_t r = 0;
    blur_h:
      for (int i = 0; i < kBlurTaps; ++i) {
#pragma HLS UNROLL
        const int col = Reflect101(x + i - kBlurRadius, w);
        r = RoundToSingle(r + uint64_t(line[col]) * kpa::tables::kBlurFloatGrid27[i]);
      }
      out[x] = r;
    }
  }
}

// Column pass at column x from the row values of rows y-3..y+3 (rows[j] = row y+j-3,
// reflected at the frame edges).
inline uint8_t BlurColumn(const uint64_t* const rows[kBlurTaps], int x) {
#pragma HLS INLINE
  uint64_t s = RoundToSingle(rows[kBlurRadius][x] * kpa::tables::kBlurFloatGrid27[kBlurRadius]);
blur_v:
  for (int k = 1; k <= kBlurRadius; ++k) {
#pragma HLS UNROLL
    const uint64_t pair = RoundToSingle(rows[kBlurRadius + k][x] + rows[kBlurRadius - k][x]);
    s = RoundToSingle(s + pair * kpa::tables::kBlurFloatGrid27[kBlurRadius + k]);  // 2^-54
  }
  uint64_t q = s >> 54;  // round half to even, saturate
  const uint64_t rem = s & ((uint64_t(1) << 54) - 1), half = uint64_t(1) << 53;
  if (rem > half || (rem == half && (q & 1))) ++q;
  return q > 255 ? uint8_t(255) : uint8_t(q);
}

// Blurred line y of a w x h image from the ring of row-pass lines (the rows reflected into
// [0, h) around y must be in the ring).
template <int Rows, int MaxWidth>
inline void BlurLine(const LineRing<uint64_t, Rows, MaxWidth>& ring, int y, int w, int h,
                     uint8_t* out) {
  const uint64_t* rows[kBlurTaps];
blur_rows:
  for (int j = 0; j < kBlurTaps; ++j) rows[j] = ring.Row(Reflect101(y + j - kBlurRadius, h));
blur_line:
  for (int x = 0; x < MaxWidth; ++x) {
#pragma HLS PIPELINE II = 1
    if (x < w) out[x] = BlurColumn(rows, x);
  }
}

}  // namespace kpa::hls
