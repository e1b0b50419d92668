// The HLS kernels stage by stage, each bit for bit against the OpenCV call it stands for:
// downscale == cv::resize(INTER_LINEAR_EXACT), FAST + NMS == cv::FAST, the describe engine's
// window blur == cv::GaussianBlur(7x7, 2, BORDER_REFLECT_101) as ORB applies it (and the golden
// model's golden::DescriptorImage) on the 37x37 window of every keypoint, moments == ORB's
// integer moments (ICAngles' sum, written here), descriptors == cv::ORB::compute at the binned
// angles (via the golden model, which calls it) also at the border distance from every edge,
// the histogram cut-off == KeyPointsFilter::retainBest; plus the bounded stream's loud
// failures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "golden/golden.h"
#include "hls/kpa_blur.h"
#include "hls/kpa_describe.h"
#include "hls/kpa_level.h"
#include "hls/kpa_pyramid.h"
#include "hls/kpa_select.h"
#include "hls/kpa_stream.h"
#include "hls/kpa_top.h"
#include "testbench/common/testutil.h"

namespace kpa::hls {
namespace {

std::vector<std::pair<std::string, cv::Mat>> Frames() {
  return {{"graf1.png", testutil::SampleGrey("graf1.png")},
          {"box.png", testutil::SampleGrey("box.png")},
          {"scene 641x479", testutil::RandomScene(641, 479, 21)},
          {"scene 97x131", testutil::RandomScene(97, 131, 22)},
          {"noise 320x240", testutil::RandomNoise(320, 240, 23)}};
}

// First differing pixel of two same-size 8-bit images, or "" when equal.
std::string FirstDiff(const cv::Mat& a, const cv::Mat& b, int border = 0) {
  if (a.size() != b.size()) return "size differs";
  for (int y = border; y < a.rows - border; ++y)
    for (int x = border; x < a.cols - border; ++x)
      if (a.at<uint8_t>(y, x) != b.at<uint8_t>(y, x))
        return "at (" + std::to_string(x) + ", " + std::to_string(y) +
               "): " + std::to_string(a.at<uint8_t>(y, x)) + " vs " +
               std::to_string(b.at<uint8_t>(y, x));
  return "";
}

// OpenCV's INTER_LINEAR_EXACT tap computation in double arithmetic (softdouble is IEEE
// double): scale = 1 / (D / S), f = scale * (d + 0.5) - 0.5, weight = cvRound(frac * 256).
ResizeTap OpenCvTap(int src, int dst, int d) {
  const double scale = 1.0 / (double(dst) / src);
  const double f = scale * (double(d) + 0.5) - 0.5;
  int s = int(std::floor(f));
  if (s >= src - 1) return {src - 1, 0};
  int q = int(std::nearbyint((f - s) * 256.0));
  if (q == 256) {
    ++s;
    q = 0;
  }
  if (s >= src - 1) return {src - 1, 0};
  return {s, q};
}

TEST(ResizeTap, MatchesOpenCvRuleOnEveryLevelChain) {
  int64_t checked = 0;
  for (int extent = kpa::kMinWidth; extent <= kpa::kMaxWidth; ++extent) {
    for (int k = 1; k < kpa::kMaxLevels; ++k) {
      const int src = kpa::LevelExtent(extent, k - 1), dst = kpa::LevelExtent(extent, k);
      for (int d = 0; d < dst; ++d, ++checked) {
        const ResizeTap a = ResizeTapOf(src, dst, d), b = OpenCvTap(src, dst, d);
        ASSERT_TRUE(a.s == b.s && a.q == b.q)
            << "extent " << extent << " level " << k << " (" << src << " -> " << dst << ") d " << d
            << ": integer rule " << a.s << "/" << a.q << ", OpenCV " << b.s << "/" << b.q;
      }
    }
  }
  EXPECT_GT(checked, 6000000);
}

TEST(Downscale, EqualsResizeLinearExactOnEveryLevel) {
  for (const auto& [name, frame] : Frames()) {
    ASSERT_FALSE(frame.empty()) << name;
    cv::Mat prev = frame;
    for (int k = 1; k < kpa::kMaxLevels; ++k) {
      const int w = kpa::LevelExtent(frame.cols, k), h = kpa::LevelExtent(frame.rows, k);
      cv::Mat want;
      cv::resize(prev, want, cv::Size(w, h), 0, 0, cv::INTER_LINEAR_EXACT);
      auto down = std::make_unique<Downscaler>();
      down->Configure(prev.cols, prev.rows, w, h);
      cv::Mat got(h, w, CV_8UC1, cv::Scalar(0));
      int rows_out = 0;
      for (int y = 0; y < prev.rows; ++y) {
        uint8_t line[kMaxWidth];
        int row = -1;
        if (down->PushLine(prev.ptr<uint8_t>(y), line, &row)) {
          ASSERT_EQ(row, rows_out) << name << " level " << k;
          std::copy(line, line + w, got.ptr<uint8_t>(row));
          ++rows_out;
        }
      }
      ASSERT_EQ(rows_out, h) << name << " level " << k;
      const std::string diff = FirstDiff(got, want);
      ASSERT_EQ(diff, "") << name << " level " << k << " " << w << "x" << h;
      prev = want;
    }
  }
}

using Corner = std::tuple<int, int, int>;  // (x, y, score)

void CollectCorner(void* ctx, int x, int y, int score) {
  static_cast<std::set<Corner>*>(ctx)->insert({x, y, score});
}

// Runs one level unit over an image; returns the NMS survivors (before the border drop).
std::set<Corner> RunLevel(const cv::Mat& img, int threshold, uint32_t* after_border) {
  auto unit = std::make_unique<LevelUnit>();
  cv::Mat image(img.size(), CV_8UC1, cv::Scalar(0));
  std::vector<uint32_t> cand(CandidateBound(img.cols, img.rows) + 1);
  LevelPorts p;
  p.image = image.data;
  p.cand = cand.data();
  p.capacity = uint32_t(cand.size());
  ScoreUnit score;
  unit->Configure(img.cols, img.rows, threshold, p, &score);
  std::set<Corner> corners;
  unit->SetNmsSink(CollectCorner, &corners);
  for (int y = 0; y < img.rows; ++y) unit->PushLine(img.ptr<uint8_t>(y));
  unit->Finish();
  EXPECT_EQ(FirstDiff(image, img), "") << "level image written to memory";
  EXPECT_EQ(score.Pixels(), uint32_t(img.total())) << "every pixel passes the score unit";
  if (after_border) *after_border = unit->Count();
  return corners;
}

TEST(FastNms, EqualsCvFast) {
  for (const auto& [name, frame] : Frames()) {
    for (int t : {5, 20, 60}) {
      std::vector<cv::KeyPoint> kps;
      cv::FAST(frame, kps, t, true);
      std::set<Corner> want;
      for (const cv::KeyPoint& k : kps)
        want.insert({cvRound(k.pt.x), cvRound(k.pt.y), cvRound(k.response)});
      uint32_t inside = 0;
      const std::set<Corner> got = RunLevel(frame, t, &inside);
      ASSERT_EQ(got.size(), want.size()) << name << " t " << t;
      auto g = got.begin();
      for (auto w = want.begin(); w != want.end(); ++w, ++g)
        ASSERT_EQ(*g, *w) << name << " t " << t << ": first differing corner (x, y, score)";
      // The border drop counts exactly the corners runByImageBorder keeps.
      std::vector<cv::KeyPoint> border = kps;
      cv::KeyPointsFilter::runByImageBorder(border, frame.size(), kBorder);
      EXPECT_EQ(inside, border.size()) << name << " t " << t;
      EXPECT_LE(inside, CandidateBound(frame.cols, frame.rows)) << name;
    }
  }
}

// The score alone, against cv::FAST's response on many single windows: a 7x7 image has one
// scored pixel, its centre, whose unscored neighbours are 0 to the NMS, so cv::FAST(t, NMS)
// returns it with its score exactly when it is a corner (the score of a corner is >= t >= 1).
// Half the windows are uniform noise; the other half are built corners near the decision: a
// run of 7 to 12 ring pixels brighter (or darker) than the centre by t - 2 .. t + 40, the
// rest random.
TEST(FastScore, EqualsCvFastResponseOnSingleWindows) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  int corners = 0;
  constexpr int kWindows = 20000;
  for (int n = 0; n < kWindows; ++n) {
    const int t = 1 + n % 60;
    cv::Mat img(kFastWindow, kFastWindow, CV_8U);
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) img.at<uint8_t>(y, x) = uint8_t(byte(rng));
    if (n % 2 == 1) {
      const int c = byte(rng);
      img.at<uint8_t>(3, 3) = uint8_t(c);
      const int start = byte(rng) % 16, len = 7 + byte(rng) % 6;
      const int sign = (byte(rng) % 2) ? 1 : -1;
      for (int k = 0; k < len; ++k) {
        const int i = (start + k) % 16;
        const int v = std::clamp(c + sign * (t - 2 + byte(rng) % 43), 0, 255);
        img.at<uint8_t>(3 + kCircleDy[i], 3 + kCircleDx[i]) = uint8_t(v);
      }
    }
    std::vector<cv::KeyPoint> kps;
    cv::FAST(img, kps, t, true);
    ASSERT_LE(kps.size(), 1u);
    Window<uint8_t, kFastWindow> w;
    for (int y = 0; y < kFastWindow; ++y)
      for (int x = 0; x < kFastWindow; ++x) w.win[y][x] = img.at<uint8_t>(y, x);
    const int want = kps.empty() ? 0 : cvRound(kps[0].response);
    ASSERT_EQ(int(FastScore(w, t)), want) << "window " << n << " t " << t;
    corners += !kps.empty();
  }
  // Both outcomes are exercised often.
  EXPECT_GT(corners, kWindows / 10);
  EXPECT_LT(corners, kWindows - kWindows / 10);
}

