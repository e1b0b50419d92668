// The accelerator's output records (48 bytes each after out_mem's 16-byte header, layout in
// hls/kpa_types.h) as keypoints and descriptors: one decoder for every backend that reads them.
#pragma once

#include <cstdint>

#include "sw/driver/backend.h"

namespace kpa::driver {

// Fills d->keypoints and d->descriptors from `count` records at `words` (the first record's
// word, not the header's). A record whose level is
// not below d->params.levels is a device fault: std::runtime_error.
void ReadRecords(const uint64_t* words, uint32_t count, Detection* d);

}  // namespace kpa::driver
