// Stage 6, brief: the 256 binary tests of ORB's pattern rotated to the keypoint's angle bin,
// on the 7x7-Gaussian-blurred level image (cv::ORB::compute with angle = bin * 360 / B).
//
// Bit t % 8 of byte t / 8 is 1 iff I(p'_2t) < I(p'_2t+1), p' being the generated rotated,
// rounded pattern point of the bin (ORB's own float rotation, done once by the table
// generator). The blurred patch arrives as a 37x37 window (kBriefSide) centred on the
// keypoint, blurred by the describe engine (kpa_blur.h, BlurWindow); the generator checks every
// rotated point lies within kPatternRadius = 18.
// Hardware: the window in a dual-port memory, one test (two reads) a clock, 256 clocks.
//
// The pattern is one quarter of the 64-bin table (kRotatedPatternQuarter, bins 0..15): bin b of
// 64 is bin b % 16 turned b / 16 quarter turns, (x, y) -> (-y, x) each, and bin b of 32 is bin
// 2b of 64. The table generator proves both for every point; the turn is a swap and negations
// of the table's two 8-bit coordinates, the same for the whole keypoint.
#pragma once

#include <cstdint>

#include "generated/kpa_tables.h"
#include "golden/constants.h"
#include "hls/kpa_config.h"

namespace kpa::hls {

static_assert(kpa::tables::kRotatedPatternRadius <= kPatternRadius,
              "the descriptor window must hold every rotated pattern point");

// Point i of the rotated pattern of bin `bin64` of the 64-bin table, from the quarter table.
inline void PatternPoint(int bin64, int i, int* x, int* y) {
  const int8_t* q = kpa::tables::kRotatedPatternQuarter[bin64 % kpa::kPatternQuarterBins][i];
  const int qx = q[0], qy = q[1];
  switch ((bin64 / kpa::kPatternQuarterBins) & 3) {
    case 0:
      *x = qx, *y = qy;
      break;
    case 1:
      *x = -qy, *y = qx;
      break;
    case 2:
      *x = -qx, *y = -qy;
      break;
    default:
      *x = qy, *y = -qx;
      break;
  }
}

inline void BriefDescriptor(const uint8_t patch[kBriefSide][kBriefSide], int bin, int bins,
                            uint8_t desc[kpa::kDescriptorBytes]) {
  const int bin64 = bins == 32 ? 2 * bin : bin;
brief_bytes:
  for (int byte = 0; byte < kpa::kDescriptorBytes; ++byte) {
    uint8_t v = 0;
  brief_bits:
    for (int bit = 0; bit < 8; ++bit) {
#pragma HLS PIPELINE II = 1
      const int t = 8 * byte + bit;
      int x0, y0, x1, y1;
      PatternPoint(bin64, 2 * t, &x0, &y0);
      PatternPoint(bin64, 2 * t + 1, &x1, &y1);
      const int i0 = patch[kPatternRadius + y0][kPatternRadius + x0];
      const int i1 = patch[kPatternRadius + y1][kPatternRadius + x1];
      if (i0 < i1) v = uint8_t(v | (1u << bit));
    }
    desc[byte] = v;
  }
}

}  // namespace kpa::hls