// ORB's blur: GaussianBlur(7x7, 2, BORDER_REFLECT_101) in place on the level inside a
// 32-pixel REFLECT_101 border of a larger buffer (a submatrix, so OpenCV's float path).
cv::Mat OrbBlur(const cv::Mat& level) {
  cv::Mat buffer;
  cv::copyMakeBorder(level, buffer, 32, 32, 32, 32, cv::BORDER_REFLECT_101);
  cv::Mat inner = buffer(cv::Rect(32, 32, level.cols, level.rows));
  cv::GaussianBlur(inner, inner, cv::Size(7, 7), 2, 2, cv::BORDER_REFLECT_101);
  return inner.clone();
}

// The describe engine's window blur around (x, y) of a level: BlurWindow on the 43x43 raw
// window, the 37x37 blurred window centred on (x, y).
cv::Mat WindowBlur(const cv::Mat& level, int x, int y) {
  uint8_t raw[kRawWindowSide][kRawWindowSide];
  for (int r = 0; r < kRawWindowSide; ++r)
    for (int c = 0; c < kRawWindowSide; ++c)
      raw[r][c] = level.at<uint8_t>(y - kRawWindowRadius + r, x - kRawWindowRadius + c);
  uint8_t out[kBriefSide][kBriefSide];
  BlurWindow(raw, out);
  return cv::Mat(kBriefSide, kBriefSide, CV_8UC1, out).clone();
}

