// Shared helpers for the project's tests: the sample images and seeded random frames.
// Library kpa_testutil (link it, include "testbench/common/testutil.h").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "golden/constants.h"

namespace kpa::testutil {

// Detection parameters of a test: levels and angle bins, then features wanted and the FAST
// threshold, which most tests leave at Params' defaults.
inline Params MakeParams(int levels, int bins, int features = 500, int threshold = 20) {
  Params p;
  p.levels = levels;
  p.bins = bins;
  p.features = features;
  p.threshold = threshold;
  return p;
}

struct SampleImage {
  std::string name;  // file name in KPA_SAMPLE_DATA, e.g. "graf1.png"
  cv::Mat grey;      // 8-bit grey, as kpa::io::ReadGreyImage reads it
};

// Every file of KPA_SAMPLE_DATA (Debian's opencv-doc examples/data) that OpenCV decodes as an
// image of at least min_width x min_height, as grey, sorted by name. Files that are not images
// (videos, XML, text) are skipped. Fails the calling test (ADD_FAILURE) when the folder holds
// no image at all, so a missing opencv-doc never passes silently.
std::vector<SampleImage> SampleImages(int min_width = 100, int min_height = 100);

// One sample image by file name, as grey; fails the calling test and returns an empty Mat
// when it cannot be read.
cv::Mat SampleGrey(const std::string& name);

// The top-left part of `grey` that fits the accelerator's largest frame (kMaxWidth x
// kMaxHeight); `grey` itself when it fits.
cv::Mat FitToAccelerator(const cv::Mat& grey);

// A seeded random 8-bit grey scene of width x height with corners at every scale: random
// filled rectangles, circles and lines on a smooth random background, plus mild noise. The
// same (size, seed) always gives the same image.
cv::Mat RandomScene(int width, int height, uint64_t seed);

// Uniform random 8-bit noise (every pixel independent), seeded.
cv::Mat RandomNoise(int width, int height, uint64_t seed);

}  // namespace kpa::testutil
