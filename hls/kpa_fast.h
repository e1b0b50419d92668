// Stage 2, fast: FAST-9/16 corner score on a 7x7 window and the 3x3 non-maximum suppression,
// equal to cv::FAST(img, t, true) (TYPE_9_16).
//
// d_i = centre - ring_i (s9) for the 16 pixels of the radius-3 Bresenham circle. For each of
// the 16 arcs of 9 consecutive circle pixels, m_arc = max(min d, min -d) over the arc; best =
// max over arcs. The pixel is a corner iff best > t (9 consecutive pixels all brighter than
// centre + t, or all darker than centre - t), and its score is best - 1 (u8, t..254), the
// largest threshold at which it is still a corner. Non-corners score 0. Only pixels with
// 3 <= x < w-3 and 3 <= y < h-3 are scored, as cv::FAST does.
// NMS keeps a corner only if its score is strictly greater than its 8 neighbours'.
#pragma once

#include <cstdint>

#include "hls/kpa_config.h"
#include "hls/kpa_window.h"

namespace kpa::hls {

// Circle offsets in order around the circle, starting above the centre.
constexpr int kCircleDx[16] = {0, 1, 2, 3, 3, 3, 2, 1, 0, -1, -2, -3, -3, -3, -2, -1};
constexpr int kCircleDy[16] = {-3, -3, -2, -1, 0, 1, 2, 3, 3, 3, 2, 1, 0, -1, -2, -3};

// Whether a 16-bit circular mask has 9 consecutive ones.
inline bool NineInARow(uint32_t mask) {
#pragma HLS INLINE
  uint32_t run = mask | (mask << 16);  // the circle unrolled twice, bit i+16 = bit i
  uint32_t all = run;
fast_run:
  for (int k = 1; k < 9; ++k) {
#pragma HLS UNROLL
    all &= run >> k;
  }
  return (all & 0xffffu) != 0;
}

// Score of the window's centre at threshold t (0 when not a corner). The corner test (two
// 16-bit masks, d > t and d < -t) gates the arc search; hardware evaluates both in parallel.
inline uint8_t FastScore(const Window<uint8_t, kFastWindow>& w, int t) {
#pragma HLS INLINE
  const int c = w.win[3][3];
  int d[16];                          // s9
  uint32_t darker = 0, brighter = 0;  // u16 masks: ring pixel darker / brighter than c -+ t
fast_ring:
  for (int i = 0; i < 16; ++i) {
#pragma HLS UNROLL
    d[i] = c - int(w.win[3 + kCircleDy[i]][3 + kCircleDx[i]]);
    if (d[i] > t) darker |= 1u << i;
    if (d[i] < -t) brighter |= 1u << i;
  }
  if (!NineInARow(darker) && !NineInARow(brighter)) return 0;
  int best = 0;  // s9, the best arc margin
fast_arcs:
  for (int a = 0; a < 16; ++a) {
#pragma HLS UNROLL
    int lo_dark = 255, lo_bright = 255;  // min d, min -d over the arc
  fast_arc:
    for (int k = 0; k < 9; ++k) {
#pragma HLS UNROLL
      const int v = d[(a + k) & 15];
      if (v < lo_dark) lo_dark = v;
      if (-v < lo_bright) lo_bright = -v;
    }
    const int m = lo_dark > lo_bright ? lo_dark : lo_bright;
    if (m > best) best = m;
  }
  return best > t ? uint8_t(best - 1) : uint8_t(0);
}

// Whether the score s at the centre of a 3x3 score window survives NMS.
inline bool NmsKeep(const uint8_t s[3][3]) {
#pragma HLS INLINE
  const int c = s[1][1];
  if (c == 0) return false;
  bool keep = true;
nms_rows:
  for (int r = 0; r < 3; ++r) {
#pragma HLS UNROLL
  nms_cols:
    for (int k = 0; k < 3; ++k) {
#pragma HLS UNROLL
      if ((r != 1 || k != 1) && s[r][k] >= c) keep = false;
    }
  }
  return keep;
}

}  // namespace kpa::hls
