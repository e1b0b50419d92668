// The golden model against cv::ORB itself: the kept keypoint set (level, x, y, score) equals
// ORB's detect(), the written pt equals ORB's float pt, the integer moments give ORB's float
// angle exactly, and the angle bin agrees with ORB's angle within half a bin (counting the
// exceptions near bin boundaries). On the sample images, random scenes and odd sizes.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

#include <opencv2/features2d.hpp>

#include "golden/golden.h"
#include "testbench/common/testutil.h"

namespace kpa::golden {
namespace {

struct Config {
  int features, levels, threshold, bins;
};

// (level, x, y) of a keypoint.
using Position = std::tuple<int, int, int>;

struct BinStats {
  int64_t keypoints = 0;
  int64_t near_boundary = 0;  // ORB's angle within 0.1 degree of a boundary, bin differs
  int64_t wrong = 0;          // outside half a bin, not near a boundary
};

// Bin figures of one test, per bin count.
struct Figures {
  BinStats bins64, bins32;
  BinStats& For(int bins) { return bins == 32 ? bins32 : bins64; }

  // Prints and records the figures; every keypoint outside half a bin has already failed.
  void Report(const std::string& what) {
    for (int bins : {64, 32}) {
      const BinStats& s = For(bins);
      std::cout << "[ figures  ] " << what << ", " << bins << " bins: " << s.keypoints
                << " keypoints, " << s.near_boundary
                << " bin exceptions (ORB angle within 0.1 deg of a boundary), " << s.wrong
                << " wrong\n";
      ::testing::Test::RecordProperty("keypoints_" + std::to_string(bins), int(s.keypoints));
      ::testing::Test::RecordProperty("bin_exceptions_" + std::to_string(bins),
                                      int(s.near_boundary));
    }
  }
};

// Angular distance in degrees, 0..180.
double AngleDistance(double a, double b) {
  double d = std::fmod(std::fabs(a - b), 360.0);
  return d > 180.0 ? 360.0 - d : d;
}

// Compares the golden result on `grey` with cv::ORB::detect (fatal failure on the first
// difference) and adds its bin figures to `figures`.
void CheckAgainstOrb(const cv::Mat& grey, const Config& c, const std::string& what,
                     Figures* figures) {
  SCOPED_TRACE(what + " N=" + std::to_string(c.features) + " n=" + std::to_string(c.levels) +
               " t=" + std::to_string(c.threshold) + " B=" + std::to_string(c.bins));
  Params p;
  p.features = c.features;
  p.levels = c.levels;
  p.threshold = c.threshold;
  p.bins = c.bins;
  const Result r = Run(grey, p);

  std::vector<cv::KeyPoint> orb_kps;
  cv::ORB::create(c.features, 1.2f, c.levels, 31, 0, 2, cv::ORB::FAST_SCORE, 31, c.threshold)
      ->detect(grey, orb_kps);

  std::map<Position, cv::KeyPoint> orb;
  for (const cv::KeyPoint& k : orb_kps) {
    ASSERT_GE(k.octave, 0);
    ASSERT_LT(k.octave, c.levels);
    const float inv = 1.0f / LevelScale(k.octave);
    const Position pos{k.octave, cvRound(k.pt.x * inv), cvRound(k.pt.y * inv)};
    ASSERT_TRUE(orb.emplace(pos, k).second) << "ORB returned a position twice";
  }
  ASSERT_EQ(r.kept.size(), orb.size()) << "kept keypoint count differs from ORB's";

  for (const Keypoint& k : r.kept) {
    const auto it = orb.find(Position{k.level, k.x, k.y});
    ASSERT_NE(it, orb.end()) << "golden keypoint level " << k.level << " (" << k.x << ", " << k.y
                             << ") not found by ORB";
    const cv::KeyPoint& o = it->second;
    ASSERT_EQ(float(k.score), o.response)
        << "score at level " << k.level << " (" << k.x << ", " << k.y << ")";
    const cv::KeyPoint mine = ToCvKeyPoint(k, c.bins);
    ASSERT_EQ(mine.pt.x, o.pt.x);
    ASSERT_EQ(mine.pt.y, o.pt.y);
    ASSERT_EQ(mine.size, o.size);
    ASSERT_EQ(mine.octave, o.octave);
    // The integer moments are ICAngles's: ORB's angle is fastAtan2 of exactly these.
    ASSERT_EQ(cv::fastAtan2(float(k.m01), float(k.m10)), o.angle)
        << "moments (" << k.m10 << ", " << k.m01 << ") at level " << k.level << " (" << k.x << ", "
        << k.y << ")";

    BinStats& s = figures->For(c.bins);
    ++s.keypoints;
    const double bin_width = 360.0 / c.bins;
    if (AngleDistance(o.angle, k.bin * bin_width) <= bin_width / 2) continue;
    double nearest_boundary = 180.0;
    for (int j = 0; j < c.bins; ++j)
      nearest_boundary = std::min(nearest_boundary, AngleDistance(o.angle, (j + 0.5) * bin_width));
    if (nearest_boundary <= 0.1) {
      ++s.near_boundary;
    } else {
      ++s.wrong;
      ADD_FAILURE() << "bin " << k.bin << " of " << c.bins << " for ORB angle " << o.angle
                    << " (moments " << k.m10 << ", " << k.m01 << ")";
    }
  }
  ASSERT_EQ(r.descriptors.rows, int(r.kept.size()));
}

const Config kConfigs[] = {
    {500, 8, 20, 64},
    {1000, 3, 12, 32},
    {150, 5, 35, 64},
};

TEST(GoldenOrb, SampleImagesMatchOrbDetect) {
  const auto images = testutil::SampleImages(100, 100);
  ASSERT_GE(images.size(), 50u) << "expected the opencv-doc sample images";
  int cropped = 0;
  Figures figures;
  for (const auto& image : images) {
    const cv::Mat frame = testutil::FitToAccelerator(image.grey);
    if (frame.size() != image.grey.size()) ++cropped;
    for (const Config& c : kConfigs) CheckAgainstOrb(frame, c, image.name, &figures);
    if (HasFatalFailure()) return;
  }
  std::cout << "[ figures  ] " << images.size() << " sample images >= 100x100 (" << cropped
            << " cropped to " << kMaxWidth << "x" << kMaxHeight << ")\n";
  RecordProperty("sample_images", int(images.size()));
  figures.Report("sample images");
  EXPECT_GT(figures.bins64.keypoints, 10000);
}

TEST(GoldenOrb, RandomScenesAndOddSizesMatchOrbDetect) {
  const cv::Size sizes[] = {{641, 479}, {97, 131}, {640, 480}, {1920, 1080},
                            {32, 32},   {63, 200}, {333, 64},  {1279, 721}};
  uint64_t seed = 1;
  Figures figures;
  for (const cv::Size& size : sizes) {
    for (const Config& c : kConfigs) {
      CheckAgainstOrb(testutil::RandomScene(size.width, size.height, seed), c,
                      "scene " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                          " seed " + std::to_string(seed),
                      &figures);
      ++seed;
      if (HasFatalFailure()) return;
    }
  }
  // Pure noise: many candidates, heavy ties at the selection cut-off.
  CheckAgainstOrb(testutil::RandomNoise(640, 480, 7), {2000, 8, 40, 64}, "noise 640x480", &figures);
  CheckAgainstOrb(testutil::RandomNoise(641, 479, 8), {300, 4, 60, 32}, "noise 641x479", &figures);
  // Parameter extremes: one level, threshold 1 and 255, more features than candidates.
  CheckAgainstOrb(testutil::RandomScene(320, 240, 9), {65535, 1, 1, 64}, "scene 320x240", &figures);
  CheckAgainstOrb(testutil::RandomScene(400, 300, 10), {1, 8, 5, 32}, "scene 400x300", &figures);
  CheckAgainstOrb(testutil::RandomNoise(400, 300, 11), {500, 8, 255, 64}, "noise 400x300",
                  &figures);
  figures.Report("random frames");
  EXPECT_GT(figures.bins64.keypoints, 1000);
  EXPECT_GT(figures.bins32.keypoints, 1000);
}

TEST(GoldenOrb, UniformAndSaturatedFramesGiveNoKeypoints) {
  for (int value : {0, 128, 255}) {
    const cv::Mat flat(240, 320, CV_8U, cv::Scalar(value));
    Figures figures;
    CheckAgainstOrb(flat, {500, 8, 20, 64}, "uniform " + std::to_string(value), &figures);
    EXPECT_TRUE(golden::Run(flat, Params{}).kept.empty());
  }
}

}  // namespace
}  // namespace kpa::golden
