#include "sw/driver/csim_backend.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "hls/kpa_top.h"
#include "hls/kpa_types.h"
#include "sw/driver/records.h"

namespace kpa::driver {
namespace {

class CsimBackend : public Backend {
 public:
  std::string Name() const override { return "csim"; }

  Detection Detect(const cv::Mat& grey, const Params& params) override {
    if (grey.empty() || grey.type() != CV_8UC1)
      throw std::invalid_argument("csim backend: the frame must be 8-bit single-channel grey");
    if (const std::string e = CheckFrameSize(grey.cols, grey.rows); !e.empty())
      throw std::invalid_argument(e);
    if (const std::string e = params.Check(); !e.empty()) throw std::invalid_argument(e);

    hls::Regs regs = hls::MakeRegs(grey.cols, grey.rows, params);
    uint64_t out_capacity = 0;
    for (int k = 0; k < params.levels; ++k)
      out_capacity += hls::CandidateBound(regs.level_width[k], regs.level_height[k]);
    regs.cand_capacity = std::max<uint32_t>(1, hls::CandidateBound(grey.cols, grey.rows));
    regs.out_capacity = uint32_t(std::max<uint64_t>(1, out_capacity));

    const uint32_t image_bytes = hls::LevelImagesBytes(regs);
    std::vector<uint8_t> level_mem(image_bytes);
    std::unique_ptr<uint32_t[]> cand_mem(new uint32_t[size_t(regs.cand_capacity) * params.levels]);
    std::unique_ptr<uint64_t[]> out_mem(new uint64_t[hls::OutMemWords(regs.out_capacity)]);

    auto in = std::make_unique<hls::FrameStream>("frame");
    for (int y = 0; y < grey.rows; ++y) {
      const uint8_t* row = grey.ptr<uint8_t>(y);
      for (int x = 0; x < grey.cols; ++x)
        in->write(hls::AxisPixel{row[x], x == 0 && y == 0, x == grey.cols - 1});
    }
    hls::Status st;
    hls::kpa_accel(*in, regs, level_mem.data(), cand_mem.get(), out_mem.get(), &st);
    if (st.flags & hls::kFlagBadRegs)
      throw std::runtime_error("csim backend: the kernel refused its registers");

    Detection d;
    d.width = grey.cols;
    d.height = grey.rows;
    d.params = params;
    d.flags = st.flags;
    d.dropped = st.out_dropped;
    for (int k = 0; k < params.levels; ++k) d.dropped += st.cand_dropped[k];
    ReadRecords(out_mem.get() + hls::kHeaderWords, st.out_count, &d);
    if (d.dropped != 0 || (st.flags & hls::kFlagBadStream)) {
      char flags[16];
      std::snprintf(flags, sizeof flags, "0x%x", unsigned(st.flags));
      throw std::runtime_error("csim backend: the kernel dropped " + std::to_string(d.dropped) +
                               " keypoints (status flags " + flags +
                               ") although its buffers were sized for every candidate");
    }
    return d;
  }
};

}  // namespace

std::unique_ptr<Backend> MakeCsimBackend() {
  return std::make_unique<CsimBackend>();
}

}  // namespace kpa::driver