// Keypoint positions whose descriptor windows cover every pixel a descriptor of a w x h level
// can sample: a grid of step kBriefSide from the border distance kBorder, its last column and
// row at the border distance from the far edges (so the four corner positions are in it).
std::vector<cv::Point> WindowTiling(int w, int h) {
  auto steps = [](int n) {
    std::vector<int> v;
    for (int i = kBorder; i < n - 1 - kBorder; i += kBriefSide) v.push_back(i);
    v.push_back(n - 1 - kBorder);
    return v;
  };
  std::vector<cv::Point> points;
  if (w <= 2 * kBorder || h <= 2 * kBorder) return points;
  for (int y : steps(h))
    for (int x : steps(w)) points.emplace_back(x, y);
  return points;
}

// Random frames and the blur's extremes: uniform noise (every rounding case), a random scene,
// saturated white (the saturation of the column pass), a 0/255 checkerboard.
std::vector<std::pair<std::string, cv::Mat>> RandomFrames() {
  std::vector<std::pair<std::string, cv::Mat>> frames;
  for (uint64_t seed : {61, 62, 63})
    frames.emplace_back("noise 203x157 seed " + std::to_string(seed),
                        testutil::RandomNoise(203, 157, seed));
  frames.emplace_back("scene 320x240", testutil::RandomScene(320, 240, 64));
  frames.emplace_back("white 96x96", cv::Mat(96, 96, CV_8UC1, cv::Scalar(255)));
  cv::Mat checker(97, 101, CV_8UC1);
  for (int y = 0; y < checker.rows; ++y)
    for (int x = 0; x < checker.cols; ++x) checker.at<uint8_t>(y, x) = ((x + y) & 1) ? 255 : 0;
  frames.emplace_back("checkerboard 101x97", checker);
  return frames;
}

