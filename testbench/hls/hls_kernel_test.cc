// The whole accelerator top (kpa_accel) against the golden model, compared as exact sets and
// exact bytes: every keypoint (level, x, y, score, m10, m01, bin), every descriptor byte, in
// canonical order, the per-level candidate counts and the header in out_mem. A failure names
// the image, the parameters and the first differing keypoint or byte. Also: output-buffer
// overflow (exactly as many records as fit, every one exact, the exact number dropped),
// candidate-memory overflow, a malformed stream and refused registers (out_mem untouched).
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "golden/golden.h"
#include "testbench/common/testutil.h"
#include "testbench/hls/hls_run.h"

namespace kpa::hls {
namespace {

using testutil::MakeParams;

std::string Describe(const std::string& image, const Params& p) {
  std::ostringstream s;
  s << image << " (threshold " << p.threshold << ", levels " << p.levels << ", features "
    << p.features << ", bins " << p.bins << ")";
  return s.str();
}

std::string Show(const Record& r) {
  std::ostringstream s;
  s << "level " << r.level << " (" << r.x << ", " << r.y << ") score " << r.score << " m10 "
    << r.m10 << " m01 " << r.m01 << " bin " << r.bin;
  return s.str();
}

std::string Show(const golden::Keypoint& k) {
  std::ostringstream s;
  s << "level " << k.level << " (" << k.x << ", " << k.y << ") score " << k.score << " m10 "
    << k.m10 << " m01 " << k.m01 << " bin " << k.bin;
  return s.str();
}

bool SameKeypoint(const Record& r, const golden::Keypoint& k) {
  return r.level == k.level && r.x == k.x && r.y == k.y && r.score == k.score && r.m10 == k.m10 &&
         r.m01 == k.m01 && r.bin == k.bin;
}

// "" when record r equals golden keypoint i with its descriptor row, else the difference.
std::string RecordDiff(const Record& r, const golden::Result& g, size_t i) {
  const golden::Keypoint& k = g.kept[i];
  if (!SameKeypoint(r, k))
    return "keypoint " + std::to_string(i) + ": kernel " + Show(r) + ", golden " + Show(k);
  for (int b = 0; b < kpa::kDescriptorBytes; ++b) {
    const int want = g.descriptors.at<uint8_t>(int(i), b);
    if (r.desc[b] != want)
      return "keypoint " + std::to_string(i) + " (" + Show(k) + ") descriptor byte " +
             std::to_string(b) + ": kernel " + std::to_string(r.desc[b]) + ", golden " +
             std::to_string(want);
  }
  return "";
}

// The header at the start of out_mem reports what the status registers do, and its bytes are
// the layout of hls/kpa_types.h: count and dropped as little-endian u32, the flags, "KPA1".
void ExpectHeader(const test::RunOutput& k, const std::string& what) {
  const Status& st = k.status;
  const uint8_t* b = k.header_bytes;
  auto u32 = [&](int at) {
    return uint32_t(b[at]) | uint32_t(b[at + 1]) << 8 | uint32_t(b[at + 2]) << 16 |
           uint32_t(b[at + 3]) << 24;
  };
  EXPECT_EQ(u32(0), st.out_count) << what;
  EXPECT_EQ(u32(4), st.out_dropped) << what;
  EXPECT_EQ(u32(8), st.flags) << what;
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b + 12), 4), "KPA1") << what;
  EXPECT_EQ(k.header.magic, kHeaderMagic) << what;
  EXPECT_EQ(k.header.out_count, st.out_count) << what;
}

// Runs both and compares everything; returns the number of keypoints compared.
size_t ExpectSame(const std::string& image, const cv::Mat& grey, const Params& p) {
  const std::string what = Describe(image, p);
  const golden::Result g = golden::Run(grey, p);
  const test::RunOutput k = test::RunKernel(grey, p);
  EXPECT_EQ(k.status.flags, 0u) << what;
  EXPECT_EQ(k.status.out_dropped, 0u) << what;
  ExpectHeader(k, what);
  for (int l = 0; l < p.levels; ++l)
    EXPECT_EQ(k.status.cand_count[l], g.candidates[l].size()) << what << " level " << l;
  const size_t n = std::min(k.records.size(), g.kept.size());
  for (size_t i = 0; i < n; ++i) {
    const std::string diff = RecordDiff(k.records[i], g, i);
    if (!diff.empty()) {
      ADD_FAILURE() << what << ": first difference at " << diff;
      return n;
    }
  }
  if (k.records.size() != g.kept.size()) {
    ADD_FAILURE() << what << ": kernel wrote " << k.records.size() << " records, golden kept "
                  << g.kept.size() << "; first unmatched: "
                  << (k.records.size() > n ? Show(k.records[n]) : Show(g.kept[n]));
  }
  return n;
}

