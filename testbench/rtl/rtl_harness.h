// Verilator harness of the RTL detection front end (rtl/kpa_detect.sv): programs its run-time
// ports the way the driver programs the registers (kpa::LevelExtent, kpa::SplitFeatures),
// streams frames in through AXI4-Stream with seeded random tvalid gaps and tready
// back-pressure, and collects everything the block shows: the output records, the level
// pixel streams and the candidate streams, the status, cycle and stall counts.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "golden/constants.h"

class Vkpa_detect;
class VerilatedContext;
class VerilatedVcdC;

namespace kpa::rtl {

// One beat of the video input.
struct Beat {
  uint8_t data = 0;
  bool user = false;  // start of frame
  bool last = false;  // end of line
};

// The beats of a well-formed frame.
std::vector<Beat> FrameBeats(const cv::Mat& grey);

// Stream timing of one run.
struct Traffic {
  uint64_t seed = 1;
  double valid_prob = 1.0;  // chance that the source offers a new beat in a cycle
  double ready_prob = 1.0;  // chance that the sink takes an output record in a cycle
};

// One kept candidate as the block emits it.
struct OutRecord {
  int level = 0, x = 0, y = 0, score = 0;
  bool last = false;
};

struct Candidate {
  int x = 0, y = 0, score = 0;
};

// What one frame produced.
struct FrameRun {
  std::vector<OutRecord> records;
  int bad_records = 0;  // records with bits set above the score (must be 0)
  std::vector<std::vector<uint8_t>> level_pixels;  // per level, in stream order
  std::vector<std::vector<Candidate>> candidates;  // per level, in stream order
  uint64_t cycles = 0;        // from the start-of-frame beat's handshake to done, inclusive
  uint64_t input_stalls = 0;  // cycles inside the frame where a beat was offered, not taken
  uint32_t err = 0;           // sticky error bits after the frame
  uint32_t kept_count = 0;
  uint32_t overflow = 0;  // per-level bits
  uint32_t cand_dropped = 0;
  uint32_t drop_count = 0;
  std::vector<uint32_t> cand_count;   // per level: candidates but the dropped ones
  std::vector<uint32_t> cand_stored;  // per level: of them in the candidate memory
  std::vector<int> cutoff;  // per level, 256 = keep none
  int out_fifo_max = 0;
  std::vector<int> share_max;  // per level: the largest use of its share FIFO (secondaries)
  bool done = false;  // done_o was seen
};

// Run-time configuration of the block.
struct Config {
  int width = 0, height = 0;
  Params params;
  int capacity = -1;  // candidate memory entries per level; -1: all of CandDepth
  // Level sizes from level 1 on, when not ORB's pyramid of the frame (empty: the pyramid).
  std::vector<int> level_width, level_height;
};

// The program's command line, handed to every model's VerilatedContext (plusargs such as
// +trace and +verilator+...); call it from main() before the first RtlDetect.
void SetCommandArgs(int argc, char** argv);

class RtlDetect {
 public:
  // trace_path: write a VCD there when non-empty (the tests pass it on +trace).
  explicit RtlDetect(const std::string& trace_path = {});
  ~RtlDetect();
  RtlDetect(const RtlDetect&) = delete;
  RtlDetect& operator=(const RtlDetect&) = delete;

  // Drives the run-time ports (sizes, levels, threshold, features, capacity) and lets the
  // pyramid taps settle.
  void Configure(const Config& config);

  // Streams `beats` (possibly several frames, possibly malformed) and runs until `frames`
  // done pulses were seen, or until the block has been idle for 1000 cycles with every beat
  // taken; returns one FrameRun per done pulse, plus the unfinished one when fewer than
  // `frames` completed (done = false). After the i-th done pulse the ports are set to
  // next_configs[i] at once, while the next frame's beats are already offered.
  std::vector<FrameRun> Stream(const std::vector<Beat>& beats, int frames, const Traffic& traffic,
                               const std::vector<Config>& next_configs = {},
                               uint64_t max_cycles = 200000000);

  // Convenience: one well-formed frame.
  FrameRun RunFrame(const cv::Mat& grey, const Traffic& traffic);

  void ClearErrors();
  // The design's assertions on or off (on by default): off only for a run that breaks an
  // assumption on purpose, to see what the hardware does then.
  void SetAssertions(bool on);
  uint64_t total_cycles() const { return cycles_; }
  const Config& config() const { return config_; }

  static int CandDepth();

 private:
  void Tick();
  void SetPorts(const Config& config);

  std::unique_ptr<VerilatedContext> context_;
  std::unique_ptr<Vkpa_detect> top_;
  std::unique_ptr<VerilatedVcdC> trace_;
  Config config_;
  uint64_t cycles_ = 0;
};

}  // namespace kpa::rtl
