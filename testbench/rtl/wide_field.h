// Fields of Verilator's flattened vector ports: a VlWide is 32-bit words, LSB first.
// SetField / GetField write and read width (<= 64) bits from bit lsb; the uint64_t overload of
// GetField reads the same field of a port of at most 64 bits.
#pragma once

#include <cstdint>

namespace kpa::rtl {

template <typename Wide>
void SetField(Wide& wide, int lsb, int width, uint64_t value) {
  for (int b = 0; b < width; ++b) {
    const int bit = lsb + b;
    auto& word = wide[bit / 32];
    const uint32_t mask = 1u << (bit % 32);
    if ((value >> b) & 1u)
      word |= mask;
    else
      word &= ~mask;
  }
}

template <typename Wide>
uint64_t GetField(const Wide& wide, int lsb, int width) {
  uint64_t value = 0;
  for (int b = 0; b < width; ++b) {
    const int bit = lsb + b;
    if ((wide[bit / 32] >> (bit % 32)) & 1u) value |= uint64_t(1) << b;
  }
  return value;
}

inline uint64_t GetField(uint64_t word, int lsb, int width) {
  return (word >> lsb) & ((width >= 64) ? ~uint64_t(0) : ((uint64_t(1) << width) - 1));
}

}  // namespace kpa::rtl