// On every level of the frames, at every golden keypoint and at every position of the tiling,
// the window blur equals ORB's blurred level (OrbBlur, and golden::DescriptorImage) on every
// byte of the 37x37 window.
TEST(Blur, WindowEqualsOrbsBlurAtEveryKeypoint) {
  std::vector<std::pair<std::string, cv::Mat>> frames = Frames();
  for (auto& f : RandomFrames()) frames.push_back(f);
  int64_t windows = 0, keypoint_windows = 0;
  for (const auto& [name, frame] : frames) {
    ASSERT_FALSE(frame.empty()) << name;
    Params p;
    p.features = 2000;
    const golden::Result g = golden::Run(frame, p);
    for (int k = 0; k < int(g.levels.size()); ++k) {
      const cv::Mat& level = g.levels[k];
      const cv::Mat want = golden::DescriptorImage(level);
      ASSERT_EQ(FirstDiff(OrbBlur(level), want), "") << name << " level " << k;
      std::vector<cv::Point> points = WindowTiling(level.cols, level.rows);
      for (const golden::Keypoint& kp : g.kept)
        if (kp.level == k) points.emplace_back(kp.x, kp.y);
      for (const cv::Point& pt : points) {
        const cv::Rect rect(pt.x - kPatternRadius, pt.y - kPatternRadius, kBriefSide, kBriefSide);
        ASSERT_EQ(FirstDiff(WindowBlur(level, pt.x, pt.y), want(rect)), "")
            << name << " level " << k << " window at (" << pt.x << ", " << pt.y
            << "), window coordinates";
      }
      windows += int64_t(points.size());
    }
    keypoint_windows += int64_t(g.kept.size());
  }
  std::cout << "[ figures  ] window blur == ORB's blur on " << windows << " windows ("
            << keypoint_windows << " at keypoints)\n";
  EXPECT_GT(keypoint_windows, 2000);
}

// BORDER_REFLECT_101 index into [0, n): -1 -> 1, n -> n-2. Valid for |overhang| < n.
int Reflect101(int i, int n) {
  if (i < 0) return -i;
  if (i >= n) return 2 * n - 2 - i;
  return i;
}

