// Helpers of the tests of the rtl backend (rtl_driver_test.cc, rtl_levels_test.cc): a frame
// case, its wait, and one frame through the register-level driver on a Verilator model's bus.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "golden/golden.h"
#include "sw/driver/device.h"
#include "sw/driver/rtl_backend.h"
#include "sw/driver/rtl_bus.h"
#include "testbench/driver/driver_check.h"

namespace kpa::testdriver {

// The wait of the tests' frames. The bus's cycle limit (RtlFrameCycleLimit) is what stops a hung
// model; this only stops a model far slower than any seen.
constexpr std::chrono::milliseconds kTimeout{600000};

// A frame of a bit-exact test: its name, the frame, the parameters, the bus's traffic seed,
// and whether it comes from memory or through the video input.
struct FrameCase {
  std::string what;
  cv::Mat frame;
  Params params;
  uint64_t seed;
  bool from_memory;
};

// One frame on `dev` over `bus`: from memory, or through the video input with the bus's
// random tvalid gaps. The bus's cycle limit is the frame's (RtlFrameCycleLimit).
inline driver::FrameStatus RunOne(driver::RtlBus& bus, driver::Device& dev, const cv::Mat& frame,
                                  const Params& p, bool from_memory, driver::BufferOptions o = {}) {
  o.frame_from_memory = from_memory;
  dev.Configure(frame.cols, frame.rows, p, o);
  bus.SetFrameTimeoutCycles(driver::RtlFrameCycleLimit(frame.cols, frame.rows, p.features));
  if (from_memory) {
    dev.Submit(frame);
  } else {
    bus.QueueStream(Beats(frame));
    dev.Start();
  }
  return dev.Wait(kTimeout);
}

}  // namespace kpa::testdriver
