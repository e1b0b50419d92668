// Co-simulation of the tap DDA rtl/kpa_resize_dda.sv on its own (Verilator model) against the
// tap rule of hls/kpa_pyramid.h (hls::ResizeTapOf). kpa_detect's tests check the DDA only on
// ORB's level chains (S / D about 1.2); the registers accept other level sizes, which C-sim
// runs by the same rule, so here the DDA runs every size pair the module's rule covers
// (S >= D >= 1, S < 2D) up to D = 48, the pairs with S close to D and close to 2D at large
// sizes, and seeded random pairs up to 2047: every tap of every destination index, its look-ahead
// (trigger_next_o), ready_o's set-up time and ready_ahead_o against the next cycle's ready_o.
//
// The DDA gives tap d as (trigger_o, weight_o): the source index that completes it and that
// sample's weight, so from the rule's (s, q): (s + 1, q), or (S - 1, 256) when the rule clamps
// (s = S - 1).
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "Vkpa_resize_dda.h"
#include "hls/kpa_pyramid.h"
#include "testbench/rtl/clocked_model.h"

namespace kpa::rtl {
namespace {

using DdaModel = ClockedModel<Vkpa_resize_dda>;

// kpa_resize_dda.sv's header: ready_o is low from the cycle after a size change for 24 cycles.
constexpr int kSetupCycles = 24;
constexpr int kMaxExtent = 2047;  // CoordWidth 11

struct Tap {
  int trigger = 0;
  int weight = 0;
  bool operator==(const Tap& o) const { return trigger == o.trigger && weight == o.weight; }
};

// The rule's tap in the DDA's form.
Tap Expected(int src, int dst, int d) {
  const hls::ResizeTap t = hls::ResizeTapOf(src, dst, d);
  if (t.s == src - 1) return Tap{src - 1, 256};
  return Tap{t.s + 1, t.q};
}

// Tap d clamps only because its rounding carries into s = S - 1 (floor(f) = S - 2, q = 256).
bool ClampsByRounding(int src, int dst, int d) {
  const int64_t a = int64_t{2 * d + 1} * src - dst;
  return hls::ResizeTapOf(src, dst, d).s == src - 1 && a / (2 * dst) == src - 2;
}

class Dda {
 public:
  Dda() : model_("kpa_resize_dda") {
    auto& top = model_.top();
    top.rst_ni = 0;
    top.src_i = 3;  // sizes no test starts with, so that the first pair is a change
    top.dst_i = 2;
    top.restart_i = 0;
    top.advance_i = 0;
    model_.Cycle();
    model_.Cycle();
    top.rst_ni = 1;
    model_.Cycle();
  }

  // Presents new sizes and clocks until ready_o; returns the number of cycles ready_o was low
  // (from the edge that sees the change), or -1 after 200. Checks on the way that
  // ready_ahead_o of each cycle is the next cycle's ready_o.
  int SetSizes(int src, int dst, std::string* error) {
    auto& top = model_.top();
    top.src_i = src;
    top.dst_i = dst;
    top.restart_i = 0;
    top.advance_i = 0;
    bool ahead = false;
    for (int c = 1; c <= 200; ++c) {
      model_.Cycle();
      if (c > 2 && top.ready_o != ahead && error->empty()) {
        std::ostringstream os;
        os << "S " << src << " D " << dst << ": ready_o " << int(top.ready_o) << " in cycle " << c
           << " after ready_ahead_o " << int(ahead);
        *error = os.str();
      }
      ahead = top.ready_ahead_o;
      if (top.ready_o) return c - 1;
    }
    return -1;
  }