// The same float filter with each product rounded before it is added (no FMA, as on a CPU
// without it) at (x, y) of a REFLECT_101-bordered image.
int MulThenAddBlur(const cv::Mat& img, int x, int y) {
  const uint32_t* f = kpa::tables::kBlurFloatGrid27;
  auto row = [&](int yy) {
    uint64_t r = 0;
    for (int i = 0; i < kBlurTaps; ++i) {
      const int col = Reflect101(x + i - kBlurRadius, img.cols);
      r = RoundToSingle(r + RoundToSingle(uint64_t(img.at<uint8_t>(yy, col)) * f[i]));
    }
    return r;
  };
  uint64_t r[kBlurTaps];
  for (int j = 0; j < kBlurTaps; ++j) r[j] = row(Reflect101(y + j - kBlurRadius, img.rows));
  uint64_t s = RoundToSingle(r[3] * f[3]);
  for (int k = 1; k <= 3; ++k)
    s = RoundToSingle(s + RoundToSingle(RoundToSingle(r[3 + k] + r[3 - k]) * f[3 + k]));
  uint64_t q = s >> 54;
  const uint64_t rem = s & ((uint64_t(1) << 54) - 1), half = uint64_t(1) << 53;
  if (rem > half || (rem == half && (q & 1))) ++q;
  return int(std::min<uint64_t>(q, 255));
}

// ORB's blur depends on fused multiply-adds: without them some pixels differ, so the blur
// unit's FMA order is not an arbitrary choice (docs/hls.md, "Blur").
TEST(Blur, MulThenAddIsNotOrbsBlur) {
  int64_t pixels = 0, differ = 0;
  for (const auto& [name, frame] : Frames()) {
    const cv::Mat orb = OrbBlur(frame);
    for (int y = 0; y < frame.rows; ++y)
      for (int x = 0; x < frame.cols; ++x)
        differ += MulThenAddBlur(frame, x, y) != orb.at<uint8_t>(y, x);
    pixels += int64_t(frame.total());
  }
  std::cout << "[ figures  ] blur without FMA differs from ORB's on " << differ << " of " << pixels
            << " pixels\n";
  EXPECT_GT(differ, 0);
}

TEST(Blur, GeneratedTapsAreOpenCvsFloatKernel) {
  const cv::Mat k = cv::getGaussianKernel(7, 2, CV_32F);
  for (int i = 0; i < kBlurTaps; ++i) {
    const float f = k.at<float>(i);
    EXPECT_EQ(std::ldexp(double(kpa::tables::kBlurFloatGrid27[i]), -27), double(f)) << i;
    uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    EXPECT_EQ(kpa::tables::kBlurFloatBits[i], bits) << i;
  }
}

TEST(Blur, RoundToSingleIsFloatRounding) {
  std::mt19937_64 rng(51);
  for (int i = 0; i < 200000; ++i) {
    const int bits = 1 + int(rng() % 62);
    const uint64_t v = rng() >> (64 - bits);
    // A value on the grid 2^-40, rounded by the hardware rule and by the FPU.
    const double exact = std::ldexp(double(v >> 11), -29) + std::ldexp(double(v & 2047), -40);
    if (bits > 53) continue;  // the double itself must hold v exactly
    const float want = float(exact);
    ASSERT_EQ(std::ldexp(double(RoundToSingle(v)), -40), double(want)) << v;
  }
}

// ORB's moments (ICAngles): the centre row, then row pairs +-v over u_max[v], written here
// from the description of the algorithm.
void OrbMoments(const cv::Mat& img, int x, int y, int32_t* m10, int32_t* m01) {
  int umax[kpa::kHalfPatch + 2];
  kpa::PatchRowHalfWidths(umax);
  int a = 0, b = 0;
  for (int u = -kHalfPatch; u <= kHalfPatch; ++u) a += u * img.at<uint8_t>(y, x + u);
  for (int v = 1; v <= kHalfPatch; ++v) {
    int vsum = 0;
    for (int u = -umax[v]; u <= umax[v]; ++u) {
      const int p = img.at<uint8_t>(y + v, x + u), m = img.at<uint8_t>(y - v, x + u);
      vsum += p - m;
      a += u * (p + m);
    }
    b += v * vsum;
  }
  *m10 = a;
  *m01 = b;
}

