// Stage 5, blur: the 7x7 Gaussian (sigma 2) that ORB applies to each level before BRIEF, on
// the window a descriptor samples.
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
// 8x25-bit product, a 36-bit adder and a leading-one detector + rounder per tap.
//
// The describe engine blurs each keypoint's 43x43 raw window (kRawWindowSide) into its 37x37
// descriptor window (BlurWindow): a blur unit of width 43 takes one raw pixel a clock in
// raster order, a 7-pixel shift register feeds the row pass, and 6 lines of row values (37
// wide, 28 bits each) plus the new value feed the column pass. Only the interior is made, so
// no border is ever reflected; it equals ORB's blurred level there because the window lies
// inside the level (kpa_config.h) and every tap of an interior pixel lies inside the window.
#pragma once

#include <cstdint>

#include "generated/kpa_tables.h"
#include "hls/kpa_config.h"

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

// Row pass at one column x from the 7 pixels taps[i] = p[x+i-3] of its row: r on the grid 2^-27
// (u35; stored in hardware as a float of 24 mantissa and 4 exponent bits, exact, since
// 2^-5 < r < 2^8 or r = 0).
inline uint64_t BlurRowValue(const uint8_t taps[kBlurTaps]) {
#pragma HLS INLINE
  uint64_t r = 0;
blur_h:
  for (int i = 0; i < kBlurTaps; ++i) {
#pragma HLS UNROLL
    r = RoundToSingle(r + uint64_t(taps[i]) * kpa::tables::kBlurFloatGrid27[i]);
  }
  return r;
}

// Column pass at (x, y) from the row values at column x of rows y-3..y+3 (rows[j] = row
// y+j-3): the blurred pixel (x, y).
inline uint8_t BlurColumnValue(const uint64_t rows[kBlurTaps]) {
#pragma HLS INLINE
  uint64_t s = RoundToSingle(rows[kBlurRadius] * kpa::tables::kBlurFloatGrid27[kBlurRadius]);
blur_v:
  for (int k = 1; k <= kBlurRadius; ++k) {
#pragma HLS UNROLL
    const uint64_t pair = RoundToSingle(rows[kBlurRadius + k] + rows[kBlurRadius - k]);
    s = RoundToSingle(s + pair * kpa::tables::kBlurFloatGrid27[kBlurRadius + k]);  // 2^-54
  }
  uint64_t q = s >> 54;  // round half to even, saturate
  const uint64_t rem = s & ((uint64_t(1) << 54) - 1), half = uint64_t(1) << 53;
  if (rem > half || (rem == half && (q & 1))) ++q;
  return q > 255 ? uint8_t(255) : uint8_t(q);
}

// The row values of rows r-6..r at interior column col: the 6 stored lines (line `oldest`
// holds row r-6, the next ones the rows after it, cyclically) and row r's new value.
inline void BlurColumnRows(const uint64_t lines[kBlurTaps - 1][kBriefSide], int oldest, int col,
                           uint64_t newest, uint64_t rows[kBlurTaps]) {
#pragma HLS INLINE
blur_column_rows:
  for (int j = 0; j < kBlurTaps - 1; ++j) {
#pragma HLS UNROLL
    const int line = oldest + j < kBlurTaps - 1 ? oldest + j : oldest + j - (kBlurTaps - 1);
    rows[j] = lines[line][col];
  }
  rows[kBlurTaps - 1] = newest;
}

// The blurred interior of the describe engine's raw window: out[i][j] is the blurred pixel at
// raw[i + 3][j + 3]. The raw pixels stream in raster order, one an iteration; at raw (r, c)
// with c >= 6 the row pass gives the row value of (r, c-3), and with r >= 6 the column pass
// gives out[r-6][c-6]. Every tap lies inside the window: nothing is reflected.
inline void BlurWindow(const uint8_t raw[kRawWindowSide][kRawWindowSide],
                       uint8_t out[kBriefSide][kBriefSide]) {
  constexpr int kLast = kBlurTaps - 1;  // 6: how far a row pass and a column pass look back
  static_assert(kBlurTaps == 2 * kBlurRadius + 1, "a centred 7-tap kernel");
  static_assert(kRawWindowSide - kLast == kBriefSide, "the interior of the raw window");
  uint8_t taps[kBlurTaps] = {};         // the row's last 7 pixels, the newest last
  uint64_t lines[kLast][kBriefSide];    // row values of the last 6 rows, 6 x 37 x u35
#pragma HLS ARRAY_PARTITION variable = taps complete
#pragma HLS ARRAY_PARTITION variable = lines complete dim = 1
  int r = 0, c = 0, oldest = 0;  // raster position; the line of row r-6 (r mod 6)
blur_window:
  for (int i = 0; i < kRawWindowSide * kRawWindowSide; ++i) {
#pragma HLS PIPELINE II = 1
  blur_shift:
    for (int t = 0; t < kLast; ++t) {
#pragma HLS UNROLL
      taps[t] = taps[t + 1];
    }
    taps[kLast] = raw[r][c];
    if (c >= kLast) {
      const int col = c - kLast;
      const uint64_t value = BlurRowValue(taps);
      if (r >= kLast) {
        uint64_t rows[kBlurTaps];
        BlurColumnRows(lines, oldest, col, value, rows);
        out[r - kLast][col] = BlurColumnValue(rows);
      }
      lines[oldest][col] = value;  // row r replaces row r-6
    }
    if (++c == kRawWindowSide) {
      c = 0;
      ++r;
      oldest = oldest + 1 == kLast ? 0 : oldest + 1;
    }
  }
}

}  // namespace kpa::hls
