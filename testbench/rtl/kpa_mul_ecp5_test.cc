// Co-simulation of rtl/kpa_mul_ecp5.sv, the MULT18X18D form of kpa_mul that scripts/fpga-report's
// ECP5 synthesis uses (KPA_ECP5_DSP), on the MULT18X18D model testbench/rtl/mult18x18d_model.sv,
// against the generic kpa_mul: kpa_mul_ecp5_tb.sv runs both for four shapes on the same operands
// and flags any cycle whose products differ. The harness also checks the generic multiplier of
// shape 0 (9 x 9 -> 19 bits, kpa_downscale's horizontal one) against its own arithmetic, two
// cycles after the operands.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "Vkpa_mul_ecp5_tb.h"
#include "testbench/rtl/clocked_model.h"

namespace kpa::rtl {
namespace {

using MulModel = ClockedModel<Vkpa_mul_ecp5_tb>;

// Shape 0's product: a = a_i[8:0] signed, b = b_i[8:0] unsigned, the low 19 bits.
uint32_t Shape0(uint32_t a_in, uint32_t b_in) {
  const int32_t a = static_cast<int32_t>(a_in & 0x1ff) - ((a_in & 0x100) ? 0x200 : 0);
  const int32_t b = static_cast<int32_t>(b_in & 0x1ff);
  return static_cast<uint32_t>(a * b) & 0x7ffff;
}

// Operands from `next`, one pair a cycle, for `cycles` cycles.
template <typename Next>
void RunOperands(int cycles, Next next) {
  MulModel model("kpa_mul_ecp5_tb");
  auto& top = model.top();
  std::vector<uint32_t> want;  // want[c]: shape 0's product of cycle c's operands
  for (int c = 0; c < cycles; ++c) {
    const auto [a, b] = next(c);
    top.a_i = a;
    top.b_i = b;
    model.Cycle();
    want.push_back(Shape0(a, b));
    if (c >= 1) {
      // After the edge of cycle c the output register holds the product of cycle c-1.
      ASSERT_EQ(top.p0_o, want[c - 1]) << "generic kpa_mul (9 x 9 -> 19) at cycle " << c;
    }
    ASSERT_EQ(top.mismatch_o, 0u)
        << "kpa_mul_ecp5 differs from kpa_mul at cycle " << c
        << "; bit k = shape k (kpa_mul_ecp5_tb.sv lists them)";
  }
}

TEST(RtlMulEcp5, RandomOperands) {
  std::mt19937 rng(1);
  RunOperands(100000, [&](int) {
    return std::pair<uint32_t, uint32_t>(rng() & 0x3ffff, rng() & 0x3ffff);
  });
}

TEST(RtlMulEcp5, ExtremeOperands) {
  // Every pair of 0, 1, the largest and smallest values of each width's a and b (all ones,
  // the sign bit alone, the sign bit and all ones below it).
  const std::vector<uint32_t> values = {0x00000, 0x00001, 0x3ffff, 0x20000, 0x1ffff, 0x000ff,
                                        0x00100, 0x001ff, 0x0ffff, 0x10000, 0x00010, 0x00007};
  const int n = static_cast<int>(values.size());
  RunOperands(n * n + 2, [&](int c) {
    const int k = c % (n * n);
    return std::pair<uint32_t, uint32_t>(values[k / n], values[k % n]);
  });
}

}  // namespace
}  // namespace kpa::rtl
