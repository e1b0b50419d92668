// Stage 4, orient: ORB's intensity-centroid moments over the radius-15 circular patch of the
// unblurred level image (ICAngles, exact integers), then the angle bin by the exact rule
// kpa::AngleBin of golden/constants.h with the generated Q1.14 boundary tables.
//
// m10 = sum u*I(x+u, y+v), m01 = sum v*I(x+u, y+v) over |v| <= 15, |u| <= umax[|v|] (the
// generated row half-widths). |m10|, |m01| < 2^21 (s22); the boundary products fit in s37.
// The patch is the centre of the square window of the level image it is given (any odd side
// of at least kPatchSide = 31); the describe engine gives its 43x43 raw window (kRawWindowSide).
#pragma once

#include <cstdint>

#include "generated/kpa_tables.h"
#include "golden/constants.h"
#include "hls/kpa_config.h"

namespace kpa::hls {

struct Moments {
  int32_t m10 = 0;  // s22
  int32_t m01 = 0;  // s22
};

// The moments over the patch centred on win[Side / 2][Side / 2].
template <int Side>
inline Moments PatchMoments(const uint8_t win[Side][Side]) {
  static_assert(Side % 2 == 1 && Side >= kPatchSide, "an odd window holding the patch");
  constexpr int kCentre = Side / 2;
  Moments m;
moment_rows:
  for (int v = -kHalfPatch; v <= kHalfPatch; ++v) {
    const int half = kpa::tables::kPatchHalfWidth[v < 0 ? -v : v];
  moment_cols:
    for (int u = -kHalfPatch; u <= kHalfPatch; ++u) {
#pragma HLS PIPELINE II = 1
      if (u >= -half && u <= half) {
        const int i = win[kCentre + v][kCentre + u];
        m.m10 += u * i;
        m.m01 += v * i;
      }
    }
  }
  return m;
}

inline int MomentBin(const Moments& m, int bins) {
  return bins == 32
             ? kpa::AngleBin(m.m10, m.m01, 32, kpa::tables::kBinCos32, kpa::tables::kBinSin32)
             : kpa::AngleBin(m.m10, m.m01, 64, kpa::tables::kBinCos64, kpa::tables::kBinSin64);
}

}  // namespace kpa::hls
