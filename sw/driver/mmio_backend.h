// The mmio backend: the register-level driver (device.h) over a memory-mapped device
// (mapped_bus.h): a board through UIO or /dev/mem, or the file-backed C-sim register model.
#pragma once

#include <memory>
#include <string>

#include "sw/driver/backend.h"

namespace kpa::driver {

// `device` as OpenBus takes it; empty: the environment variable KPA_DEVICE. Throws
// std::invalid_argument when neither names a device, std::runtime_error when it cannot be
// opened or is not a kpa_accel. Detect sizes the buffers for every candidate and throws
// std::runtime_error when the device still reports a drop, a malformed stream or refused
// registers, and TimeoutError when it does not finish within 10 s.
std::unique_ptr<Backend> MakeMmioBackend(const std::string& device);

}  // namespace kpa::driver
