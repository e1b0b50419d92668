// Co-simulation of the describe engine rtl/kpa_describe.sv (Verilator model) against
// hls::DescribeKeypoint + PackRecord (the whole 48-byte record, level and score copied) and,
// for the golden model's keypoints, against golden::Run (moments, bin, descriptor). A small
// memory model answers the read port with seeded random request acceptance, latency and data
// gaps and holds the level images at unaligned addresses (the engine blurs each keypoint's
// window itself, so the golden comparison also checks its blur); the record sink takes
// records with a seeded random ready. Every test names the first mismatch with the keypoint
// and the field.
// `+trace` on the command line writes rtl_describe_<test>.vcd in the working directory.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <iostream>
#include <memory>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <verilated.h>
#include <verilated_vcd_c.h>
#include <opencv2/core.hpp>

#include "Vkpa_describe.h"
#include "golden/golden.h"
#include "hls/kpa_describe.h"
#include "hls/kpa_types.h"
#include "testbench/common/testutil.h"

namespace kpa::rtl {
namespace {

bool g_trace = false;
int g_argc = 0;
char** g_argv = nullptr;

using Words = std::array<uint64_t, hls::kRecordWords>;

// One keypoint to describe, with the images of its level.
struct Job {
  int x = 0, y = 0, level = 0, score = 0;
  int bins = 64;
  int image = 0;  // index into Memory's images
};

// A level image at its byte address.
struct LevelImages {
  cv::Mat image;
  uint64_t image_addr = 0;
};

// Read-port timing of one run.
struct Traffic {
  uint64_t seed = 1;
  double req_ready_prob = 1.0;  // chance that a request is accepted in a cycle
  int min_latency = 0;          // cycles from a request's acceptance to its first word
  int max_latency = 0;
  double data_prob = 1.0;       // chance that the next word is offered in a cycle
  double rec_ready_prob = 1.0;  // chance that the sink takes the record in a cycle
  double job_prob = 1.0;        // chance that the next job is offered in a cycle
};

struct RunResult {
  std::vector<Words> records;
  uint64_t cycles = 0;  // from the first job offered to the last record taken
  uint64_t words = 0;   // words read
  uint64_t requests = 0;
  int bad_requests = 0;  // unaligned, beats outside 1..8, or outside every image
  std::string first_bad_request;
  int extra_records = 0;  // records after the last job's (must be 0)
  bool finished = false;  // all records arrived before the time limit
};

class DescribeModel {
 public:
  explicit DescribeModel(const std::string& trace_path)
      : context_(std::make_unique<VerilatedContext>()) {
    if (g_argc > 0) context_->commandArgs(g_argc, g_argv);
    if (!trace_path.empty()) context_->traceEverOn(true);
    top_ = std::make_unique<Vkpa_describe>(context_.get(), "kpa_describe");
    if (!trace_path.empty()) {
      trace_ = std::make_unique<VerilatedVcdC>();
      top_->trace(trace_.get(), 99);
      trace_->open(trace_path.c_str());
    }
    top_->job_valid_i = 0;
    top_->rd_req_ready_i = 0;
    top_->rd_data_valid_i = 0;
    top_->rec_ready_i = 0;
    top_->rst_ni = 0;
    for (int i = 0; i < 4; ++i) Step();
    top_->rst_ni = 1;
    Step();
  }

  ~DescribeModel() {
    top_->final();
    if (trace_) trace_->close();
  }

  bool failed() const { return context_->gotFinish(); }

