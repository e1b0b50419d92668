// The golden model's parts, each against an independent computation: level images against the
// cv::resize chain at LevelExtent's sizes, candidates against FastFeatureDetector (ORB's own
// call) + runByImageBorder, the selection against KeyPointsFilter::retainBest, the moments
// against a direct integer sum, the angle-bin rule against float angles, and the descriptors
// against a BRIEF evaluation written here from the published pattern table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "golden/golden.h"
#include "golden/orb_pattern.h"
#include "testbench/common/testutil.h"

namespace kpa::golden {
namespace {

using testutil::MakeParams;
using Entry = std::tuple<int, int, int, int>;  // (level, x, y, score)

std::set<Entry> AsSet(const std::vector<Keypoint>& kps) {
  std::set<Entry> out;
  for (const Keypoint& k : kps) out.insert({k.level, k.x, k.y, k.score});
  return out;
}

std::set<Entry> AsSet(const std::vector<cv::KeyPoint>& kps, int level) {
  std::set<Entry> out;
  for (const cv::KeyPoint& k : kps)
    out.insert({level, cvRound(k.pt.x), cvRound(k.pt.y), cvRound(k.response)});
  return out;
}

std::vector<Keypoint> KeptOfLevel(const Result& r, int level) {
  std::vector<Keypoint> out;
  for (const Keypoint& k : r.kept)
    if (k.level == level) out.push_back(k);
  return out;
}

// The frames the part tests run on: real and random, several sizes.
std::vector<std::pair<std::string, cv::Mat>> Frames() {
  return {{"graf1.png", testutil::SampleGrey("graf1.png")},
          {"box_in_scene.png", testutil::SampleGrey("box_in_scene.png")},
          {"scene 641x479", testutil::RandomScene(641, 479, 11)},
          {"scene 97x131", testutil::RandomScene(97, 131, 12)},
          {"noise 320x240", testutil::RandomNoise(320, 240, 13)}};
}

TEST(GoldenParts, LevelSizesDifferFromTheDoubleFormulaOnlyAtHalves) {
  // The brief writes the size of level k as cvRound(W / 1.2^k). ORB computes it in float
  // (LevelExtent, checked against ORB's keypoints in golden_orb_test); the two may differ only
  // where W / 1.2^k is a rounding tie (within float error of an odd multiple of 0.5).
  int differ = 0;
  for (int extent = kMinWidth; extent <= kMaxWidth; ++extent) {
    for (int k = 0; k < kMaxLevels; ++k) {
      const double exact = extent / std::pow(1.2, k);
      if (LevelExtent(extent, k) == cvRound(exact)) continue;
      ++differ;
      EXPECT_NEAR(exact - std::floor(exact), 0.5, 1e-4) << "extent " << extent << " level " << k;
      EXPECT_LE(std::abs(LevelExtent(extent, k) - exact), 0.5 + 1e-4);
    }
  }
  std::cout << "[ figures  ] level extents 32..1920 x levels 0..7: " << differ
            << " differ from cvRound(W / 1.2^k) in double, all at .5 ties\n";
  RecordProperty("extents_differing_at_ties", differ);
}

TEST(GoldenParts, LevelImagesAreTheResizeChain) {
  for (const auto& [name, frame] : Frames()) {
    SCOPED_TRACE(name);
    const Result r = golden::Run(frame, MakeParams(8, 64));
    ASSERT_EQ(r.levels.size(), 8u);
    EXPECT_EQ(cv::norm(r.levels[0], frame, cv::NORM_INF), 0.0);
    for (int k = 1; k < 8; ++k) {
      const cv::Size size(LevelExtent(frame.cols, k), LevelExtent(frame.rows, k));
      ASSERT_EQ(r.levels[k].size(), size) << "level " << k;
      ASSERT_EQ(r.levels[k].type(), CV_8UC1);
      cv::Mat expected;
      cv::resize(r.levels[k - 1], expected, size, 0, 0, cv::INTER_LINEAR_EXACT);
      EXPECT_EQ(cv::norm(r.levels[k], expected, cv::NORM_INF), 0.0) << "level " << k;
    }
  }
}

TEST(GoldenParts, CandidatesAreFastThenBorderDrop) {
  for (const auto& [name, frame] : Frames()) {
    for (int threshold : {10, 20, 45}) {
      SCOPED_TRACE(name + " t=" + std::to_string(threshold));
      const Result r = golden::Run(frame, MakeParams(8, 64, 500, threshold));
      for (int k = 0; k < 8; ++k) {
        const cv::Mat& level = r.levels[k];
        std::vector<cv::KeyPoint> fast;
        cv::FastFeatureDetector::create(threshold, true)->detect(level, fast);
        cv::KeyPointsFilter::runByImageBorder(fast, level.size(), kEdgeThreshold);
        EXPECT_EQ(AsSet(r.candidates[k]), AsSet(fast, k)) << "level " << k;
        EXPECT_TRUE(std::is_sorted(r.candidates[k].begin(), r.candidates[k].end(), CanonicalLess));
        for (const Keypoint& c : r.candidates[k]) {
          ASSERT_EQ(c.level, k);
          ASSERT_TRUE(c.x >= kEdgeThreshold && c.x < level.cols - kEdgeThreshold &&
                      c.y >= kEdgeThreshold && c.y < level.rows - kEdgeThreshold)
              << "candidate (" << c.x << ", " << c.y << ") inside the border";
        }
      }
    }
  }
}

std::vector<cv::KeyPoint> RetainBest(const std::vector<Keypoint>& kps, int n) {
  std::vector<cv::KeyPoint> cv_kps;
  for (const Keypoint& k : kps)
    cv_kps.emplace_back(float(k.x), float(k.y), 7.f, -1.f, float(k.score), k.level);
  cv::KeyPointsFilter::retainBest(cv_kps, n);
  return cv_kps;
}

TEST(GoldenParts, SelectionKeepsTiesAtTheCutOff) {
  std::vector<Keypoint> c;
  const int scores[] = {7, 9, 3, 7, 7, 12, 3};
  for (int i = 0; i < 7; ++i) {
    Keypoint k;
    k.x = i;
    k.score = scores[i];
    c.push_back(k);
  }
  // n -> kept scores, worked out by hand: all scores >= the n-th largest.
  const std::vector<std::pair<int, std::multiset<int>>> expected = {{0, {}},
                                                                    {1, {12}},
                                                                    {2, {12, 9}},
                                                                    {3, {12, 9, 7, 7, 7}},
                                                                    {5, {12, 9, 7, 7, 7}},
                                                                    {6, {12, 9, 7, 7, 7, 3, 3}},
                                                                    {7, {12, 9, 7, 7, 7, 3, 3}},
                                                                    {100, {12, 9, 7, 7, 7, 3, 3}}};
  for (const auto& [n, want] : expected) {
    std::multiset<int> got;
    for (const Keypoint& k : SelectBest(c, n)) got.insert(k.score);
    EXPECT_EQ(got, want) << "n=" << n;
    EXPECT_EQ(AsSet(SelectBest(c, n)), AsSet(RetainBest(c, n), 0)) << "n=" << n;
  }
}

TEST(GoldenParts, KeptIsRetainBestPerLevel) {
  for (const auto& [name, frame] : Frames()) {
    for (const Params& p :
         {MakeParams(8, 64), MakeParams(4, 32, 3000, 8), MakeParams(2, 64, 40, 30)}) {
      SCOPED_TRACE(name + " N=" + std::to_string(p.features));
      const Result r = golden::Run(frame, p);
      ASSERT_EQ(int(r.features_per_level.size()), p.levels);
      int total = 0;
      for (int k = 0; k < p.levels; ++k) {
        total += r.features_per_level[k];
        EXPECT_EQ(AsSet(KeptOfLevel(r, k)),
                  AsSet(RetainBest(r.candidates[k], r.features_per_level[k]), k))
            << "level " << k;
      }
      EXPECT_EQ(total, p.features) << "ORB's split hands out every feature wanted";
      EXPECT_TRUE(std::is_sorted(r.kept.begin(), r.kept.end(), CanonicalLess));
    }
  }
}

// ORB's u_max for radius 15, worked out by hand from its construction (rounded
// sqrt(225 - v^2) for v <= 11, then mirrored about the diagonal).
const int kExpectedHalfWidths[16] = {15, 15, 15, 15, 14, 14, 14, 13, 13, 12, 11, 10, 9, 8, 6, 3};

TEST(GoldenParts, CircularPatchIsOrbs) {
  int umax[kHalfPatch + 2];
  PatchRowHalfWidths(umax);
  for (int v = 0; v <= kHalfPatch; ++v) EXPECT_EQ(umax[v], kExpectedHalfWidths[v]) << "v=" << v;
  const cv::Mat& mask = CircularPatchMask();
  ASSERT_EQ(mask.size(), cv::Size(31, 31));
  EXPECT_EQ(cv::norm(mask, mask.t(), cv::NORM_INF), 0.0) << "symmetric in u and v";
  cv::Mat flipped;
  cv::flip(mask, flipped, -1);
  EXPECT_EQ(cv::norm(mask, flipped, cv::NORM_INF), 0.0);
  int area = 0;
  for (int v = -15; v <= 15; ++v) area += 2 * kExpectedHalfWidths[std::abs(v)] + 1;
  EXPECT_EQ(cv::countNonZero(mask), area);
}

// The moments as ORB's ICAngles defines them, summed directly.
void DirectMoments(const cv::Mat& img, int x, int y, int64_t* m10, int64_t* m01) {
  *m10 = *m01 = 0;
  for (int v = -15; v <= 15; ++v) {
    const int d = kExpectedHalfWidths[std::abs(v)];
    for (int u = -d; u <= d; ++u) {
      const int value = img.at<uint8_t>(y + v, x + u);
      *m10 += int64_t(u) * value;
      *m01 += int64_t(v) * value;
    }
  }
}

TEST(GoldenParts, MomentsEqualTheDirectIntegerSum) {
  int64_t checked = 0;
  for (const auto& [name, frame] : Frames()) {
    SCOPED_TRACE(name);
    const Result r = golden::Run(frame, MakeParams(8, 64, 1000, 15));
    for (const Keypoint& k : r.kept) {
      int64_t m10, m01;
      DirectMoments(r.levels[k.level], k.x, k.y, &m10, &m01);
      ASSERT_EQ(k.m10, m10) << "level " << k.level << " (" << k.x << ", " << k.y << ")";
      ASSERT_EQ(k.m01, m01) << "level " << k.level << " (" << k.x << ", " << k.y << ")";
      ++checked;
    }
  }
  // Extremes: saturated half-planes give the largest moments.
  for (int side = 0; side < 4; ++side) {
    cv::Mat img(64, 64, CV_8U, cv::Scalar(0));
    const cv::Rect halves[] = {{32, 0, 32, 64}, {0, 0, 32, 64}, {0, 32, 64, 32}, {0, 0, 64, 32}};
    img(halves[side]).setTo(255);
    int32_t m10, m01;
    int64_t d10, d01;
    PatchMoments(img, 31, 31, &m10, &m01);
    DirectMoments(img, 31, 31, &d10, &d01);
    EXPECT_EQ(m10, d10);
    EXPECT_EQ(m01, d01);
    EXPECT_LT(std::max(std::abs(d10), std::abs(d01)), int64_t(1) << 21);
    ++checked;
  }
  EXPECT_GT(checked, 2000);
}

TEST(GoldenParts, AngleBinRuleAgreesWithFloatAngles) {
  for (int bins : {32, 64}) {
    SCOPED_TRACE(std::to_string(bins) + " bins");
    const double width = 2 * M_PI / bins;
    EXPECT_EQ(BinOf(0, 0, bins), 0) << "uniform patch";
    // Bin centres and both sides of every boundary, at small and large magnitudes.
    for (int b = 0; b < bins; ++b) {
      const double c = b * width;
      EXPECT_EQ(BinOf(int32_t(std::lround(40 * std::cos(c))),
                      int32_t(std::lround(40 * std::sin(c))), bins),
                b);
      for (double r : {3000.0, 1.5e6}) {
        const double lo = (b - 0.49) * width, hi = (b + 0.49) * width;
        EXPECT_EQ(BinOf(int32_t(std::lround(r * std::cos(lo))),
                        int32_t(std::lround(r * std::sin(lo))), bins),
                  b);
        EXPECT_EQ(BinOf(int32_t(std::lround(r * std::cos(hi))),
                        int32_t(std::lround(r * std::sin(hi))), bins),
                  b);
      }
    }
    // Random vectors over the whole moment range: the bin holds the vector's angle unless the
    // angle is within 0.01 degree of a boundary (Q1.14 boundary directions).
    cv::RNG rng{uint64_t(bins)};
    int near = 0;
    for (int i = 0; i < 200000; ++i) {
      const int32_t m10 = rng.uniform(-(1 << 21) + 1, 1 << 21);
      const int32_t m01 = rng.uniform(-(1 << 21) + 1, 1 << 21);
      if (m10 == 0 && m01 == 0) continue;
      double deg = std::atan2(double(m01), double(m10)) * 180 / M_PI;
      if (deg < 0) deg += 360;
      const double in_bins = deg / (360.0 / bins);
      const double frac = in_bins - std::floor(in_bins);
      if (std::fabs(frac - 0.5) * (360.0 / bins) < 0.01) {
        ++near;
        continue;
      }
      const int want = int(std::lround(in_bins)) % bins;
      ASSERT_EQ(BinOf(m10, m01, bins), want) << "(" << m10 << ", " << m01 << ") at " << deg;
    }
    EXPECT_LT(near, 2000);
  }
  EXPECT_THROW(BinBoundaries(48), std::invalid_argument);
  for (int bins : {32, 64}) {
    const BinTable& t = BinBoundaries(bins);
    for (int j = 0; j < bins; ++j) {
      const double norm = std::hypot(double(t.cos[j]), double(t.sin[j]));
      EXPECT_NEAR(norm, 16384.0, 1.0);
    }
  }
  EXPECT_EQ(BinAngleDegrees(3, 64), 16.875f);
  EXPECT_EQ(BinAngleDegrees(31, 32), 348.75f);
}

// Descriptor of one keypoint evaluated from the pattern table on the blurred level image, with
// ORB's float rotation: the angle in radians as float, a and b its cos and sin computed in
// double and rounded to float (cosf/sinf differ in the last bit at some bins), rounded products.
cv::Mat BriefFromTable(const cv::Mat& blurred, const Keypoint& k, int bins) {
  const float angle = BinAngleDegrees(k.bin, bins) * float(CV_PI / 180.f);
  const float a = float(std::cos(double(angle))), b = float(std::sin(double(angle)));
  cv::Mat desc(1, kDescriptorBytes, CV_8U, cv::Scalar(0));
  auto sample = [&](int i) {
    const float px = kOrbPattern31[i][0], py = kOrbPattern31[i][1];
    const float x = px * a - py * b, y = px * b + py * a;
    return int(blurred.at<uint8_t>(k.y + cvRound(y), k.x + cvRound(x)));
  };
  for (int t = 0; t < kDescriptorBits; ++t)
    if (sample(2 * t) < sample(2 * t + 1)) desc.at<uint8_t>(0, t / 8) |= uint8_t(1 << (t % 8));
  return desc;
}

TEST(GoldenParts, DescriptorsAreThePatternTestsAtTheBinAngle) {
  int64_t rows = 0;
  for (const auto& [name, frame] : Frames()) {
    for (int bins : {64, 32}) {
      SCOPED_TRACE(name + " B=" + std::to_string(bins));
      const Result r = golden::Run(frame, MakeParams(8, bins, 800, 15));
      ASSERT_EQ(r.descriptors.rows, int(r.kept.size()));
      ASSERT_EQ(r.descriptors.cols, kDescriptorBytes);
      ASSERT_EQ(r.descriptors.type(), CV_8U);
      std::vector<cv::Mat> blurred(r.levels.size());
      for (size_t k = 0; k < r.levels.size(); ++k) blurred[k] = DescriptorImage(r.levels[k]);
      for (size_t i = 0; i < r.kept.size(); ++i) {
        const Keypoint& k = r.kept[i];
        const cv::Mat want = BriefFromTable(blurred[k.level], k, bins);
        ASSERT_EQ(cv::norm(r.descriptors.row(int(i)), want, cv::NORM_HAMMING), 0.0)
            << "row " << i << " level " << k.level << " (" << k.x << ", " << k.y << ") bin "
            << k.bin;
        ++rows;
      }
    }
  }
  EXPECT_GT(rows, 2000);
}

// Whole-image GaussianBlur takes OpenCV's Q8 fixed-point path, a submatrix its float path.
// The descriptor test above shows ORB samples the latter; this counts where the two blurs
// differ, and how many descriptors would change if the Q8 blur were sampled instead.
TEST(GoldenParts, BlurOfASubmatrixIsNotTheWholeImageBlur) {
  int64_t pixels = 0, differ = 0, rows = 0, rows_differ = 0, bits_differ = 0;
  double worst = 0;
  for (const auto& [name, frame] : Frames()) {
    cv::Mat whole;
    cv::GaussianBlur(frame, whole, cv::Size(7, 7), 2, 2, cv::BORDER_REFLECT_101);
    const cv::Mat sub = DescriptorImage(frame);
    ASSERT_EQ(sub.size(), frame.size());
    pixels += frame.total();
    differ += cv::countNonZero(whole != sub);
    worst = std::max(worst, cv::norm(whole, sub, cv::NORM_INF));
    const Result r = golden::Run(frame, MakeParams(1, 64, 800, 15));
    for (size_t i = 0; i < r.kept.size(); ++i) {
      const double bits = cv::norm(r.descriptors.row(int(i)), BriefFromTable(whole, r.kept[i], 64),
                                   cv::NORM_HAMMING);
      ++rows;
      rows_differ += bits > 0;
      bits_differ += int64_t(bits);
    }
  }
  std::cout << "[ figures  ] float (submatrix) vs Q8 (whole image) 7x7 blur: " << differ << " of "
            << pixels << " pixels differ, by at most " << worst << "; sampling the Q8 blur would "
            << "change " << rows_differ << " of " << rows << " level-0 descriptors (" << bits_differ
            << " bits)\n";
  RecordProperty("blur_pixels_differing", int(differ));
  RecordProperty("descriptors_differing_with_q8_blur", int(rows_differ));
  EXPECT_GT(differ, 0) << "if the two paths agree, hls may use either";
  EXPECT_LE(worst, 1.0);
}

// ORB computes a = (float)cos(angle) with a float angle; whether that is cosf or the double cos
// rounded to float differs in the last bit at two 64-bin angles, but never in the rotated,
// rounded pattern points, so the per-bin pattern tables are the same either way.
TEST(GoldenParts, RotatedPatternDoesNotDependOnCosfOrDoubleCos) {
  int angles_differing = 0;
  for (int bins : {32, 64}) {
    for (int bin = 0; bin < bins; ++bin) {
      const float angle = BinAngleDegrees(bin, bins) * float(CV_PI / 180.f);
      const float af = std::cos(angle), bf = std::sin(angle);
      const float ad = float(std::cos(double(angle))), bd = float(std::sin(double(angle)));
      angles_differing += (af != ad || bf != bd);
      for (int i = 0; i < kPatternPoints; ++i) {
        const float px = kOrbPattern31[i][0], py = kOrbPattern31[i][1];
        ASSERT_EQ(cvRound(px * af - py * bf), cvRound(px * ad - py * bd)) << bins << " " << bin;
        ASSERT_EQ(cvRound(px * bf + py * af), cvRound(px * bd + py * ad)) << bins << " " << bin;
      }
    }
  }
  std::cout << "[ figures  ] cosf/sinf vs rounded double cos/sin: " << angles_differing
            << " of 96 bin angles differ in a last bit, no rotated pattern point does\n";
}

TEST(GoldenParts, BadInputThrowsWithAMessage) {
  const cv::Mat ok = testutil::RandomScene(64, 64, 3);
  EXPECT_THROW(golden::Run(cv::Mat(), Params{}), std::invalid_argument);
  EXPECT_THROW(golden::Run(cv::Mat(64, 64, CV_8UC3, cv::Scalar::all(0)), Params{}),
               std::invalid_argument);
  EXPECT_THROW(golden::Run(cv::Mat(31, 64, CV_8U, cv::Scalar(0)), Params{}), std::invalid_argument);
  EXPECT_THROW(golden::Run(cv::Mat(64, 1921, CV_8U, cv::Scalar(0)), Params{}),
               std::invalid_argument);
  for (const Params& bad :
       {MakeParams(8, 64, 0), MakeParams(9, 64), MakeParams(0, 64), MakeParams(8, 64, 500, 0),
        MakeParams(8, 64, 500, 256), MakeParams(8, 16)}) {
    try {
      golden::Run(ok, bad);
      ADD_FAILURE() << "accepted " << bad.Check();
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), bad.Check());
    }
  }
}

}  // namespace
}  // namespace kpa::golden
