// The describe engine of pass 2: for one kept keypoint (x, y) of a level, fetch the 43x43
// unblurred window around it from the level image in memory (m_axi bursts), blur it into the
// 37x37 descriptor window (blur), compute the moments of its centre patch and the angle bin
// (orient) and the rotated BRIEF on the blurred window (brief).
#pragma once

#include <cstdint>

#include "hls/kpa_blur.h"
#include "hls/kpa_brief.h"
#include "hls/kpa_config.h"
#include "hls/kpa_orient.h"
#include "hls/kpa_types.h"

namespace kpa::hls {

// image: the level's w-wide unblurred image; (x, y) at least kBorder from every edge (the
// border drop), so the raw window lies inside the image (kpa_config.h).
inline void DescribeKeypoint(const uint8_t* image, int w, int x, int y, int bins, Record* rec) {
  uint8_t raw[kRawWindowSide][kRawWindowSide];  // 43 x 43 x u8, unblurred
  uint8_t window[kBriefSide][kBriefSide];       // 37 x 37 x u8, blurred
#pragma HLS ARRAY_PARTITION variable = window dim = 1 factor = 2 cyclic
fetch_window:
  for (int r = 0; r < kRawWindowSide; ++r) {
    for (int c = 0; c < kRawWindowSide; ++c) {
#pragma HLS PIPELINE II = 1
      raw[r][c] = image[(y - kRawWindowRadius + r) * w + (x - kRawWindowRadius + c)];
    }
  }
  BlurWindow(raw, window);
  const Moments m = PatchMoments(raw);
  rec->x = x;
  rec->y = y;
  rec->m10 = m.m10;
  rec->m01 = m.m01;
  rec->bin = MomentBin(m, bins);
  BriefDescriptor(window, rec->bin, bins, rec->desc);
}

}  // namespace kpa::hls
