// Throughput of the whole accelerator (the Verilator model of rtl/kpa_accel.sv behind the
// driver, the rtl backend's RtlBus): per frame at 640x480 and 1920x1080 (sample images, centre
// crop or resize) with 500 and 2,000 keypoints wanted, 8 levels, threshold 20, frames from
// memory, a memory that answers within 1..5 cycles and never stalls READY. Prints the CYCLES
// register (accepted start to done), its split into detection (start to the first read of the
// level images by the describe engine) and description (the rest), cycles / (W*H), the
// model's memory traffic per frame, frames per second at --clock-mhz, and cv::ORB (same N,
// 8 levels, scale 1.2, FAST threshold, FAST score) wall time on one core of this machine
// (cv::setNumThreads(1)), median of 5.
// Then the same frames pipelined: through the video input, two buffer slots, kPipelined frames
// in a row with two in flight (the next frame submitted before the last one is waited for), so
// that kpa_accel detects a frame while it describes the one before. A period is the cycles from
// one frame's done to the next one's (seen by polling every 16 cycles). The steady state is
// that of the periods between two frames that both overlap a frame before them and a frame
// after them (the first frame has no predecessor, the last no successor): the median of those
// kPipelined - 3 periods is printed, with their least and greatest. Also printed: the cycles
// the source was kept waiting inside a frame (RtlBus::InputStalls, the sum over the frames),
// the input held while kpa_mem_writer's FIFOs are close to full.
// Every frame is also compared with the golden model (keypoint count and equality).
// Run: rtl_accel_bench [--clock-mhz F] [--frame NAME] [--features N] [--table T]
// (default clock: the whole top's ECP5-85F clock after place and route, whole_top_quick.mhz_median
// of docs/results/fpga-summary.json, read when the benchmark starts; --frame, --features,
// --table run a part of it, see --help)
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "golden/golden.h"
#include "hls/kpa_types.h"
#include "sw/driver/device.h"
#include "sw/driver/rtl_backend.h"
#include "sw/driver/rtl_bus.h"
#include "testbench/common/testutil.h"

namespace {

struct Frame {
  std::string name;
  cv::Mat grey;
};

cv::Mat CentreCrop(const cv::Mat& g, int w, int h) {
  return g(cv::Rect((g.cols - w) / 2, (g.rows - h) / 2, w, h)).clone();
}

cv::Mat Resized(const cv::Mat& g, int w, int h) {
  cv::Mat out;
  cv::resize(g, out, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  return out;
}

double OrbMedianMs(const cv::Mat& grey, const kpa::Params& p) {
  cv::Ptr<cv::ORB> orb =
      cv::ORB::create(p.features, 1.2f, p.levels, 31, 0, 2, cv::ORB::FAST_SCORE, 31, p.threshold);
  std::vector<double> ms;
  for (int i = 0; i < 5; ++i) {
    std::vector<cv::KeyPoint> kps;
    cv::Mat desc;
    const auto t0 = std::chrono::steady_clock::now();
    orb->detectAndCompute(grey, cv::noArray(), kps, desc);
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[2];
}

// The whole top's ECP5-85F clock after place and route, as scripts/fpga-report writes it into
// docs/results/fpga-summary.json: the number of the key "mhz_median" directly inside the
// top-level object "whole_top_quick" (strings and nesting are skipped as JSON has them); 0 when
// the file, the key or a positive number is missing. (cv::FileStorage does not read the file:
// its keys "1", "2" of the clock by seed are not names it accepts.)
double ReportedClockMhz() {
  std::ifstream in(KPA_FPGA_SUMMARY);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  int depth = 0, inside = -1;  // inside: the depth of whole_top_quick's members, once entered
  std::string last_key;        // the last string at the current depth followed by ':'
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') {
      size_t j = i + 1;
      std::string str;
      for (; j < text.size() && text[j] != '"'; ++j) {
        if (text[j] == '\\') ++j;
        if (j < text.size()) str += text[j];
      }
      size_t k = j + 1;
      while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
      if (k < text.size() && text[k] == ':') {
        last_key = str;
        if (depth == inside && str == "mhz_median") {
          const double mhz = std::strtod(text.c_str() + k + 1, nullptr);
          return mhz > 0.0 ? mhz : 0.0;
        }
      }
      i = j;
    } else if (c == '{' || c == '[') {
      ++depth;
      if (c == '{' && depth == 2 && last_key == "whole_top_quick") inside = depth;
    } else if (c == '}' || c == ']') {
      if (depth == inside) return 0.0;
      --depth;
    }
  }
  return 0.0;
}

// The benchmark's parameters: 8 levels, threshold 20, 64 bins, n features.
kpa::Params BenchParams(int n) {
  kpa::Params p;
  p.levels = 8;
  p.threshold = 20;
  p.features = n;
  p.bins = 64;
  return p;
}

// A memory that never stalls and answers within 1..5 cycles; the cycle limit of `frames`
// frames of this size.
kpa::driver::RtlBusOptions BenchMemory(const cv::Mat& grey, int n, int frames) {
  kpa::driver::RtlBusOptions o;
  o.stall_probability = 0.0;
  o.max_latency = 4;
  o.frame_timeout_cycles =
      uint64_t(frames) * kpa::driver::RtlFrameCycleLimit(grey.cols, grey.rows, n);
  return o;
}

// Frames in a row in the pipelined table: 3 steady-state periods (see above).
constexpr int kPipelined = 6;

}  // namespace

