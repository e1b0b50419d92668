// The golden model, built from OpenCV 4.6 calls only (see golden.h and ARCHITECTURE section 4).
#include "golden/golden.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <tuple>

#include <opencv2/imgproc.hpp>

namespace kpa::golden {
namespace {

BinTable MakeBinTable(int bins) {
  BinTable table{};
  for (int j = 0; j < bins; ++j) BinBoundary(j, bins, &table.cos[j], &table.sin[j]);
  return table;
}

cv::Mat MakeCircularPatchMask() {
  int umax[kHalfPatch + 2];
  PatchRowHalfWidths(umax);
  cv::Mat mask = cv::Mat::zeros(kPatchSize, kPatchSize, CV_8U);
  for (int v = -kHalfPatch; v <= kHalfPatch; ++v) {
    const int d = umax[std::abs(v)];
    for (int u = -d; u <= d; ++u) mask.at<uint8_t>(v + kHalfPatch, u + kHalfPatch) = 255;
  }
  return mask;
}

// The kept keypoints as ORB writes them, for cv::ORB::compute.
std::vector<cv::KeyPoint> ToCvKeyPoints(const std::vector<Keypoint>& kept, int bins) {
  std::vector<cv::KeyPoint> out;
  out.reserve(kept.size());
  for (const Keypoint& k : kept) out.push_back(ToCvKeyPoint(k, bins));
  return out;
}

bool SameKeyPoint(const cv::KeyPoint& a, const cv::KeyPoint& b) {
  return a.pt == b.pt && a.octave == b.octave && a.angle == b.angle;
}

}  // namespace

bool CanonicalLess(const Keypoint& a, const Keypoint& b) {
  return std::tie(a.level, a.y, a.x) < std::tie(b.level, b.y, b.x);
}

const BinTable& BinBoundaries(int bins) {
  static const BinTable table32 = MakeBinTable(32);
  static const BinTable table64 = MakeBinTable(64);
  if (bins == 32) return table32;
  if (bins == 64) return table64;
  throw std::invalid_argument("bins must be 32 or 64, got " + std::to_string(bins));
}

int BinOf(int32_t m10, int32_t m01, int bins) {
  const BinTable& table = BinBoundaries(bins);
  return AngleBin(m10, m01, bins, table.cos, table.sin);
}

float BinAngleDegrees(int bin, int bins) {
  return static_cast<float>(bin) * 360.0f / static_cast<float>(bins);
}

const cv::Mat& CircularPatchMask() {
  static const cv::Mat mask = MakeCircularPatchMask();
  return mask;
}

void PatchMoments(const cv::Mat& level, int x, int y, int32_t* m10, int32_t* m01) {
  if (level.type() != CV_8UC1 || x < kHalfPatch || y < kHalfPatch || x + kHalfPatch >= level.cols ||
      y + kHalfPatch >= level.rows)
    throw std::invalid_argument("PatchMoments: the radius-15 patch at (" + std::to_string(x) +
                                ", " + std::to_string(y) + ") is not inside the 8-bit level");
  cv::Mat masked = cv::Mat::zeros(kPatchSize, kPatchSize, CV_8U);
  level(cv::Rect(x - kHalfPatch, y - kHalfPatch, kPatchSize, kPatchSize))
      .copyTo(masked, CircularPatchMask());
  // cv::moments accumulates 8-bit images in integers; the raw moments are exact in double
  // (|m10| < 31 * 255 * 961 < 2^23). Centre them on the patch centre (15, 15).
  const cv::Moments m = cv::moments(masked, false);
  *m10 = static_cast<int32_t>(std::llround(m.m10 - kHalfPatch * m.m00));
  *m01 = static_cast<int32_t>(std::llround(m.m01 - kHalfPatch * m.m00));
}

cv::Mat DescriptorImage(const cv::Mat& level) {
  constexpr int kBorder = 32;  // ORB's border: max(edge 31, ceil(15 * sqrt 2), 4) + 1
  cv::Mat buffer;
  cv::copyMakeBorder(level, buffer, kBorder, kBorder, kBorder, kBorder, cv::BORDER_REFLECT_101);
  cv::Mat inner = buffer(cv::Rect(kBorder, kBorder, level.cols, level.rows));
  cv::GaussianBlur(inner, inner, cv::Size(kBlurSize, kBlurSize), 2, 2, cv::BORDER_REFLECT_101);
  return inner.clone();
}

std::vector<Keypoint> SelectBest(const std::vector<Keypoint>& candidates, int n_kept) {
  if (n_kept <= 0) return {};
  if (candidates.size() <= static_cast<size_t>(n_kept)) return candidates;
  std::vector<int> scores;
  scores.reserve(candidates.size());
  for (const Keypoint& c : candidates) scores.push_back(c.score);
  std::nth_element(scores.begin(), scores.begin() + (n_kept - 1), scores.end(),
                   std::greater<int>());
  const int cut = scores[n_kept - 1];
  std::vector<Keypoint> kept;
  for (const Keypoint& c : candidates)
    if (c.score >= cut) kept.push_back(c);
  return kept;
}

cv::KeyPoint ToCvKeyPoint(const Keypoint& k, int bins) {
  // ORB: FAST gives integer level coordinates, then pt *= layerScale (float x float) and
  // size = patchSize * layerScale (int x float).
  const float scale = LevelScale(k.level);
  cv::KeyPoint out;
  out.pt = cv::Point2f(static_cast<float>(k.x) * scale, static_cast<float>(k.y) * scale);
  out.size = kPatchSize * scale;
  out.angle = BinAngleDegrees(k.bin, bins);
  out.response = static_cast<float>(k.score);
  out.octave = k.level;
  out.class_id = -1;
  return out;
}

Result Run(const cv::Mat& grey, const Params& params) {
  if (grey.empty()) throw std::invalid_argument("the frame is empty (0x0 pixels)");
  if (grey.type() != CV_8UC1)
    throw std::invalid_argument("the frame must be 8-bit single-channel (CV_8UC1), got " +
                                cv::typeToString(grey.type()));
  std::string error = CheckFrameSize(grey.cols, grey.rows);
  if (error.empty()) error = params.Check();
  if (!error.empty()) throw std::invalid_argument(error);

  Result result;
  result.width = grey.cols;
  result.height = grey.rows;
  result.params = params;
  int per_level[kMaxLevels];
  SplitFeatures(params.features, params.levels, per_level);
  result.features_per_level.assign(per_level, per_level + params.levels);

  // Pyramid: each level resized from the one before, at ORB's level sizes.
  result.levels.push_back(grey.clone());
  for (int k = 1; k < params.levels; ++k) {
    cv::Mat next;
    cv::resize(result.levels[k - 1], next,
               cv::Size(LevelExtent(grey.cols, k), LevelExtent(grey.rows, k)), 0, 0,
               cv::INTER_LINEAR_EXACT);
    result.levels.push_back(next);
  }

  result.candidates.resize(params.levels);
  for (int k = 0; k < params.levels; ++k) {
    const cv::Mat& level = result.levels[k];
    std::vector<cv::KeyPoint> corners;
    cv::FAST(level, corners, params.threshold, true, cv::FastFeatureDetector::TYPE_9_16);
    cv::KeyPointsFilter::runByImageBorder(corners, level.size(), kEdgeThreshold);
    std::vector<Keypoint>& candidates = result.candidates[k];
    candidates.reserve(corners.size());
    for (const cv::KeyPoint& c : corners) {
      Keypoint kp;
      kp.level = k;
      kp.x = cvRound(c.pt.x);
      kp.y = cvRound(c.pt.y);
      kp.score = cvRound(c.response);
      candidates.push_back(kp);
    }
    std::sort(candidates.begin(), candidates.end(), CanonicalLess);

    for (Keypoint kp : SelectBest(candidates, per_level[k])) {
      PatchMoments(level, kp.x, kp.y, &kp.m10, &kp.m01);
      kp.bin = BinOf(kp.m10, kp.m01, params.bins);
      result.kept.push_back(kp);
    }
  }

  // Descriptors: ORB's own code at the binned angles. ORB::compute drops keypoints near the
  // level-0 border and regroups them by octave; neither may happen to keypoints in canonical
  // order that passed the level borders, and this is checked rather than assumed.
  result.descriptors = cv::Mat(0, kDescriptorBytes, CV_8U);
  if (!result.kept.empty()) {
    const std::vector<cv::KeyPoint> sent = ToCvKeyPoints(result.kept, params.bins);
    std::vector<cv::KeyPoint> returned = sent;
    cv::Ptr<cv::ORB> orb =
        cv::ORB::create(params.features, kScaleFactor, params.levels, kEdgeThreshold, 0, 2,
                        cv::ORB::FAST_SCORE, kPatchSize, params.threshold);
    cv::Mat descriptors;
    orb->compute(grey, returned, descriptors);
    bool same = returned.size() == sent.size() && descriptors.rows == int(sent.size()) &&
                descriptors.cols == kDescriptorBytes && descriptors.type() == CV_8U;
    for (size_t i = 0; same && i < sent.size(); ++i) same = SameKeyPoint(sent[i], returned[i]);
    if (!same)
      throw std::logic_error("cv::ORB::compute dropped or reordered keypoints (" +
                             std::to_string(sent.size()) + " sent, " +
                             std::to_string(returned.size()) + " returned)");
    result.descriptors = descriptors;
  }
  return result;
}

}  // namespace kpa::golden
