// Co-simulation of rtl/kpa_detect.sv against the golden model, bit for bit: level images,
// candidates and kept records, under random tvalid gaps and tready back-pressure.
// `+trace` on the command line writes a VCD of every test (rtl_<test>.vcd).
#include <gtest/gtest.h>

#include <string>

#include "golden/golden.h"
#include "testbench/common/testutil.h"
#include "testbench/rtl/rtl_check.h"
#include "testbench/rtl/rtl_harness.h"

namespace kpa::rtl {
namespace {

bool g_trace = false;

std::string TracePath() {
  if (!g_trace) return {};
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string("rtl_") + info->test_suite_name() + "_" + info->name() + ".vcd";
}

Params MakeParams(int levels, int threshold, int features = 500) {
  Params p;
  p.levels = levels;
  p.threshold = threshold;
  p.features = features;
  return p;
}

// Runs one frame on the RTL and checks it against the golden model.
void ExpectExact(RtlDetect& dut, const cv::Mat& grey, const Params& params, const Traffic& traffic,
                 const std::string& what) {
  Config config;
  config.width = grey.cols;
  config.height = grey.rows;
  config.params = params;
  dut.Configure(config);
  const golden::Result want = golden::Run(grey, params);
  const FrameRun run = dut.Stream(FrameBeats(grey), 1, traffic).front();
  if (getenv("KPA_RTL_VERBOSE")) {
    printf("%s %dx%d: %zu records, %llu cycles (%.4f per pixel), stalls %llu, cands", what.c_str(),
           grey.cols, grey.rows, run.records.size(), (unsigned long long)run.cycles,
           double(run.cycles) / (grey.cols * grey.rows), (unsigned long long)run.input_stalls);
    for (int k = 0; k < params.levels; ++k)
      printf(" %zu/%zu", run.candidates[k].size(), run.level_pixels[k].size());
    printf("\n");
  }
  EXPECT_EQ(CompareWithGolden(want, run), "")
      << what << " " << grey.cols << "x" << grey.rows << " levels " << params.levels
      << " threshold " << params.threshold << " seed " << traffic.seed;
}

TEST(RtlDetect, RandomSceneSmall) {
  RtlDetect dut(TracePath());
  const cv::Mat grey = testutil::RandomScene(160, 120, 7);
  ExpectExact(dut, grey, MakeParams(4, 20), Traffic{1, 1.0, 1.0}, "scene");
  ExpectExact(dut, grey, MakeParams(8, 5), Traffic{2, 0.7, 0.5}, "scene");
  const cv::Mat big = testutil::RandomScene(640, 480, 3);
  ExpectExact(dut, big, MakeParams(8, 20), Traffic{3, 1.0, 1.0}, "scene");
  ExpectExact(dut, testutil::SampleGrey("graf1.png"), MakeParams(8, 20), Traffic{3, 0.8, 0.3},
              "graf1");
}

}  // namespace
}  // namespace kpa::rtl

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "+trace") kpa::rtl::g_trace = true;
  return RUN_ALL_TESTS();
}
