// Matching: equal to cv::BFMatcher where configured the same way, and each filter does what it
// says on descriptors built to provoke it.
#include <algorithm>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sw/match/match.h"

namespace kpa::match {
namespace {

cv::Mat OrbDescriptors(const std::string& name, int n) {
  const cv::Mat img = cv::imread(std::string(KPA_SAMPLE_DATA) + "/" + name, cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(img.empty()) << name;
  std::vector<cv::KeyPoint> kp;
  cv::Mat d;
  cv::ORB::create(n)->detectAndCompute(img, cv::noArray(), kp, d);
  return d;
}

std::vector<Match> FromCv(const std::vector<cv::DMatch>& m) {
  std::vector<Match> out;
  for (const cv::DMatch& d : m) out.push_back({d.queryIdx, d.trainIdx, int(d.distance)});
  std::sort(out.begin(), out.end(),
            [](const Match& a, const Match& b) { return a.query < b.query; });
  return out;
}

// Random descriptors with many exact ties (few distinct values).
cv::Mat TieDescriptors(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  cv::Mat d(n, 32, CV_8U, cv::Scalar(0));
  for (int i = 0; i < n; ++i)
    for (int b = 0; b < 3; ++b) d.at<uint8_t>(i, rng() % 32) = uint8_t(1u << (rng() % 8));
  return d;
}

TEST(Match, HammingIsPopcountOfXor) {
  uint8_t a[32] = {}, b[32] = {};
  a[0] = 0xff;
  b[31] = 0x0f;
  b[0] = 0x01;
  EXPECT_EQ(Hamming256(a, b), 7 + 4);
  EXPECT_EQ(Hamming256(a, a), 0);
}

TEST(Match, CrossCheckEqualsBFMatcherOnRealImages) {
  const cv::Mat q = OrbDescriptors("graf1.png", 1500), t = OrbDescriptors("graf3.png", 1500);
  std::vector<cv::DMatch> ref;
  cv::BFMatcher(cv::NORM_HAMMING, true).match(q, t, ref);
  MatchOptions o;  // cross-check on, ratio off, distance off, one-to-one on
  MatchReport rep;
  const std::vector<Match> ours = MatchDescriptors(q, t, o, &rep);
  ASSERT_GT(ref.size(), 100u);
  EXPECT_EQ(ours, FromCv(ref));
  EXPECT_EQ(rep.after_one_to_one, int(ours.size()));
}

TEST(Match, NearestEqualsBFMatcherWithoutCrossCheck) {
  const cv::Mat q = OrbDescriptors("box.png", 800), t = OrbDescriptors("box_in_scene.png", 1500);
  std::vector<cv::DMatch> ref;
  cv::BFMatcher(cv::NORM_HAMMING, false).match(q, t, ref);
  MatchOptions o;
  o.cross_check = false;
  o.one_to_one = false;
  EXPECT_EQ(MatchDescriptors(q, t, o), FromCv(ref));
}

TEST(Match, TiesResolveLikeBFMatcher) {
  const cv::Mat q = TieDescriptors(300, 1), t = TieDescriptors(400, 2);
  for (bool cross : {false, true}) {
    std::vector<cv::DMatch> ref;
    cv::BFMatcher(cv::NORM_HAMMING, cross).match(q, t, ref);
    MatchOptions o;
    o.cross_check = cross;
    o.one_to_one = false;
    EXPECT_EQ(MatchDescriptors(q, t, o), FromCv(ref)) << "cross-check " << cross;
  }
}

TEST(Match, RatioTestEqualsKnnMatchRatio) {
  const cv::Mat q = OrbDescriptors("graf1.png", 1000), t = OrbDescriptors("graf3.png", 1000);
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_HAMMING, false).knnMatch(q, t, knn, 2);
  std::vector<Match> ref;
  for (const auto& k : knn)
    if (k.size() == 2 && k[0].distance < 0.8f * k[1].distance)
      ref.push_back({k[0].queryIdx, k[0].trainIdx, int(k[0].distance)});
  MatchOptions o;
  o.cross_check = false;
  o.one_to_one = false;
  o.ratio = 0.8;
  MatchReport rep;
  EXPECT_EQ(MatchDescriptors(q, t, o, &rep), ref);
  EXPECT_EQ(rep.after_ratio, int(ref.size()));
}

TEST(Match, DistanceCutKeepsOnlyCloseMatches) {
  const cv::Mat q = OrbDescriptors("graf1.png", 1000), t = OrbDescriptors("graf3.png", 1000);
  MatchOptions all;
  all.cross_check = false;
  all.one_to_one = false;
  MatchOptions cut = all;
  cut.max_distance = 40;
  const std::vector<Match> a = MatchDescriptors(q, t, all), c = MatchDescriptors(q, t, cut);
  std::vector<Match> expect;
  for (const Match& m : a)
    if (m.distance <= 40) expect.push_back(m);
  EXPECT_EQ(c, expect);
  EXPECT_LT(c.size(), a.size());
}

TEST(Match, OneToOneKeepsTheClosestQuery) {
  // Queries 0 and 1 both have train 0 nearest; 0 at distance 2, 1 at distance 1.
  cv::Mat t(2, 32, CV_8U, cv::Scalar(0)), q(3, 32, CV_8U, cv::Scalar(0));
  t.at<uint8_t>(1, 0) = 0xff;  // train 1 far from both
  q.at<uint8_t>(0, 5) = 0x03;  // distance 2 to train 0
  q.at<uint8_t>(1, 5) = 0x01;  // distance 1 to train 0
  q.at<uint8_t>(2, 0) = 0x7f;  // distance 1 to train 1
  MatchOptions o;
  o.cross_check = false;
  o.one_to_one = true;
  MatchReport rep;
  const std::vector<Match> m = MatchDescriptors(q, t, o, &rep);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0], (Match{1, 0, 1}));
  EXPECT_EQ(m[1], (Match{2, 1, 1}));
  EXPECT_EQ(rep.after_cross_check, 3);
  EXPECT_EQ(rep.after_one_to_one, 2);
  o.one_to_one = false;
  EXPECT_EQ(MatchDescriptors(q, t, o).size(), 3u);
}

TEST(Match, RejectsBadShapesAndOptions) {
  cv::Mat bad(4, 16, CV_8U, cv::Scalar(0)), good(4, 32, CV_8U, cv::Scalar(0));
  EXPECT_THROW(MatchDescriptors(bad, good), std::invalid_argument);
  MatchOptions o;
  o.ratio = 1.5;
  EXPECT_THROW(MatchDescriptors(good, good, o), std::invalid_argument);
  o.ratio = 0;
  o.max_distance = 300;
  EXPECT_FALSE(o.Check().empty());
  EXPECT_TRUE(MatchDescriptors(cv::Mat(), good).empty());
}

}  // namespace
}  // namespace kpa::match
