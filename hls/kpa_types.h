// Interface types of the accelerator tops: the pixel stream beat, the control registers, the
// status registers, and the packed candidate and output records in host memory. The RTL
// mirrors these layouts (docs/hls.md, "Interfaces").
#pragma once

#include <cstdint>

#include "hls/kpa_config.h"

namespace kpa::hls {

// One beat of the AXI4-Stream video input: one 8-bit pixel, tuser = start of frame (first
// pixel), tlast = end of line (last pixel of each line).
struct AxisPixel {
  uint8_t data = 0;
  bool user = false;
  bool last = false;
};

// Control registers (AXI4-Lite), written by the driver before start.
struct Regs {
  uint16_t width = 0;     // u11, level-0 pixels, kMinWidth..kMaxWidth
  uint16_t height = 0;    // u11, level-0 lines, kMinHeight..kMaxHeight
  uint8_t levels = 0;     // u4, 1..kMaxLevels
  uint8_t threshold = 0;  // u8, FAST threshold 1..255
  uint8_t bins = 0;       // u7, 32 or 64
  // Level sizes, kpa::LevelExtent(width|height, k), computed by the driver (level 0 = frame).
  uint16_t level_width[kMaxLevels] = {};
  uint16_t level_height[kMaxLevels] = {};
  // Features wanted per level n_k, kpa::SplitFeatures, computed by the driver. u16.
  uint16_t level_features[kMaxLevels] = {};
  uint32_t cand_capacity = 0;  // candidate records per level region of cand_mem
  uint32_t out_capacity = 0;   // output records out_mem has room for
};

// Status flags (Status::flags).
constexpr uint32_t kFlagOutOverflow = 1u << 0;   // out_mem full: out_dropped records lost
constexpr uint32_t kFlagCandOverflow = 1u << 1;  // a level's cand_mem region full
constexpr uint32_t kFlagBadStream = 1u << 2;     // tuser/tlast not where the size says
constexpr uint32_t kFlagBadRegs = 1u << 3;       // registers outside what is allowed; no run

// Status registers, read by the driver after done.
struct Status {
  uint32_t flags = 0;
  uint32_t out_count = 0;                  // records written to out_mem
  uint32_t out_dropped = 0;                // kept keypoints that found no room in out_mem
  uint32_t cand_count[kMaxLevels] = {};    // candidates after the border drop, per level
  uint32_t cand_dropped[kMaxLevels] = {};  // of those, not stored (cand_mem region full)
  uint16_t cutoff[kMaxLevels] = {};        // u9 score cut-off per level (256: keep none)
  uint32_t kept[kMaxLevels] = {};          // keypoints kept per level (written or dropped)
  uint32_t stream_errors = 0;              // beats whose tuser/tlast were wrong
};

// Candidate record in cand_mem (one u32): x[10:0], y[21:11], score[29:22].
inline uint32_t PackCandidate(int x, int y, int score) {
  return uint32_t(x) | (uint32_t(y) << 11) | (uint32_t(score) << 22);
}
inline int CandidateX(uint32_t c) {
  return int(c & 0x7ff);
}
inline int CandidateY(uint32_t c) {
  return int((c >> 11) & 0x7ff);
}
inline int CandidateScore(uint32_t c) {
  return int((c >> 22) & 0xff);
}

// out_mem: the header (kHeaderWords words), then record i at word kHeaderWords + kRecordWords*i
// (byte 16 + 48 i). OutMemWords(capacity) words in all.
inline uint64_t OutMemWords(uint32_t out_capacity) {
  return kHeaderWords + uint64_t(out_capacity) * kRecordWords;
}

// Header at the start of out_mem, kHeaderWords (2) little-endian u64 words = 16 bytes, written
// after the last record of a frame (a host that clears it before the start sees it only once
// the records are in memory); not written for a frame refused with kFlagBadRegs:
//   word 0: out_count [31:0], out_dropped [63:32]   (as the status registers)
//   word 1: flags [31:0], kHeaderMagic [63:32]
// The magic is the bytes 'K' 'P' 'A' '1' in memory order.
constexpr uint32_t kHeaderMagic = 0x3141504Bu;

struct Header {
  uint32_t out_count = 0, out_dropped = 0, flags = 0, magic = 0;
};

inline void PackHeader(uint32_t out_count, uint32_t out_dropped, uint32_t flags, uint64_t* w) {
  w[0] = uint64_t(out_count) | (uint64_t(out_dropped) << 32);
  w[1] = uint64_t(flags) | (uint64_t(kHeaderMagic) << 32);
}

inline Header UnpackHeader(const uint64_t* w) {
  Header h;
  h.out_count = uint32_t(w[0] & 0xffffffffu);
  h.out_dropped = uint32_t(w[0] >> 32);
  h.flags = uint32_t(w[1] & 0xffffffffu);
  h.magic = uint32_t(w[1] >> 32);
  return h;
}

// Output record in out_mem, kRecordWords (6) little-endian u64 words = 48 bytes:
//   word 0: x[15:0] y[31:16] level[39:32] score[47:40] bin[55:48], bits 63:56 zero
//   word 1: m10 (s32) [31:0], m01 (s32) [63:32]
//   words 2..5: descriptor bytes 0..31, byte i at bits 8*(i%8) of word 2 + i/8
struct Record {
  int x = 0, y = 0, level = 0, score = 0, bin = 0;
  int32_t m10 = 0, m01 = 0;
  uint8_t desc[kpa::kDescriptorBytes] = {};
};

inline void PackRecord(const Record& r, uint64_t* w) {
  w[0] = uint64_t(uint16_t(r.x)) | (uint64_t(uint16_t(r.y)) << 16) |
         (uint64_t(uint8_t(r.level)) << 32) | (uint64_t(uint8_t(r.score)) << 40) |
         (uint64_t(uint8_t(r.bin)) << 48);
  w[1] = uint64_t(uint32_t(r.m10)) | (uint64_t(uint32_t(r.m01)) << 32);
pack_desc:
  for (int i = 0; i < 4; ++i) {
    uint64_t v = 0;
    for (int b = 0; b < 8; ++b) v |= uint64_t(r.desc[8 * i + b]) << (8 * b);
    w[2 + i] = v;
  }
}

inline Record UnpackRecord(const uint64_t* w) {
  Record r;
  r.x = int(w[0] & 0xffff);
  r.y = int((w[0] >> 16) & 0xffff);
  r.level = int((w[0] >> 32) & 0xff);
  r.score = int((w[0] >> 40) & 0xff);
  r.bin = int((w[0] >> 48) & 0xff);
  r.m10 = int32_t(uint32_t(w[1] & 0xffffffffu));
  r.m01 = int32_t(uint32_t(w[1] >> 32));
  for (int i = 0; i < 4; ++i)
    for (int b = 0; b < 8; ++b) r.desc[8 * i + b] = uint8_t(w[2 + i] >> (8 * b));
  return r;
}

}  // namespace kpa::hls
