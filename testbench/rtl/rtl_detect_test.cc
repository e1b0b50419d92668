// Co-simulation of rtl/kpa_detect.sv against the golden model, bit for bit: every level pixel,
// every candidate, the cut-offs and the kept records, with seeded random tvalid gaps and
// tready back-pressure. `+trace` on the command line writes a VCD of every test
// (rtl_<suite>_<test>.vcd in the working directory).
//
// Matrix (docs/rtl.md, "Verification"): every sample image at one setting and one traffic
// seed; thresholds 5, 20, 60 x levels 1, 4, 8 x three seeds on small frames; odd sizes,
// uniform and checkerboard frames; 1920x1080 once; frames of different sizes back to back;
// a frame after each kind of malformed frame; a dense level within its memory by the floor;
// candidate memory overflow.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <string>

#include "golden/golden.h"
#include "testbench/common/testutil.h"
#include "testbench/hls/hls_run.h"
#include "testbench/rtl/rtl_check.h"
#include "testbench/rtl/rtl_harness.h"

namespace kpa::rtl {
namespace {

bool g_trace = false;

std::string TracePath() {
  if (!g_trace) return {};
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string("rtl_") + info->test_suite_name() + "_" + info->name();
  std::replace(name.begin(), name.end(), '/', '_');
  return name + ".vcd";
}

Params MakeParams(int levels, int threshold, int features = 500) {
  Params p;
  p.levels = levels;
  p.threshold = threshold;
  p.features = features;
  return p;
}

Config MakeConfig(const cv::Mat& grey, const Params& params, int capacity = -1) {
  Config config;
  config.width = grey.cols;
  config.height = grey.rows;
  config.params = params;
  config.capacity = capacity;
  return config;
}

// Back-pressure of the co-simulation runs: gaps on a third of the input cycles, the output
// taken on half of them.
Traffic Random(uint64_t seed) {
  return Traffic{seed, 0.67, 0.5};
}

// Empty when the RTL's records and level images equal the HLS C-sim's (hls_run.h), else the
// first difference.
std::string CompareWithCsim(const hls::test::RunOutput& csim, const FrameRun& run) {
  std::ostringstream out;
  for (size_t k = 0; k < csim.levels.size(); ++k) {
    const cv::Mat& level = csim.levels[k];
    const std::vector<uint8_t>& pixels = run.level_pixels[k];
    if (pixels.size() != level.total()) {
      out << "level " << k << ": rtl " << pixels.size() << " pixels, C-sim " << level.total();
      return out.str();
    }
    for (int y = 0; y < level.rows; ++y)
      for (int x = 0; x < level.cols; ++x)
        if (pixels[size_t(y) * level.cols + x] != level.at<uint8_t>(y, x)) {
          out << "level " << k << " pixel (" << x << ", " << y << "): rtl "
              << int(pixels[size_t(y) * level.cols + x]) << ", C-sim "
              << int(level.at<uint8_t>(y, x));
          return out.str();
        }
  }
  for (size_t i = 0; i < std::min(csim.records.size(), run.records.size()); ++i) {
    const hls::Record& c = csim.records[i];
    const OutRecord& r = run.records[i];
    if (c.level != r.level || c.x != r.x || c.y != r.y || c.score != r.score) {
      out << "record " << i << ": rtl (level " << r.level << ", x " << r.x << ", y " << r.y
          << ", score " << r.score << "), C-sim (level " << c.level << ", x " << c.x << ", y "
          << c.y << ", score " << c.score << ")";
      return out.str();
    }
  }
  if (csim.records.size() != run.records.size()) {
    out << "rtl " << run.records.size() << " records, C-sim " << csim.records.size();
    return out.str();
  }
  return {};
}

// Runs one frame on the RTL and checks it against the golden model and, when `csim`, against
// the HLS C-sim kernel.
void ExpectExact(RtlDetect& dut, const cv::Mat& grey, const Params& params, const Traffic& traffic,
                 const std::string& what, bool csim = true) {
  dut.Configure(MakeConfig(grey, params));
  const golden::Result want = golden::Run(grey, params);
  const FrameRun run = dut.Stream(FrameBeats(grey), 1, traffic).front();
  EXPECT_EQ(CompareWithGolden(want, run), "")
      << what << " " << grey.cols << "x" << grey.rows << ", levels " << params.levels
      << ", threshold " << params.threshold << ", seed " << traffic.seed;
  if (csim) {
    EXPECT_EQ(CompareWithCsim(hls::test::RunKernel(grey, params), run), "")
        << what << " " << grey.cols << "x" << grey.rows << ", levels " << params.levels
        << ", threshold " << params.threshold;
  }
  // The input is never stalled inside a frame.
  EXPECT_EQ(run.input_stalls, 0u) << what;
}

cv::Mat Checkerboard(int width, int height, int square) {
  cv::Mat m(height, width, CV_8UC1);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      m.at<uint8_t>(y, x) = ((x / square + y / square) % 2) ? 230 : 20;
  return m;
}

// ---------------------------------------------------------------------------------------------
// Sample images: all of them (at least 100x100), one setting, one seed; four shards so that
// CTest can run them in parallel.
// ---------------------------------------------------------------------------------------------
constexpr int kShards = 4;

class RtlSampleImages : public ::testing::TestWithParam<int> {};

TEST_P(RtlSampleImages, ExactAgainstGolden) {
  const std::vector<testutil::SampleImage> images = testutil::SampleImages(100, 100);
  ASSERT_FALSE(images.empty());
  RtlDetect dut(TracePath());
  int run = 0;
  for (size_t i = GetParam(); i < images.size(); i += kShards) {
    const cv::Mat grey = testutil::FitToAccelerator(images[i].grey);
    ExpectExact(dut, grey, MakeParams(8, 20), Traffic{11 + i, 0.9, 0.5}, images[i].name);
    ++run;
  }
  EXPECT_GT(run, 0);
}

INSTANTIATE_TEST_SUITE_P(Shards, RtlSampleImages, ::testing::Range(0, kShards));

// ---------------------------------------------------------------------------------------------
// Thresholds x levels x seeds.
// ---------------------------------------------------------------------------------------------
TEST(RtlDetect, ThresholdLevelSeedMatrixSmallScene) {
  RtlDetect dut(TracePath());
  const cv::Mat grey = testutil::RandomScene(97, 131, 5);
  for (int threshold : {5, 20, 60})
    for (int levels : {1, 4, 8})
      for (uint64_t seed : {1, 2, 3})
        ExpectExact(dut, grey, MakeParams(levels, threshold), Random(seed), "scene");
}

TEST(RtlDetect, ThresholdLevelSeedMatrixSampleCrop) {
  RtlDetect dut(TracePath());
  const cv::Mat grey = testutil::SampleGrey("graf1.png")(cv::Rect(200, 150, 240, 180)).clone();
  for (int threshold : {5, 20, 60})
    for (int levels : {1, 4, 8})
      for (uint64_t seed : {4, 5, 6})
        ExpectExact(dut, grey, MakeParams(levels, threshold), Random(seed), "graf1 crop");
}

TEST(RtlDetect, ThresholdLevelMatrixOddSize641x479) {
  RtlDetect dut(TracePath());
  const cv::Mat grey = testutil::RandomScene(641, 479, 9);
  for (int threshold : {5, 20, 60})
    for (int levels : {1, 4, 8})
      ExpectExact(dut, grey, MakeParams(levels, threshold), Random(threshold + levels), "scene");
}

TEST(RtlDetect, SeedsOnSampleImage) {
  RtlDetect dut(TracePath());
  const cv::Mat grey = testutil::SampleGrey("box.png");
  for (uint64_t seed : {21, 22, 23}) ExpectExact(dut, grey, MakeParams(8, 20), Random(seed), "box");
}

// ---------------------------------------------------------------------------------------------
// Sizes and special frames.
// ---------------------------------------------------------------------------------------------
TEST(RtlDetect, OddSizes) {
  RtlDetect dut(TracePath());
  ExpectExact(dut, testutil::RandomScene(97, 131, 1), MakeParams(8, 20), Random(7), "scene");
  ExpectExact(dut, testutil::RandomNoise(201, 149, 2), MakeParams(8, 20), Random(8), "noise");
  // The smallest frame: the upper levels are under 63 pixels and keep nothing.
  ExpectExact(dut, testutil::RandomScene(32, 32, 3), MakeParams(8, 5), Random(9), "scene");
  ExpectExact(dut, testutil::RandomScene(63, 70, 4), MakeParams(2, 5), Random(10), "scene");
}

TEST(RtlDetect, UniformAndCheckerboard) {
  RtlDetect dut(TracePath());
  ExpectExact(dut, cv::Mat(240, 320, CV_8UC1, cv::Scalar(0)), MakeParams(8, 20), Random(1),
              "black");
  ExpectExact(dut, cv::Mat(240, 320, CV_8UC1, cv::Scalar(255)), MakeParams(8, 20), Random(2),
              "white");
  ExpectExact(dut, Checkerboard(320, 240, 8), MakeParams(8, 20), Random(3), "checkerboard");
  ExpectExact(dut, Checkerboard(333, 251, 5), MakeParams(4, 5), Random(4), "checkerboard");
}

TEST(RtlDetect, FullHd) {
  RtlDetect dut(TracePath());
  ExpectExact(dut, testutil::RandomScene(1920, 1080, 12), MakeParams(8, 20, 2000), Random(13),
              "scene");
}

// The shared FAST score units at the worst level arrival: the largest frame, every level, the
// input offered every cycle and the output always taken (docs/sharing.md: the level streams'
// timing does not depend on the image). Exact, the input never stalled, and each secondary
// level's FIFO holds a few pixels at most: the cycle model of the level streams gives a backlog
// of 3, 3 and 4 pixels for levels 5, 6 and 7; half the FIFO's 16 is the bound asserted here,
// and a level that had to wait at all shows a use of at least 1.
TEST(RtlDetect, SharedScoreUnitsAtTheFullRateOfTheLargestFrame) {
  RtlDetect dut(TracePath());
  const cv::Mat grey = testutil::RandomScene(1920, 1080, 15);
  const Params params = MakeParams(8, 20, 2000);
  dut.Configure(MakeConfig(grey, params));
  const golden::Result want = golden::Run(grey, params);
  const FrameRun run = dut.Stream(FrameBeats(grey), 1, Traffic{16, 1.0, 1.0}).front();
  ASSERT_TRUE(run.done);
  EXPECT_EQ(run.err, 0u);
  EXPECT_EQ(run.input_stalls, 0u);
  EXPECT_EQ(CompareWithGolden(want, run), "");
  ASSERT_EQ(run.share_max.size(), size_t(kMaxLevels));
  // The secondaries, from the HLS kernel's table of the units (the RTL has its own copy of
  // the grouping: a level whose unit also serves a lower level waits in a FIFO).
  for (int k = 0; k < kMaxLevels; ++k) {
    bool secondary = false;
    for (int j = 0; j < k; ++j) secondary |= hls::kScoreUnitOfLevel[j] == hls::kScoreUnitOfLevel[k];
    std::printf("level %d: share FIFO use at most %d\n", k, run.share_max[k]);
    if (secondary) {
      EXPECT_GE(run.share_max[k], 1) << "level " << k;
      EXPECT_LE(run.share_max[k], 8) << "level " << k;
    } else {
      EXPECT_EQ(run.share_max[k], 0) << "level " << k << " has no share FIFO";
    }
  }
}

// A level chain that overloads a shared unit (every level one pixel smaller than the one
// before, so levels 2 and 7 each bring nearly a pixel a clock to their unit; the registers of
// kpa_accel and hls::RegsValid refuse such a chain): a secondary pixel finds its FIFO full, and
// the frame fails as a level fault (err bit 3), with no records, instead of running on with a
// pixel lost. The design's assertions are off for that frame (one of them is that the FIFO
// always has room); the next frame on ORB's pyramid runs exact.
TEST(RtlDetect, OverloadedScoreUnitFailsTheFrame) {
  RtlDetect dut(TracePath());
  const cv::Mat grey = testutil::RandomScene(160, 120, 17);
  const Params params = MakeParams(8, 20, 500);
  Config over = MakeConfig(grey, params);
  for (int k = 1; k < kMaxLevels; ++k) {
    over.level_width.push_back(grey.cols - k);
    over.level_height.push_back(grey.rows - k);
  }
  dut.SetAssertions(false);
  dut.Configure(over);
  const FrameRun bad = dut.Stream(FrameBeats(grey), 1, Traffic{18, 1.0, 1.0}).front();
  EXPECT_NE(bad.err & 8u, 0u) << "the lost pixel is a level fault";
  EXPECT_TRUE(bad.records.empty());
  EXPECT_FALSE(bad.done) << "an aborted frame has no done";
  dut.SetAssertions(true);
  dut.ClearErrors();
  ExpectExact(dut, grey, params, Traffic{19, 1.0, 1.0}, "after the overload");
}

TEST(RtlDetect, FeatureCounts) {
  RtlDetect dut(TracePath());
  const cv::Mat grey = testutil::RandomScene(320, 240, 14);
  // N = 1 leaves n_k = 0 on the lower levels (keep none); N = 65535 keeps everything.
  for (int features : {1, 10, 65535})
    ExpectExact(dut, grey, MakeParams(8, 10, features), Random(features), "scene");
}

// ---------------------------------------------------------------------------------------------
// Frame sequences.
// ---------------------------------------------------------------------------------------------
TEST(RtlDetect, BackToBackFramesOfDifferentSizes) {
  RtlDetect dut(TracePath());
  const Params params = MakeParams(8, 20);
  const cv::Mat a = testutil::RandomScene(320, 240, 15);
  const cv::Mat b = testutil::RandomScene(211, 173, 16);
  const cv::Mat c = testutil::RandomScene(211, 173, 17);
  std::vector<Beat> beats = FrameBeats(a);
  for (const cv::Mat* m : {&b, &c}) {
    const std::vector<Beat> more = FrameBeats(*m);
    beats.insert(beats.end(), more.begin(), more.end());
  }
  dut.Configure(MakeConfig(a, params));
  const std::vector<FrameRun> runs =
      dut.Stream(beats, 3, Random(18), {MakeConfig(b, params), MakeConfig(c, params)});
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(CompareWithGolden(golden::Run(a, params), runs[0]), "") << "frame 1";
  EXPECT_EQ(CompareWithGolden(golden::Run(b, params), runs[1]), "") << "frame 2";
  EXPECT_EQ(CompareWithGolden(golden::Run(c, params), runs[2]), "") << "frame 3";
}

enum class Malformation { kShortLine, kMissingTlast, kEarlyStart };

// A malformed frame of `grey`'s size, then the well-formed frame `next`: the error bit is set,
// the malformed frame yields nothing, the next one is exact.
void ExpectRecovery(Malformation kind, uint32_t err_bit, uint64_t seed) {
  RtlDetect dut(TracePath());
  // Few features, so that every level's cut-off depends on a cleared histogram.
  const Params params = MakeParams(8, 20, 60);
  const cv::Mat bad = testutil::RandomScene(200, 150, seed);
  const cv::Mat next = testutil::RandomScene(200, 150, seed + 100);
  std::vector<Beat> beats = FrameBeats(bad);
  const int w = bad.cols;
  switch (kind) {
    case Malformation::kShortLine:  // line 40 ends 3 pixels early
      beats.erase(beats.begin() + 40 * w + w - 4, beats.begin() + 40 * w + w - 1);
      beats[40 * w + w - 5].last = true;
      break;
    case Malformation::kMissingTlast:  // line 60 has no tlast
      beats[60 * w + w - 1].last = false;
      break;
    case Malformation::kEarlyStart:  // the frame stops after 100.5 lines
      beats.resize(100 * w + w / 2);
      break;
  }
  const std::vector<Beat> good = FrameBeats(next);
  beats.insert(beats.end(), good.begin(), good.end());
  dut.Configure(MakeConfig(bad, params));
  std::vector<FrameRun> runs = dut.Stream(beats, 1, Random(seed));
  ASSERT_EQ(runs.size(), 1u);
  FrameRun run = runs[0];
  EXPECT_EQ(run.err, err_bit) << "sticky error bits";
  if (kind != Malformation::kEarlyStart) {
    EXPECT_GT(run.drop_count, 0u) << "dropped beats counted";
  }
  run.err = 0;
  EXPECT_EQ(CompareWithGolden(golden::Run(next, params), run), "") << "frame after the bad one";

  // The sticky bits stay until cleared; a further frame runs clean.
  dut.ClearErrors();
  const std::vector<FrameRun> again = dut.Stream(FrameBeats(bad), 1, Random(seed + 1));
  EXPECT_EQ(CompareWithGolden(golden::Run(bad, params), again.at(0)), "") << "clean frame";
}

TEST(RtlDetect, RecoversAfterShortLine) {
  ExpectRecovery(Malformation::kShortLine, 1u, 30);
}
TEST(RtlDetect, RecoversAfterMissingTlast) {
  ExpectRecovery(Malformation::kMissingTlast, 2u, 31);
}
TEST(RtlDetect, RecoversAfterEarlyStartOfFrame) {
  ExpectRecovery(Malformation::kEarlyStart, 4u, 32);
}

// ---------------------------------------------------------------------------------------------
// The floor: a level with more candidates than its memory holds, of which fewer than that are
// at or above the rising floor, drops nothing and gives the golden records. aero1.jpg at
// threshold 20 has 4,458 candidates on level 0 (golden); with 2,000 features (n_0 = 434) a
// capacity of 2,048 holds what the floor keeps.
// ---------------------------------------------------------------------------------------------
TEST(RtlDetect, FloorKeepsADenseLevelWithinItsMemory) {
  RtlDetect dut(TracePath());
  const cv::Mat grey = testutil::SampleGrey("aero1.jpg");
  const Params params = MakeParams(8, 20, 2000);
  constexpr int kCapacity = 2048;
  const golden::Result want = golden::Run(grey, params);
  ASSERT_GT(want.candidates[0].size(), size_t(kCapacity)) << "level 0 must not fit unfiltered";
  dut.Configure(MakeConfig(grey, params, kCapacity));
  const FrameRun run = dut.Stream(FrameBeats(grey), 1, Random(51)).front();
  ASSERT_TRUE(run.done);
  EXPECT_EQ(run.err, 0u);
  EXPECT_EQ(run.overflow, 0u);
  EXPECT_EQ(run.cand_dropped, 0u);
  EXPECT_EQ(CompareWithGolden(want, run), "");
  for (int k = 0; k < params.levels; ++k) {
    EXPECT_LE(run.cand_stored[k], run.cand_count[k]) << "level " << k;
    EXPECT_LE(run.cand_stored[k], uint32_t(kCapacity)) << "level " << k;
  }
  // The kept records of level 0 are fewer than its memory holds; the floor stored some more.
  EXPECT_LT(run.cand_stored[0], want.candidates[0].size());
  EXPECT_GE(run.cand_stored[0], uint32_t(want.features_per_level[0]));
}

// ---------------------------------------------------------------------------------------------
// Candidate memory overflow: flagged, counted, and the kept set is the tie-inclusive best of
// the candidates that were stored (the first `capacity` in raster order; with 12 entries and
// n_k above 12 on every level the floor never rises, so every candidate is offered).
// ---------------------------------------------------------------------------------------------
TEST(RtlDetect, CandidateOverflowIsFlaggedAndCounted) {
  RtlDetect dut(TracePath());
  const Params params = MakeParams(4, 10, 100);
  const cv::Mat grey = testutil::RandomScene(320, 240, 40);
  constexpr int kCapacity = 12;
  dut.Configure(MakeConfig(grey, params, kCapacity));
  const golden::Result want = golden::Run(grey, params);
  const FrameRun run = dut.Stream(FrameBeats(grey), 1, Random(41)).front();
  ASSERT_TRUE(run.done);
  EXPECT_EQ(run.err, 0u);
  std::vector<golden::Keypoint> kept;
  uint32_t overflow = 0, dropped = 0;
  for (int k = 0; k < params.levels; ++k) {
    const std::vector<golden::Keypoint>& all = want.candidates[k];
    ASSERT_GT(all.size(), size_t(kCapacity)) << "level " << k << " must overflow";
    overflow |= 1u << k;
    dropped += uint32_t(all.size() - kCapacity);
    EXPECT_EQ(run.cand_count[k], uint32_t(kCapacity));
    const std::vector<golden::Keypoint> stored(all.begin(), all.begin() + kCapacity);
    const int n = want.features_per_level[k];
    std::vector<int> scores;
    for (const golden::Keypoint& c : stored) scores.push_back(c.score);
    std::sort(scores.begin(), scores.end(), std::greater<int>());
    const int cut = (n == 0) ? 256 : (int(stored.size()) > n ? scores[n - 1] : 0);
    for (const golden::Keypoint& c : stored)
      if (c.score >= cut) kept.push_back(c);
  }
  EXPECT_EQ(run.overflow, overflow);
  EXPECT_EQ(run.cand_dropped, dropped);
  EXPECT_EQ(CompareRecords(kept, run), "");
}

}  // namespace
}  // namespace kpa::rtl

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  kpa::rtl::SetCommandArgs(argc, argv);
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "+trace") kpa::rtl::g_trace = true;
  return RUN_ALL_TESTS();
}
