// The accelerator's top function (thin layer: interfaces and the order of the passes).
//
//   kpa_accel(in, regs, level_mem, blur_mem, cand_mem, out_mem, status)
//
// Pass 1 (detect, streaming at one pixel a clock): the frame arrives on `in`; the cascade of
// downscalers makes levels 1..n-1; each level's unit scores FAST, suppresses non-maxima,
// drops the border, appends candidates to its region of cand_mem and counts them in its score
// histogram, and writes its unblurred and blurred image to level_mem and blur_mem.
// Pass 2 (select + describe, at end of frame): per level the histogram cut-off; candidates
// at or above it, level by level in raster order (the canonical order), get moments, an angle
// bin and a rotated-BRIEF descriptor from the level images in memory, and one record each in
// out_mem while it has room (then out_dropped counts; never silent).
//
// Memory layout (host allocates, driver programs base addresses):
//   level_mem, blur_mem: LevelImagesBytes(regs) bytes each; level k at LevelOffset(regs, k),
//                        row-major, stride level_width[k].
//   cand_mem:            levels * cand_capacity u32 records; level k from k * cand_capacity.
//   out_mem:             out_capacity * kRecordWords u64 words.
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

void kpa_accel(FrameStream& in, const Regs& regs, uint8_t* level_mem, uint8_t* blur_mem,
               uint32_t* cand_mem, uint64_t* out_mem, Status* status);

}  // namespace kpa::hls