TEST(Moments, EqualOrbIntegerMoments) {
  std::mt19937 rng(31);
  for (const auto& [name, frame] : Frames()) {
    std::uniform_int_distribution<int> xs(kBorder, frame.cols - kBorder - 1),
        ys(kBorder, frame.rows - kBorder - 1);
    for (int i = 0; i < 300; ++i) {
      const int x = xs(rng), y = ys(rng);
      uint8_t patch[kPatchSide][kPatchSide];
      for (int r = 0; r < kPatchSide; ++r)
        for (int c = 0; c < kPatchSide; ++c)
          patch[r][c] = frame.at<uint8_t>(y - kHalfPatch + r, x - kHalfPatch + c);
      const Moments m = PatchMoments(patch);
      int32_t m10, m01;
      OrbMoments(frame, x, y, &m10, &m01);
      ASSERT_EQ(m.m10, m10) << name << " at (" << x << ", " << y << ")";
      ASSERT_EQ(m.m01, m01) << name << " at (" << x << ", " << y << ")";
    }
  }
}

// DescribeKeypoint at the golden model's kept keypoint i, against its record: "" when the
// moments, the bin and every descriptor byte are equal, else the first difference.
std::string RecordVsGolden(const golden::Result& g, size_t i, int bins) {
  const golden::Keypoint& k = g.kept[i];
  const cv::Mat& level = g.levels[k.level];
  Record rec;
  DescribeKeypoint(level.data, level.cols, k.x, k.y, bins, &rec);
  const std::string at = "keypoint " + std::to_string(i) + " (level " + std::to_string(k.level) +
                         ", " + std::to_string(k.x) + ", " + std::to_string(k.y) + ", bin " +
                         std::to_string(k.bin) + ")";
  if (rec.x != k.x || rec.y != k.y) return at + ": position";
  if (rec.m10 != k.m10 || rec.m01 != k.m01)
    return at + ": moments " + std::to_string(rec.m10) + ", " + std::to_string(rec.m01);
  if (rec.bin != k.bin) return at + ": bin " + std::to_string(rec.bin);
  for (int b = 0; b < kpa::kDescriptorBytes; ++b)
    if (rec.desc[b] != g.descriptors.at<uint8_t>(int(i), b))
      return at + ": descriptor byte " + std::to_string(b);
  return "";
}

TEST(Describe, EqualsOrbComputeAtBinnedAngles) {
  // The golden model's descriptors come from cv::ORB::compute with angle = bin * 360 / B.
  for (const auto& [name, frame] : Frames()) {
    for (int bins : {64, 32}) {
      Params p;
      p.bins = bins;
      p.features = 300;
      const golden::Result g = golden::Run(frame, p);
      ASSERT_EQ(g.descriptors.rows, int(g.kept.size())) << name;
      for (size_t i = 0; i < g.kept.size(); ++i)
        ASSERT_EQ(RecordVsGolden(g, i, bins), "") << name << " bins " << bins;
    }
  }
}

// Keypoints at exactly the border distance kBorder from each edge (the nearest the border drop
// lets through, their raw windows 10 px from the edges): bright dots planted at the four corner
// positions, the middle of each side and the centre, on a background squeezed into [80, 150]
// (noise, a real image, a scene), at threshold 50. A dot scores at least 104 and every pixel
// next to it at most 69, so each dot is a kept keypoint of level 0; every kept keypoint's
// record equals the golden model's.
TEST(Describe, EqualsGoldenAtTheBorderDistanceFromEachEdge) {
  const cv::Mat graf = testutil::SampleGrey("graf1.png");
  ASSERT_FALSE(graf.empty());
  const std::vector<std::pair<std::string, cv::Mat>> backgrounds = {
      {"noise 97x131", testutil::RandomNoise(97, 131, 71)},
      {"graf1.png 160x120", graf(cv::Rect(200, 150, 160, 120)).clone()},
      {"scene 641x479", testutil::RandomScene(641, 479, 72)}};
  int border_keypoints = 0;
  for (const auto& [name, background] : backgrounds) {
    cv::Mat frame;
    background.convertTo(frame, CV_8U, 70.0 / 255.0, 80.0);
    const int w = frame.cols, h = frame.rows;
    std::vector<cv::Point> dots;
    for (int y : {kBorder, h / 2, h - 1 - kBorder})
      for (int x : {kBorder, w / 2, w - 1 - kBorder}) {
        frame.at<uint8_t>(y, x) = 255;
        dots.emplace_back(x, y);
      }
    for (int bins : {64, 32}) {
      Params p;
      p.levels = 1;
      p.threshold = 50;
      p.bins = bins;
      p.features = 10000;
      const golden::Result g = golden::Run(frame, p);
      for (const cv::Point& d : dots) {
        const auto it = std::find_if(g.kept.begin(), g.kept.end(), [&](const golden::Keypoint& k) {
          return k.level == 0 && k.x == d.x && k.y == d.y;
        });
        ASSERT_NE(it, g.kept.end()) << name << ": no golden keypoint at (" << d.x << ", " << d.y
                                    << ")";
        const bool at_border = d.x == kBorder || d.y == kBorder || d.x == w - 1 - kBorder ||
                               d.y == h - 1 - kBorder;
        border_keypoints += at_border;
      }
      for (size_t i = 0; i < g.kept.size(); ++i)
        ASSERT_EQ(RecordVsGolden(g, i, bins), "") << name << " bins " << bins;
    }
  }
  EXPECT_EQ(border_keypoints, 3 * 2 * 8);
}

