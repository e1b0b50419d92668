// Descriptor quality of binned angles: cross-checked Hamming matching with the golden model's
// descriptors (angle = bin * 360 / B) keeps at least 98% of the homography inliers that ORB's
// continuous angles keep, with 64 bins, over a sweep of in-plane rotations of graf1 and on
// graf1 -> graf3 (H1to3p.xml). The 32-bin figures are printed and recorded, not asserted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "golden/golden.h"
#include "testbench/common/testutil.h"

namespace kpa::golden {
namespace {

constexpr double kInlierPixels = 3.0;  // reprojection distance under the known homography
constexpr int kFeatures = 1000, kLevels = 8, kThreshold = 20;

struct Features {
  std::vector<cv::Point2f> points;  // level-0 coordinates
  cv::Mat descriptors;
};

Features Golden(const cv::Mat& grey, int bins) {
  Params p;
  p.features = kFeatures;
  p.levels = kLevels;
  p.threshold = kThreshold;
  p.bins = bins;
  const Result r = Run(grey, p);
  Features f;
  for (const Keypoint& k : r.kept) f.points.push_back(ToCvKeyPoint(k, bins).pt);
  f.descriptors = r.descriptors;
  return f;
}

Features Orb(const cv::Mat& grey) {
  std::vector<cv::KeyPoint> kps;
  Features f;
  cv::ORB::create(kFeatures, 1.2f, kLevels, 31, 0, 2, cv::ORB::FAST_SCORE, 31, kThreshold)
      ->detectAndCompute(grey, cv::noArray(), kps, f.descriptors);
  for (const cv::KeyPoint& k : kps) f.points.push_back(k.pt);
  return f;
}

// Cross-checked matches whose first point maps within kInlierPixels of the second under H.
int Inliers(const Features& a, const Features& b, const cv::Matx33d& H) {
  if (a.descriptors.empty() || b.descriptors.empty()) return 0;
  std::vector<cv::DMatch> matches;
  cv::BFMatcher(cv::NORM_HAMMING, true).match(a.descriptors, b.descriptors, matches);
  int inliers = 0;
  for (const cv::DMatch& m : matches) {
    const cv::Point2f& p = a.points[m.queryIdx];
    const cv::Vec3d q = H * cv::Vec3d(p.x, p.y, 1.0);
    const cv::Point2d mapped(q[0] / q[2], q[1] / q[2]);
    if (cv::norm(mapped - cv::Point2d(b.points[m.trainIdx])) <= kInlierPixels) ++inliers;
  }
  return inliers;
}

struct Tally {
  int64_t orb = 0, bins64 = 0, bins32 = 0;
  double Ratio(int64_t binned) const { return orb ? double(binned) / double(orb) : 0.0; }
};

void Add(const cv::Mat& a, const cv::Mat& b, const cv::Matx33d& H, const std::string& what,
         Tally* tally) {
  const int orb = Inliers(Orb(a), Orb(b), H);
  const int b64 = Inliers(Golden(a, 64), Golden(b, 64), H);
  const int b32 = Inliers(Golden(a, 32), Golden(b, 32), H);
  std::printf("[ figures  ] %-22s inliers: ORB %4d, 64 bins %4d, 32 bins %4d\n", what.c_str(), orb,
              b64, b32);
  tally->orb += orb;
  tally->bins64 += b64;
  tally->bins32 += b32;
}

void Report(const Tally& t, const std::string& what) {
  std::printf("[ figures  ] %s: 64 bins keep %.1f%%, 32 bins keep %.1f%% of ORB's %lld inliers\n",
              what.c_str(), 100 * t.Ratio(t.bins64), 100 * t.Ratio(t.bins32),
              static_cast<long long>(t.orb));
  ::testing::Test::RecordProperty("orb_inliers", std::to_string(t.orb));
  ::testing::Test::RecordProperty("kept_percent_64", std::to_string(100 * t.Ratio(t.bins64)));
  ::testing::Test::RecordProperty("kept_percent_32", std::to_string(100 * t.Ratio(t.bins32)));
}

TEST(GoldenQuality, RotationSweepOfGraf1Keeps98PercentWith64Bins) {
  const cv::Mat graf1 = testutil::SampleGrey("graf1.png");
  ASSERT_FALSE(graf1.empty());
  const cv::Point2f centre(graf1.cols / 2.0f, graf1.rows / 2.0f);
  Tally tally;
  int rotations = 0;
  // 15 rotations, 7..343 degrees in steps of 24: off the bin centres and boundaries alike.
  for (int degrees = 7; degrees < 360; degrees += 24, ++rotations) {
    const cv::Mat affine = cv::getRotationMatrix2D(centre, degrees, 1.0);
    cv::Mat rotated;
    cv::warpAffine(graf1, rotated, affine, graf1.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    cv::Matx33d H = cv::Matx33d::eye();
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 3; ++c) H(r, c) = affine.at<double>(r, c);
    Add(graf1, rotated, H, "graf1 rotated " + std::to_string(degrees), &tally);
  }
  ASSERT_GE(rotations, 12);
  Report(tally, "rotation sweep of graf1 (" + std::to_string(rotations) + " rotations)");
  ASSERT_GT(tally.orb, 1000) << "too few inliers for a meaningful figure";
  EXPECT_GE(tally.Ratio(tally.bins64), 0.98);
}

TEST(GoldenQuality, Graf1ToGraf3Keeps98PercentWith64Bins) {
  const cv::Mat graf1 = testutil::SampleGrey("graf1.png");
  const cv::Mat graf3 = testutil::SampleGrey("graf3.png");
  cv::FileStorage fs(std::string(KPA_SAMPLE_DATA) + "/H1to3p.xml", cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  cv::Mat H;
  fs["H13"] >> H;
  ASSERT_EQ(H.size(), cv::Size(3, 3));
  Tally tally;
  Add(graf1, graf3, cv::Matx33d(H), "graf1 -> graf3", &tally);
  Report(tally, "graf1 -> graf3");
  ASSERT_GT(tally.orb, 50);
  EXPECT_GE(tally.Ratio(tally.bins64), 0.98);
}

}  // namespace
}  // namespace kpa::golden