  // Restarts at index 0 and advances through every destination index, comparing each tap and
  // its look-ahead with the rule; the first difference goes to error. Counts into
  // rounding_clamps the taps that clamp by the rounding's carry.
  void CheckTaps(int src, int dst, std::string* error, int* rounding_clamps) {
    auto& top = model_.top();
    top.restart_i = 1;
    model_.Cycle();
    top.restart_i = 0;
    for (int d = 0; d < dst; ++d) {
      const Tap got{int(top.trigger_o), int(top.weight_o)};
      const Tap want = Expected(src, dst, d);
      if (ClampsByRounding(src, dst, d)) ++*rounding_clamps;
      const bool next_ok =
          d + 1 == dst || int(top.trigger_next_o) == Expected(src, dst, d + 1).trigger;
      if ((!(got == want) || !next_ok || !top.ready_o) && error->empty()) {
        std::ostringstream os;
        os << "S " << src << " D " << dst << " d " << d << ": trigger " << got.trigger << " weight "
           << got.weight << " next " << int(top.trigger_next_o) << " ready " << int(top.ready_o)
           << ", want trigger " << want.trigger << " weight " << want.weight;
        if (d + 1 < dst) os << " next " << Expected(src, dst, d + 1).trigger;
        *error = os.str();
      }
      if (d + 1 < dst) {
        top.advance_i = 1;
        model_.Cycle();
        top.advance_i = 0;
      }
    }
  }

 private:
  DdaModel model_;
};

// Runs every pair on one model, one after the other (each a size change), and checks the
// set-up time and every tap.
void RunPairs(const std::vector<std::pair<int, int>>& pairs, int* rounding_clamps) {
  Dda dda;
  std::string error;
  for (const auto& [src, dst] : pairs) {
    ASSERT_TRUE(dst >= 1 && src >= dst && src < 2 * dst && src <= kMaxExtent)
        << "S " << src << " D " << dst << " is outside the rule";
    const int setup = dda.SetSizes(src, dst, &error);
    ASSERT_EQ(setup, kSetupCycles) << "S " << src << " D " << dst;
    dda.CheckTaps(src, dst, &error, rounding_clamps);
    ASSERT_EQ(error, "");
  }
}

TEST(RtlDda, EverySizePairUpTo48) {
  std::vector<std::pair<int, int>> pairs;
  for (int dst = 1; dst <= 48; ++dst)
    for (int src = dst; src < 2 * dst; ++src) pairs.emplace_back(src, dst);
  int rounding_clamps = 0;
  RunPairs(pairs, &rounding_clamps);
  EXPECT_EQ(pairs.size(), 1176u);
}

// S = D + 1 ... D + 3 (where a rounding carry clamps the last tap: S / D within 1/256 of 1),
// S = D and S = 2D - 1 at large sizes.
TEST(RtlDda, RatiosNearOneAndTwoAtLargeSizes) {
  std::vector<std::pair<int, int>> pairs;
  for (int dst : {255, 256, 257, 300, 511, 512, 1000, 1023, 1024, 1600, 1919, 1920, 2044}) {
    for (int src : {dst, dst + 1, dst + 2, dst + 3, 2 * dst - 1})
      if (src <= kMaxExtent && src < 2 * dst) pairs.emplace_back(src, dst);
  }
  pairs.emplace_back(2047, 2047);
  pairs.emplace_back(2047, 1024);
  int rounding_clamps = 0;
  RunPairs(pairs, &rounding_clamps);
  // The case that derive1's wrap and ge2 exist for: the rule's rounding carries the last
  // tap's s into S - 1. It occurs here (S = D + 1 for D >= 256, among others).
  EXPECT_GE(rounding_clamps, 10);
}

TEST(RtlDda, SeededRandomPairs) {
  std::mt19937 rng(20261218);
  std::vector<std::pair<int, int>> pairs;
  std::uniform_int_distribution<int> src_of(2, kMaxExtent);
  for (int i = 0; i < 150; ++i) {
    const int src = src_of(rng);
    std::uniform_int_distribution<int> dst_of(src / 2 + 1, src);
    pairs.emplace_back(src, dst_of(rng));
  }
  int rounding_clamps = 0;
  RunPairs(pairs, &rounding_clamps);
}

}  // namespace
}  // namespace kpa::rtl