// Bin b of 32 is the float angle of bin 2b of 64, so hardware needs the 64-bin table only.
TEST(Tables, ThirtyTwoBinPatternIsTheEvenBinsOfTheSixtyFourBinPattern) {
  for (int b = 0; b < 32; ++b)
    for (int i = 0; i < kpa::kPatternPoints; ++i)
      for (int c = 0; c < 2; ++c)
        ASSERT_EQ(kpa::tables::kRotatedPattern32[b][i][c],
                  kpa::tables::kRotatedPattern64[2 * b][i][c])
            << "bin " << b << " point " << i;
}

// The kernels read the quarter table only (hls::PatternPoint): turned, it gives every point of
// every bin of ORB's float rotation, as the generator's tables kRotatedPattern64 and 32 hold it.
TEST(Tables, QuarterTableTurnedGivesEveryBinOfBothTables) {
  for (int bins : {64, 32})
    for (int b = 0; b < bins; ++b)
      for (int i = 0; i < kpa::kPatternPoints; ++i) {
        int x = 0, y = 0;
        kpa::hls::PatternPoint(bins == 32 ? 2 * b : b, i, &x, &y);
        const int8_t* want = bins == 64 ? kpa::tables::kRotatedPattern64[b][i]
                                        : kpa::tables::kRotatedPattern32[b][i];
        ASSERT_EQ(x, want[0]) << bins << " bins, bin " << b << " point " << i;
        ASSERT_EQ(y, want[1]) << bins << " bins, bin " << b << " point " << i;
      }
}

