#include "sw/driver/mmio_backend.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "sw/driver/device.h"
#include "sw/driver/mapped_bus.h"

namespace kpa::driver {
namespace {

class MmioBackend : public Backend {
 public:
  explicit MmioBackend(std::unique_ptr<Bus> bus) : bus_(std::move(bus)), device_(*bus_) {}
  std::string Name() const override { return "mmio"; }

  Detection Detect(const cv::Mat& grey, const Params& params) override {
    if (grey.empty() || grey.type() != CV_8UC1)
      throw std::invalid_argument("mmio backend: the frame must be 8-bit single-channel grey");
    Detection d = RunFrame(device_, grey, params, std::chrono::seconds(10));
    if (d.dropped != 0 || d.flags != 0) {
      char flags[16];
      std::snprintf(flags, sizeof flags, "0x%x", unsigned(d.flags));
      throw std::runtime_error("mmio backend: the device dropped " + std::to_string(d.dropped) +
                               " keypoints (status flags " + flags +
                               ") although its buffers were sized for every candidate");
    }
    return d;
  }

 private:
  std::unique_ptr<Bus> bus_;
  Device device_;
};

}  // namespace

std::unique_ptr<Backend> MakeMmioBackend(const std::string& device) {
  std::string name = device;
  if (name.empty()) {
    const char* env = std::getenv("KPA_DEVICE");
    if (env != nullptr) name = env;
  }
  if (name.empty())
    throw std::invalid_argument(
        "the mmio backend needs --device (or KPA_DEVICE): /dev/uioN, /dev/mem:REGS:MEM:BYTES "
        "or model:DIR");
  return std::make_unique<MmioBackend>(OpenBus(name));
}

}  // namespace kpa::driver
