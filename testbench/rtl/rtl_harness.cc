#include "testbench/rtl/rtl_harness.h"

#include <stdexcept>

#include "Vkpa_detect.h"
#include "testbench/rtl/wide_field.h"
#include "verilated.h"
#include "verilated_vcd_c.h"

namespace kpa::rtl {
namespace {

constexpr int kCoordBits = 11;
// Cycles from the handshake of the start-of-frame beat to frame_start_o (the input spill
// register and kpa_video_in's output register).
constexpr uint64_t kInputLatency = 2;

int BitsFor(int value) {
  int bits = 0;
  while ((1 << bits) <= value) ++bits;
  return bits;
}

int g_argc = 0;
char** g_argv = nullptr;

}  // namespace

void SetCommandArgs(int argc, char** argv) {
  g_argc = argc;
  g_argv = argv;
}

int RtlDetect::CandDepth() {
  return KPA_RTL_CAND_DEPTH;
}

std::vector<Beat> FrameBeats(const cv::Mat& grey) {
  std::vector<Beat> beats;
  beats.reserve(size_t(grey.rows) * grey.cols);
  for (int y = 0; y < grey.rows; ++y) {
    const uint8_t* row = grey.ptr<uint8_t>(y);
    for (int x = 0; x < grey.cols; ++x) {
      beats.push_back(Beat{row[x], x == 0 && y == 0, x == grey.cols - 1});
    }
  }
  return beats;
}

RtlDetect::RtlDetect(const std::string& trace_path)
    : context_(std::make_unique<VerilatedContext>()) {
  if (g_argc > 0) context_->commandArgs(g_argc, g_argv);
  if (!trace_path.empty()) context_->traceEverOn(true);
  top_ = std::make_unique<Vkpa_detect>(context_.get(), "kpa_detect");
  if (!trace_path.empty()) {
    trace_ = std::make_unique<VerilatedVcdC>();
    top_->trace(trace_.get(), 99);
    trace_->open(trace_path.c_str());
  }
  top_->s_axis_tvalid_i = 0;
  top_->m_axis_tready_i = 0;
  top_->err_clear_i = 0;
  top_->rst_ni = 0;
  for (int i = 0; i < 4; ++i) Tick();
  top_->rst_ni = 1;
  Tick();
}

RtlDetect::~RtlDetect() {
  top_->final();
  if (trace_) trace_->close();
}

void RtlDetect::Tick() {
  top_->clk_i = 0;
  top_->eval();
  if (trace_) trace_->dump(2 * cycles_);
  top_->clk_i = 1;
  top_->eval();
  if (trace_) trace_->dump(2 * cycles_ + 1);
  ++cycles_;
}

void RtlDetect::Configure(const Config& config) {
  SetPorts(config);
  // Let the pyramid taps settle for the new sizes (25 cycles).
  for (int i = 0; i < 32; ++i) Tick();
}

void RtlDetect::SetPorts(const Config& config) {
  const std::string error = config.params.Check();
  if (!error.empty()) throw std::invalid_argument(error);
  const std::string size_error = CheckFrameSize(config.width, config.height);
  if (!size_error.empty()) throw std::invalid_argument(size_error);
  if (config.capacity > CandDepth())
    throw std::invalid_argument("capacity must be at most CandDepth = " +
                                std::to_string(CandDepth()));
  config_ = config;
  const int levels = config.params.levels;
  int per_level[kMaxLevels];
  SplitFeatures(config.params.features, levels, per_level);
  top_->levels_i = levels;
  top_->threshold_i = config.params.threshold;
  for (int k = 0; k < kMaxLevels; ++k) {
    const bool on = k < levels;
    const bool given = k >= 1 && size_t(k - 1) < config.level_width.size();
    const int w = given ? config.level_width[k - 1] : LevelExtent(config.width, k);
    const int h = given ? config.level_height.at(k - 1) : LevelExtent(config.height, k);
    SetField(top_->level_width_i, kCoordBits * k, kCoordBits, on ? w : 0);
    SetField(top_->level_height_i, kCoordBits * k, kCoordBits, on ? h : 0);
    SetField(top_->features_i, 16 * k, 16, on ? per_level[k] : 0);
  }
  top_->capacity_i = config.capacity < 0 ? CandDepth() : config.capacity;
}

void RtlDetect::SetAssertions(bool on) {
  context_->assertOn(on);
}

void RtlDetect::ClearErrors() {
  top_->err_clear_i = 1;
  Tick();
  top_->err_clear_i = 0;
}

std::vector<FrameRun> RtlDetect::Stream(const std::vector<Beat>& beats, int frames,
                                        const Traffic& traffic,
                                        const std::vector<Config>& next_configs,
                                        uint64_t max_cycles) {
  const int stored_bits = BitsFor(CandDepth());
  std::mt19937_64 rng(traffic.seed);
  std::bernoulli_distribution offer(traffic.valid_prob);
  std::bernoulli_distribution take(traffic.ready_prob);
  uint64_t frame_beats = uint64_t(config_.width) * config_.height;

  std::vector<FrameRun> runs;
  auto fresh_run = [] {
    FrameRun run;
    run.level_pixels.resize(kMaxLevels);
    run.candidates.resize(kMaxLevels);
    return run;
  };
  FrameRun run = fresh_run();
  size_t next = 0;
  bool offering = false;
  bool frame_open = false;
  uint64_t frame_start = 0, frame_accepted = 0;
  bool finalize = false;
  uint64_t idle_run = 0;

  for (uint64_t cycle = 0; cycle < max_cycles; ++cycle) {
    if (!offering && next < beats.size() && offer(rng)) offering = true;
    const Beat beat = offering ? beats[next] : Beat{};
    top_->s_axis_tvalid_i = offering;
    top_->s_axis_tdata_i = beat.data;
    top_->s_axis_tuser_i = beat.user;
    top_->s_axis_tlast_i = beat.last;
    const bool ready = take(rng);
    top_->m_axis_tready_i = ready;
    top_->clk_i = 0;
    top_->eval();
    if (trace_) trace_->dump(2 * cycles_);

    // Status of the frame completed last cycle (kept_count_o updates in the done cycle).
    if (finalize) {
      run.err = top_->err_o;
      run.kept_count = top_->kept_count_o;
      run.overflow = top_->overflow_o;
      run.cand_dropped = top_->cand_dropped_o;
      run.drop_count = top_->drop_count_o;
      run.out_fifo_max = top_->out_fifo_max_o;
      run.share_max.clear();
      for (int k = 0; k < kMaxLevels; ++k)
        run.share_max.push_back(int(GetField(top_->share_max_o, 5 * k, 5)));
      run.cand_count.clear();
      run.cutoff.clear();
      for (int k = 0; k < kMaxLevels; ++k)
        run.cutoff.push_back(int(GetField(top_->cutoff_o, 9 * k, 9)));
      for (int k = 0; k < kMaxLevels; ++k)
        run.cand_count.push_back(uint32_t(GetField(top_->cand_count_o, 32 * k, 32)));
      run.cand_stored.clear();
      for (int k = 0; k < kMaxLevels; ++k)
        run.cand_stored.push_back(
            uint32_t(GetField(top_->cand_stored_o, stored_bits * k, stored_bits)));
      runs.push_back(std::move(run));
      run = fresh_run();
      finalize = false;
      if (int(runs.size()) >= frames) break;
      if (runs.size() <= next_configs.size()) SetPorts(next_configs[runs.size() - 1]);
      frame_beats = uint64_t(config_.width) * config_.height;
    }

    const bool in_fire = offering && top_->s_axis_tready_o;
    if (offering && !top_->s_axis_tready_o && frame_open && frame_accepted < frame_beats)
      ++run.input_stalls;
    if (in_fire) {
      if (beat.user) {
        frame_open = true;
        frame_accepted = 0;
      }
      ++frame_accepted;
    }
    if (top_->frame_start_o) {
      // The frame starts inside the block; what an aborted frame left is not part of it.
      // Cycles count from the start-of-frame beat's handshake, kInputLatency cycles earlier.
      run = fresh_run();
      frame_start = cycle - kInputLatency;
    }
    if (top_->m_axis_tvalid_o && ready) {
      const uint64_t d = top_->m_axis_tdata_o;
      if (GetField(d, 48, 16) != 0) ++run.bad_records;
      run.records.push_back(OutRecord{int(GetField(d, 32, 8)), int(GetField(d, 0, 16)),
                                      int(GetField(d, 16, 16)), int(GetField(d, 40, 8)),
                                      bool(top_->m_axis_tlast_o)});
    }
    for (int k = 0; k < kMaxLevels; ++k) {
      if ((top_->lvl_valid_o >> k) & 1u)
        run.level_pixels[k].push_back(uint8_t(GetField(top_->lvl_pix_o, 8 * k, 8)));
      if ((top_->cand_valid_o >> k) & 1u) {
        const uint64_t c = GetField(top_->cand_data_o, 30 * k, 30);
        run.candidates[k].push_back(
            Candidate{int(GetField(c, 0, 11)), int(GetField(c, 11, 11)), int(GetField(c, 22, 8))});
      }
    }
    if (top_->done_o) {
      run.done = true;
      run.cycles = cycle - frame_start + 1;
      frame_open = false;
      finalize = true;
    }

    top_->clk_i = 1;
    top_->eval();
    if (trace_) trace_->dump(2 * cycles_ + 1);
    ++cycles_;
    if (in_fire) {
      offering = false;
      ++next;
    }
    if (context_->gotFinish()) break;

    // Nothing left to send and nothing happening: stop.
    idle_run = (next == beats.size() && !offering && top_->idle_o && !finalize) ? idle_run + 1 : 0;
    if (idle_run > 1000) break;
  }
  if (int(runs.size()) < frames) {
    run.err = top_->err_o;
    run.drop_count = top_->drop_count_o;
    runs.push_back(std::move(run));
  }
  return runs;
}

FrameRun RtlDetect::RunFrame(const cv::Mat& grey, const Traffic& traffic) {
  Config config = config_;
  if (config.width != grey.cols || config.height != grey.rows) {
    config.width = grey.cols;
    config.height = grey.rows;
    Configure(config);
  }
  return Stream(FrameBeats(grey), 1, traffic).front();
}

}  // namespace kpa::rtl
