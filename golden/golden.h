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
  int x = 0, y = 0;  // level coordinates
  int score = 0;     // FAST-9 score (cv::FAST's response)
  int32_t m10 = 0;   // intensity-centroid moments over the radius-15 patch of the unblurred
  int32_t m01 = 0;   // level image (ORB's ICAngles, exact integers)
  int bin = 0;       // angle bin by kpa::AngleBin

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
  std::vector<cv::Mat> levels;          // L0..L(n-1), CV_8UC1, ORB's level sizes
  std::vector<int> features_per_level;  // ORB's n_k
  // Per level, after FAST + NMS and the border drop, before the top-n_k selection; in
  // canonical order; moments and bins are not filled in for candidates.
  std::vector<std::vector<Keypoint>> candidates;
  std::vector<Keypoint> kept;  // union over levels of the kept keypoints, canonical order
  cv::Mat descriptors;         // kept.size() x 32, CV_8U; row i belongs to kept[i]
};

// Runs the contract on an 8-bit single-channel frame. Throws std::invalid_argument with a
// message a user can act on when the frame or the parameters are outside what is allowed, and
// std::logic_error if cv::ORB::compute drops or reorders a kept keypoint (it never has).
Result Run(const cv::Mat& grey, const Params& params);

// The keypoint as cv::ORB writes it: pt in level-0 coordinates (x * layerScale), octave =
// level, angle = bin * 360 / bins, response = score, size = 31 * layerScale.
cv::KeyPoint ToCvKeyPoint(const Keypoint& k, int bins);

// The Q1.14 boundary tables of kpa::AngleBin for `bins` bins (from kpa::BinBoundary).
struct BinTable {
  int16_t cos[kMaxBins];
  int16_t sin[kMaxBins];
};
// Throws std::invalid_argument unless bins is 32 or 64.
const BinTable& BinBoundaries(int bins);

// kpa::AngleBin with the tables of BinBoundaries(bins).
int BinOf(int32_t m10, int32_t m01, int bins);

// The angle in degrees that bin `bin` of `bins` stands for: bin * 360 / bins, exact in float
// for 32 and 64 bins. It is the keypoint angle the descriptor is computed at.
float BinAngleDegrees(int bin, int bins);

// ORB's intensity-centroid moments of the radius-15 circular patch (kpa::PatchRowHalfWidths)
// centred on (x, y) of an 8-bit level image, x to the right and y down, as exact integers.
// Computed with cv::moments on the masked 31x31 patch. (x, y) must be at least 15 pixels from
// every border; throws std::invalid_argument otherwise.
void PatchMoments(const cv::Mat& level, int x, int y, int32_t* m10, int32_t* m01);

// The 31x31 CV_8U mask (255 inside, 0 outside) of the radius-15 circular orientation patch.
const cv::Mat& CircularPatchMask();

// The image ORB's descriptor samples for a level: GaussianBlur(7x7, sigma 2, BORDER_REFLECT_101)
// of the level, applied as ORB applies it, to the level inside a 32-pixel REFLECT_101 border of
// a larger buffer. On such a submatrix OpenCV 4.6 runs its float separable filter, not the
// Q8 fixed-point path it uses on a whole image; the two differ by 1 at some pixels
// (golden_parts_test BlurOfASubmatrixIsNotTheWholeImageBlur counts them).
cv::Mat DescriptorImage(const cv::Mat& level);

// The kept subset of one level's candidates: every candidate whose score is >= the
// n_kept-th largest score (ties at the cut-off are all kept, as KeyPointsFilter::retainBest
// does); all of them when there are at most n_kept; none when n_kept is 0. Order preserved.
std::vector<Keypoint> SelectBest(const std::vector<Keypoint>& candidates, int n_kept);

}  // namespace kpa::golden
