// Helpers of the driver tests (driver_test.cc, rtl_driver_test.cc): the bit-exact comparison of
// a backend's Detection with the golden model, frame crops, stream beats, a recording Bus.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "golden/golden.h"
#include "hls/kpa_types.h"
#include "sw/driver/backend.h"
#include "sw/driver/bus.h"

namespace kpa::testdriver {

// The centre crop of `grey`, width x height.
inline cv::Mat Crop(const cv::Mat& grey, int width, int height) {
  const cv::Rect r((grey.cols - width) / 2, (grey.rows - height) / 2, width, height);
  return grey(r).clone();
}

// Asserts keypoints and descriptors equal the golden model's, and returns how many there are.
inline size_t ExpectExact(const driver::Detection& d, const golden::Result& want,
                          const std::string& what) {
  EXPECT_EQ(d.width, want.width) << what;
  EXPECT_EQ(d.height, want.height) << what;
  EXPECT_EQ(d.dropped, 0) << what;
  EXPECT_EQ(d.flags, 0u) << what;
  EXPECT_EQ(d.keypoints.size(), want.kept.size()) << what;
  for (size_t i = 0; i < std::min(d.keypoints.size(), want.kept.size()); ++i) {
    if (d.keypoints[i] != want.kept[i]) {
      ADD_FAILURE() << what << ": keypoint " << i << " differs (level " << d.keypoints[i].level
                    << " x " << d.keypoints[i].x << " y " << d.keypoints[i].y << ")";
      break;
    }
  }
  EXPECT_EQ(d.descriptors.rows, want.descriptors.rows) << what;
  if (d.descriptors.size() == want.descriptors.size() && !d.descriptors.empty()) {
    EXPECT_EQ(cv::countNonZero(d.descriptors != want.descriptors), 0) << what;
  }
  return want.kept.size();
}

// The AXI4-Stream beats of a well-formed frame.
inline std::vector<hls::AxisPixel> Beats(const cv::Mat& frame) {
  std::vector<hls::AxisPixel> beats;
  for (int y = 0; y < frame.rows; ++y)
    for (int x = 0; x < frame.cols; ++x)
      beats.push_back({frame.at<uint8_t>(y, x), x == 0 && y == 0, x == frame.cols - 1});
  return beats;
}

// A bus that records the register offsets written through it.
class RecordingBus : public driver::Bus {
 public:
  explicit RecordingBus(driver::Bus& inner) : inner_(inner) {}
  uint32_t Read32(uint32_t off) override { return inner_.Read32(off); }
  void Write32(uint32_t off, uint32_t v) override {
    writes.push_back(off);
    inner_.Write32(off, v);
  }
  void ReadMemory(uint64_t a, void* d, size_t n) override { inner_.ReadMemory(a, d, n); }
  void WriteMemory(uint64_t a, const void* s, size_t n) override { inner_.WriteMemory(a, s, n); }
  uint64_t MemoryBase() const override { return inner_.MemoryBase(); }
  uint64_t MemoryBytes() const override { return inner_.MemoryBytes(); }
  void Idle() override { inner_.Idle(); }
  std::vector<uint32_t> writes;

 private:
  driver::Bus& inner_;
};

}  // namespace kpa::testdriver