cv::Mat Checkerboard(int w, int h, int square) {
  cv::Mat m(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<uint8_t>(y, x) = ((x / square + y / square) % 2) ? 230 : 25;
  return m;
}

TEST(KernelVsGolden, EverySampleImageAtDefaults) {
  const std::vector<testutil::SampleImage> images = testutil::SampleImages(100, 100);
  ASSERT_GE(images.size(), 20u);
  const Params p = MakeParams(8, 64);
  size_t keypoints = 0;
  for (const testutil::SampleImage& s : images)
    keypoints += ExpectSame(s.name, testutil::FitToAccelerator(s.grey), p);
  EXPECT_GT(keypoints, 10000u);
  RecordProperty("sample_images", int(images.size()));
}

TEST(KernelVsGolden, ParameterMatrixOnA641x479Scene) {
  const cv::Mat scene = testutil::RandomScene(641, 479, 101);
  for (int t : {5, 20, 60})
    for (int levels : {1, 4, 8})
      for (int features : {100, 500, 2000})
        for (int bins : {64, 32})
          ExpectSame("scene 641x479", scene, MakeParams(levels, bins, features, t));
}

TEST(KernelVsGolden, OddAndSmallSizes) {
  const cv::Mat scene = testutil::RandomScene(97, 131, 102);
  for (int t : {5, 20, 60})
    for (int levels : {1, 4, 8})
      for (int bins : {64, 32}) ExpectSame("scene 97x131", scene, MakeParams(levels, bins, 500, t));
  ExpectSame("scene 32x32", testutil::RandomScene(32, 32, 103), MakeParams(8, 64, 500, 5));
  ExpectSame("noise 641x479", testutil::RandomNoise(641, 479, 104), MakeParams(8, 64, 2000));
  for (int t : {5, 60})
    ExpectSame("noise 320x240", testutil::RandomNoise(320, 240, 105), MakeParams(4, 32, 500, t));
}

TEST(KernelVsGolden, FullHd) {
  const cv::Mat scene = testutil::RandomScene(1920, 1080, 106);
  ExpectSame("scene 1920x1080", scene, MakeParams(8, 64, 2000));
  ExpectSame("scene 1920x1080", scene, MakeParams(4, 32, 500, 5));
  ExpectSame("noise 1920x1080", testutil::RandomNoise(1920, 1080, 107),
             MakeParams(8, 64, 2000, 60));
}

TEST(KernelVsGolden, UniformAndCheckerboardFrames) {
  for (int value : {0, 255}) {
    const cv::Mat flat(480, 640, CV_8UC1, cv::Scalar(value));
    const std::string name = value ? "all-white 640x480" : "all-black 640x480";
    EXPECT_EQ(ExpectSame(name, flat, MakeParams(8, 64, 500, 5)), 0u) << name;
    const test::RunOutput k = test::RunKernel(flat, MakeParams(8, 64, 500, 5));
    EXPECT_EQ(k.status.out_count, 0u) << name;
  }
  // Many equal scores: the tie-inclusive cut-off keeps more than n_k.
  const cv::Mat board = Checkerboard(640, 480, 24);
  for (int bins : {64, 32})
    for (int features : {100, 2000})
      ExpectSame("checkerboard 640x480", board, MakeParams(8, bins, features));
}

// A frame with more kept keypoints than the output buffer holds.
TEST(KernelOverflow, OutputBufferWritesWhatFitsAndCountsTheRest) {
  const cv::Mat img = testutil::SampleGrey("graf1.png");
  const Params p = MakeParams(8, 64, 1000);
  const golden::Result g = golden::Run(img, p);
  ASSERT_GT(g.kept.size(), 100u);
  for (int64_t capacity : {int64_t(0), int64_t(1), int64_t(g.kept.size() / 3),
                           int64_t(g.kept.size() - 1), int64_t(g.kept.size())}) {
    test::RunOptions o;
    o.out_capacity = capacity;
    const test::RunOutput k = test::RunKernel(img, p, o);
    const uint32_t dropped = uint32_t(g.kept.size() - size_t(capacity));
    EXPECT_EQ(k.status.out_count, uint32_t(capacity)) << "capacity " << capacity;
    EXPECT_EQ(k.status.out_dropped, dropped) << "capacity " << capacity;
    EXPECT_EQ((k.status.flags & kFlagOutOverflow) != 0, dropped != 0) << "capacity " << capacity;
    EXPECT_EQ(k.status.flags & ~kFlagOutOverflow, 0u);
    ExpectHeader(k, "capacity " + std::to_string(capacity));
    ASSERT_EQ(k.records.size(), size_t(capacity));
    for (size_t i = 0; i < k.records.size(); ++i)
      ASSERT_EQ(RecordDiff(k.records[i], g, i), "") << "capacity " << capacity;
  }
}

TEST(KernelOverflow, CandidateMemoryFlagsCountsAndKeepsRecordsExact) {
  const cv::Mat img = testutil::SampleGrey("graf1.png");
  const Params p = MakeParams(4, 64, 1000);
  const golden::Result g = golden::Run(img, p);
  test::RunOptions o;
  o.cand_capacity = 50;
  const test::RunOutput k = test::RunKernel(img, p, o);
  EXPECT_NE(k.status.flags & kFlagCandOverflow, 0u);
  ExpectHeader(k, "cand_capacity 50");
  std::map<std::tuple<int, int, int>, size_t> golden_index;
  for (size_t i = 0; i < g.kept.size(); ++i)
    golden_index[{g.kept[i].level, g.kept[i].y, g.kept[i].x}] = i;
  for (int l = 0; l < p.levels; ++l) {
    const uint32_t count = uint32_t(g.candidates[l].size());
    EXPECT_EQ(k.status.cand_count[l], count) << "level " << l;
    EXPECT_EQ(k.status.cand_dropped[l], count > 50 ? count - 50 : 0u) << "level " << l;
  }
  ASSERT_GT(k.records.size(), 0u);
  for (const Record& r : k.records) {
    const auto it = golden_index.find({r.level, r.y, r.x});
    ASSERT_NE(it, golden_index.end()) << "record not kept by golden: " << Show(r);
    EXPECT_EQ(RecordDiff(r, g, it->second), "");
  }
}

TEST(KernelErrors, MalformedStreamIsFlaggedAndCounted) {
  const cv::Mat img = testutil::RandomScene(160, 120, 108);
  test::RunOptions o;
  o.drop_tlast = true;
  const test::RunOutput k = test::RunKernel(img, MakeParams(4, 64), o);
  EXPECT_NE(k.status.flags & kFlagBadStream, 0u);
  EXPECT_EQ(k.status.stream_errors, 1u);
  ExpectHeader(k, "malformed stream");
}

// Every level size the driver programs (ORB's pyramid of a frame up to kMaxWidth) fits the
// level units; with the levels up to k at their widest (each within the chain rule of the one
// before), one pixel wider than the largest is refused.
TEST(KernelErrors, PyramidLevelsFitTheLevelUnits) {
  for (int k = 1; k < kMaxLevels; ++k) {
    EXPECT_LE(kpa::LevelExtent(kMaxWidth, k), LevelMaxWidth(k)) << "level " << k;
    Regs r = MakeRegs(kMaxWidth, kMaxHeight, MakeParams(kMaxLevels, 64));
    EXPECT_TRUE(RegsValid(r));
    ASSERT_LT(LevelMaxWidth(k), r.level_width[k - 1]) << "level " << k;
    for (int j = 1; j <= k; ++j) r.level_width[j] = uint16_t(LevelMaxWidth(j));
    EXPECT_TRUE(RegsValid(r)) << "level " << k;
    r.level_width[k] = uint16_t(LevelMaxWidth(k) + 1);
    EXPECT_FALSE(RegsValid(r)) << "level " << k;
  }
}

// ORB's pyramid steps by at most 5/6 plus one pixel (6 n_k - 5 n_(k-1) <= 5 over every extent
// up to twice the largest frame), inside the chain rule's 5/6 plus two.
TEST(KernelErrors, PyramidIsInsideTheLevelChainRule) {
  int worst = -(1 << 20);
  for (int n = kFastWindow; n <= 2 * kMaxWidth; ++n) {
    for (int k = 1; k < kMaxLevels; ++k) {
      const int from = kpa::LevelExtent(n, k - 1), to = kpa::LevelExtent(n, k);
      worst = std::max(worst, 6 * to - 5 * from);
      EXPECT_TRUE(LevelChainStep(from, to)) << "extent " << n << " level " << k;
    }
  }
  EXPECT_LE(worst, 5);
}

// A level more than 5/6 of the one before plus 2 pixels, in width or in height, is refused;
// exactly at the rule it is taken.
TEST(KernelErrors, LevelChainOffTheRuleIsRefused) {
  const Regs good = MakeRegs(640, 480, MakeParams(kMaxLevels, 64));
  ASSERT_TRUE(RegsValid(good));
  for (int k = 1; k < kMaxLevels; ++k) {
    for (int axis = 0; axis < 2; ++axis) {
      Regs r = good;
      uint16_t* n = axis == 0 ? r.level_width : r.level_height;
      // The largest n_k of the rule (6 n_k <= 5 n_(k-1) + 12), below the level before.
      const int at_rule = (5 * n[k - 1] + 12) / 6;
      ASSERT_LT(at_rule, n[k - 1]);
      n[k] = uint16_t(at_rule);
      if (k + 1 < kMaxLevels) n[k + 1] = uint16_t(std::min<int>(n[k + 1], (5 * at_rule + 12) / 6));
      EXPECT_TRUE(RegsValid(r)) << "level " << k << " axis " << axis;
      n[k] = uint16_t(at_rule + 1);
      EXPECT_FALSE(RegsValid(r)) << "level " << k << " axis " << axis;
    }
  }
}

// Two levels at most on a FAST score unit, every level on one, and on the fastest chain the
// rule allows from the largest frame (each level at its rule's largest) no unit's levels bring
// more pixels than the frame has: a unit that takes one a clock keeps up.
TEST(KernelErrors, ScoreUnitsKeepUpOnTheFastestLevelChain) {
  int levels_of[kScoreUnits] = {};
  for (int k = 0; k < kMaxLevels; ++k) {
    ASSERT_GE(kScoreUnitOfLevel[k], 0);
    ASSERT_LT(kScoreUnitOfLevel[k], kScoreUnits);
    ++levels_of[kScoreUnitOfLevel[k]];
  }
  for (int u = 0; u < kScoreUnits; ++u) EXPECT_TRUE(levels_of[u] == 1 || levels_of[u] == 2);
  int64_t w = kMaxWidth, h = kMaxHeight;
  int64_t pixels[kScoreUnits] = {};
  for (int k = 0; k < kMaxLevels; ++k) {
    pixels[kScoreUnitOfLevel[k]] += w * h;
    w = (5 * w + 12) / 6;
    h = (5 * h + 12) / 6;
  }
  for (int u = 0; u < kScoreUnits; ++u)
    EXPECT_LE(pixels[u], int64_t(kMaxWidth) * kMaxHeight) << "unit " << u;
}

TEST(KernelErrors, BadRegistersAreRefusedWithoutReadingOrWriting) {
  const Regs good = MakeRegs(64, 48, MakeParams(2, 64, 100));
  std::vector<Regs> bad(7, good);
  bad[0].levels = 0;
  bad[1].levels = 9;
  bad[2].bins = 16;
  bad[3].threshold = 0;
  bad[4].level_width[1] = 64;  // not smaller than level 0
  bad[5].width = 1921;
  bad[6] = MakeRegs(kMaxWidth, 48, MakeParams(2, 64, 100));
  bad[6].level_width[1] = uint16_t(LevelMaxWidth(1) + 1);  // smaller than level 0, too wide
  for (size_t i = 0; i < bad.size(); ++i) {
    FrameStream in("frame");
    in.write(AxisPixel{});
    Status st;
    uint64_t out[kHeaderWords + kRecordWords];
    std::fill(std::begin(out), std::end(out), 0xCDCDCDCDCDCDCDCDull);
    kpa_accel(in, bad[i], nullptr, nullptr, out, &st);
    EXPECT_EQ(st.flags, kFlagBadRegs) << "case " << i;
    EXPECT_EQ(st.out_count, 0u) << "case " << i;
    EXPECT_EQ(std::count(std::begin(out), std::end(out), 0xCDCDCDCDCDCDCDCDull),
              kHeaderWords + kRecordWords)
        << "case " << i << ": out_mem was written";
    EXPECT_EQ(in.size(), 1) << "case " << i << ": the stream was read";
  }
}

}  // namespace
}  // namespace kpa::hls
