// RTL throughput in cycles: the Verilator model of rtl/kpa_detect.sv on 640x480 sample images
// and on 1920x1080 frames made from sample images, with the input never stalled by the source
// and the output always taken. Prints cycles per frame, cycles / (W*H), the cycles the design
// stalled the input inside the frame, the largest output FIFO occupancy and the records.
// Cycle counts are exact and deterministic (no timing of the host). Run: rtl_detect_bench
// [--features N] [--threshold T] [--levels L].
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
  std::printf("%-36s %9s %11s %9s %7s %8s %7s\n", "frame", "WxH", "cycles", "cyc/WH", "stalls",
              "fifo_max", "kept");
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
    const double pixels = double(f.grey.cols) * f.grey.rows;
    char size[32];
    std::snprintf(size, sizeof size, "%dx%d", f.grey.cols, f.grey.rows);
    std::printf("%-36s %9s %11llu %9.4f %7llu %8d %7zu%s\n", f.name.c_str(), size,
                (unsigned long long)run.cycles, double(run.cycles) / pixels,
                (unsigned long long)run.input_stalls, run.out_fifo_max, run.records.size(),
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
