// Stage 3, select: the border drop and the tie-inclusive top-n_k of a level through a
// 256-bin score histogram.
//
// The border drop keeps a candidate at (x, y) of a w x h level only if 31 <= x < w-31 and
// 31 <= y < h-31 (KeyPointsFilter::runByImageBorder). Every candidate that passes is counted
// in hist[score] (u20 counters: a level holds at most 1920*1080/4 NMS survivors < 2^19).
// At end of frame the cut-off is the largest s with count(score >= s) >= n_k, or 0 (keep all)
// when the level has n_k candidates or fewer, or 256 (keep none) when n_k == 0: exactly the
// set KeyPointsFilter::retainBest(candidates, n_k) keeps, ties at the n_k-th score included.
#pragma once

#include <cstdint>

#include "hls/kpa_config.h"

namespace kpa::hls {

inline bool InsideBorder(int x, int y, int w, int h) {
#pragma HLS INLINE
  return x >= kBorder && x < w - kBorder && y >= kBorder && y < h - kBorder;
}

struct ScoreHistogram {
  uint32_t count[kScoreBins];  // u20 each

  void Clear() {
  hist_clear:
    for (int s = 0; s < kScoreBins; ++s) {
#pragma HLS PIPELINE II = 1
      count[s] = 0;
    }
  }
  void Add(int score) {
    ++count[score];
  }

  // The cut-off score (u9) for n_k wanted, and the number of candidates at or above it.
  int Cutoff(uint32_t wanted, uint32_t* kept) const {
    if (wanted == 0) {
      *kept = 0;
      return kScoreBins;
    }
    uint32_t at_or_above = 0;
  hist_scan:
    for (int s = kScoreBins - 1; s >= 0; --s) {
#pragma HLS PIPELINE II = 1
      at_or_above += count[s];
      if (at_or_above >= wanted) {
        *kept = at_or_above;
        return s;
      }
    }
    *kept = at_or_above;  // fewer than wanted: keep all
    return 0;
  }
};

}  // namespace kpa::hls
