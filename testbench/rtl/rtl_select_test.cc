// Co-simulation of rtl/kpa_select.sv on its own (Verilator model, CandDepth 1024): one level's
// candidate memory, score histogram, floor and cut-off, on candidate streams that kpa_detect's
// tests cannot aim: scores crowded into a few bins and features from 1 to 200, so that the
// floor steps hundreds of times a frame, and candidates as close as the module takes them (two
// cycles apart), so that increments land in the cycle of a step and the cycle after it, at the
// floor's bin and the one above. Each frame is checked against ORB's retainBest computed here
// from the whole stream (the n-th best score and every candidate that ties with it), and the
// module's own assertions (a_above, a_inc_above, a_floor_below_cutoff, ...) run on every cycle.
// All frames of a test run on one model, one after the other (each from start_i).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "Vkpa_select.h"
#include "testbench/rtl/clocked_model.h"
#include "testbench/rtl/wide_field.h"

namespace kpa::rtl {
namespace {

constexpr int kDepth = 1024;  // -GCandDepth of select.cmake
constexpr int kLanes = 4;     // kpa_select's default
constexpr int kRecBits = 30;  // {score[7:0], y[10:0], x[10:0]}

struct Cand {
  int x = 0;
  int y = 0;
  int score = 0;
  bool operator==(const Cand& o) const { return x == o.x && y == o.y && score == o.score; }
};

struct Result {
  int stored = 0;  // count_o
  uint32_t counted = 0;
  uint32_t dropped = 0;
  bool overflow = false;
  int cutoff = 0;
  bool keep_none = false;
  int kept = 0;
  std::vector<Cand> memory;  // the stored candidates, in memory order
};

// ORB's retainBest on scores: the cut-off (the n-th best score, 0 when there are fewer than n)
// and the number kept (those at or above it).
struct Best {
  int cutoff = 0;
  int kept = 0;
};
Best RetainBest(const std::vector<Cand>& cands, int n) {
  if (n == 0) return {0, 0};
  if (int(cands.size()) < n) return {0, int(cands.size())};
  std::vector<int> s;
  for (const Cand& c : cands) s.push_back(c.score);
  std::nth_element(s.begin(), s.begin() + (n - 1), s.end(), std::greater<int>());
  const int cutoff = s[n - 1];
  return {cutoff, int(std::count_if(cands.begin(), cands.end(),
                                    [&](const Cand& c) { return c.score >= cutoff; }))};
}

std::vector<Cand> AtOrAbove(const std::vector<Cand>& cands, int cutoff) {
  std::vector<Cand> out;
  for (const Cand& c : cands) {
    if (c.score >= cutoff) out.push_back(c);
  }
  return out;
}

class Select {
 public:
  Select() : model_("kpa_select") {
    auto& top = model_.top();
    top.rst_ni = 0;
    top.start_i = 0;
    top.cand_valid_i = 0;
    top.scan_i = 0;
    top.rd_en_i = 0;
    top.capacity_i = kDepth;
    top.features_i = 0;
    model_.Cycle();
    model_.Cycle();
    top.rst_ni = 1;
    model_.Cycle();
  }

  // One frame: start, the candidates (gaps[i] idle cycles more than the least after candidate
  // i), the scan, then every stored candidate read back.
  Result Frame(const std::vector<Cand>& cands, const std::vector<int>& gaps, int features,
               int capacity) {
    auto& top = model_.top();
    top.capacity_i = capacity;
    top.features_i = features;
    top.start_i = 1;
    model_.Cycle();
    top.start_i = 0;
    for (size_t i = 0; i < cands.size(); ++i) {
      top.cand_valid_i = 1;
      top.cand_x_i = cands[i].x;
      top.cand_y_i = cands[i].y;
      top.cand_score_i = cands[i].score;
      model_.Cycle();
      top.cand_valid_i = 0;
      for (int g = 0; g <= gaps[i]; ++g) model_.Cycle();
    }
    for (int c = 0; c < 8; ++c) model_.Cycle();  // the histogram's last increment written
    top.scan_i = 1;
    model_.Cycle();
    top.scan_i = 0;
    int wait = 0;
    while (top.scan_busy_o && wait < 400) {
      model_.Cycle();
      ++wait;
    }
    EXPECT_LT(wait, 400) << "the scan did not end";

    Result r;
    r.stored = int(top.count_o);
    r.counted = top.counted_o;
    r.dropped = top.dropped_o;
    r.overflow = top.overflow_o;
    r.cutoff = int(top.cutoff_o);
    r.keep_none = top.keep_none_o;
    r.kept = int(top.kept_o);

    // Row k at rd_idx_i in cycle k is on rd_data_o after the edge of cycle k + 1.
    const int rows = (r.stored + kLanes - 1) / kLanes;
    for (int k = 0; k <= rows; ++k) {
      top.rd_en_i = k < rows;
      top.rd_idx_i = k < rows ? k : 0;
      model_.Cycle();
      if (k == 0) continue;
      for (int j = 0; j < kLanes && (k - 1) * kLanes + j < r.stored; ++j) {
        const uint32_t rec = uint32_t(GetField(top.rd_data_o, kRecBits * j, kRecBits));
        r.memory.push_back(Cand{int(rec & 0x7ff), int((rec >> 11) & 0x7ff), int(rec >> 22)});
      }
    }
    top.rd_en_i = 0;
    model_.Cycle();
    return r;
  }

