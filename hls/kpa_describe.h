// The describe engine of pass 2: for one kept keypoint (x, y) of a level, fetch the 31x31
// unblurred patch and the 37x37 blurred window from the level images in memory (m_axi
// bursts), compute the moments and angle bin (orient) and the rotated BRIEF (brief).
#pragma once

#include <cstdint>

#include "hls/kpa_brief.h"
#include "hls/kpa_config.h"
#include "hls/kpa_orient.h"
#include "hls/kpa_types.h"

namespace kpa::hls {

// image, blurred: the level's w-wide images; (x, y) at least kBorder from every edge.
inline void DescribeKeypoint(const uint8_t* image, const uint8_t* blurred, int w, int x, int y,
                             int bins, Record* rec) {
  uint8_t patch[kPatchSide][kPatchSide];   // 31 x 31 x u8
  uint8_t window[kBriefSide][kBriefSide];  // 37 x 37 x u8
#pragma HLS ARRAY_PARTITION variable = window dim = 1 factor = 2 cyclic
fetch_patch:
  for (int r = 0; r < kPatchSide; ++r) {
    for (int c = 0; c < kPatchSide; ++c) {
#pragma HLS PIPELINE II = 1
      patch[r][c] = image[(y - kHalfPatch + r) * w + (x - kHalfPatch + c)];
    }
  }
fetch_window:
  for (int r = 0; r < kBriefSide; ++r) {
    for (int c = 0; c < kBriefSide; ++c) {
#pragma HLS PIPELINE II = 1
      window[r][c] = blurred[(y - kPatternRadius + r) * w + (x - kPatternRadius + c)];
    }
  }
  const Moments m = PatchMoments(patch);
  rec->x = x;
  rec->y = y;
  rec->m10 = m.m10;
  rec->m01 = m.m01;
  rec->bin = MomentBin(m, bins);
  BriefDescriptor(window, rec->bin, bins, rec->desc);
}

}  // namespace kpa::hls
