// Stage 6, brief: the 256 binary tests of ORB's pattern rotated to the keypoint's angle bin,
// on the 7x7-Gaussian-blurred level image (cv::ORB::compute with angle = bin * 360 / B).
//
// Bit t % 8 of byte t / 8 is 1 iff I(p'_2t) < I(p'_2t+1), p' being the generated rotated,
// rounded pattern point of the bin (ORB's own float rotation, done once by the table
// generator). The blurred patch arrives as a 37x37 window (kBriefSide) centred on the
// keypoint; the generator checks every rotated point lies within kPatternRadius = 18.
// Hardware: the window in a dual-port memory, one test (two reads) a clock, 256 clocks.
#pragma once

#include <cstdint>

#include "generated/kpa_tables.h"
#include "golden/constants.h"
#include "hls/kpa_config.h"

namespace kpa::hls {

static_assert(kpa::tables::kRotatedPatternRadius <= kPatternRadius,
              "the descriptor window must hold every rotated pattern point");

inline void BriefDescriptor(const uint8_t patch[kBriefSide][kBriefSide], int bin, int bins,
                            uint8_t desc[kpa::kDescriptorBytes]) {
  const int8_t(*pattern)[2] =
      bins == 32 ? kpa::tables::kRotatedPattern32[bin] : kpa::tables::kRotatedPattern64[bin];
brief_bytes:
  for (int byte = 0; byte < kpa::kDescriptorBytes; ++byte) {
    uint8_t v = 0;
  brief_bits:
    for (int bit = 0; bit < 8; ++bit) {
#pragma HLS PIPELINE II = 1
      const int t = 8 * byte + bit;
      const int8_t* p0 = pattern[2 * t];
      const int8_t* p1 = pattern[2 * t + 1];
      const int i0 = patch[kPatternRadius + p0[1]][kPatternRadius + p0[0]];
      const int i1 = patch[kPatternRadius + p1[1]][kPatternRadius + p1[0]];
      if (i0 < i1) v = uint8_t(v | (1u << bit));
    }
    desc[byte] = v;
  }
}

}  // namespace kpa::hls