 private:
  ClockedModel<Vkpa_select> model_;
};

// Candidates at distinct positions in raster order, scores from score(i, rng); gaps of 0 (two
// cycles apart) three times in four, else 1..6.
struct Stream {
  std::vector<Cand> cands;
  std::vector<int> gaps;
};
template <typename ScoreFn>
Stream MakeStream(int n, uint32_t seed, ScoreFn score) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> gap(1, 6), quarter(0, 3);
  Stream s;
  for (int i = 0; i < n; ++i) {
    s.cands.push_back(Cand{(i * 7) % 2000, i / 200, score(i, rng)});
    s.gaps.push_back(quarter(rng) == 0 ? gap(rng) : 0);
  }
  return s;
}

// A frame whose every candidate that ORB keeps must be stored: the cut-off and kept count
// equal retainBest over the whole stream, nothing is dropped, and the stored candidates at or
// above the cut-off are exactly the stream's, in order.
void ExpectExact(Select& sel, const Stream& s, int features, const std::string& what) {
  SCOPED_TRACE(what);
  const Result r = sel.Frame(s.cands, s.gaps, features, kDepth);
  const Best want = RetainBest(s.cands, features);
  EXPECT_EQ(r.dropped, 0u);
  EXPECT_FALSE(r.overflow);
  EXPECT_EQ(r.counted, uint32_t(s.cands.size()));
  EXPECT_EQ(r.keep_none, features == 0);
  EXPECT_EQ(r.kept, want.kept);
  if (features == 0) return;
  EXPECT_EQ(r.cutoff, want.cutoff);
  EXPECT_TRUE(AtOrAbove(r.memory, want.cutoff) == AtOrAbove(s.cands, want.cutoff))
      << AtOrAbove(r.memory, want.cutoff).size() << " stored at or above the cut-off, want "
      << want.kept;
}

// Scores in a few bins, 3,000 candidates, features from 1 to 200: the floor climbs to the
// cut-off within the first candidates and steps again as the counts above it grow, and the
// memory holds far fewer than the stream (the floor's purpose) with the exact kept set.
TEST(RtlSelect, FloorStepsOnCrowdedScores) {
  Select sel;
  uint32_t seed = 1;
  for (int lo : {20, 100, 240}) {
    for (int features : {1, 5, 40, 200}) {
      const int hi = std::min(255, lo + 12);
      const Stream s = MakeStream(3000, seed++, [&](int, std::mt19937& rng) {
        return std::uniform_int_distribution<int>(lo, hi)(rng);
      });
      ExpectExact(sel, s, features,
                  "scores " + std::to_string(lo) + ".." + std::to_string(hi) + ", features " +
                      std::to_string(features));
    }
  }
}

// Scores over the whole range, and falling along the raster (the floor rises at once and
// then holds), and every candidate at one score (the floor stops just below it; all tie).
TEST(RtlSelect, FloorOnWideFallingAndTiedScores) {
  Select sel;
  const Stream wide = MakeStream(3000, 11, [](int, std::mt19937& rng) {
    return std::uniform_int_distribution<int>(0, 255)(rng);
  });
  // (With uniform scores the floor stores about n (1 + ln(N / n)) of N: at n = 500 some 1,400,
  // more than the memory, which RisingScoresOverflowFlaggedAndCounted covers.)
  for (int features : {1, 100, 200}) {
    ExpectExact(sel, wide, features, "wide, features " + std::to_string(features));
  }
  const Stream falling = MakeStream(3000, 12, [](int i, std::mt19937& rng) {
    return std::max(0, 250 - i / 12 - std::uniform_int_distribution<int>(0, 3)(rng));
  });
  ExpectExact(sel, falling, 150, "falling");
  const Stream tied = MakeStream(900, 13, [](int, std::mt19937&) { return 30; });
  ExpectExact(sel, tied, 10, "tied");
  // Fewer candidates than features: the floor stays at 0 and all are kept.
  ExpectExact(sel, MakeStream(50, 14, [](int i, std::mt19937&) { return 20 + i % 3; }), 60,
              "fewer than wanted");
  // No features wanted: nothing kept (the floor climbs to 255 and stores almost nothing).
  ExpectExact(sel, wide, 0, "no features");
}

// Rising scores defeat the floor (each candidate is above it): the memory fills, the rest are
// counted as dropped and flagged, and the cut-off is retainBest of what was stored.
TEST(RtlSelect, RisingScoresOverflowFlaggedAndCounted) {
  Select sel;
  const Stream rising = MakeStream(2000, 21, [](int i, std::mt19937& rng) {
    return std::min(255, 5 + i / 9 + std::uniform_int_distribution<int>(0, 2)(rng));
  });
  const int capacity = 300;
  const int features = 50;
  const Result r = sel.Frame(rising.cands, rising.gaps, features, capacity);
  EXPECT_EQ(r.stored, capacity);
  EXPECT_TRUE(r.overflow);
  EXPECT_GT(r.dropped, 0u);
  EXPECT_EQ(r.counted + r.dropped, uint32_t(rising.cands.size()));
  // The stored candidates are stream candidates, in stream order.
  size_t at = 0;
  for (const Cand& c : r.memory) {
    while (at < rising.cands.size() && !(rising.cands[at] == c)) ++at;
    ASSERT_LT(at, rising.cands.size()) << "a stored candidate out of order or not sent";
    ++at;
  }
  const Best want = RetainBest(r.memory, features);
  EXPECT_EQ(r.cutoff, want.cutoff);
  EXPECT_EQ(r.kept, want.kept);
  // The next frame on the same model starts clean.
  const Stream s = MakeStream(1000, 22, [](int, std::mt19937& rng) {
    return std::uniform_int_distribution<int>(30, 40)(rng);
  });
  ExpectExact(sel, s, 25, "after the overflow");
}

}  // namespace
}  // namespace kpa::rtl
