#include "sw/driver/rtl_backend.h"

#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "sw/driver/device.h"
#include "sw/driver/rtl_bus.h"

namespace kpa::driver {

uint64_t RtlFrameCycleLimit(int width, int height, int features) {
  return 8 * uint64_t(width) * uint64_t(height) + 20000 * uint64_t(features) + 1000000;
}

namespace {

class RtlBackend : public Backend {
 public:
  RtlBackend() : bus_(Options()), device_(bus_) {}
  std::string Name() const override { return "rtl"; }

  Detection Detect(const cv::Mat& grey, const Params& params) override {
    if (grey.empty() || grey.type() != CV_8UC1)
      throw std::invalid_argument("rtl backend: the frame must be 8-bit single-channel grey");
    bus_.SetFrameTimeoutCycles(RtlFrameCycleLimit(grey.cols, grey.rows, params.features));
    // The cycle limit is the timeout that counts; the wall-clock one only stops a model that
    // runs far slower than any seen.
    Detection d = RunFrame(device_, grey, params, std::chrono::hours(2));
    if (d.dropped != 0 || d.flags != 0) {
      char flags[16];
      std::snprintf(flags, sizeof flags, "0x%x", unsigned(d.flags));
      throw std::runtime_error("rtl backend: the device dropped " + std::to_string(d.dropped) +
                               " keypoints (status flags " + flags +
                               ") although its buffers were sized for every candidate");
    }
    return d;
  }

 private:
  static RtlBusOptions Options() {
    RtlBusOptions o;
    o.stall_probability = 0.0;  // a memory as fast as the model can use it
    o.max_latency = 4;
    return o;
  }
  RtlBus bus_;
  Device device_;
};

}  // namespace

std::unique_ptr<Backend> MakeRtlBackend(const std::string& device) {
  if (!device.empty())
    throw std::invalid_argument(
        "--device applies to the mmio backend, not to rtl (the Verilator "
        "model runs in this process), got '" +
        device + "'");
  return std::make_unique<RtlBackend>();
}

}  // namespace kpa::driver
