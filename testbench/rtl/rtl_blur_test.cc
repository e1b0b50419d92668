// Co-simulation of the blur unit rtl/kpa_blur.sv (Verilator model, MaxWidth 700) against the
// HLS blur (hls/kpa_blur.h: BlurRowPass, BlurColumn, called directly) and against ORB's blur
// (golden::DescriptorImage), bit for bit on the interior 3 <= x < W-3, 3 <= y < H-3. Pixels go
// in with seeded random valid gaps (short ones and occasional gaps of thousands of cycles);
// every output is checked for its position in raster order, its value and its latency.
// `+trace` on the command line writes rtl_blur_<test>.vcd in the working directory.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <verilated.h>
#include <verilated_vcd_c.h>
#include <opencv2/core.hpp>

#include "Vkpa_blur.h"
#include "golden/golden.h"
#include "hls/kpa_blur.h"
#include "testbench/common/testutil.h"

namespace kpa::rtl {
namespace {

bool g_trace = false;
int g_argc = 0;
char** g_argv = nullptr;

constexpr int kMaxWidth = KPA_RTL_BLUR_MAX_WIDTH;
// Cycles from a pixel on pix_i to the output it completes (kpa_blur.sv, OutLatency).
constexpr uint64_t kLatency = 42;
constexpr int kRadius = hls::kBlurRadius;

struct Output {
  int x = 0, y = 0, pix = 0;
  uint64_t cycle = 0;
};

// Pixel timing: each cycle a pixel is offered with probability valid_prob; in any cycle a
// long gap of 1..max_gap cycles starts with probability long_gap_prob.
struct Traffic {
  uint64_t seed = 1;
  double valid_prob = 0.7;
  double long_gap_prob = 1e-4;
  int max_gap = 3000;
};

class BlurModel {
 public:
  explicit BlurModel(const std::string& trace_path)
      : context_(std::make_unique<VerilatedContext>()) {
    if (g_argc > 0) context_->commandArgs(g_argc, g_argv);
    if (!trace_path.empty()) context_->traceEverOn(true);
    top_ = std::make_unique<Vkpa_blur>(context_.get(), "kpa_blur");
    if (!trace_path.empty()) {
      trace_ = std::make_unique<VerilatedVcdC>();
      top_->trace(trace_.get(), 99);
      trace_->open(trace_path.c_str());
    }
    top_->frame_start_i = 0;
    top_->pix_valid_i = 0;
    top_->rst_ni = 0;
    for (int i = 0; i < 4; ++i) Step();
    top_->rst_ni = 1;
    Step();
    outputs_.clear();
  }

  ~BlurModel() {
    top_->final();
    if (trace_) trace_->close();
  }

  // One cycle of frame_start_i with the level's size.
  void StartFrame(int width, int height) {
    top_->frame_start_i = 1;
    top_->width_i = width;
    top_->height_i = height;
    Step();
    top_->frame_start_i = 0;
  }

  // The first `count` pixels of `level` in raster order (all when count < 0), with gaps.
  // pixel_cycles() gives the cycle of each pixel sent since the last StartFrame.
  void Stream(const cv::Mat& level, const Traffic& traffic, int count = -1) {
    std::mt19937_64 rng(traffic.seed);
    std::bernoulli_distribution offer(traffic.valid_prob), long_gap(traffic.long_gap_prob);
    std::uniform_int_distribution<int> gap_length(1, traffic.max_gap);
    const int n = count < 0 ? int(level.total()) : std::min(count, int(level.total()));
    pixel_cycles_.assign(size_t(n), 0);
    for (int i = 0; i < n;) {
      if (long_gap(rng)) Idle(gap_length(rng));
      if (!offer(rng)) {
        Step();
        continue;
      }
      top_->pix_valid_i = 1;
      top_->pix_i = level.at<uint8_t>(i / level.cols, i % level.cols);
      pixel_cycles_[size_t(i)] = cycle_;
      Step();
      top_->pix_valid_i = 0;
      ++i;
    }
  }

  void Idle(int cycles) {
    for (int i = 0; i < cycles; ++i) Step();
  }

  // Outputs seen since the last call.
  std::vector<Output> TakeOutputs() { return std::move(outputs_); }
  const std::vector<uint64_t>& pixel_cycles() const { return pixel_cycles_; }
  bool finished() const { return context_->gotFinish(); }
  uint64_t cycle() const { return cycle_; }  // the cycle the next input goes into

