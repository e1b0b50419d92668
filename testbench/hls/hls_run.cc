#include "testbench/hls/hls_run.h"

#include <algorithm>
#include <cstring>

namespace kpa::hls::test {

RunOutput RunKernel(const cv::Mat& grey, const Params& params, const RunOptions& options) {
  CV_Assert(grey.type() == CV_8UC1);
  RunOutput out;
  out.regs = MakeRegs(grey.cols, grey.rows, params);
  Regs& r = out.regs;
  uint64_t out_bound = 0;
  for (int k = 0; k < params.levels; ++k)
    out_bound += CandidateBound(r.level_width[k], r.level_height[k]);
  r.cand_capacity = options.cand_capacity >= 0
                        ? uint32_t(options.cand_capacity)
                        : std::max<uint32_t>(1, CandidateBound(grey.cols, grey.rows));
  r.out_capacity = options.out_capacity >= 0 ? uint32_t(options.out_capacity)
                                             : uint32_t(std::max<uint64_t>(1, out_bound));

  const uint32_t image_bytes = LevelImagesBytes(r);
  std::vector<uint8_t> level_mem(image_bytes);
  std::vector<uint32_t> cand_mem(size_t(r.cand_capacity) * params.levels + 1);
  // Filled with 0xCD, as host memory would hold anything: only what the kernel writes is read.
  const size_t out_words = size_t(OutMemWords(r.out_capacity));
  std::unique_ptr<uint64_t[]> out_mem(new uint64_t[out_words]);
  std::memset(out_mem.get(), 0xCD, out_words * 8);

  auto in = std::make_unique<FrameStream>("frame");
  for (int y = 0; y < grey.rows; ++y)
    for (int x = 0; x < grey.cols; ++x) {
      AxisPixel p;
      p.data = grey.at<uint8_t>(y, x);
      p.user = (x == 0 && y == 0);
      p.last = (x == grey.cols - 1) && !(options.drop_tlast && y == 1);
      in->write(p);
    }
  kpa_accel(*in, r, level_mem.data(), cand_mem.data(), out_mem.get(), &out.status);

  for (uint32_t i = 0; i < out.status.out_count && i < r.out_capacity; ++i)
    out.records.push_back(UnpackRecord(&out_mem[kHeaderWords + size_t(i) * kRecordWords]));
  std::memcpy(out.header_bytes, out_mem.get(), sizeof out.header_bytes);
  out.header = UnpackHeader(out_mem.get());
  if (!(out.status.flags & kFlagBadRegs)) {
    for (int k = 0; k < params.levels; ++k) {
      const uint32_t off = LevelOffset(r, k);
      out.levels.push_back(
          cv::Mat(r.level_height[k], r.level_width[k], CV_8UC1, level_mem.data() + off).clone());
    }
  }
  return out;
}

}  // namespace kpa::hls::test
