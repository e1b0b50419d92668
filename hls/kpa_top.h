// The accelerator's top function (thin layer: interfaces and the order of the passes).
//
//   kpa_accel(in, regs, level_mem, cand_mem, out_mem, status)
//
// Pass 1 (detect, streaming at one pixel a clock): the frame arrives on `in`; the cascade of
// downscalers makes levels 1..n-1; each level's unit scores FAST, suppresses non-maxima,
// drops the border, appends candidates to its region of cand_mem and counts them in its score
// histogram, and writes its level image to level_mem.
// Pass 2 (select + describe, at end of frame): per level the histogram cut-off; candidates
// at or above it, level by level in raster order (the canonical order), get moments, an angle
// bin and a rotated-BRIEF descriptor from their 43x43 window of the level image in memory,
// blurred by the describe engine, and one record each in out_mem while it has room (then
// out_dropped counts; never silent); then the header.
//
// Memory layout (host allocates, driver programs base addresses):
//   level_mem: LevelImagesBytes(regs) bytes, the unblurred level images; level k at
//              LevelOffset(regs, k), row-major, stride level_width[k].
//   cand_mem:  levels * cand_capacity u32 records; level k from k * cand_capacity.
//   out_mem:   OutMemWords(out_capacity) u64 words: the header (count, dropped, flags; written
//              last), then the records (kpa_types.h).
#pragma once

#include <cstdint>

#include "hls/kpa_config.h"
#include "hls/kpa_stream.h"
#include "hls/kpa_types.h"

namespace kpa::hls {

// The input stream of the C-sim top. The testbench writes a whole frame before the call (as
// with hls::stream in C-sim), so its declared depth is a frame; on chip the port is a plain
// AXI4-Stream with no FIFO.
constexpr int kFrameStreamDepth = kMaxWidth * kMaxHeight;
using FrameStream = Stream<AxisPixel, kFrameStreamDepth>;

inline uint32_t LevelOffset(const Regs& regs, int level) {
  uint32_t off = 0;
level_offset:
  for (int k = 0; k < kMaxLevels; ++k)
    if (k < level) off += uint32_t(regs.level_width[k]) * regs.level_height[k];
  return off;
}
inline uint32_t LevelImagesBytes(const Regs& regs) {
  return LevelOffset(regs, regs.levels);
}

// Whether the registers are inside what the accelerator accepts; when not, the
// hardware sets kFlagBadRegs, consumes nothing and writes nothing.
bool RegsValid(const Regs& regs);

#ifndef __SYNTHESIS__
// Driver-side register values for a width x height frame: level sizes by kpa::LevelExtent and
// n_k by kpa::SplitFeatures (ORB's float rules, computed on the host); capacities left 0.
inline Regs MakeRegs(int width, int height, const Params& params) {
  Regs r;
  r.width = uint16_t(width);
  r.height = uint16_t(height);
  r.levels = uint8_t(params.levels);
  r.threshold = uint8_t(params.threshold);
  r.bins = uint8_t(params.bins);
  int per_level[kMaxLevels];
  kpa::SplitFeatures(params.features, params.levels, per_level);
  for (int k = 0; k < params.levels && k < kMaxLevels; ++k) {
    r.level_width[k] = uint16_t(kpa::LevelExtent(width, k));
    r.level_height[k] = uint16_t(kpa::LevelExtent(height, k));
    r.level_features[k] = uint16_t(per_level[k]);
  }
  return r;
}

// The most candidates a w x h level can have after the border drop: NMS keeps at most one
// pixel of every 2x2 block. A cand_capacity of CandidateBound(level 0) never overflows.
inline uint32_t CandidateBound(int w, int h) {
  const int iw = w - 2 * kBorder, ih = h - 2 * kBorder;
  if (iw <= 0 || ih <= 0) return 0;
  return uint32_t((iw + 1) / 2) * uint32_t((ih + 1) / 2);
}
#endif  // __SYNTHESIS__

void kpa_accel(FrameStream& in, const Regs& regs, uint8_t* level_mem, uint32_t* cand_mem,
               uint64_t* out_mem, Status* status);

}  // namespace kpa::hls
