// The register-level driver through the golden, csim and mmio backends, bit for bit against
// the golden model; the mmio backend on the file-backed C-sim register model (regs.bin and
// mem.bin in a temporary folder). Frames are 97x131 crops of three sample images.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "generated/kpa_regmap.h"
#include "golden/golden.h"
#include "hls/kpa_types.h"
#include "sw/driver/backend.h"
#include "sw/driver/device.h"
#include "sw/driver/mapped_bus.h"
#include "sw/driver/register_model.h"
#include "testbench/common/testutil.h"
#include "testbench/driver/driver_check.h"

namespace kpa {
namespace {

namespace fs = std::filesystem;
using driver::BufferOptions;
using driver::Detection;
using driver::Device;
using driver::FrameStatus;
using driver::ModelBus;
using std::chrono::milliseconds;
using testdriver::Beats;
using testdriver::Crop;
using testdriver::ExpectExact;
using testdriver::RecordingBus;

constexpr uint64_t kMemBase = 0x100000000ull;  // above 4 GiB: the _HI registers matter
constexpr size_t kMemBytes = 8u << 20;
constexpr milliseconds kTimeout{5000};

// A fresh temporary folder, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("kpa_driver_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  fs::path path_;
};

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<cv::Mat> Frames(int width = 97, int height = 131) {
  std::vector<cv::Mat> out;
  for (const char* name : {"graf1.png", "box_in_scene.png", "building.jpg"})
    out.push_back(Crop(testutil::SampleGrey(name), width, height));
  return out;
}

Params Make(int levels, int bins) {
  Params p;
  p.levels = levels;
  p.bins = bins;
  p.threshold = 12;
  p.features = 300;
  return p;
}

struct ModelFixture {
  TempDir dir;
  ModelBus bus{(dir.path() / "regs.bin").string(), (dir.path() / "mem.bin").string(), kMemBytes,
               kMemBase};
};

TEST(Driver, EveryBackendIsBitExact) {
  TempDir dir;
  driver::BackendOptions options;
  options.device = "model:" + dir.path().string() + ":" + std::to_string(kMemBytes);
  std::vector<std::unique_ptr<driver::Backend>> backends;
  backends.push_back(driver::MakeBackend("golden"));
  backends.push_back(driver::MakeBackend("csim"));
  backends.push_back(driver::MakeBackend("mmio", options));
  const std::vector<cv::Mat> frames = Frames();
  for (size_t f = 0; f < frames.size(); ++f) {
    for (int levels : {1, 8}) {
      for (int bins : {64, 32}) {
        const Params p = Make(levels, bins);
        const golden::Result want = golden::Run(frames[f], p);
        EXPECT_GT(want.kept.size(), 0u) << "frame " << f << " has no keypoint to compare";
        for (auto& b : backends) {
          const std::string what = b->Name() + " frame " + std::to_string(f) + " levels " +
                                   std::to_string(levels) + " bins " + std::to_string(bins);
          ExpectExact(b->Detect(frames[f], p), want, what);
        }
      }
    }
  }
}

// The C-sim backends through the driver at full size: every opencv-doc sample image of at
// least 100x100 (the part that fits 1920x1080), 641x479 and 1920x1080 random scenes; levels
// 8 and 1, bins 64 and 32 in turn. (The rtl backend's run of the same kind is in
// rtl_driver_test.cc; the golden backend is the reference itself.)
TEST(Driver, CsimAndMmioOnTheSampleImagesAndSizes) {
  TempDir dir;
  driver::BackendOptions options;
  options.device = "model:" + dir.path().string() + ":" + std::to_string(256u << 20);
  std::vector<std::unique_ptr<driver::Backend>> backends;
  backends.push_back(driver::MakeBackend("csim"));
  backends.push_back(driver::MakeBackend("mmio", options));
  std::vector<testutil::SampleImage> frames = testutil::SampleImages();
  for (testutil::SampleImage& s : frames) s.grey = testutil::FitToAccelerator(s.grey);
  frames.push_back({"random 641x479", testutil::RandomScene(641, 479, 23)});
  frames.push_back({"random 1920x1080", testutil::RandomScene(1920, 1080, 29)});
  for (size_t f = 0; f < frames.size(); ++f) {
    Params p;
    p.levels = f % 2 == 0 ? 8 : 1;
    p.bins = (f / 2) % 2 == 0 ? 64 : 32;
    const golden::Result want = golden::Run(frames[f].grey, p);
    for (auto& b : backends) {
      const std::string what = b->Name() + " " + frames[f].name + " levels " +
                               std::to_string(p.levels) + " bins " + std::to_string(p.bins);
      ExpectExact(b->Detect(frames[f].grey, p), want, what);
    }
  }
}

TEST(Driver, BackToBackFramesWithoutReprogramming) {
  ModelFixture m;
  RecordingBus bus(m.bus);
  Device dev(bus);
  const Params p = Make(8, 64);
  dev.Configure(97, 131, p);
  for (const cv::Mat& frame : Frames()) {
    bus.writes.clear();
    dev.Submit(frame);
    const FrameStatus st = dev.Wait(kTimeout);
    ExpectExact(dev.ReadResults(st), golden::Run(frame, p), "back-to-back");
    // Between frames only CTRL is written (ap_start): the configuration stays.
    for (uint32_t off : bus.writes) EXPECT_EQ(off, regmap::kCtrl);
    EXPECT_EQ(bus.writes.size(), 1u);
  }
  EXPECT_EQ(m.bus.Model().FramesRun(), 3);
}

TEST(Driver, ReprogrammingBetweenFrames) {
  ModelFixture m;
  Device dev(m.bus);
  const std::vector<cv::Mat> tall = Frames(97, 131), wide = Frames(131, 97);
  struct Step {
    const cv::Mat* frame;
    Params p;
  };
  // Size, levels and bins change every frame; fewer levels after more leave no stale level.
  const std::vector<Step> steps = {{&tall[0], Make(8, 64)},
                                   {&wide[1], Make(1, 32)},
                                   {&tall[2], Make(3, 32)},
                                   {&wide[0], Make(8, 64)},
                                   {&tall[1], Make(1, 64)}};
  for (const Step& s : steps) {
    dev.Configure(s.frame->cols, s.frame->rows, s.p);
    dev.Submit(*s.frame);
    ExpectExact(dev.ReadResults(dev.Wait(kTimeout)), golden::Run(*s.frame, s.p), "reprogrammed");
  }
}

TEST(Driver, BufferAddressesAreProgrammedAndAbove4GiB) {
  ModelFixture m;
  Device dev(m.bus);
  dev.Configure(97, 131, Make(8, 64));
  const driver::BufferPlan& plan = dev.Plan();
  auto addr = [&](uint32_t lo, uint32_t hi) {
    return uint64_t(m.bus.Read32(lo)) | uint64_t(m.bus.Read32(hi)) << 32;
  };
  EXPECT_EQ(addr(regmap::kFrameAddrLo, regmap::kFrameAddrHi), plan.frame);
  EXPECT_EQ(addr(regmap::kLevelAddrLo, regmap::kLevelAddrHi), plan.level);
  EXPECT_EQ(addr(regmap::kOutAddrLo, regmap::kOutAddrHi), plan.out);
  EXPECT_EQ(addr(regmap::kCandAddrLo, regmap::kCandAddrHi), plan.cand);
  EXPECT_GE(plan.frame, kMemBase);
  // One buffer after the other, 64-byte aligned: the frame, the level images, the candidates,
  // the header and records.
  auto align = [](uint64_t v) { return (v + 63) / 64 * 64; };
  EXPECT_EQ(plan.level, align(plan.frame + plan.frame_bytes));
  EXPECT_EQ(plan.cand, align(plan.level + plan.level_bytes));
  EXPECT_EQ(plan.out, align(plan.cand + uint64_t(plan.cand_capacity) * 4 * 8));
  EXPECT_EQ(plan.end, align(plan.out + hls::OutMemWords(plan.out_capacity) * 8));
  EXPECT_EQ(m.bus.Read32(regmap::kOutAddrHi), 1u);
  EXPECT_EQ(m.bus.Read32(regmap::kOutCapacity), plan.out_capacity);
}

// Two buffer slots on the register model (which finishes a frame at its start): frames
// alternate between the slots, the addresses of the slot are in the registers at each start,
// and a frame's results stay readable while the next one runs in the other slot. More than
// the slots in flight, or a slot count other than 1 or 2, is refused.
TEST(Driver, TwoBufferSlotsAlternate) {
  ModelFixture m;
  Device dev(m.bus);
  const Params p = Make(8, 64);
  BufferOptions o;
  o.slots = 3;
  EXPECT_THROW(dev.Configure(97, 131, p, o), std::invalid_argument);
  o.slots = 2;
  dev.Configure(97, 131, p, o);
  const driver::BufferPlan& plan = dev.Plan();
  ASSERT_EQ(plan.slots, 2);
  EXPECT_GE(plan.slot_stride, plan.out + hls::OutMemWords(plan.out_capacity) * 8 - plan.frame);
  EXPECT_EQ(plan.end, plan.frame + 2 * plan.slot_stride);
  const std::vector<cv::Mat> frames = Frames();
  auto out_addr = [&] {
    return uint64_t(m.bus.Read32(regmap::kOutAddrLo)) | uint64_t(m.bus.Read32(regmap::kOutAddrHi))
                                                            << 32;
  };
  dev.Submit(frames[0]);
  EXPECT_EQ(out_addr(), plan.out);
  dev.Submit(frames[1]);
  EXPECT_EQ(out_addr(), plan.out + plan.slot_stride);
  EXPECT_EQ(dev.InFlight(), 2);
  EXPECT_THROW(dev.Submit(frames[2]), std::logic_error);
  const FrameStatus s0 = dev.Wait(kTimeout);
  const FrameStatus s1 = dev.Wait(kTimeout);
  EXPECT_EQ(s0.slot, 0);
  EXPECT_EQ(s1.slot, 1);
  ExpectExact(dev.ReadResults(s1), golden::Run(frames[1], p), "slot 1");
  ExpectExact(dev.ReadResults(s0), golden::Run(frames[0], p), "slot 0");
  dev.Submit(frames[2]);
  EXPECT_EQ(out_addr(), plan.out);
  ExpectExact(dev.ReadResults(dev.Wait(kTimeout)), golden::Run(frames[2], p), "slot 0 again");

  Device one(m.bus);
  one.Configure(97, 131, p);
  one.Submit(frames[0]);
  EXPECT_THROW(one.Submit(frames[1]), std::logic_error);
}

// Output buffer too small: exact prefix, count and dropped reported, guard bytes untouched.
TEST(Driver, OutputOverflowIsCountedAndNothingIsWrittenPastTheBuffer) {
  ModelFixture m;
  Device dev(m.bus);
  const cv::Mat frame = Frames()[0];
  const Params p = Make(8, 64);
  const golden::Result want = golden::Run(frame, p);
  ASSERT_GT(want.kept.size(), 4u);
  BufferOptions o;
  o.out_capacity = uint32_t(want.kept.size() / 2);
  o.guard_bytes = 4096;
  dev.Configure(97, 131, p, o);
  std::vector<uint8_t> fill(kMemBytes, 0xA5);
  m.bus.WriteMemory(kMemBase, fill.data(), fill.size());
  dev.Submit(frame);
  const FrameStatus st = dev.Wait(kTimeout);
  EXPECT_EQ(st.flags, hls::kFlagOutOverflow) << st.Describe();
  EXPECT_EQ(st.out_count, o.out_capacity);
  EXPECT_EQ(st.out_dropped, want.kept.size() - o.out_capacity);
  EXPECT_NE(st.Describe().find("output buffer full"), std::string::npos) << st.Describe();
  const Detection d = dev.ReadResults(st);
  EXPECT_EQ(d.dropped, int64_t(want.kept.size() - o.out_capacity));
  ASSERT_EQ(d.keypoints.size(), o.out_capacity);
  for (size_t i = 0; i < d.keypoints.size(); ++i) {
    EXPECT_EQ(d.keypoints[i], want.kept[i]) << i;
    EXPECT_EQ(cv::countNonZero(d.descriptors.row(int(i)) != want.descriptors.row(int(i))), 0);
  }
  const uint64_t out_end = dev.Plan().out + hls::OutMemWords(o.out_capacity) * 8;
  std::vector<uint8_t> guard(4096);
  m.bus.ReadMemory(out_end, guard.data(), guard.size());
  EXPECT_EQ(std::count(guard.begin(), guard.end(), 0xA5), 4096) << "write past out_mem";
}

TEST(Driver, CandidateOverflowIsCountedAndStaysInItsRegion) {
  ModelFixture m;
  Device dev(m.bus);
  const cv::Mat frame = Frames()[0];
  const Params p = Make(1, 64);
  const golden::Result want = golden::Run(frame, p);
  ASSERT_GT(want.candidates[0].size(), 4u);
  BufferOptions o;
  o.cand_capacity = 3;
  o.guard_bytes = 4096;
  dev.Configure(97, 131, p, o);
  std::vector<uint8_t> fill(kMemBytes, 0x5A);
  m.bus.WriteMemory(kMemBase, fill.data(), fill.size());
  dev.Submit(frame);
  const FrameStatus st = dev.Wait(kTimeout);
  EXPECT_TRUE(st.flags & hls::kFlagCandOverflow) << st.Describe();
  EXPECT_EQ(st.cand_count[0], want.candidates[0].size());
  EXPECT_EQ(st.cand_dropped[0], want.candidates[0].size() - 3);
  EXPECT_GE(st.Dropped(), int64_t(want.candidates[0].size() - 3));
  std::vector<uint8_t> guard(4096);
  m.bus.ReadMemory(dev.Plan().cand + 3 * 4, guard.data(), guard.size());
  EXPECT_EQ(std::count(guard.begin(), guard.end(), 0x5A), 4096) << "write past cand_mem";
}

TEST(Driver, OversizeFrameIsRefusedByTheDriverAndBadRegistersByTheDevice) {
  ModelFixture m;
  {
    Device dev(m.bus);
    try {
      dev.Configure(kMaxWidth + 1, 100, Make(8, 64));
      ADD_FAILURE() << "no error for an oversize frame";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("synthesized maximum"), std::string::npos) << e.what();
    }
    EXPECT_THROW(dev.Configure(97, 131, Make(9, 64)), std::invalid_argument);
  }
  // A device synthesized for 96x128 (the model's MAX_FRAME patched in the window) refuses
  // the 97x131 frame although the software maximum would take it.
  m.bus.Mapped().Write32(regmap::kMaxFrame, 96u | (128u << 16));
  Device small(m.bus);
  EXPECT_EQ(small.Info().max_width, 96);
  EXPECT_THROW(small.Configure(97, 131, Make(8, 64)), std::invalid_argument);
  small.Configure(96, 128, Make(8, 64));
  // Registers outside the contract written behind the driver's back: the device refuses them.
  m.bus.Write32(regmap::kBins, 48);
  small.Submit(Crop(testutil::SampleGrey("graf1.png"), 96, 128));
  const FrameStatus st = small.Wait(kTimeout);
  EXPECT_EQ(st.flags, hls::kFlagBadRegs);
  EXPECT_THROW(small.ReadResults(st), std::runtime_error);
}

