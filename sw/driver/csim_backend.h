// The csim backend: the HLS C++ top (hls/kpa_top.h, kpa_accel) run natively, programmed and
// read back the way the driver programs the device: registers from the host-side rules
// (kpa::hls::MakeRegs), host buffers for the memory ports, results unpacked from the output
// records. Same Detection as the golden backend, bit for bit.
#pragma once

#include <memory>
#include <string>

#include "sw/driver/backend.h"

namespace kpa::driver {

// Sizes the buffers so that nothing can be dropped: each level's candidate region holds the
// most NMS survivors a level can have, the output buffer the sum over levels. A run whose
// status still reports a drop or a malformed stream throws std::runtime_error.
std::unique_ptr<Backend> MakeCsimBackend();

}  // namespace kpa::driver
