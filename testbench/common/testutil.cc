#include "testbench/common/testutil.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "golden/constants.h"
#include "sw/io/image.h"

namespace kpa::testutil {

std::vector<SampleImage> SampleImages(int min_width, int min_height) {
  std::vector<std::string> paths;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(KPA_SAMPLE_DATA, ec))
    if (entry.is_regular_file()) paths.push_back(entry.path().string());
  std::sort(paths.begin(), paths.end());
  std::vector<SampleImage> images;
  int decodable = 0;
  for (const std::string& path : paths) {
    if (!cv::haveImageReader(path)) continue;
    cv::Mat grey;
    try {
      grey = io::ReadGreyImage(path);
    } catch (const std::invalid_argument&) {
      continue;  // a file with an image extension that does not decode
    }
    ++decodable;
    if (grey.cols < min_width || grey.rows < min_height) continue;
    images.push_back({std::filesystem::path(path).filename().string(), grey});
  }
  if (decodable == 0) ADD_FAILURE() << "no sample image in " << KPA_SAMPLE_DATA;
  return images;
}

cv::Mat SampleGrey(const std::string& name) {
  try {
    return io::ReadGreyImage(std::string(KPA_SAMPLE_DATA) + "/" + name);
  } catch (const std::invalid_argument& e) {
    ADD_FAILURE() << e.what();
    return {};
  }
}

cv::Mat FitToAccelerator(const cv::Mat& grey) {
  if (grey.cols <= kMaxWidth && grey.rows <= kMaxHeight) return grey;
  return grey(cv::Rect(0, 0, std::min(grey.cols, kMaxWidth), std::min(grey.rows, kMaxHeight)))
      .clone();
}

cv::Mat RandomScene(int width, int height, uint64_t seed) {
  cv::RNG rng(seed);
  // Smooth background: coarse noise scaled up.
  cv::Mat coarse(std::max(2, height / 32), std::max(2, width / 32), CV_8U);
  rng.fill(coarse, cv::RNG::UNIFORM, 40, 216);
  cv::Mat scene;
  cv::resize(coarse, scene, cv::Size(width, height), 0, 0, cv::INTER_CUBIC);
  const int shapes = std::max(8, width * height / 2500);
  const int extent = std::max(4, std::min(width, height) / 6);
  for (int i = 0; i < shapes; ++i) {
    const cv::Point p(rng.uniform(0, width), rng.uniform(0, height));
    const cv::Scalar grey(rng.uniform(0, 256));
    switch (rng.uniform(0, 3)) {
      case 0:
        cv::rectangle(scene, p, p + cv::Point(rng.uniform(2, extent), rng.uniform(2, extent)), grey,
                      cv::FILLED);
        break;
      case 1:
        cv::circle(scene, p, rng.uniform(2, extent / 2 + 3), grey, cv::FILLED);
        break;
      default:
        cv::line(scene, p, cv::Point(rng.uniform(0, width), rng.uniform(0, height)), grey,
                 rng.uniform(1, 4));
    }
  }
  cv::Mat noise(height, width, CV_16S);
  rng.fill(noise, cv::RNG::NORMAL, 0, 4);
  cv::Mat noisy;
  cv::add(scene, noise, noisy, cv::noArray(), CV_8U);
  return noisy;
}

cv::Mat RandomNoise(int width, int height, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat noise(height, width, CV_8U);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  return noise;
}

}  // namespace kpa::testutil