TEST(Driver, TimeoutWhenTheDeviceNeverSignalsDone) {
  ModelFixture m;
  Device dev(m.bus);
  dev.Configure(97, 131, Make(8, 64));
  m.bus.Model().SetHang(true);
  dev.Submit(Frames()[0]);
  try {
    dev.Wait(milliseconds(50));
    ADD_FAILURE() << "no timeout";
  } catch (const driver::TimeoutError& e) {
    EXPECT_NE(std::string(e.what()).find("did not signal done within 50 ms"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(m.bus.Model().FramesRun(), 0);
}

// The device is held for the whole frame sequence: a second open (another process, or this
// one again) is refused at once with DeviceBusy, and the CLI exits 1 with nothing written.
TEST(Driver, DeviceIsExclusive) {
  TempDir dir;
  const std::string device = "model:" + dir.path().string() + ":" + std::to_string(kMemBytes);
  const fs::path image = dir.path() / "frame.png";
  ASSERT_TRUE(cv::imwrite(image.string(), Frames()[2]));
  const fs::path out = dir.path() / "m.yml", err = dir.path() / "err.txt";
  {
    std::unique_ptr<driver::Bus> held = driver::OpenBus(device);
    try {
      driver::OpenBus(device);
      ADD_FAILURE() << "a held device was opened a second time";
    } catch (const driver::DeviceBusy& e) {
      EXPECT_NE(std::string(e.what()).find("is busy"), std::string::npos) << e.what();
    }
    EXPECT_THROW(driver::MakeBackend("mmio", {device}), driver::DeviceBusy);
    const std::string cmd = std::string(KPACCEL_BINARY) + " detect " + image.string() +
                            " --backend mmio --device " + device + " --out " + out.string() +
                            " 2>" + err.string();
    EXPECT_EQ(std::system(cmd.c_str()), 1 << 8);
    EXPECT_FALSE(fs::exists(out));
    EXPECT_NE(ReadFile(err).find("is busy"), std::string::npos) << ReadFile(err);
  }
  // Released with the bus: the next holder runs frames.
  const Params p = Make(8, 64);
  ExpectExact(driver::MakeBackend("mmio", {device})->Detect(Frames()[2], p),
              golden::Run(Frames()[2], p), "after the holder closed the device");
}

// A run that timed out, or a holder killed while it held the device, leaves the device free
// and usable: the next run gets the lock and the golden result.
TEST(Driver, TimeoutOrKilledHolderLeavesTheDeviceUsable) {
  TempDir dir;
  const std::string device = "model:" + dir.path().string() + ":" + std::to_string(kMemBytes);
  const Params p = Make(8, 64);
  const golden::Result want = golden::Run(Frames()[1], p);
  {
    std::unique_ptr<driver::Bus> bus = driver::OpenBus(device);
    auto* model = dynamic_cast<ModelBus*>(bus.get());
    ASSERT_NE(model, nullptr);
    model->Model().SetHang(true);
    Device dev(*bus);
    dev.Configure(97, 131, p);
    dev.Submit(Frames()[1]);
    EXPECT_THROW(dev.Wait(milliseconds(50)), driver::TimeoutError);
  }
  ExpectExact(driver::MakeBackend("mmio", {device})->Detect(Frames()[1], p), want,
              "after a timeout");

  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(ready[0]);
    try {
      std::unique_ptr<driver::Bus> bus = driver::OpenBus(device);
      const char c = 1;
      if (::write(ready[1], &c, 1) != 1) ::_exit(2);
      for (;;) ::pause();  // holds the device until killed
    } catch (...) {
      ::_exit(3);
    }
  }
  ::close(ready[1]);
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  ::close(ready[0]);
  EXPECT_THROW(driver::OpenBus(device), driver::DeviceBusy);
  ::kill(child, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status));
  ExpectExact(driver::MakeBackend("mmio", {device})->Detect(Frames()[1], p), want,
              "after the holder was killed");
}

// Two kpaccel processes started together on one device, 20 rounds: each either writes the
// golden result or exits 1 with "busy" and writes nothing; at least one wins every round.
TEST(Driver, TwoProcessesRacingOnOneDevice) {
  TempDir dir;
  const std::string device = "model:" + dir.path().string() + ":" + std::to_string(kMemBytes);
  const fs::path image = dir.path() / "frame.png";
  ASSERT_TRUE(cv::imwrite(image.string(), Frames()[0]));
  const std::string base = std::string(KPACCEL_BINARY) + " detect " + image.string() +
                           " --levels 8 --bins 32 --threshold 12 --features 300";
  const fs::path golden_out = dir.path() / "g.yml";
  ASSERT_EQ(std::system((base + " --out " + golden_out.string() + " >/dev/null").c_str()), 0);
  const std::string want = ReadFile(golden_out);
  ASSERT_GT(want.size(), 100u);
  int busy = 0;
  for (int round = 0; round < 20; ++round) {
    std::string script;
    for (int w = 0; w < 2; ++w) {
      const std::string stem = (dir.path() / ("w" + std::to_string(w))).string();
      fs::remove(stem + ".yml");
      script += "(" + base + " --backend mmio --device " + device + " --out " + stem +
                ".yml >/dev/null 2>" + stem + ".err; echo $? >" + stem + ".rc) & ";
    }
    ASSERT_EQ(std::system(("sh -c '" + script + "wait'").c_str()), 0);
    int wins = 0;
    for (int w = 0; w < 2; ++w) {
      const std::string stem = (dir.path() / ("w" + std::to_string(w))).string();
      const std::string rc = ReadFile(stem + ".rc");
      if (rc == "0\n") {
        ++wins;
        EXPECT_EQ(ReadFile(stem + ".yml"), want) << "round " << round << " process " << w;
      } else {
        EXPECT_EQ(rc, "1\n") << "round " << round << " process " << w;
        EXPECT_NE(ReadFile(stem + ".err").find("is busy"), std::string::npos)
            << "round " << round << ": " << ReadFile(stem + ".err");
        EXPECT_FALSE(fs::exists(stem + ".yml")) << "round " << round;
        ++busy;
      }
    }
    EXPECT_GE(wins, 1) << "round " << round;
  }
  std::printf("  %d of 40 runs found the device busy\n", busy);
}

// The header in out_mem is checked against the status registers: a frame whose header was not
// written (cleared by Start, left so) or disagrees is refused, with the reason.
TEST(Driver, HeaderMustBeWrittenAndAgreeWithTheRegisters) {
  ModelFixture m;
  Device dev(m.bus);
  const Params p = Make(8, 64);
  dev.Configure(97, 131, p);
  dev.Submit(Frames()[0]);
  const FrameStatus st = dev.Wait(kTimeout);
  ASSERT_GT(st.out_count, 0u);
  uint64_t header[hls::kHeaderWords];
  m.bus.ReadMemory(dev.Plan().out, header, sizeof header);
  const hls::Header h = hls::UnpackHeader(header);
  EXPECT_EQ(h.magic, hls::kHeaderMagic);
  EXPECT_EQ(h.out_count, st.out_count);
  EXPECT_EQ(h.out_dropped, st.out_dropped);
  EXPECT_EQ(h.flags, st.flags);
  ExpectExact(dev.ReadResults(st), golden::Run(Frames()[0], p), "with its header");

  auto expect_refused = [&](const uint64_t(&words)[hls::kHeaderWords], const std::string& why) {
    m.bus.WriteMemory(dev.Plan().out, words, sizeof words);
    try {
      dev.ReadResults(st);
      ADD_FAILURE() << "no error for " << why;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  expect_refused({0, 0}, "wrote no header");
  expect_refused({header[0] + 1, header[1]}, "disagrees with its status registers");
  expect_refused({header[0] + (uint64_t(1) << 32), header[1]}, "disagrees");
  expect_refused({header[0], header[1] | hls::kFlagBadStream}, "disagrees");
}

TEST(Driver, StreamInputAndMalformedStream) {
  ModelFixture m;
  Device dev(m.bus);
  const cv::Mat frame = Frames()[1];
  const Params p = Make(8, 64);
  const golden::Result want = golden::Run(frame, p);
  BufferOptions o;
  o.frame_from_memory = false;
  dev.Configure(97, 131, p, o);

  // A well-formed stream: exact.
  m.bus.Model().SetStreamInput(Beats(frame));
  dev.Start();
  ExpectExact(dev.ReadResults(dev.Wait(kTimeout)), want, "stream input");

  // tlast missing at the end of line 5 and a stray tuser on line 9: two bad beats, flagged
  // and counted; the pixels are still all there.
  std::vector<hls::AxisPixel> bad = Beats(frame);
  bad[size_t(5 * 97 + 96)].last = false;
  bad[size_t(9 * 97 + 10)].user = true;
  m.bus.Model().SetStreamInput(bad);
  dev.Start();
  const FrameStatus st = dev.Wait(kTimeout);
  EXPECT_EQ(st.flags, hls::kFlagBadStream);
  EXPECT_EQ(st.stream_errors, 2u);
  EXPECT_NE(st.Describe().find("malformed input stream"), std::string::npos) << st.Describe();
  const Detection d = dev.ReadResults(st);
  EXPECT_EQ(d.flags, hls::kFlagBadStream);
  EXPECT_EQ(d.keypoints, want.kept);

  // A stream that ends early: the device waits for the rest, the driver times out.
  std::vector<hls::AxisPixel> short_stream = Beats(frame);
  short_stream.resize(short_stream.size() - 97);
  m.bus.Model().SetStreamInput(short_stream);
  dev.Start();
  EXPECT_THROW(dev.Wait(milliseconds(50)), driver::TimeoutError);
}

TEST(Driver, InterruptStatusTogglesOnWrite) {
  ModelFixture m;
  Device dev(m.bus);
  dev.Configure(97, 131, Make(1, 64));
  m.bus.Write32(regmap::kIer, regmap::kIerDone);
  m.bus.Write32(regmap::kGie, regmap::kGieEnable);
  dev.Submit(Frames()[0]);
  dev.Wait(kTimeout);  // acknowledges ISR by writing back what it read
  EXPECT_EQ(m.bus.Read32(regmap::kIsr), 0u);
  m.bus.Write32(regmap::kIsr, regmap::kIsrDone);  // toggle: sets it
  EXPECT_EQ(m.bus.Read32(regmap::kIsr), regmap::kIsrDone);
  m.bus.Write32(regmap::kIsr, regmap::kIsrDone);
  EXPECT_EQ(m.bus.Read32(regmap::kIsr), 0u);
  // Read-only registers ignore writes; ap_done is cleared by the read of CTRL.
  m.bus.Write32(regmap::kId, 0);
  EXPECT_EQ(m.bus.Read32(regmap::kId), regmap::kAccelId);
  EXPECT_EQ(m.bus.Read32(regmap::kCtrl) & regmap::kCtrlApDone, 0u);
  EXPECT_TRUE(m.bus.Read32(regmap::kCtrl) & regmap::kCtrlApIdle);
}

TEST(Driver, NoAcceleratorBehindTheWindow) {
  TempDir dir;
  const std::string regs = (dir.path() / "regs.bin").string();
  driver::MappedBus bus(std::make_unique<driver::MappedWindow>(regs, 0, 4096, true),
                        std::make_unique<driver::MappedWindow>(regs + ".mem", 0, 4096, true), 0);
  try {
    Device dev(bus);
    ADD_FAILURE() << "a zero ID was taken for a kpa_accel";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no kpa_accel"), std::string::npos) << e.what();
  }
  EXPECT_THROW(driver::OpenBus("/dev/nothing:1"), std::invalid_argument);
  EXPECT_THROW(driver::MakeBackend("mmio", {}), std::invalid_argument);  // no device named
  EXPECT_THROW(driver::MakeBackend("csim", {"model:/tmp"}), std::invalid_argument);
  // The backends that need no device, and with them those that take one (mmio, rtl).
  EXPECT_EQ(driver::BackendNames(), (std::vector<std::string>{"golden", "csim"}));
  EXPECT_EQ(driver::BackendNames(true),
            (std::vector<std::string>{"golden", "csim", "mmio", "rtl"}));
}

// kpaccel detect --backend mmio on the file-backed model writes the golden backend's file.
TEST(Driver, CliMmioWritesTheGoldenYaml) {
  TempDir dir;
  const fs::path image = dir.path() / "frame.png";
  ASSERT_TRUE(cv::imwrite(image.string(), Frames()[2]));
  const std::string base = std::string(KPACCEL_BINARY) + " detect " + image.string() +
                           " --levels 8 --bins 32 --threshold 12 --features 300";
  ASSERT_EQ(
      std::system((base + " --out " + (dir.path() / "g.yml").string() + " >/dev/null").c_str()), 0);
  fs::create_directories(dir.path() / "dev");
  ASSERT_EQ(std::system((base + " --backend mmio --device model:" + (dir.path() / "dev").string() +
                         " --out " + (dir.path() / "m.yml").string() + " >/dev/null")
                            .c_str()),
            0);
  const std::string g = ReadFile(dir.path() / "g.yml");
  EXPECT_GT(g.size(), 100u);
  EXPECT_EQ(ReadFile(dir.path() / "m.yml"), g);
  // Without a device the mmio backend is a usage error (exit 2).
  EXPECT_EQ(std::system(("env -u KPA_DEVICE " + base + " --backend mmio --out " +
                         (dir.path() / "x.yml").string() + " 2>/dev/null")
                            .c_str()),
            2 << 8);
}

}  // namespace
}  // namespace kpa