// The RTL's copies of the tables ($readmemh files, SystemVerilog package) hold the same values
// as the header the kernels use; kpa_pattern_quarter.memh (the one the hardware stores) holds
// bins 0..15 of the 64-bin table.
TEST(Tables, RtlFilesHoldTheHeadersValues) {
  for (int bins : {64, 32, kpa::kPatternQuarterBins}) {
    const bool quarter = bins == kpa::kPatternQuarterBins;
    const std::string path = std::string(KPA_GENERATED_DIR) + "/kpa_pattern" +
                             (quarter ? std::string("_quarter") : std::to_string(bins)) + ".memh";
    std::ifstream in(path);
    ASSERT_TRUE(in.good()) << path;
    std::string line;
    std::getline(in, line);
    EXPECT_NE(line.find("Generated by hls/tools/kpa_gen_tables"), std::string::npos) << path;
    // One line a test: point 2t+1 in the high 16 bits, point 2t in the low, each XXYY.
    for (int b = 0; b < bins; ++b)
      for (int t = 0; t < kpa::kPatternPoints / 2; ++t) {
        ASSERT_TRUE(bool(std::getline(in, line))) << path << " ends at bin " << b;
        ASSERT_EQ(line.size(), 8u) << path << " bin " << b << " test " << t;
        const unsigned long v = std::stoul(line, nullptr, 16);
        for (int h = 0; h < 2; ++h) {
          const int i = 2 * t + h;
          const unsigned u = unsigned(v >> (16 * h)) & 0xffffu;
          const int8_t* want = bins == 32 ? kpa::tables::kRotatedPattern32[b][i]
                                          : kpa::tables::kRotatedPattern64[b][i];
          ASSERT_EQ(int8_t(u >> 8), want[0]) << path << " bin " << b << " point " << i;
          ASSERT_EQ(int8_t(u & 0xff), want[1]) << path << " bin " << b << " point " << i;
        }
      }
    EXPECT_FALSE(bool(std::getline(in, line))) << path << " has extra lines";
  }
  std::ifstream sv(std::string(KPA_GENERATED_DIR) + "/kpa_tables_pkg.sv");
  std::stringstream text;
  text << sv.rdbuf();
  std::string cos64 = "BinCos64 [64] = '{";
  for (int j = 0; j < 64; ++j) {
    const int v = kpa::tables::kBinCos64[j];
    cos64 +=
        std::string(j ? ", " : "") + (v < 0 ? "-" : "") + "16'sd" + std::to_string(std::abs(v));
  }
  EXPECT_NE(text.str().find(cos64 + "};"), std::string::npos);
  std::string taps = "BlurFloatGrid27 [7] = '{";
  for (int i = 0; i < kBlurTaps; ++i)
    taps += (i ? ", " : "") + std::to_string(kpa::tables::kBlurFloatGrid27[i]);
  EXPECT_NE(text.str().find(taps + "};"), std::string::npos);
}

TEST(Select, CutoffKeepsWhatRetainBestKeeps) {
  std::mt19937 rng(41);
  for (int trial = 0; trial < 400; ++trial) {
    const int n = int(rng() % 600);
    const int spread = 1 + int(rng() % 255);  // few distinct scores: many ties
    std::vector<cv::KeyPoint> kps;
    ScoreHistogram hist;
    hist.Clear();
    for (int i = 0; i < n; ++i) {
      const int s = 1 + int(rng() % spread);
      kps.emplace_back(cv::Point2f(float(i), 0.f), 7.f, -1.f, float(s));
      hist.Add(s);
    }
    const int wanted = int(rng() % 700);
    std::vector<cv::KeyPoint> kept = kps;
    cv::KeyPointsFilter::retainBest(kept, wanted);
    uint32_t count = 0;
    const int cutoff = hist.Cutoff(uint32_t(wanted), &count);
    size_t at_or_above = 0;
    for (const cv::KeyPoint& k : kps) at_or_above += (k.response >= cutoff);
    ASSERT_EQ(at_or_above, kept.size()) << "n " << n << " wanted " << wanted;
    ASSERT_EQ(count, kept.size()) << "n " << n << " wanted " << wanted;
    for (const cv::KeyPoint& k : kept) ASSERT_GE(k.response, cutoff);
  }
}

TEST(StreamDeathTest, FailsLoudlyOnOverflowAndOnEmptyRead) {
  auto overflow = [] {
    Stream<int, 2> s("two");
    s.write(1);
    s.write(2);
    s.write(3);
  };
  EXPECT_DEATH(overflow(), "write to a full stream \\(stream 'two'\\)");
  auto underflow = [] {
    Stream<int, 4> s("four");
    s.write(1);
    (void)s.read();
    (void)s.read();
  };
  EXPECT_DEATH(underflow(), "read from an empty stream \\(stream 'four'\\)");
  Stream<int, 3> s("fifo");
  for (int round = 0; round < 5; ++round) {
    s.write(round);
    s.write(round + 10);
    EXPECT_EQ(s.read(), round);
    EXPECT_EQ(s.read(), round + 10);
  }
  EXPECT_TRUE(s.empty());
}

}  // namespace
}  // namespace kpa::hls
