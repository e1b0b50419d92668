// The accelerator's top (see kpa_top.h): interfaces, the two passes, nothing else.
#include "hls/kpa_top.h"

#include "hls/kpa_describe.h"
#include "hls/kpa_level.h"
#include "hls/kpa_pyramid.h"
#include "hls/kpa_select.h"

namespace kpa::hls {

bool RegsValid(const Regs& r) {
  if (r.width < kpa::kMinWidth || r.width > kMaxWidth) return false;
  if (r.height < kpa::kMinHeight || r.height > kMaxHeight) return false;
  if (r.levels < 1 || r.levels > kMaxLevels) return false;
  if (r.threshold < kpa::kMinThreshold) return false;  // u8: <= 255 by width
  if (r.bins != 32 && r.bins != 64) return false;
  if (r.level_width[0] != r.width || r.level_height[0] != r.height) return false;
check_levels:
  for (int k = 1; k < kMaxLevels; ++k) {
    if (k < r.levels) {
      // Each level strictly smaller than the one it is made from, and at least the 7x7 window.
      if (r.level_width[k] >= r.level_width[k - 1] || r.level_width[k] < kFastWindow) return false;
      if (r.level_width[k] > LevelMaxWidth(k)) return false;  // wider than its line buffers
      if (r.level_height[k] >= r.level_height[k - 1] || r.level_height[k] < kFastWindow)
        return false;
      // At most 5/6 of the level before plus 2 pixels in each direction (ORB's pyramid is
      // within 5/6 plus one): the level rates the shared FAST score units are sized for.
      if (!LevelChainStep(r.level_width[k - 1], r.level_width[k]) ||
          !LevelChainStep(r.level_height[k - 1], r.level_height[k]))
        return false;
    }
  }
  return true;
}

void kpa_accel(FrameStream& in, const Regs& regs, uint8_t* level_mem, uint32_t* cand_mem,
               uint64_t* out_mem, Status* status) {
#pragma HLS INTERFACE axis port = in
#pragma HLS INTERFACE s_axilite port = regs bundle = control
#pragma HLS INTERFACE m_axi port = level_mem offset = slave bundle = gmem_level
#pragma HLS INTERFACE m_axi port = cand_mem offset = slave bundle = gmem_cand
#pragma HLS INTERFACE m_axi port = out_mem offset = slave bundle = gmem_out
#pragma HLS INTERFACE s_axilite port = status bundle = control
#pragma HLS INTERFACE s_axilite port = return bundle = control
  static LevelUnit units[kMaxLevels];
  static ScoreUnit score_units[kScoreUnits];  // levels {2, 7}, {3, 5}, {4, 6} share one
  static Downscaler down[kMaxLevels];  // down[k] makes level k from level k-1 (k >= 1)
  static Stream<uint8_t, kLineStreamDepth> lines[kMaxLevels];
  static uint8_t line[kMaxLevels][kMaxWidth];  // the line a unit is working on
#pragma HLS STREAM variable = lines depth = kLineStreamDepth
#pragma HLS ARRAY_PARTITION variable = units complete
#pragma HLS ARRAY_PARTITION variable = score_units complete
#pragma HLS ARRAY_PARTITION variable = down complete

  Status st;
  if (!RegsValid(regs)) {
    st.flags = kFlagBadRegs;
    *status = st;
    return;
  }
  const int levels = regs.levels;

configure:
  for (int u = 0; u < kScoreUnits; ++u) score_units[u].Clear();
  for (int k = 0; k < kMaxLevels; ++k) {
    if (k < levels) {
      LevelPorts p;
      const uint32_t off = LevelOffset(regs, k);
      p.image = level_mem + off;
      p.cand = cand_mem + uint32_t(k) * regs.cand_capacity;
      p.capacity = regs.cand_capacity;
      units[k].Configure(regs.level_width[k], regs.level_height[k], regs.threshold, p,
                         &score_units[kScoreUnitOfLevel[k]]);
      if (k >= 1)
        down[k].Configure(regs.level_width[k - 1], regs.level_height[k - 1], regs.level_width[k],
                          regs.level_height[k]);
    }
  }

  // ---- Pass 1: detect, streaming. -------------------------------------------------------
frame_lines:
  for (int y = 0; y < kMaxHeight; ++y) {
    if (y >= regs.height) break;
  frame_pixels:
    for (int x = 0; x < kMaxWidth; ++x) {
#pragma HLS PIPELINE II = 1
      if (x < regs.width) {
        const AxisPixel px = in.read();
        const bool sof = (x == 0 && y == 0);
        const bool eol = (x == regs.width - 1);
        if (px.user != sof || px.last != eol) ++st.stream_errors;
        lines[0].write(px.data);
      }
    }
    // The cascade: each level takes the line in its stream; its downscaler may complete a
    // line of the next level.
  cascade:
    for (int k = 0; k < kMaxLevels; ++k) {
      if (k < levels && lines[k].size() > 0) {
        const int w = regs.level_width[k];
        for (int x = 0; x < w; ++x) line[k][x] = lines[k].read();
        units[k].PushLine(line[k]);
        if (k + 1 < levels) {
          uint8_t next[kMaxWidth];
          int next_row = 0;
          if (down[k + 1].PushLine(line[k], next, &next_row)) {
            for (int x = 0; x < regs.level_width[k + 1]; ++x) lines[k + 1].write(next[x]);
          }
        }
      }
    }
  }
finish:
  for (int k = 0; k < kMaxLevels; ++k) {
    if (k < levels) {
#ifndef __SYNTHESIS__
      if (units[k].LinesIn() != regs.level_height[k] || !lines[k].empty())
        CsimFail("a level did not receive exactly its lines", "lines");
#endif
      units[k].Finish();
    }
  }
#ifndef __SYNTHESIS__
  for (int u = 0; u < kScoreUnits; ++u) {
    if (score_units[u].Pixels() > uint32_t(regs.width) * uint32_t(regs.height))
      CsimFail("a FAST score unit has more level pixels than the frame has input pixels",
               "score unit");
  }
#endif
  if (st.stream_errors != 0) st.flags |= kFlagBadStream;

  // ---- Pass 2: select + describe. ---------------------------------------------------------
describe_levels:
  for (int k = 0; k < kMaxLevels; ++k) {
    if (k >= levels) break;
    uint32_t kept = 0;
    const int cutoff = units[k].Histogram().Cutoff(regs.level_features[k], &kept);
    st.cutoff[k] = uint16_t(cutoff);
    st.kept[k] = kept;
    st.cand_count[k] = units[k].Count();
    st.cand_dropped[k] = units[k].Dropped();
    if (units[k].Dropped() != 0) st.flags |= kFlagCandOverflow;
    const uint32_t stored = units[k].Count() - units[k].Dropped();
    const uint32_t off = LevelOffset(regs, k);
    const uint32_t* cand = cand_mem + uint32_t(k) * regs.cand_capacity;
  describe_candidates:
    for (uint32_t i = 0; i < stored; ++i) {
      const uint32_t c = cand[i];
      const int score = CandidateScore(c);
      if (score < cutoff) continue;
      if (st.out_count >= regs.out_capacity) {
        ++st.out_dropped;
        st.flags |= kFlagOutOverflow;
        continue;
      }
      Record rec;
      DescribeKeypoint(level_mem + off, regs.level_width[k], CandidateX(c), CandidateY(c),
                       regs.bins, &rec);
      rec.level = k;
      rec.score = score;
      PackRecord(rec, out_mem + kHeaderWords + uint64_t(st.out_count) * kRecordWords);
      ++st.out_count;
    }
  }
  // The header last: once it is in memory, so are the records.
  PackHeader(st.out_count, st.out_dropped, st.flags, out_mem);
  *status = st;
}

}  // namespace kpa::hls
