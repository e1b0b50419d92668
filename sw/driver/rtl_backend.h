// The rtl backend: the register-level driver (device.h) over the Verilator model of the RTL top
// kpa_accel (rtl_bus.h, CMake target kpa_rtl_accel).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "sw/driver/backend.h"

namespace kpa::driver {

// Detect sizes the buffers for every candidate, gives the frame from device memory, and throws
// std::invalid_argument for a frame or parameters the device refuses (larger than its
// MAX_FRAME, levels above MAX_LEVELS), TimeoutError when the model does not finish within
// RtlFrameCycleLimit cycles, and std::runtime_error when the device reports a drop, a
// malformed stream or refused registers, or breaks the bus protocol. The model has no device
// to name: a non-empty `device` is std::invalid_argument.
std::unique_ptr<Backend> MakeRtlBackend(const std::string& device = {});

// The cycle budget of one frame the backend allows: generous (several times the frame's
// pixels plus a describe budget per wanted keypoint), so that only a hung model reaches it.
uint64_t RtlFrameCycleLimit(int width, int height, int features);

}  // namespace kpa::driver
