// Co-simulation of rtl/kpa_ram_ecp5.sv, the DP16KD form of kpa_ram with OutReg = 1 that
// scripts/fpga-report's ECP5 synthesis uses (KPA_ECP5_EBR), on the DP16KD model
// testbench/rtl/dp16kd_model.sv, against the generic kpa_ram: kpa_ram_ecp5_tb.sv runs both for
// six shapes (every DP16KD width) on the same traffic and flags any cycle whose outputs differ.
// The harness also checks the generic RAM of shape 0 (48 x 1920) against a memory of its own:
// read latency 2, the output held between reads.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "Vkpa_ram_ecp5_tb.h"
#include "testbench/rtl/clocked_model.h"

namespace kpa::rtl {
namespace {

constexpr int kAddrSpace = 16384;  // waddr_i / raddr_i: 14 bits, taken modulo each depth
constexpr int kShape0Depth = 1920;
constexpr uint64_t kMask48 = (uint64_t{1} << 48) - 1;

using RamModel = ClockedModel<Vkpa_ram_ecp5_tb>;

void RunTraffic(uint64_t seed, int cycles, double write_prob, double read_prob) {
  RamModel model("kpa_ram_ecp5_tb");
  auto& top = model.top();
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution write(write_prob), read(read_prob);
  std::uniform_int_distribution<int> addr(0, kAddrSpace - 1);

  // Fill every address of every shape first, so that every read returns written data.
  std::vector<uint64_t> mem0(kShape0Depth, 0);
  for (int a = 0; a < kAddrSpace; ++a) {
    const uint64_t data = rng() & kMask48;
    top.we_i = 1;
    top.waddr_i = a;
    top.wdata_i = data;
    top.re_i = 0;
    model.Cycle();
    mem0[a % kShape0Depth] = data;
  }

  // Then random writes and reads.
  uint64_t latch = 0;  // shape 0's read latch (the data of its last read) ...
  bool latch_valid = false;  // ... once there was one
  int reads = 0, changes = 0;
  uint64_t last_seen = 0;
  for (int c = 0; c < cycles; ++c) {
    const bool we = write(rng), re = read(rng);
    const int wa = addr(rng), ra = addr(rng);
    const uint64_t data = rng() & kMask48;
    top.we_i = we;
    top.waddr_i = wa;
    top.wdata_i = data;
    top.re_i = re;
    top.raddr_i = ra;
    model.Cycle();
    // Shape 0 after this edge: the output register took the latch of before the edge.
    const uint64_t expect = latch;
    const bool checked = latch_valid;
    if (re) {
      latch = mem0[ra % kShape0Depth];
      latch_valid = true;
      ++reads;
    }
    // The tb drops a write to the address read in the same cycle (for each shape).
    const bool collide0 = re && (wa % kShape0Depth) == (ra % kShape0Depth);
    if (we && !collide0) mem0[wa % kShape0Depth] = data;
    if (checked) {
      ASSERT_EQ(top.rdata0_o, expect)
          << "shape 0 (generic kpa_ram, 48 x 1920) at traffic cycle " << c;
      if (top.rdata0_o != last_seen) ++changes;
      last_seen = top.rdata0_o;
    }
    ASSERT_EQ(top.mismatch_o, 0u)
        << "kpa_ram_ecp5 differs from kpa_ram at traffic cycle " << c
        << "; bit k = shape k (kpa_ram_ecp5_tb.sv lists them)";
  }
  EXPECT_GT(reads, cycles * read_prob / 2);
  EXPECT_GT(changes, reads / 2);  // reads of random data: the output really changes
}

TEST(RtlRamEcp5, RandomTrafficDense) { RunTraffic(1, 100000, 0.5, 0.7); }
TEST(RtlRamEcp5, RandomTrafficSparseReads) { RunTraffic(2, 100000, 0.8, 0.1); }
TEST(RtlRamEcp5, RandomTrafficEveryCycle) { RunTraffic(3, 50000, 1.0, 1.0); }

}  // namespace
}  // namespace kpa::rtl
