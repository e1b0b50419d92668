// Line-buffer and window helpers shared by the kernels.
//
// LineRing keeps the last Rows lines of a level image (u8 pixels); a line is addressed by
// its image row, stored at row % Rows. In hardware it is Rows-1 block-RAM line buffers plus
// the incoming line; the units read a column of Rows pixels per clock from it.
#pragma once

#include <cstdint>

#include "hls/kpa_config.h"

namespace kpa::hls {

template <typename T, int Rows, int MaxWidth>
struct LineRing {
  T line[Rows][MaxWidth];

  T* Row(int row) { return line[row % Rows]; }
  const T* Row(int row) const { return line[row % Rows]; }
  T At(int row, int x) const { return line[row % Rows][x]; }
};

// A Side x Side window: win[r][c], r and c from 0; the centre is win[Side/2][Side/2].
template <typename T, int Side>
struct Window {
  T win[Side][Side];
};

// Copies the Side x Side window centred on column x out of Side line pointers (rows[r] is
// the line of window row r); the columns must be inside the lines. In hardware the window is
// a shift register fed with one ring column a clock.
template <typename T, int Side>
inline void LoadWindow(const T* const rows[Side], int x, Window<T, Side>* w) {
  constexpr int kHalf = Side / 2;
load_rows:
  for (int r = 0; r < Side; ++r) {
#pragma HLS UNROLL
  load_cols:
    for (int c = 0; c < Side; ++c) {
#pragma HLS UNROLL
      w->win[r][c] = rows[r][x - kHalf + c];
    }
  }
}

}  // namespace kpa::hls
