// Co-simulation of the RTL top kpa_accel (rtl/kpa_accel.sv) through its registers, on the rtl
// backend's bus (sw/driver/rtl_bus.h: AXI4-Lite master, checked AXI4 memory with random stalls
// and latency, video source): every frame is compared by == with the HLS C-sim kernel
// hls::kpa_accel run on the same registers — the header and the output records word for word,
// every status register and the level images — and its keypoints and descriptors with the golden model.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "generated/kpa_regmap.h"
#include "golden/golden.h"
#include "hls/kpa_top.h"
#include "sw/driver/device.h"
#include "sw/driver/rtl_bus.h"
#include "testbench/common/testutil.h"
#include "testbench/driver/driver_check.h"

namespace kpa {
namespace {

using driver::BufferOptions;
using driver::Device;
using driver::FrameStatus;
using driver::RtlBus;
using driver::RtlBusOptions;

constexpr std::chrono::milliseconds kTimeout{600000};  // the cycle limit below stops a hang

bool g_trace = false;  // +trace on the command line: a VCD a test, rtl_<test>.vcd

RtlBusOptions Timing(uint64_t seed) {
  RtlBusOptions o;
  if (g_trace)
    o.trace_path = std::string("rtl_") +
                   ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".vcd";
  o.seed = seed;
  o.stall_probability = 0.25;
  o.max_latency = 10;
  o.frame_timeout_cycles = 20'000'000;
  return o;
}

// What the C-sim kernel produced for a frame.
struct Csim {
  hls::Regs regs;
  hls::Status status;
  std::vector<uint8_t> level;
  std::vector<uint64_t> out;
};

// hls::kpa_accel on the registers the driver programs for `grey` (Device::Configure's plan),
// fed the given beats (the frame's own when empty), the registers changed by edit_regs.
Csim RunCsim(const cv::Mat& grey, const Params& params, const driver::BufferPlan& plan,
             std::vector<hls::AxisPixel> beats = {},
             const std::function<void(hls::Regs&)>& edit_regs = {}) {
  Csim c;
  c.regs = hls::MakeRegs(grey.cols, grey.rows, params);
  if (edit_regs) edit_regs(c.regs);
  c.regs.cand_capacity = plan.cand_capacity;
  c.regs.out_capacity = plan.out_capacity;
  c.level.assign(plan.level_bytes, 0);
  c.out.assign(size_t(hls::OutMemWords(plan.out_capacity)), 0);
  std::vector<uint32_t> cand(size_t(plan.cand_capacity) * params.levels, 0);
  if (beats.empty()) beats = testdriver::Beats(grey);
  auto in = std::make_unique<hls::FrameStream>("frame");
  for (const hls::AxisPixel& b : beats) in->write(b);
  hls::kpa_accel(*in, c.regs, c.level.data(), cand.data(), c.out.data(), &c.status);
  return c;
}

// Every status register of the RTL equals the kernel's.
void ExpectStatus(const FrameStatus& st, const hls::Status& want, int levels,
                  const std::string& what) {
  EXPECT_EQ(st.flags, want.flags) << what;
  EXPECT_EQ(st.out_count, want.out_count) << what;
  EXPECT_EQ(st.out_dropped, want.out_dropped) << what;
  EXPECT_EQ(st.stream_errors, want.stream_errors) << what;
  for (int k = 0; k < levels; ++k) {
    EXPECT_EQ(st.cand_count[k], want.cand_count[k]) << what << " level " << k;
    EXPECT_EQ(st.cand_dropped[k], want.cand_dropped[k]) << what << " level " << k;
    EXPECT_EQ(st.cutoff[k], want.cutoff[k]) << what << " level " << k;
    EXPECT_EQ(st.kept[k], want.kept[k]) << what << " level " << k;
  }
}

// The header and the output records and the level images in device memory equal the
// kernel's.
void ExpectMemory(RtlBus& bus, const driver::BufferPlan& plan, const Csim& c, uint32_t records,
                  const std::string& what) {
  std::vector<uint64_t> out(hls::kHeaderWords + size_t(records) * hls::kRecordWords);
  bus.ReadMemory(plan.out, out.data(), out.size() * 8);
  for (size_t i = 0; i < out.size(); ++i) {
    if (out[i] != c.out[i]) {
      const size_t r = i - hls::kHeaderWords;
      ADD_FAILURE() << what << ": "
                    << (i < hls::kHeaderWords ? "header"
                                              : "record " + std::to_string(r / hls::kRecordWords))
                    << " word " << (i < hls::kHeaderWords ? i : r % hls::kRecordWords) << " is 0x"
                    << std::hex << out[i] << ", C-sim 0x" << c.out[i];
      break;
    }
  }
  std::vector<uint8_t> level(plan.level_bytes);
  bus.ReadMemory(plan.level, level.data(), level.size());
  for (int k = 0; k < c.regs.levels; ++k) {
    const int w = c.regs.level_width[k], h = c.regs.level_height[k];
    const uint32_t off = hls::LevelOffset(c.regs, k);
    int bad_level = 0;
    for (size_t i = off; i < off + size_t(w) * h; ++i) bad_level += level[i] != c.level[i];
    EXPECT_EQ(bad_level, 0) << what << ": level " << k << " image bytes differ";
  }
}

// A frame the registers refused: BAD_REGS alone, no records, nothing read or written.
void ExpectRefused(RtlBus& bus, const FrameStatus& st) {
  EXPECT_EQ(st.flags, hls::kFlagBadRegs);
  EXPECT_EQ(st.out_count, 0u);
  EXPECT_EQ(bus.FrameStats().bytes_read, 0u);
  EXPECT_EQ(bus.FrameStats().bytes_written, 0u);
}

// One frame through the registers from memory (or the video input), compared with C-sim and
// golden.
void RunAndCompare(const cv::Mat& grey, const Params& params, uint64_t seed, bool from_memory,
                   const std::string& what) {
  RtlBus bus(Timing(seed));
  Device dev(bus);
  BufferOptions opt;
  opt.frame_from_memory = from_memory;
  dev.Configure(grey.cols, grey.rows, params, opt);
  const Csim c = RunCsim(grey, params, dev.Plan());
  if (from_memory) {
    dev.Submit(grey);
  } else {
    bus.QueueStream(testdriver::Beats(grey));
    dev.Start();
  }
  const FrameStatus st = dev.Wait(kTimeout);
  ExpectStatus(st, c.status, params.levels, what);
  EXPECT_GE(st.cycles, uint64_t(grey.cols) * grey.rows) << what;
  ExpectMemory(bus, dev.Plan(), c, std::min(st.out_count, c.status.out_count), what);
  EXPECT_GT(c.status.out_count, 0u) << what << ": a frame without keypoints tests little";
  testdriver::ExpectExact(dev.ReadResults(st), golden::Run(grey, params), what);
  // Describe engine 1 (m_axi1) takes every second record's job: 258 to 301 words each (43 rows
  // of the raw window, 6 or 7 words each: docs/rtl.md, "Memory traffic").
  const uint64_t engine1 = st.out_count / 2;
  EXPECT_GE(bus.FrameStats().bytes_read1, engine1 * 258 * 8) << what;
  EXPECT_LE(bus.FrameStats().bytes_read1, engine1 * 301 * 8) << what;
}

TEST(RtlAccel, RandomScene97x131FromMemory) {
  Params p;
  p.features = 200;
  RunAndCompare(testutil::RandomScene(97, 131, 7), p, 1, true, "97x131");
}

// The frame reader takes any byte address: frames at byte offsets 5 (the head word's fifth
// byte first), 64 + 3 (bursts meet 4 KiB boundaries half-way through their 16 beats) and
// 4096 - 3 (the first burst is one word before a boundary), each against C-sim and golden.
TEST(RtlAccel, UnalignedFramesFromMemory) {
  const cv::Mat grey = testutil::RandomScene(97, 131, 8);
  Params p;
  p.features = 200;
  uint64_t seed = 11;
  for (const uint64_t offset : {uint64_t(5), uint64_t(64 + 3), uint64_t(4096 - 3)}) {
    const std::string what = "97x131 at frame address + " + std::to_string(offset);
    RtlBus bus(Timing(seed++));
    Device dev(bus);
    BufferOptions opt;
    opt.guard_bytes = 4096;  // room after the frame buffer for the shifted frame
    dev.Configure(grey.cols, grey.rows, p, opt);
    const uint64_t frame = dev.Plan().frame + offset;
    ASSERT_LE(frame + uint64_t(grey.total()), dev.Plan().level) << what;
    for (int y = 0; y < grey.rows; ++y)
      bus.WriteMemory(frame + uint64_t(y) * uint64_t(grey.cols), grey.ptr<uint8_t>(y),
                      size_t(grey.cols));
    bus.Write32(regmap::kFrameAddrLo, uint32_t(frame));
    bus.Write32(regmap::kFrameAddrHi, uint32_t(frame >> 32));
    const Csim c = RunCsim(grey, p, dev.Plan());
    dev.Start();
    const FrameStatus st = dev.Wait(kTimeout);
    ExpectStatus(st, c.status, p.levels, what);
    ExpectMemory(bus, dev.Plan(), c, std::min(st.out_count, c.status.out_count), what);
    EXPECT_GT(c.status.out_count, 0u) << what;
    testdriver::ExpectExact(dev.ReadResults(st), golden::Run(grey, p), what);
  }
}

TEST(RtlAccel, RandomScene641x479FromMemory32Bins) {
  Params p;
  p.features = 1000;
  p.bins = 32;
  RunAndCompare(testutil::RandomScene(641, 479, 11), p, 2, true, "641x479");
}

TEST(RtlAccel, SampleCropFromTheVideoInputFourLevels) {
  Params p;
  p.levels = 4;
  p.threshold = 12;
  RunAndCompare(testdriver::Crop(testutil::SampleGrey("graf1.png"), 97, 131), p, 3, false,
                "graf1 97x131 stream");
}

// A frame the registers refuse (LEVEL_BYTES one short of the level areas): BAD_REGS, done, and
// nothing read or written.
TEST(RtlAccel, RefusedRegistersReadAndWriteNothing) {
  RtlBus bus(Timing(4));
  Device dev(bus);
  const cv::Mat grey = testutil::RandomScene(97, 131, 5);
  dev.Configure(grey.cols, grey.rows, Params{});
  bus.Write32(regmap::kLevelBytes, dev.Plan().level_bytes - 1);
  dev.Submit(grey);
  const FrameStatus st = dev.Wait(kTimeout);
  ExpectRefused(bus, st);
  // The next frame with the right value runs.
  bus.Write32(regmap::kLevelBytes, dev.Plan().level_bytes);
  dev.Submit(grey);
  EXPECT_EQ(dev.Wait(kTimeout).flags, 0u);
}

// LEVEL_WIDTH[1] two pixels wider than ORB's pyramid gives a 1920-wide frame, the widest the
// level units take (hls::LevelMaxWidth, the RTL's level_max): the registers are accepted and
// the frame runs exactly as C-sim runs it on the same registers. One pixel wider is refused by
// both: BAD_REGS, nothing read or written.
TEST(RtlAccel, LevelWidthsOffThePyramidRunAsCsimUpToTheLevelUnitsWidth) {
  const cv::Mat grey = testutil::RandomScene(kMaxWidth, 72, 29);
  const Params p;
  RtlBus bus(Timing(10));
  Device dev(bus);
  BufferOptions opt;
  opt.guard_bytes = 4096;  // room after the level buffers for the wider level 1
  dev.Configure(grey.cols, grey.rows, p, opt);
  driver::BufferPlan plan = dev.Plan();
  const int pyramid_w1 = LevelExtent(grey.cols, 1);
  const int w1 = hls::LevelMaxWidth(1);
  ASSERT_GT(w1, pyramid_w1);
  plan.level_bytes += uint32_t(w1 - pyramid_w1) * uint32_t(LevelExtent(grey.rows, 1));
  const Csim c = RunCsim(grey, p, plan, {}, [&](hls::Regs& r) { r.level_width[1] = uint16_t(w1); });
  ASSERT_TRUE(hls::RegsValid(c.regs));
  ASSERT_EQ(c.status.flags, 0u);
  ASSERT_GT(c.status.out_count, 0u);
  bus.Write32(regmap::LevelWidth(1), uint32_t(w1));
  bus.Write32(regmap::kLevelBytes, plan.level_bytes);
  dev.Submit(grey);
  FrameStatus st = dev.Wait(kTimeout);
  ExpectStatus(st, c.status, p.levels, "level 1 at its widest");
  ExpectMemory(bus, plan, c, std::min(st.out_count, c.status.out_count), "level 1 at its widest");

  hls::Regs wider = c.regs;
  wider.level_width[1] = uint16_t(w1 + 1);
  EXPECT_FALSE(hls::RegsValid(wider));
  bus.Write32(regmap::LevelWidth(1), uint32_t(w1 + 1));
  dev.Submit(grey);
  st = dev.Wait(kTimeout);
  ExpectRefused(bus, st);
}

// A level more than 5/6 of the one before plus 2 pixels (hls::LevelChainStep: the rates the
// shared FAST score units are sized for), in width or in height, with room in LEVEL_BYTES for
// it: refused by both, BAD_REGS, nothing read or written; exactly at the rule the frame runs.
TEST(RtlAccel, LevelChainOffTheRuleIsRefused) {
  const cv::Mat grey = testutil::RandomScene(320, 240, 33);
  RtlBus bus(Timing(12));
  Device dev(bus);
  BufferOptions opt;
  opt.guard_bytes = 4096;
  dev.Configure(grey.cols, grey.rows, Params{}, opt);
  const uint32_t roomy = dev.Plan().level_bytes + 4096;
  constexpr int k = 3;
  for (bool width : {true, false}) {
    const int extent = width ? grey.cols : grey.rows;
    const int before = LevelExtent(extent, k - 1), pyramid = LevelExtent(extent, k);
    const int at_rule = (5 * before + 12) / 6;
    ASSERT_GT(at_rule, pyramid);
    ASSERT_TRUE(hls::LevelChainStep(before, at_rule));
    ASSERT_FALSE(hls::LevelChainStep(before, at_rule + 1));
    ASSERT_TRUE(hls::LevelChainStep(at_rule, LevelExtent(extent, k + 1)));
    const uint32_t reg = width ? regmap::LevelWidth(k) : regmap::LevelHeight(k);
    bus.Write32(regmap::kLevelBytes, roomy);
    bus.Write32(reg, uint32_t(at_rule + 1));
    dev.Submit(grey);
    FrameStatus st = dev.Wait(kTimeout);
    ExpectRefused(bus, st);
    bus.Write32(reg, uint32_t(at_rule));
    dev.Submit(grey);
    st = dev.Wait(kTimeout);
    EXPECT_EQ(st.flags, 0u) << (width ? "width" : "height") << " at the rule";
    EXPECT_GT(st.out_count, 0u);
    bus.Write32(reg, uint32_t(pyramid));
  }
}

// A frame wider than the synthesized MaxWidth written straight into the registers (the driver
// refuses it before): BAD_REGS, done, nothing read or written; a frame that fits runs after.
TEST(RtlAccel, OversizeFrameInTheRegistersIsRefused) {
  RtlBus bus(Timing(8));
  Device dev(bus);
  const cv::Mat grey = testutil::RandomScene(97, 131, 19);
  dev.Configure(grey.cols, grey.rows, Params{});
  bus.Write32(regmap::kWidth, kMaxWidth + 1);
  bus.Write32(regmap::kLevelWidth, kMaxWidth + 1);
  dev.Submit(grey);
  FrameStatus st = dev.Wait(kTimeout);
  ExpectRefused(bus, st);
  dev.Configure(grey.cols, grey.rows, Params{});
  dev.Submit(grey);
  st = dev.Wait(kTimeout);
  EXPECT_EQ(st.flags, 0u);
  EXPECT_GT(st.out_count, 0u);
}

// A write response SLVERR (the 5th write burst: a level image's), a read response SLVERR on
// m_axi (the 1st read burst: the frame reader's) or on m_axi1 (its 1st: describe engine 1's
// first request): the frame ends with STATUS.BUS_ERROR as its only flag, the rest of the status
// as C-sim's, and ReadResults refuses it; the next frame, without injection, is clean.
TEST(RtlAccel, ErrorResponsesSetBusError) {
  const cv::Mat grey = testutil::RandomScene(97, 131, 7);
  Params p;
  p.features = 200;
  for (const int port : {-1, 0, 1}) {
    SCOPED_TRACE(port < 0    ? "BRESP SLVERR"
                 : port == 0 ? "RRESP SLVERR, m_axi"
                             : "RRESP SLVERR, m_axi1");
    RtlBus bus(Timing(9));
    Device dev(bus);
    dev.Configure(grey.cols, grey.rows, p);
    const Csim c = RunCsim(grey, p, dev.Plan());
    ASSERT_GE(c.status.out_count, 2u) << "engine 1 needs a job";
    bus.SetErrorInjection(port < 0 ? 5 : 0, port == 0 ? 1 : 0, port == 1 ? 1 : 0);
    dev.Submit(grey);
    FrameStatus st = dev.Wait(kTimeout);
    EXPECT_EQ(st.flags, regmap::kStatusBusError);
    EXPECT_EQ(st.out_count, c.status.out_count);
    EXPECT_THROW(dev.ReadResults(st), std::runtime_error);
    bus.SetErrorInjection(0, 0);
    dev.Submit(grey);
    st = dev.Wait(kTimeout);
    EXPECT_EQ(st.flags, 0u);
    ExpectMemory(bus, dev.Plan(), c, st.out_count, "after the bus error");
  }
}

// Fewer output records than kept keypoints: the first OUT_CAPACITY records as C-sim's, the
// rest counted, nothing written past the buffer (the bus checks every write).
TEST(RtlAccel, OutputOverflowIsCountedLikeCsim) {
  RtlBus bus(Timing(5));
  Device dev(bus);
  const cv::Mat grey = testutil::RandomScene(97, 131, 7);
  Params p;
  BufferOptions opt;
  opt.out_capacity = 3;
  dev.Configure(grey.cols, grey.rows, p, opt);
  const Csim c = RunCsim(grey, p, dev.Plan());
  ASSERT_GT(c.status.out_dropped, 0u);
  dev.Submit(grey);
  const FrameStatus st = dev.Wait(kTimeout);
  ExpectStatus(st, c.status, p.levels, "overflow");
  ExpectMemory(bus, dev.Plan(), c, 3, "overflow");
}

// A short line: the frame ends with done, BAD_STREAM and no records; STREAM_ERRORS counts the
// one malformation (the RTL aborts where C-sim reads on, docs/rtl.md). The rest of the bad
// frame stays on the video input; the next frame takes those beats as beats outside a frame
// (counted in its STREAM_ERRORS, BAD_STREAM) and is otherwise exact.
TEST(RtlAccel, MalformedStreamEndsTheFrameFlagged) {
  RtlBus bus(Timing(6));
  Device dev(bus);
  const cv::Mat grey = testutil::RandomScene(97, 131, 13);
  Params p;
  BufferOptions opt;
  opt.frame_from_memory = false;
  dev.Configure(grey.cols, grey.rows, p, opt);
  std::vector<hls::AxisPixel> beats = testdriver::Beats(grey);
  beats[size_t(40) * grey.cols + 50].last = true;  // line 40 ends early
  bus.QueueStream(beats);
  dev.Start();
  const FrameStatus st = dev.Wait(kTimeout);
  EXPECT_EQ(st.flags, hls::kFlagBadStream);
  EXPECT_EQ(st.out_count, 0u);
  EXPECT_GE(st.stream_errors, 1u);
  // The aborted frame still has its header: no records, BAD_STREAM.
  uint64_t header[hls::kHeaderWords];
  bus.ReadMemory(dev.Plan().out, header, sizeof header);
  const hls::Header h = hls::UnpackHeader(header);
  EXPECT_EQ(h.magic, hls::kHeaderMagic);
  EXPECT_EQ(h.out_count, 0u);
  EXPECT_EQ(h.out_dropped, 0u);
  EXPECT_EQ(h.flags, hls::kFlagBadStream);
  const size_t left = bus.StreamBeatsLeft();
  EXPECT_GT(left, 0u);
  Csim c = RunCsim(grey, p, dev.Plan());
  c.status.flags |= hls::kFlagBadStream;
  c.status.stream_errors = uint32_t(left);
  hls::PackHeader(c.status.out_count, c.status.out_dropped, c.status.flags, c.out.data());
  bus.QueueStream(testdriver::Beats(grey));
  dev.Start();
  const FrameStatus good = dev.Wait(kTimeout);
  ExpectStatus(good, c.status, p.levels, "after the malformed frame");
  ExpectMemory(bus, dev.Plan(), c, good.out_count, "after the malformed frame");
}

// AUTO_RESTART runs the next frame with the same registers without a new AP_START; the
// register file answers ID, VERSION, MAX_FRAME, MAX_LEVELS and ISR as the map says.
TEST(RtlAccel, AutoRestartAndRegisterFile) {
  RtlBus bus(Timing(7));
  EXPECT_EQ(bus.Read32(regmap::kId), regmap::kAccelId);
  EXPECT_EQ(bus.Read32(regmap::kVersion) >> 16, regmap::kMapVersionMajor);
  EXPECT_EQ(bus.Read32(regmap::kMaxFrame), 1080u << 16 | 1920u);
  EXPECT_EQ(bus.Read32(regmap::kMaxLevels), uint32_t(kMaxLevels));
  EXPECT_EQ(bus.Read32(regmap::kCtrl), regmap::kCtrlApIdle);
  Device dev(bus);
  const cv::Mat grey = testutil::RandomScene(97, 131, 17);
  dev.Configure(grey.cols, grey.rows, Params{});
  for (int y = 0; y < grey.rows; ++y)
    bus.WriteMemory(dev.Plan().frame + uint64_t(y) * grey.cols, grey.ptr<uint8_t>(y),
                    size_t(grey.cols));
  bus.Write32(regmap::kIer, regmap::kIerDone);
  bus.Write32(regmap::kCtrl, regmap::kCtrlApStart | regmap::kCtrlAutoRestart);
  int dones = 0;
  uint32_t first_out = 0;
  for (int polls = 0; dones < 2 && polls < 200000; ++polls) {
    if (bus.Read32(regmap::kCtrl) & regmap::kCtrlApDone) {
      const uint32_t out = bus.Read32(regmap::kOutCount);
      if (dones == 0) first_out = out;
      EXPECT_EQ(out, first_out) << "frame " << dones;
      EXPECT_NE(bus.Read32(regmap::kIsr) & regmap::kIsrDone, 0u);
      ++dones;
    }
    bus.Idle();
  }
  EXPECT_EQ(dones, 2);
  EXPECT_GT(first_out, 0u);
  // ISR toggles on a write of 1; clearing AUTO_RESTART lets the device go idle.
  bus.Write32(regmap::kIsr, regmap::kIsrDone);
  EXPECT_EQ(bus.Read32(regmap::kIsr) & regmap::kIsrDone, 0u);
  bus.Write32(regmap::kCtrl, 0);
  bool idle = false;
  for (int polls = 0; !idle && polls < 200000; ++polls) {
    idle = (bus.Read32(regmap::kCtrl) & regmap::kCtrlApIdle) != 0;
    if (!idle) bus.Idle();
  }
  EXPECT_TRUE(idle);
}

}  // namespace
}  // namespace kpa

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "+trace") kpa::g_trace = true;
  return RUN_ALL_TESTS();
}
