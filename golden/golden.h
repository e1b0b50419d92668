// The golden model: the keypoint contract of ARCHITECTURE section 4, computed with OpenCV 4.6
// calls (resize, FAST, KeyPointsFilter, moments, ORB::compute) and ORB's published pattern.
// Every other layer (hls C-sim, RTL, driver backends) is compared with it by ==.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "golden/constants.h"

namespace kpa::golden {

// One keypoint in the integer coordinates of its level.
struct Keypoint {
  int level = 0;
  int x = 0, y = 0;   // level coordinates
  int score = 0;      // FAST-9 score (cv::FAST's response)
  int32_t m10 = 0;    // intensity-centroid moments over the radius-15 patch of the unblurred
  int32_t m01 = 0;    // level image (ORB's ICAngles, exact integers)
  int bin = 0;        // angle bin by kpa::AngleBin

  bool operator==(const Keypoint& o) const {
    return level == o.level && x == o.x && y == o.y && score == o.score && m10 == o.m10 &&
           m01 == o.m01 && bin == o.bin;
  }
  bool operator!=(const Keypoint& o) const { return !(*this == o); }
};

// Canonical order of keypoints: by level, then y, then x.
bool CanonicalLess(const Keypoint& a, const Keypoint& b);

struct Result {
  int width = 0, height = 0;
  Params params;
  std::vector<cv::Mat> levels;  // L0..L(n-1), CV_8UC1, ORB's level sizes
  std::vector<int> features_per_level;  // ORB's n_k
  // Per level, after FAST + NMS and the border drop, before the top-n_k selection; in
  // canonical order; moments and bins are not filled in for candidates.
  std::vector<std::vector<Keypoint>> candidates;
  std::vector<Keypoint> kept;   // union over levels of the kept keypoints, canonical order
  cv::Mat descriptors;          // kept.size() x 32, CV_8U; row i belongs to kept[i]
};

// Runs the contract on an 8-bit single-channel frame. Throws std::invalid_argument with a
// message a user can act on when the frame or the parameters are outside what is allowed.
Result Run(const cv::Mat& grey, const Params& params);

// The keypoint as cv::ORB writes it: pt in level-0 coordinates (x * layerScale), octave =
// level, angle = bin * 360 / bins, response = score, size = 31 * layerScale.
cv::KeyPoint ToCvKeyPoint(const Keypoint& k, int bins);

// The Q1.14 boundary tables of kpa::AngleBin for `bins` bins (from kpa::BinBoundary).
struct BinTable {
  int16_t cos[kMaxBins];
  int16_t sin[kMaxBins];
};
const BinTable& BinBoundaries(int bins);

}  // namespace kpa::golden
