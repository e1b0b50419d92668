// Sizes and variants of the accelerator as synthesized (the config layer of the HLS kernels).
//
// Everything that fixes an array size or a loop bound is here, derived from the shared
// contract constants (golden/constants.h). Run-time values (frame size, levels, threshold,
// features wanted, capacities) arrive in kpa::hls::Regs (kpa_types.h).
#pragma once

#include <cstdint>

#include "golden/constants.h"

namespace kpa::hls {

// Frame limits (compile time). 1920 needs 11 bits: every x, y and width below is a u11.
constexpr int kMaxWidth = kpa::kMaxWidth;
constexpr int kMaxHeight = kpa::kMaxHeight;
constexpr int kMaxLevels = kpa::kMaxLevels;
constexpr int kCoordBits = 11;

// Widest level k the RTL's level units are built for (its level_max): a kMaxWidth frame scaled
// by (5/6)^k, rounded down, plus 2; ORB's level width of that frame, kpa::LevelExtent, never
// exceeds it (tested). A LEVEL_WIDTH[k] above it is refused (RegsValid), here as in the RTL.
constexpr int LevelMaxWidth(int k) {
  int64_t num = kMaxWidth, den = 1;
  for (int i = 0; i < k; ++i) {
    num *= 5;
    den *= 6;
  }
  return int(num / den) + 2;
}

// The level chain the accelerator takes: level k at most 5/6 of level k-1 plus 2 pixels in
// each direction (6 n_k <= 5 n_(k-1) + 12). ORB's pyramid (kpa::LevelExtent) is within 5/6
// plus one (tested); the rule bounds the pixel rates of the levels that share a FAST score
// unit. A chain off it is refused (RegsValid), here as in the RTL.
constexpr bool LevelChainStep(int from, int to) {
  return 6 * to <= 5 * from + 12;
}

// FAST score units and the levels they serve: levels 0 and 1 have one each, levels {2, 7},
// {3, 5} and {4, 6} share one (the RTL's kpa_detect: the secondary level's pixels wait in a
// FIFO for the cycles the primary's do not take; docs/sharing.md).
constexpr int kScoreUnits = 5;
constexpr int kScoreUnitOfLevel[kMaxLevels] = {0, 1, 2, 3, 4, 3, 4, 2};

// FAST-9/16 on a 7x7 window: 6 stored lines plus the incoming one.
constexpr int kFastWindow = 2 * kpa::kFastRadius + 1;  // 7
// NMS needs the scores of 3 lines: 2 stored plus the line being scored.
constexpr int kNmsLines = 3;
// The border drop of the contract.
constexpr int kBorder = kpa::kEdgeThreshold;  // 31

// Score histogram of the select stage: one bin per 8-bit FAST score.
constexpr int kScoreBins = 256;

// Orientation patch: rows -15..15 of the radius-15 circle, 31x31 bounding box.
constexpr int kHalfPatch = kpa::kHalfPatch;
constexpr int kPatchSide = 2 * kHalfPatch + 1;  // 31

// Descriptor window on the blurred level image: the rotated pattern reaches at most
// kPatternRadius pixels from the keypoint (the table generator checks this bound).
constexpr int kPatternRadius = 18;
constexpr int kBriefSide = 2 * kPatternRadius + 1;  // 37

// Gaussian 7x7, separable (ORB's float arithmetic done exactly in integers, kpa_blur.h).
constexpr int kBlurTaps = kpa::kBlurSize;  // 7
constexpr int kBlurRadius = kpa::kBlurRadius;

// The unblurred window the describe engine reads around a keypoint: the descriptor window
// plus the blur's reach, so that its blurred interior is the descriptor window.
constexpr int kRawWindowRadius = kPatternRadius + kBlurRadius;  // 21
constexpr int kRawWindowSide = 2 * kRawWindowRadius + 1;        // 43
// Every keypoint passed the border drop, so its raw window lies inside the level image (no
// border reflection), and the orientation patch lies inside the raw window.
static_assert(kBorder >= kRawWindowRadius, "the raw window must stay inside the level image");
static_assert(kRawWindowRadius >= kHalfPatch, "the raw window must hold the orientation patch");
static_assert(kRawWindowSide - 2 * kBlurRadius == kBriefSide,
              "the blurred interior of the raw window is the descriptor window");

// Depth of the line streams between the units of the C-sim model: one line of the widest
// level plus slack. The C-sim schedules the units one line at a time (see docs/hls.md); the
// hardware moves one pixel a clock through the same units and needs only skid registers.
constexpr int kLineStreamDepth = kMaxWidth + 2;

// out_mem: a header of 2 64-bit words (16 bytes), then records of 6 words (48 bytes) each; see
// kpa_types.h.
constexpr int kHeaderWords = 2;
constexpr int kRecordWords = 6;

}  // namespace kpa::hls
