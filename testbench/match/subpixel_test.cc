// Sub-pixel refinement on a real wide-baseline pair: box.png and box_in_scene.png (the box seen
// rotated and smaller, where a translation-only patch alignment fails for every pair). With the
// fallback (the default) and fewer aligned pairs than fallback_below, every matched pair is kept,
// those that failed at their matched keypoints; strict drops exactly those; the pairs that
// aligned move to the same points either way. With enough aligned pairs the fallback drops
// the failed ones as strict does.
#include <algorithm>
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sw/match/subpixel.h"

namespace kpa::match {
namespace {

struct Pairs {
  cv::Mat img1, img2;
  std::vector<cv::Point2f> p1, p2;
};

Pairs BoxPairs() {
  Pairs p;
  const std::string dir = std::string(KPA_SAMPLE_DATA) + "/";
  p.img1 = cv::imread(dir + "box.png", cv::IMREAD_GRAYSCALE);
  p.img2 = cv::imread(dir + "box_in_scene.png", cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(p.img1.empty());
  EXPECT_FALSE(p.img2.empty());
  // RefineMatches takes images of one size: the box on a canvas of the scene's size.
  cv::Mat canvas(p.img2.size(), CV_8UC1, cv::Scalar(0));
  p.img1.copyTo(canvas(cv::Rect(0, 0, p.img1.cols, p.img1.rows)));
  p.img1 = canvas;
  std::vector<cv::KeyPoint> k1, k2;
  cv::Mat d1, d2;
  cv::Ptr<cv::ORB> orb = cv::ORB::create(1000);
  orb->detectAndCompute(p.img1, cv::noArray(), k1, d1);
  orb->detectAndCompute(p.img2, cv::noArray(), k2, d2);
  std::vector<cv::DMatch> m;
  cv::BFMatcher(cv::NORM_HAMMING, true).match(d1, d2, m);
  for (const cv::DMatch& d : m) {
    p.p1.push_back(k1[d.queryIdx].pt);
    p.p2.push_back(k2[d.trainIdx].pt);
  }
  return p;
}

// RefineMatches on the pairs' points with `options`: the refined second points, the kept flags
// and the report.
struct Refined {
  std::vector<cv::Point2f> p2;
  std::vector<bool> keep;
  SubpixelReport report;
};

Refined Refine(const Pairs& p, const SubpixelOptions& options) {
  Refined r;
  r.p2 = p.p2;
  RefineMatches(p.img1, p.img2, p.p1, &r.p2, &r.keep, options, &r.report);
  return r;
}

TEST(Subpixel, FallbackKeepsEveryPairOfAWideBaselinePair) {
  const Pairs p = BoxPairs();
  ASSERT_GE(p.p1.size(), 100u);

  SubpixelOptions strict;
  strict.fallback = false;
  const Refined st = Refine(p, strict);
  const SubpixelReport& s = st.report;

  SubpixelOptions fallback;  // the default
  ASSERT_TRUE(fallback.fallback);
  fallback.fallback_below = int(p.p1.size());  // fewer aligned pairs than all of them
  const Refined fb = Refine(p, fallback);
  const SubpixelReport& f = fb.report;

  const int n = int(p.p1.size());
  std::printf("%d pairs: %d aligned; strict drops %d (%d lost, %d moved far, %d forward-backward)\n",
              n, s.kept, s.dropped, s.failed, s.moved_far, s.fb_failed);
  EXPECT_EQ(s.pairs, n);
  EXPECT_EQ(f.pairs, n);
  // The rotation and the scale change defeat the alignment of most pairs.
  EXPECT_GT(s.dropped, n / 2) << "a wide-baseline pair must make strict refinement drop pairs";
  EXPECT_EQ(s.kept + s.dropped, n);
  EXPECT_EQ(s.failed + s.moved_far + s.fb_failed, s.dropped);
  EXPECT_EQ(s.fell_back, 0);
  EXPECT_EQ(f.dropped, 0);
  EXPECT_EQ(f.fell_back, s.dropped);
  EXPECT_EQ(f.kept, s.kept);
  EXPECT_EQ(f.failed + f.moved_far + f.fb_failed, f.fell_back);
  for (int i = 0; i < n; ++i) {
    EXPECT_TRUE(fb.keep[i]) << "pair " << i;
    if (st.keep[i])
      EXPECT_EQ(fb.p2[i], st.p2[i]) << "aligned pair " << i << " moves to the same point";
    else
      EXPECT_EQ(fb.p2[i], p.p2[i]) << "pair " << i << " keeps its matched keypoint";
  }

  // As many aligned pairs as fallback_below asks for: no fallback, strict's result.
  fallback.fallback_below = s.kept;
  const Refined e = Refine(p, fallback);
  EXPECT_EQ(e.report.fell_back, 0);
  EXPECT_EQ(e.report.dropped, s.dropped);
  EXPECT_EQ(e.keep, st.keep);
  EXPECT_EQ(e.p2, st.p2);
}

TEST(Subpixel, OffKeepsEveryPairUnchanged) {
  const Pairs p = BoxPairs();
  SubpixelOptions off;
  off.enabled = false;
  const Refined r = Refine(p, off);
  EXPECT_EQ(r.report.kept, r.report.pairs);
  EXPECT_EQ(r.p2, p.p2);
  EXPECT_EQ(std::count(r.keep.begin(), r.keep.end(), true), long(r.keep.size()));
}

}  // namespace
}  // namespace kpa::match
