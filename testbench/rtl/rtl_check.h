// Scoreboard of the RTL harness: compares what the RTL produced with the golden model (and
// with the HLS C-sim) by ==, and names the first mismatch with its coordinates.
#pragma once

#include <string>
#include <vector>

#include "golden/golden.h"
#include "testbench/rtl/rtl_harness.h"

namespace kpa::rtl {

// Empty when `run` equals `want` in every level pixel, every candidate (x, y, score, in raster
// order) and every output record (level, x, y, score, canonical order, tlast on the last one),
// with no error, overflow or drop; else the first difference.
std::string CompareWithGolden(const golden::Result& want, const FrameRun& run);

// Empty when the output records equal `want` (level, x, y, score) in order.
std::string CompareRecords(const std::vector<golden::Keypoint>& want, const FrameRun& run);

}  // namespace kpa::rtl
