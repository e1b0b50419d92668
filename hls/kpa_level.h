// The per-level streaming unit of the detect pass: one a level, fed its level's lines in
// order. It holds the 7-line pixel ring of FAST, a 3-line score ring for NMS and the level's
// score histogram, and scores its windows on the FAST score unit of its group (ScoreUnit,
// shared by two levels for levels 2 to 7); it writes each line to the level image in memory and appends candidates
// (after the border drop) to the level's candidate region, counting what does not fit.
//
// Line timing (line y has just arrived): FAST scores line y-3, NMS decides line y-4. Finish()
// decides the last line NMS has not reached (h-4) after the frame.
#pragma once

#include <cstdint>

#include "hls/kpa_config.h"
#include "hls/kpa_fast.h"
#include "hls/kpa_select.h"
#include "hls/kpa_window.h"

namespace kpa::hls {

// Where a level's unit writes.
struct LevelPorts {
  uint8_t* image = nullptr;  // w*h bytes, row-major: the level image
  uint32_t* cand = nullptr;  // candidate region (PackCandidate), `capacity` records
  uint32_t capacity = 0;
};

class LevelUnit {
 public:
  // unit: the FAST score unit of the level's group (kScoreUnitOfLevel).
  void Configure(int w, int h, int threshold, const LevelPorts& ports, ScoreUnit* unit) {
    unit_ = unit;
    w_ = w;
    h_ = h;
    t_ = threshold;
    ports_ = ports;
    next_row_ = 0;
    count_ = 0;
    dropped_ = 0;
    hist_.Clear();
  }

  // Line next_row_ of the level (w_ pixels).
  void PushLine(const uint8_t* line) {
    const int y = next_row_;
    uint8_t* store = ring_.Row(y);
  level_store:
    for (int x = 0; x < kMaxWidth; ++x) {
#pragma HLS PIPELINE II = 1
      if (x < w_) {
        store[x] = line[x];
        ports_.image[y * w_ + x] = line[x];
      }
    }
    unit_->Take(w_);
    if (y >= 2 * kpa::kFastRadius) ScoreLine(y - kpa::kFastRadius);
    if (y >= 2 * kpa::kFastRadius + 1) NmsLine(y - kpa::kFastRadius - 1);
    ++next_row_;
  }

  // After the last line: the line NMS has not reached yet.
  void Finish() {
    if (h_ >= 2 * kpa::kFastRadius + 1) NmsLine(h_ - kpa::kFastRadius - 1);
  }

  int LinesIn() const {
    return next_row_;
  }
  // Candidates after the border drop, and how many of them found no room.
  uint32_t Count() const {
    return count_;
  }
  uint32_t Dropped() const {
    return dropped_;
  }
  const ScoreHistogram& Histogram() const {
    return hist_;
  }

#ifndef __SYNTHESIS__
  // Every NMS survivor of a line before the border drop, for the per-stage FAST test; when
  // set, it is called as sink(ctx, x, y, score). C-sim only.
  void SetNmsSink(void (*sink)(void*, int, int, int), void* ctx) {
    sink_ = sink;
    sink_ctx_ = ctx;
  }
#endif

 private:
  void ScoreLine(int y) {
    uint8_t* out = scores_.Row(y);
    const uint8_t* rows[kFastWindow];
  fast_rows:
    for (int r = 0; r < kFastWindow; ++r) rows[r] = ring_.Row(y - kpa::kFastRadius + r);
  fast_line:
    for (int x = 0; x < kMaxWidth; ++x) {
#pragma HLS PIPELINE II = 1
      if (x < w_) {
        uint8_t s = 0;
        if (x >= kpa::kFastRadius && x < w_ - kpa::kFastRadius && y >= kpa::kFastRadius &&
            y < h_ - kpa::kFastRadius) {
          Window<uint8_t, kFastWindow> win;
          LoadWindow<uint8_t, kFastWindow>(rows, x, &win);
          s = unit_->Score(win, t_);
        }
        out[x] = s;
      }
    }
  }

  // Score at (x, y), 0 where FAST does not score.
  uint8_t ScoreAt(int x, int y) const {
    if (y < kpa::kFastRadius || y >= h_ - kpa::kFastRadius) return 0;
    if (x < 0 || x >= w_) return 0;
    return scores_.At(y, x);
  }

  void NmsLine(int y) {
    if (y < kpa::kFastRadius || y >= h_ - kpa::kFastRadius) return;
  nms_line:
    for (int x = kpa::kFastRadius; x < kMaxWidth; ++x) {
#pragma HLS PIPELINE II = 1
      if (x < w_ - kpa::kFastRadius) {
        uint8_t s3[3][3];
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) s3[r][c] = ScoreAt(x - 1 + c, y - 1 + r);
        if (NmsKeep(s3)) Candidate(x, y, s3[1][1]);
      }
    }
  }

  void Candidate(int x, int y, int score) {
#ifndef __SYNTHESIS__
    if (sink_ != nullptr) sink_(sink_ctx_, x, y, score);
#endif
    if (!InsideBorder(x, y, w_, h_)) return;
    hist_.Add(score);
    if (count_ - dropped_ < ports_.capacity)
      ports_.cand[count_ - dropped_] = PackCandidate(x, y, score);
    else
      ++dropped_;
    ++count_;
  }

  LineRing<uint8_t, kFastWindow, kMaxWidth> ring_;  // 7 x 1920 x u8
  LineRing<uint8_t, kNmsLines, kMaxWidth> scores_;  // 3 x 1920 x u8
  ScoreHistogram hist_;                             // 256 x u20
  ScoreUnit* unit_ = nullptr;
  int w_ = 0, h_ = 0, t_ = 0;
  LevelPorts ports_;
  int next_row_ = 0;
  uint32_t count_ = 0, dropped_ = 0;
#ifndef __SYNTHESIS__
  void (*sink_)(void*, int, int, int) = nullptr;
  void* sink_ctx_ = nullptr;
#endif
};

}  // namespace kpa::hls