int main(int argc, char** argv) {
  double clock_mhz = 0.0;
  std::string only_frame;  // --frame: run the frames whose name contains it
  int only_n = 0;          // --features: run only this N (500 or 2000)
  std::string only_table;  // --table: "single" or "pipelined"
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help") {
      std::printf(
          "usage: rtl_accel_bench [--clock-mhz F] [--frame NAME] [--features N] [--table T]\n"
          "Cycles, memory traffic and frames per second of the kpa_accel RTL model through the\n"
          "driver, one frame at a time and pipelined (two frames in flight, the next one detected\n"
          "while the last one is described), and cv::ORB's wall time on one core of this machine.\n"
          "Every frame is compared with the golden model; exit status 1 if one differs.\n"
          "--clock-mhz: the clock the frames per second are computed at (default: the whole top's\n"
          "ECP5-85F clock after place and route, whole_top_quick.mhz_median of\n"
          "docs/results/fpga-summary.json).\n"
          "--frame NAME: only the frames whose name contains NAME (aero1, basketball1, aloeL).\n"
          "--features N: only the rows with N features wanted (500 or 2000).\n"
          "--table T: only the table T, 'single' (one frame at a time) or 'pipelined'.\n");
      return 0;
    }
    if (a == "--clock-mhz" && i + 1 < argc) {
      char* end = nullptr;
      clock_mhz = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(clock_mhz > 0.0) || clock_mhz > 1000.0) {
        std::fprintf(stderr, "--clock-mhz must be a number in (0, 1000], got '%s'\n", argv[i]);
        return 2;
      }
      continue;
    }
    if (a == "--frame" && i + 1 < argc) {
      only_frame = argv[++i];
      continue;
    }
    if (a == "--features" && i + 1 < argc) {
      only_n = std::atoi(argv[++i]);
      if (only_n != 500 && only_n != 2000) {
        std::fprintf(stderr, "--features must be 500 or 2000, got '%s'\n", argv[i]);
        return 2;
      }
      continue;
    }
    if (a == "--table" && i + 1 < argc) {
      only_table = argv[++i];
      if (only_table != "single" && only_table != "pipelined") {
        std::fprintf(stderr, "--table must be 'single' or 'pipelined', got '%s'\n", argv[i]);
        return 2;
      }
      continue;
    }
    std::fprintf(stderr, "unknown argument '%s' (see --help)\n", a.c_str());
    return 2;
  }

  if (clock_mhz == 0.0) {
    clock_mhz = ReportedClockMhz();
    if (!(clock_mhz > 0.0)) {
      std::fprintf(stderr, "no whole_top_quick.mhz_median in %s: give --clock-mhz F\n",
                   KPA_FPGA_SUMMARY);
      return 2;
    }
  }

  cv::setNumThreads(1);  // cv::ORB on one core
  std::vector<Frame> frames;
  for (const char* name : {"aero1.jpg", "basketball1.png"})
    frames.push_back(
        {std::string(name) + " 640x480", CentreCrop(kpa::testutil::SampleGrey(name), 640, 480)});
  frames.push_back({"aloeL.jpg resized to 1920x1080",
                    Resized(kpa::testutil::SampleGrey("aloeL.jpg"), 1920, 1080)});
  if (!only_frame.empty()) {
    std::vector<Frame> kept;
    for (Frame& f : frames)
      if (f.name.find(only_frame) != std::string::npos) kept.push_back(std::move(f));
    if (kept.empty()) {
      std::fprintf(stderr, "--frame '%s' matches no frame (see --help)\n", only_frame.c_str());
      return 2;
    }
    frames = std::move(kept);
  }
  std::vector<int> counts;
  for (int n : {500, 2000})
    if (only_n == 0 || only_n == n) counts.push_back(n);

  std::printf(
      "kpa_accel RTL (Verilator) through the driver; 8 levels, threshold 20, frames from "
      "memory; fps at %.2f MHz\n\n",
      clock_mhz);
  bool all_exact = true;
  if (only_table != "pipelined") {
    std::printf(
        "| frame | N | kept | cycles | detection | description | cycles/(W*H) | read B | "
        "written B | fps | cv::ORB ms | == golden |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const Frame& f : frames) {
      for (int n : counts) {
        const kpa::Params p = BenchParams(n);
        kpa::driver::RtlBus bus(BenchMemory(f.grey, n, 1));
        kpa::driver::Device dev(bus);
        dev.Configure(f.grey.cols, f.grey.rows, p);
        dev.Submit(f.grey);
        const kpa::driver::FrameStatus st = dev.Wait(std::chrono::hours(2));
        const kpa::driver::RtlFrameStats fs = bus.FrameStats();
        const kpa::driver::Detection d = dev.ReadResults(st);
        const kpa::golden::Result want = kpa::golden::Run(f.grey, p);
        const bool exact = d.flags == 0 && d.keypoints == want.kept &&
                           cv::countNonZero(d.descriptors != want.descriptors) == 0;
        all_exact = all_exact && exact;
        const uint64_t detection =
            fs.first_describe_read > fs.start_cycle ? fs.first_describe_read - fs.start_cycle : 0;
        const double pixels = double(f.grey.total());
        std::printf(
            "| %s | %d | %zu | %llu | %llu | %llu | %.4f | %llu | %llu | %.1f | %.2f | %s |\n",
            f.name.c_str(), n, d.keypoints.size(), (unsigned long long)st.cycles,
            (unsigned long long)detection,
            (unsigned long long)(st.cycles > detection ? st.cycles - detection : 0),
            double(st.cycles) / pixels, (unsigned long long)fs.bytes_read,
            (unsigned long long)fs.bytes_written, clock_mhz * 1e6 / double(st.cycles),
            OrbMedianMs(f.grey, p), exact ? "yes" : "NO");
        std::fflush(stdout);
      }
    }
  }

  if (only_table == "single") return all_exact ? 0 : 1;
  std::printf(
      "\nPipelined: video input, 2 buffer slots, %d frames in a row; period = cycles from one "
      "frame's done to the next one's, the median of the %d between frames that overlap a frame "
      "on both sides (least..greatest beside it)\n\n"
      "| frame | N | kept | period | least..greatest | period/(W*H) | CYCLES of a frame | "
      "input held | fps | == golden |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n",
      kPipelined, kPipelined - 3);
  for (const Frame& f : frames) {
    for (int n : counts) {
      const kpa::Params p = BenchParams(n);
      kpa::driver::RtlBusOptions o = BenchMemory(f.grey, n, 2);
      o.idle_cycles = 16;
      kpa::driver::RtlBus bus(o);
      kpa::driver::Device dev(bus);
      kpa::driver::BufferOptions b;
      b.frame_from_memory = false;
      b.slots = 2;
      dev.Configure(f.grey.cols, f.grey.rows, p, b);
      const kpa::golden::Result want = kpa::golden::Run(f.grey, p);
      std::vector<kpa::hls::AxisPixel> beats;
      for (int y = 0; y < f.grey.rows; ++y)
        for (int x = 0; x < f.grey.cols; ++x)
          beats.push_back({f.grey.at<uint8_t>(y, x), x == 0 && y == 0, x == f.grey.cols - 1});
      std::vector<uint64_t> done;
      bool exact = true;
      size_t kept = 0;
      auto wait_one = [&] {
        const kpa::driver::FrameStatus st = dev.Wait(std::chrono::hours(2));
        done.push_back(bus.Cycles());
        const kpa::driver::Detection d = dev.ReadResults(st);
        kept = d.keypoints.size();
        exact = exact && d.flags == 0 && d.keypoints == want.kept &&
                cv::countNonZero(d.descriptors != want.descriptors) == 0;
        return st.cycles;
      };
      uint64_t cycles = 0;
      for (int i = 0; i < kPipelined; ++i) {
        bus.QueueStream(beats);
        dev.Start();
        if (i >= 1) cycles = wait_one();
      }
      cycles = wait_one();
      all_exact = all_exact && exact;
      // done[i] - done[i - 1] for frames i - 1 and i that each have a frame before and after.
      std::vector<uint64_t> periods;
      for (int i = 2; i + 1 < kPipelined; ++i) periods.push_back(done[i] - done[i - 1]);
      std::sort(periods.begin(), periods.end());
      const uint64_t period = periods[periods.size() / 2];
      std::printf("| %s | %d | %zu | %llu | %llu..%llu | %.4f | %llu | %llu | %.1f | %s |\n",
                  f.name.c_str(), n, kept, (unsigned long long)period,
                  (unsigned long long)periods.front(), (unsigned long long)periods.back(),
                  double(period) / double(f.grey.total()), (unsigned long long)cycles,
                  (unsigned long long)bus.InputStalls(), clock_mhz * 1e6 / double(period),
                  exact ? "yes" : "NO");
      std::fflush(stdout);
    }
  }
  return all_exact ? 0 : 1;
}
