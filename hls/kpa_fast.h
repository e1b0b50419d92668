// Stage 2, fast: FAST-9/16 corner score on a 7x7 window and the 3x3 non-maximum suppression,
// equal to cv::FAST(img, t, true) (TYPE_9_16).
//
// cv::FAST's score, with d_i = centre - ring_i over the 16 pixels of the radius-3 Bresenham
// circle: best = max over the 16 arcs of 9 consecutive circle pixels of max(min d, min -d)
// over the arc. The pixel is a corner iff best > t (9 consecutive pixels all brighter than
// centre + t, or all darker than centre - t), and its score is best - 1 (u8, t..254), the
// largest threshold at which it is still a corner. Non-corners score 0. Only pixels with
// 3 <= x < w-3 and 3 <= y < h-3 are scored, as cv::FAST does.
//
// The reductions run on the u8 ring pixels, as rtl/kpa_fast_score.sv does: the centre c is
// the same in every term, so min d over an arc is c - (max of the arc's pixels) and min -d is
// (min of the arc's pixels) - c, and best = max(c - A, B - c) with A the min over the arcs of
// their max and B the max over the arcs of their min. The arc from j (pixels j..j+8) is pixel
// j and the run of 8 from j+1 for even j, the run of 8 from j and pixel j+8 for odd j, so the
// runs of 8 are needed from the odd positions only; they come by doubling (runs of 2, 4, 8
// from odd positions, one compare-and-select each). Arcs 2k and 2k+1 share the run from 2k+1
// (max hi, min lo) and add e = pixel 2k and o = pixel 2k+9: the smaller of their maxima is
// max(min(e, o), hi), the larger of their minima min(max(e, o), lo) (max distributes over
// min), so one ordering of e and o and two compare-and-selects take a pair of arcs into A and B.
// NMS keeps a corner only if its score is strictly greater than its 8 neighbours'.
#pragma once

#include <cstdint>

#include "hls/kpa_config.h"
#include "hls/kpa_window.h"

namespace kpa::hls {

// Circle offsets in order around the circle, starting above the centre.
constexpr int kCircleDx[16] = {0, 1, 2, 3, 3, 3, 2, 1, 0, -1, -2, -3, -3, -3, -2, -1};
constexpr int kCircleDy[16] = {-3, -3, -2, -1, 0, 1, 2, 3, 3, 3, 2, 1, 0, -1, -2, -3};

// Score of the window's centre at threshold t (0 when not a corner).
inline uint8_t FastScore(const Window<uint8_t, kFastWindow>& w, int t) {
#pragma HLS INLINE
  const int c = w.win[3][3];
  uint8_t ring[16];
fast_ring:
  for (int i = 0; i < 16; ++i) {
#pragma HLS UNROLL
    ring[i] = w.win[3 + kCircleDy[i]][3 + kCircleDx[i]];
  }
  // hi[k], lo[k]: max and min of the run of 2, then 4, then 8 ring pixels from 2k+1.
  uint8_t hi[8], lo[8];
fast_run2:
  for (int k = 0; k < 8; ++k) {
#pragma HLS UNROLL
    const uint8_t p = ring[2 * k + 1], q = ring[(2 * k + 2) & 15];
    hi[k] = p > q ? p : q;
    lo[k] = p > q ? q : p;
  }
fast_double:
  for (int step = 1; step <= 2; ++step) {  // runs of 4 (k, k+1), then of 8 (k, k+2)
#pragma HLS UNROLL
    uint8_t nhi[8], nlo[8];
  fast_double_pos:
    for (int k = 0; k < 8; ++k) {
#pragma HLS UNROLL
      const int n = (k + step) & 7;
      nhi[k] = hi[k] > hi[n] ? hi[k] : hi[n];
      nlo[k] = lo[k] < lo[n] ? lo[k] : lo[n];
    }
  fast_double_copy:
    for (int k = 0; k < 8; ++k) {
#pragma HLS UNROLL
      hi[k] = nhi[k];
      lo[k] = nlo[k];
    }
  }
  int a = 255, b = 0;  // A: min over the arcs of their max; B: max over the arcs of their min
fast_arcs:
  for (int k = 0; k < 8; ++k) {
#pragma HLS UNROLL
    // Arcs 2k and 2k+1: the run of 8 from 2k+1 and e = pixel 2k, o = pixel 2k+9. The smaller
    // of their maxima is max(min(e, o), hi), the larger of their minima min(max(e, o), lo).
    const uint8_t e = ring[2 * k], o = ring[(2 * k + 9) & 15];
    const uint8_t eo_min = e > o ? o : e, eo_max = e > o ? e : o;
    const int pair_hi = eo_min > hi[k] ? eo_min : hi[k];
    const int pair_lo = eo_max < lo[k] ? eo_max : lo[k];
    if (pair_hi < a) a = pair_hi;
    if (pair_lo > b) b = pair_lo;
  }
  const int best = c - a > b - c ? c - a : b - c;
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

// A FAST score unit: one window scored a clock, serving one level or two (kScoreUnitOfLevel;
// the RTL's kpa_fast_score instances in kpa_detect). Level units score their windows through
// the unit of their group. C-sim counts the pixels the unit's levels bring in a frame: more
// than the frame's input pixels (one a clock) would be a unit that falls behind the stream,
// which the level chain's rule (LevelChainStep) excludes; the top checks it.
class ScoreUnit {
 public:
  void Clear() {
    pixels_ = 0;
  }
  // A level line of w pixels passes the unit (every pixel takes its cycle, scored or not).
  void Take(int w) {
    pixels_ += uint32_t(w);
  }
  uint8_t Score(const Window<uint8_t, kFastWindow>& w, int t) const {
#pragma HLS INLINE
    return FastScore(w, t);
  }
  uint32_t Pixels() const {
    return pixels_;
  }

 private:
  uint32_t pixels_ = 0;
};

}  // namespace kpa::hls