  RunResult Run(const std::vector<Job>& jobs, const std::vector<LevelImages>& images,
                const Traffic& traffic) {
    std::mt19937_64 rng(traffic.seed);
    std::bernoulli_distribution req_ready(traffic.req_ready_prob), data(traffic.data_prob),
        rec_ready(traffic.rec_ready_prob), offer_job(traffic.job_prob);
    std::uniform_int_distribution<int> latency(traffic.min_latency, traffic.max_latency);
    struct Pending {
      uint64_t addr = 0;
      int beats = 0;
      uint64_t due = 0;  // first cycle its first word may be offered
    };
    std::deque<Pending> pending;
    int beat = 0;  // next beat of pending.front()
    RunResult result;
    size_t next_job = 0;
    const uint64_t start = cycle_;
    const uint64_t limit = start + 20000 + 4000 * uint64_t(jobs.size());
    uint64_t done_at = 0;
    while (cycle_ < limit && !context_->gotFinish()) {
      // Inputs for this cycle. A valid stays up, with its data, until taken.
      if (!top_->job_valid_i && next_job < jobs.size() && offer_job(rng)) {
        const Job& j = jobs[next_job];
        const LevelImages& l = images[size_t(j.image)];
        top_->job_valid_i = 1;
        top_->job_x_i = uint16_t(j.x);
        top_->job_y_i = uint16_t(j.y);
        top_->job_level_i = uint8_t(j.level);
        top_->job_score_i = uint8_t(j.score);
        top_->job_bins64_i = j.bins == 64;
        top_->job_stride_i = uint16_t(l.image.cols);
        top_->job_image_addr_i = l.image_addr;
      }
      top_->rd_req_ready_i = req_ready(rng);
      if (!top_->rd_data_valid_i && !pending.empty() && pending.front().due <= cycle_ &&
          data(rng)) {
        top_->rd_data_valid_i = 1;
        top_->rd_data_i = ReadWord(images, pending.front().addr + 8 * uint64_t(beat));
      }
      top_->rec_ready_i = rec_ready(rng);
      top_->clk_i = 0;
      top_->eval();
      if (trace_) trace_->dump(2 * cycle_);

      // Handshakes of this cycle, seen before the clock edge; inputs change after it.
      const bool job_fire = top_->job_valid_i && top_->job_ready_o;
      const bool data_fire = top_->rd_data_valid_i && top_->rd_data_ready_o;
      if (top_->rd_req_valid_o && top_->rd_req_ready_i) {
        const uint64_t addr = top_->rd_req_addr_o;
        const int beats = int(top_->rd_req_beats_o);
        CheckRequest(images, addr, beats, &result);
        pending.push_back(Pending{addr, beats, cycle_ + 1 + uint64_t(latency(rng))});
        ++result.requests;
      }
      if (top_->rec_valid_o && top_->rec_ready_i) {
        Words w;
        for (int i = 0; i < hls::kRecordWords; ++i)
          w[size_t(i)] = uint64_t(top_->rec_data_o[size_t(2 * i)]) |
                         (uint64_t(top_->rec_data_o[size_t(2 * i + 1)]) << 32);
        if (result.records.size() < jobs.size()) {
          result.records.push_back(w);
          if (result.records.size() == jobs.size()) {
            result.cycles = cycle_ + 1 - start;
            done_at = cycle_;
          }
        } else {
          ++result.extra_records;
        }
      }
      top_->clk_i = 1;
      top_->eval();
      if (trace_) trace_->dump(2 * cycle_ + 1);
      ++cycle_;
      if (job_fire) {
        top_->job_valid_i = 0;
        ++next_job;
      }
      if (data_fire) {
        top_->rd_data_valid_i = 0;
        ++result.words;
        if (++beat == pending.front().beats) {
          pending.pop_front();
          beat = 0;
        }
      }
      // After the last record, watch for 1,000 more cycles that nothing else comes out.
      if (done_at != 0 && cycle_ > done_at + 1000) {
        result.finished = true;
        break;
      }
    }
    if (jobs.empty()) result.finished = true;
    return result;
  }

 private:
  void Step() {
    top_->clk_i = 0;
    top_->eval();
    if (trace_) trace_->dump(2 * cycle_);
    top_->clk_i = 1;
    top_->eval();
    if (trace_) trace_->dump(2 * cycle_ + 1);
    ++cycle_;
  }

  // The byte at `addr`: from whichever image holds it, else a fixed junk pattern.
  static uint8_t ReadByte(const std::vector<LevelImages>& images, uint64_t addr) {
    for (const LevelImages& l : images) {
      const uint64_t size = l.image.total();
      if (addr >= l.image_addr && addr - l.image_addr < size)
        return l.image.data[addr - l.image_addr];
    }
    return uint8_t((addr * 0x9e3779b97f4a7c15ull) >> 56);
  }

  static uint64_t ReadWord(const std::vector<LevelImages>& images, uint64_t addr) {
    uint64_t w = 0;
    for (int i = 0; i < 8; ++i) w |= uint64_t(ReadByte(images, addr + uint64_t(i))) << (8 * i);
    return w;
  }

