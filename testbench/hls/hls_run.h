// Test harness of the HLS top: runs kpa_accel on a cv::Mat the way the driver would (registers
// from kpa::LevelExtent and kpa::SplitFeatures, host buffers for the m_axi ports) and unpacks
// what it wrote.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "golden/constants.h"
#include "hls/kpa_top.h"
#include "hls/kpa_types.h"

namespace kpa::hls::test {

struct RunOptions {
  int64_t out_capacity = -1;   // records; -1: the sum of the levels' CandidateBound
  int64_t cand_capacity = -1;  // per level; -1: CandidateBound of level 0
  bool drop_tlast = false;     // send a malformed stream (no tlast on line 1)
};

struct RunOutput {
  Regs regs;
  Status status;
  std::vector<Record> records;                  // status.out_count of them, in the order written
  uint8_t header_bytes[8 * kHeaderWords] = {};  // the first 16 bytes of out_mem after the run
  Header header;                // those bytes unpacked (0xCD bytes when nothing was written)
  std::vector<cv::Mat> levels;  // what the kernel wrote to level_mem, per level
};

RunOutput RunKernel(const cv::Mat& grey, const Params& params, const RunOptions& options = {});

}  // namespace kpa::hls::test
