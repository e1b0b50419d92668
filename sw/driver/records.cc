#include "sw/driver/records.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "hls/kpa_types.h"

namespace kpa::driver {

void ReadRecords(const uint64_t* words, uint32_t count, Detection* d) {
  d->keypoints.clear();
  d->keypoints.reserve(count);
  d->descriptors.create(int(count), kDescriptorBytes, CV_8U);
  for (uint32_t i = 0; i < count; ++i) {
    const hls::Record r = hls::UnpackRecord(&words[size_t(i) * hls::kRecordWords]);
    if (r.level >= d->params.levels)
      throw std::runtime_error("kpa_accel record " + std::to_string(i) + " has level " +
                               std::to_string(r.level) + " of " + std::to_string(d->params.levels));
    golden::Keypoint k;
    k.level = r.level;
    k.x = r.x;
    k.y = r.y;
    k.score = r.score;
    k.m10 = r.m10;
    k.m01 = r.m01;
    k.bin = r.bin;
    d->keypoints.push_back(k);
    std::copy(r.desc, r.desc + kDescriptorBytes, d->descriptors.ptr<uint8_t>(int(i)));
  }
}

}  // namespace kpa::driver