  // A request must be aligned, 1..8 beats, and every word must overlap one image.
  static void CheckRequest(const std::vector<LevelImages>& images, uint64_t addr, int beats,
                           RunResult* result) {
    bool ok = (addr % 8 == 0) && beats >= 1 && beats <= 8;
    for (int k = 0; ok && k < beats; ++k) {
      const uint64_t a = addr + 8 * uint64_t(k);
      bool inside = false;
      for (const LevelImages& l : images) {
        const uint64_t size = l.image.total();
        inside = inside || (a + 8 > l.image_addr && a < l.image_addr + size);
      }
      ok = inside;
    }
    if (!ok) {
      if (result->bad_requests == 0) {
        std::ostringstream s;
        s << "request 0x" << std::hex << addr << std::dec << " x " << beats << " words";
        result->first_bad_request = s.str();
      }
      ++result->bad_requests;
    }
  }

  std::unique_ptr<VerilatedContext> context_;
  std::unique_ptr<Vkpa_describe> top_;
  std::unique_ptr<VerilatedVcdC> trace_;
  uint64_t cycle_ = 0;
};

std::string TracePath() {
  if (!g_trace) return {};
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string("rtl_describe_") + info->name();
  std::replace(name.begin(), name.end(), '/', '_');
  return name + ".vcd";
}

// The record hls::DescribeKeypoint + PackRecord writes for a job.
Words HlsRecord(const Job& j, const std::vector<LevelImages>& images) {
  const LevelImages& l = images[size_t(j.image)];
  hls::Record rec;
  hls::DescribeKeypoint(l.image.data, l.image.cols, j.x, j.y, j.bins, &rec);
  rec.level = j.level;
  rec.score = j.score;
  Words w;
  hls::PackRecord(rec, w.data());
  return w;
}

std::string Where(const Job& j, size_t i) {
  std::ostringstream s;
  s << "keypoint " << i << " (level " << j.level << ", x " << j.x << ", y " << j.y << ", " << j.bins
    << " bins)";
  return s.str();
}

// The first field in which two records differ, "" when equal.
std::string FirstFieldDiff(const Words& got, const Words& want) {
  const hls::Record g = hls::UnpackRecord(got.data()), w = hls::UnpackRecord(want.data());
  std::ostringstream s;
  auto field = [&](const char* name, int64_t a, int64_t b) {
    if (a != b && s.tellp() == 0) s << name << " " << a << ", expected " << b;
  };
  field("x", g.x, w.x);
  field("y", g.y, w.y);
  field("level", g.level, w.level);
  field("score", g.score, w.score);
  field("m10", g.m10, w.m10);
  field("m01", g.m01, w.m01);
  field("bin", g.bin, w.bin);
  for (int b = 0; b < kpa::kDescriptorBytes; ++b) {
    const std::string name = "descriptor byte " + std::to_string(b);
    field(name.c_str(), g.desc[b], w.desc[b]);
  }
  if (s.tellp() == 0 && got != want) s << "bits outside the fields (word 0 bits 63:56)";
  return s.str();
}

// Runs `jobs` and compares every record with the HLS record; "" when all agree.
std::string CheckRun(const RunResult& run, const std::vector<Job>& jobs,
                     const std::vector<LevelImages>& images) {
  std::ostringstream s;
  if (run.bad_requests != 0)
    s << run.bad_requests << " bad read requests, first " << run.first_bad_request << "; ";
  if (!run.finished)
    s << "not finished: " << run.records.size() << " of " << jobs.size() << " records; ";
  if (run.extra_records != 0) s << run.extra_records << " records more than jobs; ";
  for (size_t i = 0; i < run.records.size(); ++i) {
    const std::string diff = FirstFieldDiff(run.records[i], HlsRecord(jobs[i], images));
    if (!diff.empty()) {
      s << Where(jobs[i], i) << ": " << diff;
      break;
    }
  }
  return s.str();
}

// Level images of a golden run placed in memory at unaligned, 64-bit addresses.
std::vector<LevelImages> PlaceLevels(const std::vector<cv::Mat>& levels, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<LevelImages> out;
  uint64_t addr = 0x0000'7f12'3456'0000ull + rng() % 8;
  for (const cv::Mat& level : levels) {
    LevelImages l;
    l.image = level;
    l.image_addr = addr;
    addr += level.total() + 64 + rng() % 8;
    out.push_back(l);
  }
  return out;
}

std::vector<Job> GoldenJobs(const golden::Result& g) {
  std::vector<Job> jobs;
  for (const golden::Keypoint& k : g.kept)
    jobs.push_back(Job{k.x, k.y, k.level, k.score, g.params.bins, k.level});
  return jobs;
}

// The records against the golden model's keypoints and descriptors; "" when all agree.
std::string CheckGolden(const RunResult& run, const std::vector<Job>& jobs,
                        const golden::Result& g) {
  std::ostringstream s;
  for (size_t i = 0; i < run.records.size() && i < g.kept.size(); ++i) {
    const hls::Record r = hls::UnpackRecord(run.records[i].data());
    const golden::Keypoint& k = g.kept[i];
    auto field = [&](const char* name, int64_t a, int64_t b) {
      if (a != b && s.tellp() == 0)
        s << Where(jobs[i], i) << ": " << name << " " << a << ", golden " << b;
    };
    field("x", r.x, k.x);
    field("y", r.y, k.y);
    field("level", r.level, k.level);
    field("score", r.score, k.score);
    field("m10", r.m10, k.m10);
    field("m01", r.m01, k.m01);
    field("bin", r.bin, k.bin);
    for (int b = 0; b < kpa::kDescriptorBytes; ++b) {
      const std::string name = "descriptor byte " + std::to_string(b);
      field(name.c_str(), r.desc[b], g.descriptors.at<uint8_t>(int(i), b));
    }
    if (s.tellp() != 0) break;
  }
  return s.str();
}

// A 640x480 crop of a sample image.
cv::Mat SampleCrop() {
  const cv::Mat grey = testutil::SampleGrey("graf1.png");
  if (grey.cols < 640 || grey.rows < 480) return {};
  return grey(cv::Rect(80, 80, 640, 480)).clone();
}

Traffic RandomTraffic(uint64_t seed) {
  Traffic t;
  t.seed = seed;
  t.req_ready_prob = 0.6;
  t.min_latency = 0;
  t.max_latency = 40;
  t.data_prob = 0.7;
  t.rec_ready_prob = 0.5;
  t.job_prob = 0.5;
  return t;
}

// Every kept keypoint of a 640x480 sample crop, levels 1, 4 and 8, 64 and 32 bins, under ideal
// and random memory timing: record == HLS, fields == golden.
TEST(RtlDescribe, GoldenKeypointsOfASampleCrop) {
  const cv::Mat frame = SampleCrop();
  ASSERT_FALSE(frame.empty());
  struct Case {
    int levels, bins;
    uint64_t seed;
  };
  for (const Case& c : {Case{1, 64, 1}, Case{4, 64, 2}, Case{8, 32, 3}, Case{4, 32, 4}}) {
    Params p;
    p.levels = c.levels;
    p.bins = c.bins;
    p.features = 250;
    const golden::Result g = golden::Run(frame, p);
    ASSERT_GT(g.kept.size(), 100u);
    const std::vector<LevelImages> images = PlaceLevels(g.levels, c.seed);
    const std::vector<Job> jobs = GoldenJobs(g);
    for (const Traffic& t : {Traffic{}, RandomTraffic(c.seed * 10 + 1)}) {
      const std::string what = "levels " + std::to_string(c.levels) + ", bins " +
                               std::to_string(c.bins) + ", traffic seed " + std::to_string(t.seed) +
                               ": ";
      DescribeModel model(TracePath());
      const RunResult run = model.Run(jobs, images, t);
      ASSERT_FALSE(model.failed()) << what << "an assertion failed";
      EXPECT_EQ(CheckRun(run, jobs, images), "") << what;
      EXPECT_EQ(CheckGolden(run, jobs, g), "") << what;
    }
  }
}

// Keypoints at the extreme allowed positions (x = 31, w-32; y = 31, h-32, and between) of
// random images of several widths (odd strides), every image alignment, both bin counts; plus a uniform image (zero moments: bin 0).
TEST(RtlDescribe, ExtremePositionsAndAlignments) {
  std::vector<LevelImages> images;
  std::vector<Job> jobs;
  std::mt19937_64 rng(7);
  const std::vector<cv::Size> sizes = {{64, 64}, {101, 77}, {67, 90}, {203, 64}};
  int n = 0;
  for (const cv::Size& size : sizes) {
    for (int align = 0; align < 8; ++align) {
      LevelImages l;
      l.image = testutil::RandomNoise(size.width, size.height, 100 + uint64_t(n));
      l.image_addr = 0x1000'0000ull * uint64_t(n + 1) + uint64_t(align);
      const int w = size.width, h = size.height;
      for (int x : {31, w / 2, w - 32})
        for (int y : {31, h / 2, h - 32})
          jobs.push_back(Job{x, y, int(rng() % 8), int(rng() % 256), (n + x + y) % 2 ? 64 : 32,
                             int(images.size())});
      images.push_back(l);
      ++n;
    }
  }
  LevelImages uniform;
  uniform.image = cv::Mat(70, 70, CV_8U, cv::Scalar(90));
  uniform.image_addr = 0x9'0000'0000ull + 5;
  for (int bins : {64, 32}) jobs.push_back(Job{35, 33, 1, 9, bins, int(images.size())});
  images.push_back(uniform);

  for (const Traffic& t : {Traffic{}, RandomTraffic(21), RandomTraffic(22)}) {
    DescribeModel model(TracePath());
    const RunResult run = model.Run(jobs, images, t);
    ASSERT_FALSE(model.failed()) << "traffic seed " << t.seed << ": an assertion failed";
    EXPECT_EQ(CheckRun(run, jobs, images), "") << "traffic seed " << t.seed;
    // The uniform patch has zero moments and gets bin 0 (AngleBin's rule for a zero vector).
    for (size_t i = jobs.size() - 2; i < run.records.size(); ++i) {
      const hls::Record r = hls::UnpackRecord(run.records[i].data());
      EXPECT_EQ(r.m10, 0);
      EXPECT_EQ(r.m01, 0);
      EXPECT_EQ(r.bin, 0);
    }
  }
}

// A 70x70 image, zero but for a few pixels on row and column 15 of the keypoint (35, 35)
// that give its patch the moments (m10, m01) exactly (|m| <= 30,600): pixels (u, 0) add u * I
// to m10 only, (0, v) add v * I to m01 only.
cv::Mat ImageWithMoments(int m10, int m01) {
  cv::Mat img = cv::Mat::zeros(70, 70, CV_8U);
  auto place = [&](int target, bool horizontal) {
    const int sign = target < 0 ? -1 : 1;
    int rest = std::abs(target);
    for (int d = 15; d >= 1 && rest > 0; --d) {
      const int i = std::min(255, rest / d);
      rest -= i * d;
      if (horizontal)
        img.at<uint8_t>(35, 35 + sign * d) = uint8_t(i);
      else
        img.at<uint8_t>(35 + sign * d, 35) = uint8_t(i);
    }
  };
  place(m10, true);
  place(m01, false);
  return img;
}

// Moment vectors exactly on every bin boundary (cross_j = 0, where the rule's "> 0" and
// "<= 0" decide) and one step off it on either side, both bin counts: record == HLS, bin ==
// golden::BinOf.
TEST(RtlDescribe, MomentsOnTheBinBoundaries) {
  std::vector<LevelImages> images;
  std::vector<Job> jobs;
  std::vector<std::pair<int, int>> moments;
  for (int bins : {64, 32}) {
    const golden::BinTable& table = golden::BinBoundaries(bins);
    for (int j = 0; j < bins; ++j) {
      const int c = table.cos[j], s = table.sin[j];
      int g = std::gcd(std::abs(c), std::abs(s));
      int m10 = c / g, m01 = s / g;
      while (std::max(std::abs(m10), std::abs(m01)) > 30000) {
        // Not representable exactly: scale down (then it is just off the boundary).
        m10 /= 2;
        m01 /= 2;
      }
      for (int off : {0, -1, 1}) {
        LevelImages l;
        l.image = ImageWithMoments(m10 + off, m01);
        l.image_addr = 0x2'0000'0000ull + 0x10000ull * images.size() + images.size() % 8;
        jobs.push_back(Job{35, 35, 0, 1, bins, int(images.size())});
        moments.push_back({m10 + off, m01});
        images.push_back(l);
      }
    }
  }
  int on_boundary = 0;
  for (size_t i = 0; i < jobs.size(); ++i) {
    const golden::BinTable& table = golden::BinBoundaries(jobs[i].bins);
    for (int j = 0; j < jobs[i].bins; ++j)
      on_boundary +=
          int64_t(table.cos[j]) * moments[i].second == int64_t(table.sin[j]) * moments[i].first;
  }
  EXPECT_GE(on_boundary, 64) << "the test vectors must lie on boundaries";
  DescribeModel model(TracePath());
  const RunResult run = model.Run(jobs, images, RandomTraffic(41));
  ASSERT_FALSE(model.failed()) << "an assertion failed";
  EXPECT_EQ(CheckRun(run, jobs, images), "");
  for (size_t i = 0; i < run.records.size(); ++i) {
    const hls::Record r = hls::UnpackRecord(run.records[i].data());
    ASSERT_EQ(r.m10, moments[i].first) << Where(jobs[i], i);
    ASSERT_EQ(r.m01, moments[i].second) << Where(jobs[i], i);
    ASSERT_EQ(r.bin, golden::BinOf(r.m10, r.m01, jobs[i].bins)) << Where(jobs[i], i);
  }
}

// A slow record sink (ready on 10% of the cycles, or only in long bursts) loses and duplicates
// nothing: every record arrives once, in job order.
TEST(RtlDescribe, RecordBackPressureLosesNothing) {
  const cv::Mat frame = SampleCrop();
  ASSERT_FALSE(frame.empty());
  Params p;
  p.levels = 2;
  p.features = 120;
  const golden::Result g = golden::Run(frame, p);
  const std::vector<LevelImages> images = PlaceLevels(g.levels, 5);
  const std::vector<Job> jobs = GoldenJobs(g);
  for (uint64_t seed : {31, 32}) {
    Traffic t = RandomTraffic(seed);
    t.rec_ready_prob = 0.02;
    t.job_prob = 1.0;
    DescribeModel model(TracePath());
    const RunResult run = model.Run(jobs, images, t);
    ASSERT_FALSE(model.failed()) << "seed " << seed << ": an assertion failed";
    EXPECT_EQ(run.records.size(), jobs.size()) << "seed " << seed;
    EXPECT_EQ(CheckRun(run, jobs, images), "") << "seed " << seed;
    EXPECT_EQ(CheckGolden(run, jobs, g), "") << "seed " << seed;
  }
}

// Cycles a keypoint with a memory that accepts every request and answers one word a clock
// after a fixed latency L, and an always-ready sink (the figures of docs/rtl.md). The window
// blur takes one cycle a raw pixel (43 x 43 = 1,849) plus its pipeline (1,895 from start to
// done); with two banks the fetch of job j+2 and the BRIEF of job j run during the blur of
// job j+1, so for these latencies a keypoint takes the blur's cycles and a few of hand-over.
TEST(RtlDescribe, CyclesPerKeypoint) {
  const cv::Mat frame = SampleCrop();
  ASSERT_FALSE(frame.empty());
  Params p;
  p.levels = 4;
  p.features = 400;
  const golden::Result g = golden::Run(frame, p);
  const std::vector<LevelImages> images = PlaceLevels(g.levels, 9);
  const std::vector<Job> jobs = GoldenJobs(g);
  for (int latency : {0, 30, 100}) {
    Traffic t;
    t.min_latency = t.max_latency = latency;
    DescribeModel model(TracePath());
    const RunResult run = model.Run(jobs, images, t);
    ASSERT_FALSE(model.failed());
    ASSERT_EQ(CheckRun(run, jobs, images), "");
    EXPECT_EQ(run.requests, 43 * jobs.size());
    const double n = double(jobs.size());
    const double per_kp = double(run.cycles) / n, words_per_kp = double(run.words) / n;
    std::cout << "latency " << latency << ": " << jobs.size() << " keypoints, " << run.cycles
              << " cycles, " << per_kp << " cycles a keypoint, " << words_per_kp
              << " words a keypoint\n";
    EXPECT_GE(per_kp, 1849.0) << "latency " << latency << ": faster than a pixel a clock";
    EXPECT_LE(per_kp, 1900.0 + 3000.0 / n) << "latency " << latency;
  }
}

}  // namespace
}  // namespace kpa::rtl

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  kpa::rtl::g_argc = argc;
  kpa::rtl::g_argv = argv;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "+trace") kpa::rtl::g_trace = true;
  return RUN_ALL_TESTS();
}
