// The rtl backend: the register-level driver over the Verilator model of kpa_accel (RtlBus),
// bit for bit against the golden model, with random back-pressure on the video input and
// random memory latency and ready stalls; the failure cases; the CLI. First the memory model
// itself (AxiMemory), driven by a small AXI4 master written here, so that its checks are
// known to catch what they claim.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "generated/kpa_regmap.h"
#include "golden/golden.h"
#include "hls/kpa_top.h"
#include "hls/kpa_types.h"
#include "sw/driver/backend.h"
#include "sw/driver/device.h"
#include "sw/driver/rtl_backend.h"
#include "sw/driver/rtl_bus.h"
#include "testbench/common/testutil.h"
#include "testbench/driver/driver_check.h"
#include "testbench/driver/rtl_run.h"

namespace kpa {
namespace {

namespace fs = std::filesystem;
using driver::AxiMasterPins;
using driver::AxiMemory;
using driver::AxiSlavePins;
using driver::BufferOptions;
using driver::Detection;
using driver::Device;
using driver::FrameStatus;
using driver::RtlBus;
using driver::RtlBusOptions;
using std::chrono::milliseconds;
using testdriver::Beats;
using testdriver::Crop;
using testdriver::ExpectExact;
using testdriver::FrameCase;
using testdriver::kTimeout;
using testdriver::RunOne;
using testutil::MakeParams;

// ---------------------------------------------------------------------------------------------
// The memory model under a master written here.

constexpr uint64_t kBase = 0x10000000;

RtlBusOptions Timing(uint64_t seed, double stall = 0.3, int latency = 12) {
  RtlBusOptions o;
  o.seed = seed;
  o.stall_probability = stall;
  o.max_latency = latency;
  return o;
}

// An AXI4 master that issues bursts on AxiMemory one cycle at a time.
class TestMaster {
 public:
  explicit TestMaster(AxiMemory& memory) : m_(memory) {}

  // One write burst of data.size() beats; `strb` per beat (default all bytes), WLAST on beat
  // `wlast_beat` (default the last); waits for its B. Returns the cycles it took.
  int Write(uint64_t addr, const std::vector<uint64_t>& data, std::vector<uint32_t> strb = {},
            int wlast_beat = -1, uint32_t size = 3, uint32_t burst = 1) {
    if (strb.empty()) strb.assign(data.size(), 0xff);
    if (wlast_beat < 0) wlast_beat = int(data.size()) - 1;
    AxiMasterPins p;
    p.awvalid = true;
    p.awaddr = addr;
    p.awlen = uint32_t(data.size() - 1);
    p.awsize = size;
    p.awburst = burst;
    p.bready = true;
    size_t beat = 0;
    bool b = false;
    int cycles = 0;
    for (; !b && cycles < 100000; ++cycles) {
      p.wvalid = beat < data.size();
      if (p.wvalid) {
        p.wdata = data[beat];
        p.wstrb = strb[beat];
        p.wlast = int(beat) == wlast_beat;
      }
      const AxiSlavePins s = m_.Drive();
      const bool aw = p.awvalid && s.awready, w = p.wvalid && s.wready;
      b = s.bvalid;
      m_.Edge(p);
      if (aw) p.awvalid = false;
      if (w) ++beat;
    }
    return cycles;
  }

  // `bursts` read bursts of `beats` beats from consecutive addresses, all issued before the
  // first data is taken (several outstanding); returns the data in arrival order and checks
  // RLAST.
  std::vector<uint64_t> Read(uint64_t addr, int bursts, int beats, uint32_t* rresp = nullptr) {
    std::vector<uint64_t> data;
    AxiMasterPins p;
    p.arvalid = true;
    p.araddr = addr;
    p.arlen = uint32_t(beats - 1);
    p.arsize = 3;
    p.arburst = 1;
    int issued = 0;
    for (int cycles = 0; int(data.size()) < bursts * beats && cycles < 100000; ++cycles) {
      p.rready = issued == bursts || (cycles % 3 == 0);  // the master stalls too
      const AxiSlavePins s = m_.Drive();
      const bool ar = p.arvalid && s.arready, r = s.rvalid && p.rready;
      m_.Edge(p);
      if (ar && ++issued < bursts) {
        p.araddr += 8 * uint64_t(beats);
      } else if (ar) {
        p.arvalid = false;
      }
      if (r) {
        EXPECT_EQ(s.rlast, (data.size() + 1) % size_t(beats) == 0) << "beat " << data.size();
        if (rresp != nullptr) *rresp |= s.rresp;
        data.push_back(s.rdata);
      }
    }
    return data;
  }

