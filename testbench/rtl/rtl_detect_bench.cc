// RTL throughput in cycles: the Verilator model of rtl/kpa_detect.sv on 640x480 sample images
// and on 1920x1080 frames made from sample images, with the input never stalled by the source
// and the output always taken. Prints cycles per frame, cycles / (W*H), the cycles the design
// stalled the input inside the frame, the largest output FIFO occupancy and the records.
// Cycle counts are exact and deterministic (no timing of the host). Run: rtl_detect_bench
// [--features N] [--threshold T] [--levels L].
//
// The model's candidate memories hold 65,536 a level (KPA_RTL_CAND_DEPTH), the synthesized
// design's 4,096 (CandDepth's default, the depth of docs/results/). So each frame also gives
// the candidates found over all levels and on its richest level, the most that one level
// stored (kpa_select keeps only those at or above its rising floor), and is run again with the
// run-time capacity at 4,096: the candidates that depth drops, and whether its records are
// the records of the deep run (which rtl_detect_test checks against the golden model).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "testbench/common/testutil.h"
#include "testbench/rtl/rtl_harness.h"

namespace {

struct Frame {
  std::string name;
  cv::Mat grey;
};

int ParseInt(const char* flag, const char* value, int lo, int hi) {
  char* end = nullptr;
  const long v = std::strtol(value, &end, 10);
  if (*value == '\0' || *end != '\0' || v < lo || v > hi) {
    std::fprintf(stderr, "%s must be an integer %d..%d, got '%s'\n", flag, lo, hi, value);
    std::exit(2);
  }
  return int(v);
}

// CandDepth of the synthesized design (rtl/kpa_detect.sv's default, scripts/fpga-report).
constexpr int kSynthCandDepth = 4096;

bool SameRecords(const std::vector<kpa::rtl::OutRecord>& a,
                 const std::vector<kpa::rtl::OutRecord>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].level != b[i].level || a[i].x != b[i].x || a[i].y != b[i].y ||
        a[i].score != b[i].score || a[i].last != b[i].last)
      return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  kpa::Params params;
  params.levels = 8;
  params.threshold = 20;
  params.features = 2000;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help") {
      std::printf(
          "usage: rtl_detect_bench [--features N] [--threshold T] [--levels L]\n"
          "Cycles per frame of the RTL detection front end (Verilator), input never\n"
          "stalled by the source. Defaults: features 2000, threshold 20, levels 8.\n");
      return 0;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s needs a value (see --help)\n", a.c_str());
      return 2;
    }
    if (a == "--features")
      params.features = ParseInt("--features", argv[++i], 1, kpa::kMaxFeatures);
    else if (a == "--threshold")
      params.threshold = ParseInt("--threshold", argv[++i], 1, 255);
    else if (a == "--levels")
      params.levels = ParseInt("--levels", argv[++i], 1, kpa::kMaxLevels);
    else {
      std::fprintf(stderr, "unknown option %s (see --help)\n", a.c_str());
      return 2;
    }
  }

  std::vector<Frame> frames;
  for (const char* name : {"aero1.jpg", "basketball1.png", "left01.jpg", "stuff.jpg"})
    frames.push_back({name, kpa::testutil::SampleGrey(name)});
  cv::Mat hd;
  cv::resize(kpa::testutil::SampleGrey("aloeL.jpg"), hd, cv::Size(1920, 1080), 0, 0,
             cv::INTER_LINEAR);
  frames.push_back({"aloeL.jpg resized to 1920x1080", hd});
  frames.push_back({"chessboard.png top-left 1920x1080",
                    kpa::testutil::SampleGrey("chessboard.png")(cv::Rect(0, 0, 1920, 1080))});

  std::printf("RTL kpa_detect (Verilator), levels %d, threshold %d, features %d\n", params.levels,
              params.threshold, params.features);
  std::printf("%-36s %9s %11s %9s %7s %8s %7s %7s %8s %10s %9s %9s\n", "frame", "WxH", "cycles",
              "cyc/WH", "stalls", "fifo_max", "kept", "found", "lvl_max", "stored_max",
              "drop@4096", "same@4096");
  kpa::rtl::RtlDetect dut;
  for (const Frame& f : frames) {
    if (f.grey.empty()) return 1;
    kpa::rtl::Config config;
    config.width = f.grey.cols;
    config.height = f.grey.rows;
    config.params = params;
    dut.Configure(config);
    const kpa::rtl::FrameRun run =
        dut.Stream(kpa::rtl::FrameBeats(f.grey), 1, kpa::rtl::Traffic{1, 1.0, 1.0}).front();
    if (!run.done || run.err != 0) {
      std::fprintf(stderr, "%s: the frame did not complete cleanly (err 0x%x)\n", f.name.c_str(),
                   run.err);
      return 1;
    }
    uint32_t found = 0, lvl_max = 0, stored_max = 0;
    for (uint32_t c : run.cand_count) {
      found += c;
      lvl_max = std::max(lvl_max, c);
    }
    for (uint32_t c : run.cand_stored) stored_max = std::max(stored_max, c);
    config.capacity = kSynthCandDepth;
    dut.Configure(config);
    const kpa::rtl::FrameRun shallow =
        dut.Stream(kpa::rtl::FrameBeats(f.grey), 1, kpa::rtl::Traffic{1, 1.0, 1.0}).front();
    if (!shallow.done || shallow.err != 0) {
      std::fprintf(stderr, "%s at capacity %d: the frame did not complete cleanly (err 0x%x)\n",
                   f.name.c_str(), kSynthCandDepth, shallow.err);
      return 1;
    }
    const bool same = SameRecords(shallow.records, run.records);
    const double pixels = double(f.grey.cols) * f.grey.rows;
    char size[32];
    std::snprintf(size, sizeof size, "%dx%d", f.grey.cols, f.grey.rows);
    std::printf("%-36s %9s %11llu %9.4f %7llu %8d %7zu %7u %8u %10u %9u %9s%s\n",
                f.name.c_str(), size, (unsigned long long)run.cycles, double(run.cycles) / pixels,
                (unsigned long long)run.input_stalls, run.out_fifo_max, run.records.size(), found,
                lvl_max, stored_max, shallow.cand_dropped, same ? "yes" : "no",
                run.overflow ? " (candidate memory overflow)" : "");
  }
  // The same 640x480 frame with the sink taking a record on half of the cycles: the output
  // FIFO fills, the input is still never stalled inside the frame.
  {
    const Frame& f = frames.front();
    kpa::rtl::Config config;
    config.width = f.grey.cols;
    config.height = f.grey.rows;
    config.params = params;
    dut.Configure(config);
    const kpa::rtl::FrameRun run =
        dut.Stream(kpa::rtl::FrameBeats(f.grey), 1, kpa::rtl::Traffic{1, 1.0, 0.5}).front();
    std::printf("%-36s %9s %11llu %9.4f %7llu %8d %7zu\n", (f.name + ", sink ready 50%").c_str(),
                "640x480", (unsigned long long)run.cycles, double(run.cycles) / (640.0 * 480.0),
                (unsigned long long)run.input_stalls, run.out_fifo_max, run.records.size());
  }
  return 0;
}