 private:
  void Step() {
    top_->clk_i = 0;
    top_->eval();
    if (trace_) trace_->dump(2 * cycle_);
    if (top_->out_valid_o)
      outputs_.push_back(
          Output{int(top_->out_x_o), int(top_->out_y_o), int(top_->out_pix_o), cycle_});
    top_->clk_i = 1;
    top_->eval();
    if (trace_) trace_->dump(2 * cycle_ + 1);
    ++cycle_;
  }

  std::unique_ptr<VerilatedContext> context_;
  std::unique_ptr<Vkpa_blur> top_;
  std::unique_ptr<VerilatedVcdC> trace_;
  uint64_t cycle_ = 0;
  std::vector<Output> outputs_;
  std::vector<uint64_t> pixel_cycles_;
};

std::string TracePath() {
  if (!g_trace) return {};
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string("rtl_blur_") + info->name();
  std::replace(name.begin(), name.end(), '/', '_');
  return name + ".vcd";
}

// The blurred level as hls/kpa_blur.h computes it, on the interior (0 elsewhere): the row
// value of every interior column of every line, then the column pass of rows y-3..y+3.
cv::Mat HlsBlurInterior(const cv::Mat& level) {
  const int w = level.cols, h = level.rows;
  std::vector<std::vector<uint64_t>> rows(static_cast<size_t>(h), std::vector<uint64_t>(w, 0));
  for (int y = 0; y < h; ++y)
    for (int x = kRadius; x < w - kRadius; ++x)
      rows[size_t(y)][size_t(x)] = hls::BlurRowValue(level.ptr<uint8_t>(y) + x - kRadius);
  cv::Mat out = cv::Mat::zeros(h, w, CV_8U);
  for (int y = kRadius; y < h - kRadius; ++y) {
    for (int x = kRadius; x < w - kRadius; ++x) {
      uint64_t column[hls::kBlurTaps];
      for (int j = 0; j < hls::kBlurTaps; ++j) column[j] = rows[size_t(y + j - kRadius)][size_t(x)];
      out.at<uint8_t>(y, x) = hls::BlurColumnValue(column);
    }
  }
  return out;
}

// The first difference of two images on the interior, as "(x, y): a vs b"; "" when equal.
std::string FirstInteriorDiff(const cv::Mat& a, const cv::Mat& b) {
  for (int y = kRadius; y < a.rows - kRadius; ++y)
    for (int x = kRadius; x < a.cols - kRadius; ++x)
      if (a.at<uint8_t>(y, x) != b.at<uint8_t>(y, x)) {
        std::ostringstream s;
        s << "(" << x << ", " << y << "): " << int(a.at<uint8_t>(y, x)) << " vs "
          << int(b.at<uint8_t>(y, x));
        return s.str();
      }
  return "";
}

// Checks the outputs of one frame of `level`: the first `expected_count` interior pixels in
// raster order (all of them when negative), each == the HLS blur and == ORB's blur
// (golden::DescriptorImage), each kLatency cycles after the pixel that completed its window.
// Returns the first mismatch, "" when all agree.
std::string CheckFrame(const std::vector<Output>& outputs, const cv::Mat& level,
                       const std::vector<uint64_t>& pixel_cycles, int64_t expected_count = -1) {
  const int iw = std::max(level.cols - 2 * kRadius, 0), ih = std::max(level.rows - 2 * kRadius, 0);
  const int64_t interior = int64_t(iw) * ih;
  const int64_t want_count = expected_count < 0 ? interior : expected_count;
  std::ostringstream s;
  if (int64_t(outputs.size()) != want_count) {
    s << "output count " << outputs.size() << ", expected " << want_count << "; ";
  }
  const cv::Mat hls_blur = HlsBlurInterior(level), orb_blur = golden::DescriptorImage(level);
  for (size_t i = 0; i < outputs.size() && int64_t(i) < interior; ++i) {
    const int x = kRadius + int(i % size_t(iw)), y = kRadius + int(i / size_t(iw));
    const Output& o = outputs[i];
    if (o.x != x || o.y != y) {
      s << "output " << i << " at (" << o.x << ", " << o.y << "), expected (" << x << ", " << y
        << ")";
      return s.str();
    }
    for (const auto& [name, want] : {std::pair<const char*, const cv::Mat&>{"hls", hls_blur},
                                     std::pair<const char*, const cv::Mat&>{"ORB", orb_blur}}) {
      if (o.pix != want.at<uint8_t>(y, x)) {
        s << "first mismatch with the " << name << " blur at (" << x << ", " << y << "): expected "
          << int(want.at<uint8_t>(y, x)) << ", got " << o.pix;
        return s.str();
      }
    }
    const size_t completing = size_t(y + kRadius) * size_t(level.cols) + size_t(x + kRadius);
    if (completing >= pixel_cycles.size() || o.cycle != pixel_cycles[completing] + kLatency) {
      s << "(" << x << ", " << y << ") left at cycle " << o.cycle << ", not " << kLatency
        << " cycles after pixel (" << x + kRadius << ", " << y + kRadius << ")";
      return s.str();
    }
  }
  return s.str();
}

// One complete frame of `level` in a fresh model; the outputs must be exact. The HLS blur and
// ORB's must also agree on the whole interior (a check of the two references).
void ExpectExact(const cv::Mat& level, const Traffic& traffic, const std::string& name) {
  ASSERT_FALSE(level.empty()) << name;
  ASSERT_LE(level.cols, kMaxWidth) << name;
  BlurModel model(TracePath());
  model.StartFrame(level.cols, level.rows);
  model.Stream(level, traffic);
  model.Idle(int(kLatency) + 8);
  ASSERT_FALSE(model.finished()) << name << ": an assertion failed";
  const std::vector<Output> outputs = model.TakeOutputs();
  EXPECT_EQ(CheckFrame(outputs, level, model.pixel_cycles()), "") << name;
  EXPECT_EQ(FirstInteriorDiff(HlsBlurInterior(level), golden::DescriptorImage(level)), "")
      << name << ": hls vs ORB's blur";
}

TEST(RtlBlur, SampleImageCrop640x480) {
  const cv::Mat grey = testutil::SampleGrey("graf1.png");
  ASSERT_GE(grey.cols, 640);
  ASSERT_GE(grey.rows, 480);
  ExpectExact(grey(cv::Rect(0, 0, 640, 480)).clone(), Traffic{1, 0.8}, "graf1.png 640x480");
}

TEST(RtlBlur, RandomScene97x131Seeds) {
  const cv::Mat scene = testutil::RandomScene(97, 131, 7);
  for (uint64_t seed : {1, 2, 3}) {
    Traffic t;
    t.seed = seed;
    t.valid_prob = 0.3 + 0.3 * double(seed - 1);  // 0.3, 0.6, 0.9
    t.long_gap_prob = 2e-3;
    ExpectExact(scene, t, "scene 97x131 seed " + std::to_string(seed));
  }
}

TEST(RtlBlur, Minimum7x7HasNoOutput) {
  ExpectExact(testutil::RandomNoise(7, 7, 3), Traffic{4, 0.5}, "noise 7x7");
}

TEST(RtlBlur, Size8x8) {
  ExpectExact(testutil::RandomNoise(8, 8, 5), Traffic{5, 0.5}, "noise 8x8");
  ExpectExact(testutil::RandomScene(8, 8, 5), Traffic{6, 1.0}, "scene 8x8");
}

// White: the top of the range. The kernel on the grid sums to 2^27 - 2 (just below 1), so a
// white level blurs to 254.99999... before the final rounding, which rounds it to 255; the
// clamp of a rounded 256 cannot be reached by any image.
TEST(RtlBlur, WhiteLevel) {
  const cv::Mat white(48, 64, CV_8U, cv::Scalar(255));
  ExpectExact(white, Traffic{7, 0.7}, "white 64x48");
  const cv::Mat want = HlsBlurInterior(white);
  EXPECT_EQ(want.at<uint8_t>(10, 10), 255);
  uint64_t kernel_sum = 0;
  for (int i = 0; i < hls::kBlurTaps; ++i) kernel_sum += kpa::tables::kBlurFloatGrid27[i];
  EXPECT_LE(kernel_sum, uint64_t(1) << 27);
}

// Black with isolated pixels of 1, 2 and 255: the smallest non-zero row and column values
// (a single pixel of 1 under the outermost taps), on which the leading-one search's bound
// rests (kpa_blur.sv, smear_of).
TEST(RtlBlur, ImpulsesOnBlack) {
  cv::Mat level = cv::Mat::zeros(60, 80, CV_8U);
  std::mt19937_64 rng(13);
  std::uniform_int_distribution<int> col(0, level.cols - 1), row(0, level.rows - 1);
  for (int i = 0; i < 30; ++i)
    level.at<uint8_t>(row(rng), col(rng)) = uint8_t(i % 3 == 2 ? 255 : 1 + i % 3);
  ExpectExact(level, Traffic{14, 0.6}, "impulses 80x60");
}

TEST(RtlBlur, RandomNoise) {
  ExpectExact(testutil::RandomNoise(201, 149, 11), Traffic{8, 0.9}, "noise 201x149");
  ExpectExact(testutil::RandomNoise(700, 23, 12), Traffic{9, 1.0}, "noise 700x23 (MaxWidth)");
}

// Two frames of different sizes with the shortest allowed gap: the second frame_start_i comes
// kLatency cycles after the first frame's last pixel, the cycle its last output leaves.
TEST(RtlBlur, BackToBackFramesOfDifferentSizes) {
  const cv::Mat a = testutil::RandomScene(211, 173, 21), b = testutil::RandomNoise(97, 131, 22);
  BlurModel model(TracePath());
  model.StartFrame(a.cols, a.rows);
  model.Stream(a, Traffic{31, 0.8});
  const std::vector<uint64_t> a_cycles = model.pixel_cycles();
  model.Idle(int(kLatency) - 1);
  model.StartFrame(b.cols, b.rows);
  const std::vector<Output> a_out = model.TakeOutputs();
  model.Stream(b, Traffic{32, 0.6});
  model.Idle(int(kLatency) + 8);
  ASSERT_FALSE(model.finished()) << "an assertion failed";
  EXPECT_EQ(CheckFrame(a_out, a, a_cycles), "") << "first frame 211x173";
  EXPECT_EQ(CheckFrame(model.TakeOutputs(), b, model.pixel_cycles()), "") << "second frame 97x131";
}

// A frame that stops after 60% of its pixels (the front end aborted it), then at once a good
// frame of another size: what the aborted frame produced is correct as far as it went, and the
// good frame is exact.
TEST(RtlBlur, FrameStoppedEarlyThenGoodFrame) {
  const cv::Mat bad = testutil::RandomScene(200, 150, 41),
                good = testutil::RandomScene(150, 100, 42);
  BlurModel model(TracePath());
  model.StartFrame(bad.cols, bad.rows);
  const int sent = int(bad.total()) * 3 / 5;
  model.Stream(bad, Traffic{51, 0.7}, sent);
  const std::vector<uint64_t> bad_cycles = model.pixel_cycles();
  const uint64_t start_cycle = model.cycle();
  model.StartFrame(good.cols, good.rows);
  const std::vector<Output> bad_out = model.TakeOutputs();
  // Expected from the aborted frame: every interior pixel whose window was completed by a
  // pixel sent at least kLatency cycles before the flush (frame_start_i) reaches the output;
  // those still in the pipeline are dropped with the frame.
  int64_t reached = 0;
  for (int y = kRadius; y < bad.rows - kRadius; ++y)
    for (int x = kRadius; x < bad.cols - kRadius; ++x) {
      const size_t completing = size_t(y + kRadius) * size_t(bad.cols) + size_t(x + kRadius);
      if (completing < bad_cycles.size() && bad_cycles[completing] + kLatency <= start_cycle)
        ++reached;
    }
  ASSERT_GT(reached, 0);
  EXPECT_EQ(CheckFrame(bad_out, bad, bad_cycles, reached), "") << "aborted frame 200x150";
  model.Stream(good, Traffic{52, 0.7});
  model.Idle(int(kLatency) + 8);
  ASSERT_FALSE(model.finished()) << "an assertion failed";
  EXPECT_EQ(CheckFrame(model.TakeOutputs(), good, model.pixel_cycles()), "") << "good frame";
}

}  // namespace
}  // namespace kpa::rtl

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  kpa::rtl::g_argc = argc;
  kpa::rtl::g_argv = argv;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "+trace") kpa::rtl::g_trace = true;
  return RUN_ALL_TESTS();
}