 private:
  AxiMemory& m_;
};

std::vector<std::string> Violations(AxiMemory& m, uint64_t* count) {
  return m.TakeViolations(count);
}

TEST(RtlMemoryModel, BurstsUnderStallsAndLatencyLandAndReadBack) {
  for (uint64_t seed : {1, 2, 3}) {
    AxiMemory m(kBase, 1 << 20, Timing(seed));
    m.SetWriteWindows({{"out", kBase, kBase + 0x8000}});
    TestMaster master(m);
    std::vector<uint64_t> data(256);
    for (size_t i = 0; i < data.size(); ++i) data[i] = 0x0101010101010101ull * (i + seed);
    // A 256-beat burst of a 4 KiB-aligned half page takes longer than its beats under stalls.
    EXPECT_GT(master.Write(kBase + 0x1000, data), 256);
    // Partial strobes: bytes 2..7 of the first beat (unaligned address), 0..2 of the last.
    master.Write(kBase + 0x3002, {~0ull, ~0ull, ~0ull}, {0xfc, 0xff, 0x07});
    uint64_t count = 0;
    EXPECT_TRUE(Violations(m, &count).empty());
    EXPECT_EQ(count, 0u);
    EXPECT_EQ(m.BytesWritten(), 256u * 8 + 6 + 8 + 3);
    const uint8_t* host = m.Host(kBase + 0x3000, 24);
    EXPECT_EQ(host[1], 0);
    EXPECT_EQ(host[2], 0xff);
    EXPECT_EQ(host[18], 0xff);
    EXPECT_EQ(host[19], 0);
    // Four outstanding 64-beat reads come back in order.
    const std::vector<uint64_t> back = master.Read(kBase + 0x1000, 4, 64);
    EXPECT_EQ(back, data);
    EXPECT_EQ(m.BytesRead(), 256u * 8);
    EXPECT_FALSE(m.Busy());
    EXPECT_GT(m.FirstDescribeReadCycle(), 0u) << "a read inside a write window is not marked";
  }
}

// The second port (RtlBus's m_axi1) reads the bytes the first one wrote and the host put there,
// under timing of its own, and counts its own traffic.
TEST(RtlMemoryModel, SecondPortSharesTheBytes) {
  AxiMemory m(kBase, 1 << 20, Timing(4));
  AxiMemory m1(m, Timing(5));
  m.SetWriteWindows({{"out", kBase, kBase + 0x8000}});
  m1.SetWriteWindows({{"out", kBase, kBase + 0x8000}});
  TestMaster master(m), master1(m1);
  std::vector<uint64_t> data(64);
  for (size_t i = 0; i < data.size(); ++i) data[i] = 0x0123456789abcdefull ^ (i * 0x1111);
  master.Write(kBase + 0x2000, data);
  EXPECT_EQ(master1.Read(kBase + 0x2000, 2, 32), data);
  std::memset(m.Host(kBase + 0x5000, 16), 0x5a, 16);
  EXPECT_EQ(master1.Read(kBase + 0x5000, 1, 2), std::vector<uint64_t>(2, 0x5a5a5a5a5a5a5a5aull));
  EXPECT_EQ(m1.Host(kBase + 0x2000, 8), m.Host(kBase + 0x2000, 8));
  EXPECT_EQ(m.BytesRead(), 0u);
  EXPECT_EQ(m1.BytesRead(), (64u + 2u) * 8);
  EXPECT_EQ(m1.BytesWritten(), 0u);
  uint64_t count = 0, count1 = 0;
  EXPECT_TRUE(Violations(m, &count).empty());
  EXPECT_TRUE(Violations(m1, &count1).empty());
  EXPECT_EQ(count + count1, 0u);
}

TEST(RtlMemoryModel, EveryBadWriteIsRecordedWithItsAddress) {
  struct Bad {
    const char* what;
    uint64_t addr;
    int beats;
    int wlast_beat;
    uint32_t size, burst;
    const char* message;
  };
  const std::vector<Bad> cases = {
      {"across 4 KiB", kBase + 0xff8, 2, -1, 3, 1, "crosses a 4 KiB boundary at 0x10000ff8"},
      {"4-byte beats", kBase + 0x100, 1, -1, 2, 1, "AxSIZE 2"},
      {"FIXED burst", kBase + 0x100, 2, -1, 3, 0, "not INCR"},
      {"WLAST early", kBase + 0x100, 4, 1, 3, 1, "WLAST set on beat 1 of a 4-beat burst"},
      {"WLAST missing", kBase + 0x100, 4, 9, 3, 1, "WLAST missing on beat 3"},
      {"past the window", kBase + 0x7fe8, 2, -1, 3, 1,
       "outside the level and output buffers at 0x10007ff0"},
      {"outside memory", kBase + (1 << 20), 1, -1, 3, 1, "outside the device memory at 0x10100000"},
  };
  for (const Bad& c : cases) {
    AxiMemory m(kBase, 1 << 20, Timing(7));
    m.SetWriteWindows({{"out", kBase, kBase + 0x7ff0}});
    TestMaster master(m);
    master.Write(c.addr, std::vector<uint64_t>(size_t(c.beats), 1), {}, c.wlast_beat, c.size,
                 c.burst);
    uint64_t count = 0;
    const std::vector<std::string> v = Violations(m, &count);
    ASSERT_GE(count, 1u) << c.what;
    EXPECT_NE(v.front().find(c.message), std::string::npos) << c.what << ": " << v.front();
  }
}

TEST(RtlMemoryModel, ReadsOutsideMemoryAndDroppedValidAreRecorded) {
  AxiMemory m(kBase, 1 << 20, Timing(3));
  TestMaster master(m);
  uint32_t rresp = 0;
  master.Read(kBase + (1 << 20), 1, 2, &rresp);
  EXPECT_EQ(rresp, 2u) << "SLVERR for beats outside the memory";
  uint64_t count = 0;
  std::vector<std::string> v = Violations(m, &count);
  ASSERT_EQ(count, 1u);
  EXPECT_NE(v[0].find("read of 2 beats outside the device memory at 0x10100000"), std::string::npos)
      << v[0];

  // AWVALID withdrawn before AWREADY.
  AxiMemory stalled(kBase, 1 << 20, Timing(3, 0.9));
  AxiMasterPins p;
  p.awvalid = true;
  p.awaddr = kBase + 0x40;
  p.awsize = 3;
  p.awburst = 1;
  for (int i = 0; i < 1000; ++i) {
    const AxiSlavePins s = stalled.Drive();
    stalled.Edge(p);
    if (!s.awready) break;  // offered and not taken: withdraw it next cycle
  }
  p.awvalid = false;
  stalled.Drive();
  stalled.Edge(p);
  v = Violations(stalled, &count);
  ASSERT_GE(count, 1u);
  EXPECT_NE(v[0].find("AWVALID dropped"), std::string::npos) << v[0];
}

// ---------------------------------------------------------------------------------------------
// The model.

// Ready stalls and gaps of the memory and the video source in the frame tests, on one cycle in
// ten: the first pass writes some 3.1 bytes a level-0 pixel (the image of every level, 8
// levels) through an 8-byte bus, about 0.39 beats a clock, which leaves the memory room.
constexpr double kStall = 0.1;

cv::Mat Resized(const std::string& name, int width, int height) {
  cv::Mat out;
  cv::resize(testutil::SampleGrey(name), out, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  return out;
}

// Bytes the model must write for a frame: every level image, the header and the records.
uint64_t ExpectedWrites(int width, int height, const Params& p, uint32_t records) {
  const hls::Regs r = hls::MakeRegs(width, height, p);
  uint64_t bytes = (hls::kHeaderWords + uint64_t(records) * hls::kRecordWords) * 8;
  for (int k = 0; k < p.levels; ++k) {
    bytes += uint64_t(r.level_width[k]) * r.level_height[k];
  }
  return bytes;
}

void RunCases(const std::vector<FrameCase>& cases) {
  for (const FrameCase& c : cases) {
    SCOPED_TRACE(c.what);
    const golden::Result want = golden::Run(c.frame, c.params);
    EXPECT_GT(want.kept.size(), 0u) << "nothing to compare";
    RtlBus bus(Timing(c.seed, kStall, 16));
    Device dev(bus);
    const FrameStatus st = RunOne(bus, dev, c.frame, c.params, c.from_memory);
    EXPECT_EQ(st.flags, 0u) << st.Describe();
    ExpectExact(dev.ReadResults(st), want, c.what);
    // The cycle counter runs from the accepted start to done: at least a clock a pixel.
    EXPECT_GE(st.cycles, uint64_t(c.frame.total())) << c.what;
    const driver::RtlFrameStats fs = bus.FrameStats();
    EXPECT_EQ(fs.bytes_written, ExpectedWrites(c.frame.cols, c.frame.rows, c.params, st.out_count));
    if (c.from_memory) {
      EXPECT_GE(fs.bytes_read, uint64_t(c.frame.total())) << c.what;
    }
    EXPECT_GT(fs.first_describe_read, fs.start_cycle + c.frame.total() / 2) << c.what;
  }
}

std::string Name(const std::string& image, const cv::Mat& f) {
  return image + " " + std::to_string(f.cols) + "x" + std::to_string(f.rows);
}

// Ten varied sample images, their centre 320x240 (a 640x480 frame costs about 5 s of
// simulation, a 320x240 one about 1.3 s: 640x480 is covered by the odd size 641x479 below), 8
// levels, alternately from memory and through the video input, three traffic seeds spread
// over them.
TEST(RtlBackend, SampleImagesAreBitExact) {
  const std::vector<std::string> images = {
      "graf1.png",  "box_in_scene.png", "building.jpg",   "aero1.jpg",  "basketball1.png",
      "left01.jpg", "stuff.jpg",        "chessboard.png", "fruits.jpg", "baboon.jpg"};
  std::vector<FrameCase> cases;
  for (size_t i = 0; i < images.size(); ++i) {
    const cv::Mat g = testutil::SampleGrey(images[i]);
    const cv::Mat f = Crop(g, std::min(g.cols, 320), std::min(g.rows, 240));
    cases.push_back(
        {Name(images[i], f), f, MakeParams(8, i % 3 == 2 ? 32 : 64), 1 + i % 3, i % 2 == 0});
  }
  RunCases(cases);
}

// Odd sizes, levels 1 and 8, bins 64 and 32, both inputs, seeds 1..3.
TEST(RtlBackend, OddSizesLevelsAndBinsAreBitExact) {
  const cv::Mat small = Crop(testutil::SampleGrey("graf1.png"), 97, 131);
  const cv::Mat odd = Resized("box_in_scene.png", 641, 479);
  RunCases({{"97x131 levels 1 bins 64", small, MakeParams(1, 64, 300, 12), 1, false},
            {"97x131 levels 8 bins 32", small, MakeParams(8, 32, 300, 12), 2, true},
            {"97x131 levels 8 bins 64", small, MakeParams(8, 64, 300, 12), 3, false},
            {"97x131 levels 1 bins 32", small, MakeParams(1, 32, 300, 12), 1, true},
            {"641x479 levels 8 bins 32", odd, MakeParams(8, 32, 1000), 2, false}});
}

TEST(RtlBackend, FullHdIsBitExact) {
  RunCases({{"aloeL.jpg resized to 1920x1080", Resized("aloeL.jpg", 1920, 1080),
             MakeParams(8, 64, 2000), 3, false}});
}

TEST(RtlBackend, BackToBackFramesWithoutReprogramming) {
  RtlBus rtl(Timing(2, kStall, 16));
  testdriver::RecordingBus bus(rtl);
  Device dev(bus);
  const Params p = MakeParams(8, 64, 300, 12);
  dev.Configure(97, 131, p);
  rtl.SetFrameTimeoutCycles(driver::RtlFrameCycleLimit(97, 131, p.features));
  for (const char* name : {"graf1.png", "box_in_scene.png", "building.jpg"}) {
    const cv::Mat frame = Crop(testutil::SampleGrey(name), 97, 131);
    bus.writes.clear();
    dev.Submit(frame);
    ExpectExact(dev.ReadResults(dev.Wait(kTimeout)), golden::Run(frame, p), name);
    // Between frames only CTRL is written (ap_start): the configuration stays.
    EXPECT_EQ(bus.writes, std::vector<uint32_t>{regmap::kCtrl}) << name;
  }
}

TEST(RtlBackend, ReprogrammingBetweenFrames) {
  RtlBus bus(Timing(3, kStall, 16));
  Device dev(bus);
  const cv::Mat tall = Crop(testutil::SampleGrey("graf1.png"), 97, 131);
  const cv::Mat wide = Crop(testutil::SampleGrey("box_in_scene.png"), 131, 97);
  const cv::Mat big = Crop(testutil::SampleGrey("building.jpg"), 200, 150);
  struct Step {
    const cv::Mat* frame;
    Params p;
    bool from_memory;
  };
  // Size, levels, bins and the input change every frame; fewer levels after more leave no
  // stale level.
  const std::vector<Step> steps = {{&tall, MakeParams(8, 64, 300, 12), true},
                                   {&wide, MakeParams(1, 32, 300, 12), false},
                                   {&big, MakeParams(3, 32, 300, 12), true},
                                   {&wide, MakeParams(8, 64, 300, 12), false},
                                   {&tall, MakeParams(1, 64, 300, 12), true}};
  for (const Step& s : steps) {
    const FrameStatus st = RunOne(bus, dev, *s.frame, s.p, s.from_memory);
    ExpectExact(dev.ReadResults(st), golden::Run(*s.frame, s.p), "reprogrammed");
  }
}

// Frames in flight two at a time (BufferOptions::slots = 2, the video input): kpa_accel takes
// the next frame while it still describes the last one. Small frames with many keypoints, so
// that a frame's description (about 290 cycles a keypoint) is longer than the next one's
// detection (about a cycle a pixel). Each frame is exact, and the three together take less
// than the same frames one at a time by more than 1.8 frames' worth of pixel clocks: the
// second and third frames' detection ran during the first and second's description.
TEST(RtlBackend, PipelinedFramesOverlapAndAreBitExact) {
  const Params p = MakeParams(8, 64, 400, 12);
  std::vector<cv::Mat> frames;
  for (const char* name : {"graf1.png", "box_in_scene.png", "building.jpg"})
    frames.push_back(Crop(testutil::SampleGrey(name), 160, 120));
  const uint64_t pixels = frames[0].total();

  uint64_t serial = 0;  // the frames one at a time, each from its start to its done
  {
    RtlBus bus(Timing(4, kStall, 16));
    Device dev(bus);
    for (const cv::Mat& f : frames) serial += RunOne(bus, dev, f, p, false).cycles;
  }

  RtlBusOptions t = Timing(4, kStall, 16);
  t.idle_cycles = 32;
  RtlBus bus(t);
  Device dev(bus);
  BufferOptions o;
  o.frame_from_memory = false;
  o.slots = 2;
  dev.Configure(160, 120, p, o);
  bus.SetFrameTimeoutCycles(2 * driver::RtlFrameCycleLimit(160, 120, p.features));
  const uint64_t begin = bus.Cycles();
  std::vector<FrameStatus> st;
  for (size_t i = 0; i < frames.size(); ++i) {
    bus.QueueStream(Beats(frames[i]));
    dev.Start();
    EXPECT_EQ(dev.InFlight(), i == 0 ? 1 : 2);
    if (i >= 1) {
      st.push_back(dev.Wait(kTimeout));
      ExpectExact(dev.ReadResults(st.back()), golden::Run(frames[i - 1], p), "pipelined");
    }
  }
  st.push_back(dev.Wait(kTimeout));
  ExpectExact(dev.ReadResults(st.back()), golden::Run(frames.back(), p), "pipelined last");
  const uint64_t pipelined = bus.Cycles() - begin;
  for (size_t i = 0; i < st.size(); ++i) {
    EXPECT_EQ(st[i].flags, 0u) << st[i].Describe();
    EXPECT_EQ(st[i].slot, int(i % 2));
  }
  EXPECT_LT(pipelined + pixels * 18 / 10, serial)
      << "pipelined " << pipelined << " cycles, one at a time " << serial;
}

// The device does not overlap frames when it must not: a frame from memory waits for the last
// one's description (the frame reader and the describe engine share the read channels), and
// so does a frame whose image buffers are the last one's (the start written to CTRL by hand
// while the first frame is in flight, the configuration unchanged). Both are exact, and in
// both the second frame ends at least its pixel clocks after the first.
TEST(RtlBackend, FramesThatMustWaitAreNotOverlappedAndAreBitExact) {
  const Params p = MakeParams(8, 64, 400, 12);
  const cv::Mat a = Crop(testutil::SampleGrey("graf1.png"), 160, 120);
  const cv::Mat b = Crop(testutil::SampleGrey("box_in_scene.png"), 160, 120);
  const uint64_t pixels = a.total();
  RtlBusOptions t = Timing(5, kStall, 16);
  t.idle_cycles = 32;
  {
    SCOPED_TRACE("from memory");
    RtlBus bus(t);
    Device dev(bus);
    BufferOptions o;
    o.slots = 2;
    dev.Configure(160, 120, p, o);
    bus.SetFrameTimeoutCycles(2 * driver::RtlFrameCycleLimit(160, 120, p.features));
    dev.Submit(a);
    dev.Submit(b);
    const FrameStatus sa = dev.Wait(kTimeout);
    const uint64_t done_a = bus.Cycles();
    ExpectExact(dev.ReadResults(sa), golden::Run(a, p), "first");
    const FrameStatus sb = dev.Wait(kTimeout);
    ExpectExact(dev.ReadResults(sb), golden::Run(b, p), "second");
    EXPECT_GE(bus.Cycles() - done_a, pixels);
  }
  {
    SCOPED_TRACE("the same buffers");
    RtlBus bus(t);
    Device dev(bus);
    BufferOptions o;
    o.frame_from_memory = false;
    dev.Configure(160, 120, p, o);
    bus.SetFrameTimeoutCycles(2 * driver::RtlFrameCycleLimit(160, 120, p.features));
    bus.QueueStream(Beats(a));
    bus.QueueStream(Beats(b));
    dev.Start();
    while (bus.Read32(regmap::kCtrl) & regmap::kCtrlApStart) bus.Idle();
    bus.Write32(regmap::kCtrl, regmap::kCtrlApStart);  // b, into a's buffers
    const FrameStatus sa = dev.Wait(kTimeout);
    const uint64_t done_a = bus.Cycles();
    ExpectExact(dev.ReadResults(sa), golden::Run(a, p), "first");
    // b, polled by hand (the Device knows of one frame only).
    while (!(bus.Read32(regmap::kCtrl) & regmap::kCtrlApDone)) bus.Idle();
    EXPECT_GE(bus.Cycles() - done_a, pixels);
    FrameStatus sb;
    sb.flags = bus.Read32(regmap::kStatus);
    sb.out_count = bus.Read32(regmap::kOutCount);
    sb.out_dropped = bus.Read32(regmap::kOutDropped);
    EXPECT_EQ(sb.flags, 0u);
    ExpectExact(dev.ReadResults(sb), golden::Run(b, p), "second");
  }
}

// Output buffer too small: exactly the first `capacity` golden records, the rest counted, the
// guard bytes after out_mem untouched (and the bus refuses any write outside the buffers).
TEST(RtlBackend, OutputOverflowIsCountedAndNothingIsWrittenPastTheBuffer) {
  RtlBus bus(Timing(1, kStall, 16));
  Device dev(bus);
  const cv::Mat frame = Crop(testutil::SampleGrey("graf1.png"), 160, 120);
  const Params p = MakeParams(8, 64, 300, 12);
  const golden::Result want = golden::Run(frame, p);
  ASSERT_GT(want.kept.size(), 4u);
  BufferOptions o;
  o.out_capacity = uint32_t(want.kept.size() / 2);
  o.guard_bytes = 4096;
  dev.Configure(frame.cols, frame.rows, p, o);
  std::vector<uint8_t> fill(dev.Plan().end - bus.MemoryBase(), 0xA5);
  bus.WriteMemory(bus.MemoryBase(), fill.data(), fill.size());
  const FrameStatus st = RunOne(bus, dev, frame, p, true, o);
  EXPECT_EQ(st.flags, hls::kFlagOutOverflow) << st.Describe();
  EXPECT_EQ(st.out_count, o.out_capacity);
  EXPECT_EQ(st.out_dropped, want.kept.size() - o.out_capacity);
  const Detection d = dev.ReadResults(st);
  EXPECT_EQ(d.dropped, int64_t(want.kept.size() - o.out_capacity));
  ASSERT_EQ(d.keypoints.size(), o.out_capacity);
  for (size_t i = 0; i < d.keypoints.size(); ++i) {
    EXPECT_EQ(d.keypoints[i], want.kept[i]) << i;
    EXPECT_EQ(cv::countNonZero(d.descriptors.row(int(i)) != want.descriptors.row(int(i))), 0);
  }
  const uint64_t out_end = dev.Plan().out + hls::OutMemWords(o.out_capacity) * 8;
  std::vector<uint8_t> guard(4096);
  bus.ReadMemory(out_end, guard.data(), guard.size());
  EXPECT_EQ(std::count(guard.begin(), guard.end(), 0xA5), 4096) << "write past out_mem";
}

TEST(RtlBackend, OversizeFrameIsRefused) {
  RtlBus bus(Timing(1, kStall, 16));
  Device dev(bus);
  EXPECT_EQ(dev.Info().max_width, kMaxWidth);
  EXPECT_EQ(dev.Info().max_height, kMaxHeight);
  EXPECT_EQ(dev.Info().max_levels, kMaxLevels);
  try {
    dev.Configure(kMaxWidth + 1, 100, MakeParams(8, 64));
    ADD_FAILURE() << "no error for an oversize frame";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("synthesized maximum"), std::string::npos) << e.what();
  }
  EXPECT_THROW(dev.Configure(97, 131, MakeParams(9, 64)), std::invalid_argument);
  auto backend = driver::MakeBackend("rtl");
  EXPECT_THROW(
      backend->Detect(cv::Mat(100, kMaxWidth + 1, CV_8U, cv::Scalar(0)), MakeParams(8, 64)),
      std::invalid_argument);
}

TEST(RtlBackend, TimeoutWhenNoFrameArrives) {
  RtlBus bus(Timing(2, kStall, 16));
  Device dev(bus);
  BufferOptions o;
  o.frame_from_memory = false;
  dev.Configure(97, 131, MakeParams(8, 64), o);
  dev.Start();  // the video input never delivers a beat
  try {
    dev.Wait(milliseconds(300));
    ADD_FAILURE() << "no timeout";
  } catch (const driver::TimeoutError& e) {
    EXPECT_NE(std::string(e.what()).find("did not signal done within 300 ms"), std::string::npos)
        << e.what();
  }
  // The bus's own cycle limit.
  RtlBusOptions limited = Timing(2, kStall, 16);
  limited.frame_timeout_cycles = 20000;
  RtlBus bus2(limited);
  Device dev2(bus2);
  dev2.Configure(97, 131, MakeParams(8, 64), o);
  dev2.Start();
  try {
    dev2.Wait(kTimeout);
    ADD_FAILURE() << "no timeout";
  } catch (const driver::TimeoutError& e) {
    EXPECT_NE(std::string(e.what()).find("within 20000 cycles"), std::string::npos) << e.what();
    EXPECT_GE(bus2.Cycles(), 20000u);
  }
}

// A short line (tlast one pixel early on line 5): the device finishes the frame with
// STATUS.BAD_STREAM, counts the error and writes no record. The rest of the broken frame is
// still in the source: the next frame drops it (beats before its start of frame, flagged
// again) and is exact; the one after is clean.
TEST(RtlBackend, MalformedStreamIsFlaggedAndTheNextFramesAreExact) {
  RtlBus bus(Timing(3, kStall, 16));
  Device dev(bus);
  const cv::Mat frame = Crop(testutil::SampleGrey("box_in_scene.png"), 97, 131);
  const Params p = MakeParams(8, 64, 300, 12);
  const golden::Result want = golden::Run(frame, p);
  BufferOptions o;
  o.frame_from_memory = false;
  dev.Configure(97, 131, p, o);
  bus.SetFrameTimeoutCycles(driver::RtlFrameCycleLimit(97, 131, p.features));
  std::vector<hls::AxisPixel> bad = Beats(frame);
  bad.erase(bad.begin() + (5 * 97 + 96));
  bad[size_t(5 * 97 + 95)].last = true;
  bus.QueueStream(bad);
  dev.Start();
  const FrameStatus st = dev.Wait(kTimeout);
  EXPECT_EQ(st.flags, hls::kFlagBadStream) << st.Describe();
  EXPECT_GE(st.stream_errors, 1u) << st.Describe();
  EXPECT_EQ(st.out_count, 0u) << st.Describe();
  EXPECT_NE(st.Describe().find("malformed input stream"), std::string::npos) << st.Describe();
  const Detection d = dev.ReadResults(st);
  EXPECT_TRUE(d.keypoints.empty());
  EXPECT_EQ(d.flags, hls::kFlagBadStream);

  bus.QueueStream(Beats(frame));
  dev.Start();
  const FrameStatus next = dev.Wait(kTimeout);
  EXPECT_EQ(next.flags & ~hls::kFlagBadStream, 0u) << next.Describe();
  const Detection dn = dev.ReadResults(next);
  EXPECT_EQ(dn.keypoints, want.kept) << "the frame after the broken one";
  EXPECT_EQ(cv::countNonZero(dn.descriptors != want.descriptors), 0);
  EXPECT_EQ(bus.StreamBeatsLeft(), 0u);

  bus.QueueStream(Beats(frame));
  dev.Start();
  ExpectExact(dev.ReadResults(dev.Wait(kTimeout)), want, "two frames after the broken one");
}

TEST(RtlBackend, IsRegisteredForDetectAndTakesNoDevice) {
  const std::vector<std::string> with = driver::BackendNames(true),
                                 without = driver::BackendNames();
  EXPECT_NE(std::find(with.begin(), with.end(), "rtl"), with.end());
  EXPECT_EQ(std::find(without.begin(), without.end(), "rtl"), without.end());
  EXPECT_THROW(driver::MakeBackend("rtl", {"/dev/uio0"}), std::invalid_argument);
  auto rtl = driver::MakeBackend("rtl");
  EXPECT_EQ(rtl->Name(), "rtl");
  const cv::Mat frame = Crop(testutil::SampleGrey("building.jpg"), 97, 131);
  const Params p = MakeParams(8, 32, 300, 12);
  ExpectExact(rtl->Detect(frame, p), golden::Run(frame, p), "through the registry");
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// kpaccel detect --backend rtl writes the golden backend's file, byte for byte.
TEST(RtlBackend, CliWritesTheGoldenYaml) {
  const fs::path dir = fs::temp_directory_path() / ("kpa_rtl_cli_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path image = dir / "frame.png";
  ASSERT_TRUE(
      cv::imwrite(image.string(), Crop(testutil::SampleGrey("box_in_scene.png"), 160, 120)));
  const std::string base = std::string(KPACCEL_BINARY) + " detect " + image.string() +
                           " --levels 8 --bins 32 --threshold 12 --features 300";
  ASSERT_EQ(std::system((base + " --out " + (dir / "g.yml").string() + " >/dev/null").c_str()), 0);
  ASSERT_EQ(
      std::system(
          (base + " --backend rtl --out " + (dir / "r.yml").string() + " >/dev/null").c_str()),
      0);
  const std::string g = ReadFile(dir / "g.yml");
  EXPECT_GT(g.size(), 100u);
  EXPECT_EQ(ReadFile(dir / "r.yml"), g);
  // A device named for rtl is a usage error (exit 2).
  EXPECT_EQ(std::system((base + " --backend rtl --device /dev/uio0 --out " +
                         (dir / "x.yml").string() + " 2>/dev/null")
                            .c_str()),
            2 << 8);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace kpa
