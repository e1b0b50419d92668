// ORB's published BRIEF test pattern for the 31x31 patch (see orb_pattern.cc for its origin and
// licence). Later layers (hls, rtl tables) rotate it per angle bin; the golden model itself
// computes descriptors with cv::ORB::compute, and testbench/golden checks this table against it.
#pragma once

#include <cstdint>

#include "golden/constants.h"

namespace kpa::golden {

// Point i is (kOrbPattern31[i][0], kOrbPattern31[i][1]) = (x, y) in pixels from the keypoint,
// y pointing down. Test t (0..255) sets bit t % 8 of descriptor byte t / 8 when
// I(point 2t) < I(point 2t+1), I being the 7x7 sigma-2 Gaussian-blurred level image sampled at
// the rotated, rounded point (ARCHITECTURE section 4).
extern const int8_t kOrbPattern31[kPatternPoints][2];

}  // namespace kpa::golden
