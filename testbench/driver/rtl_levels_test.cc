// A build of kpa_accel with fewer level units than the design's 8: the Verilator model of
// MaxLevels = 4 (kpa_rtl_accel_l4) under the register-level driver (kpa_driver_l4). It says
// what it is (MAX_LEVELS), the driver and the device refuse more levels, the per-level
// registers of the levels it does not have read 0 and ignore writes, and frames of up to its
// 4 levels are bit-exact against the golden model (cv::ORB with that many levels), with random
// back-pressure and memory latency.
#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "generated/kpa_regmap.h"
#include "golden/golden.h"
#include "hls/kpa_types.h"
#include "sw/driver/device.h"
#include "sw/driver/rtl_backend.h"
#include "sw/driver/rtl_bus.h"
#include "testbench/common/testutil.h"
#include "testbench/driver/driver_check.h"
#include "testbench/driver/rtl_run.h"

namespace kpa {
namespace {

using driver::BufferOptions;
using driver::Device;
using driver::FrameStatus;
using driver::RtlBus;
using driver::RtlBusOptions;
using testdriver::Crop;
using testdriver::ExpectExact;
using testdriver::FrameCase;
using testdriver::kTimeout;
using testdriver::RunOne;
using testutil::MakeParams;
using testutil::SampleGrey;

constexpr int kBuildLevels = 4;  // rtl/accel.cmake: kpa_accel_model(kpa_rtl_accel_l4 4)

RtlBusOptions Timing(uint64_t seed) {
  RtlBusOptions o;
  o.seed = seed;
  o.stall_probability = 0.1;  // as rtl_driver_test's frame tests
  o.max_latency = 16;
  return o;
}

TEST(RtlFewerLevels, ReportsItsLevelsAndTheDriverRefusesMore) {
  RtlBus bus(Timing(1));
  Device dev(bus);
  EXPECT_EQ(dev.Info().max_levels, kBuildLevels);
  EXPECT_EQ(bus.Read32(regmap::kMaxLevels), uint32_t(kBuildLevels));
  try {
    dev.Configure(97, 131, MakeParams(kBuildLevels + 1, 64));
    ADD_FAILURE() << "no error for more levels than the device has";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("levels must be 1..4 on this device"), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(dev.Configure(97, 131, MakeParams(kBuildLevels, 64)));
}

// The map keeps its 8 elements a per-level array: those of levels 4 to 7 answer OKAY, read 0
// and keep nothing written; those of levels 0 to 3 hold what is written.
TEST(RtlFewerLevels, RegistersOfMissingLevelsReadZeroAndIgnoreWrites) {
  RtlBus bus(Timing(2));
  for (int k = 0; k < kMaxLevels; ++k) {
    SCOPED_TRACE("level " + std::to_string(k));
    const uint32_t v = 0x100u + uint32_t(k);
    for (const uint32_t off :
         {regmap::LevelWidth(k), regmap::LevelHeight(k), regmap::LevelFeatures(k)}) {
      ASSERT_NO_THROW(bus.Write32(off, v)) << "write answered SLVERR";
      EXPECT_EQ(bus.Read32(off), k < kBuildLevels ? v : 0u);
    }
    for (const uint32_t off : {regmap::CandCount(k), regmap::CandDropped(k), regmap::Cutoff(k),
                               regmap::Kept(k)}) {
      EXPECT_EQ(bus.Read32(off), 0u);
    }
  }
  // Past the last array, still a hole.
  EXPECT_THROW(bus.Read32(regmap::Kept(kMaxLevels - 1) + 4), std::runtime_error);
}

// LEVELS above the build written behind the driver's back: the device refuses the frame itself
// (STATUS.BAD_REGS, done, no record), and the next frame is exact.
TEST(RtlFewerLevels, TheDeviceRefusesMoreLevelsThanItHas) {
  const cv::Mat f = Crop(SampleGrey("graf1.png"), 97, 131);
  RtlBus bus(Timing(3));
  Device dev(bus);
  BufferOptions o;
  o.frame_from_memory = true;
  dev.Configure(f.cols, f.rows, MakeParams(kBuildLevels, 64, 300), o);
  bus.Write32(regmap::kLevels, kBuildLevels + 1);
  bus.SetFrameTimeoutCycles(driver::RtlFrameCycleLimit(f.cols, f.rows, 300));
  dev.Submit(f);
  const FrameStatus st = dev.Wait(kTimeout);
  EXPECT_EQ(st.flags, hls::kFlagBadRegs) << st.Describe();
  EXPECT_EQ(st.out_count, 0u);
  EXPECT_EQ(bus.FrameStats().bytes_written, 0u) << "a refused frame writes nothing";

  const Params p = MakeParams(kBuildLevels, 64, 300);
  const FrameStatus again = RunOne(bus, dev, f, p, true);
  EXPECT_EQ(again.flags, 0u) << again.Describe();
  ExpectExact(dev.ReadResults(again), golden::Run(f, p), "the next frame");
}

// Frames of 1 to 4 levels, bins 64 and 32, from memory and through the video input: every
// keypoint, descriptor and per-level candidate count == the golden model's, and the counts of
// the levels the build does not have read 0.
TEST(RtlFewerLevels, FramesUpToItsLevelsAreBitExact) {
  cv::Mat odd;
  cv::resize(SampleGrey("box_in_scene.png"), odd, cv::Size(641, 479), 0, 0, cv::INTER_AREA);
  const std::vector<FrameCase> cases = {
      {"aero1 320x240 levels 4 bins 64", Crop(SampleGrey("aero1.jpg"), 320, 240), MakeParams(4, 64),
       1, true},
      {"graf1 97x131 levels 1 bins 32", Crop(SampleGrey("graf1.png"), 97, 131),
       MakeParams(1, 32, 300), 2, false},
      {"building 320x240 levels 3 bins 32", Crop(SampleGrey("building.jpg"), 320, 240),
       MakeParams(3, 32), 3, false},
      {"box_in_scene 641x479 levels 4 bins 64", odd, MakeParams(4, 64, 1000), 4, true}};
  for (const FrameCase& c : cases) {
    SCOPED_TRACE(c.what);
    const golden::Result want = golden::Run(c.frame, c.params);
    ASSERT_GT(want.kept.size(), 0u) << "nothing to compare";
    RtlBus bus(Timing(c.seed));
    Device dev(bus);
    const FrameStatus st = RunOne(bus, dev, c.frame, c.params, c.from_memory);
    EXPECT_EQ(st.flags, 0u) << st.Describe();
    ExpectExact(dev.ReadResults(st), want, c.what);
    for (int k = 0; k < kMaxLevels; ++k) {
      const uint32_t cands = k < c.params.levels ? uint32_t(want.candidates[size_t(k)].size()) : 0;
      EXPECT_EQ(st.cand_count[k], cands) << "level " << k;
      EXPECT_EQ(st.cand_dropped[k], 0u) << "level " << k;
    }
  }
}

}  // namespace
}  // namespace kpa
