// The register-level driver: the one place where the register sequence of the kpa_accel top
// (docs/register-map.md, docs/driver.md) is written. Every register-level backend (mmio on a
// board or on a file-backed model, rtl on the Verilator model) is a Device over its Bus.
//
//   Device dev(bus);                       // checks ID and VERSION, reads MAX_FRAME/MAX_LEVELS
//   dev.Configure(w, h, params);           // checks, lays out buffers, writes config registers
//   dev.Submit(grey);                      // frame into device memory, ap_start
//   FrameStatus st = dev.Wait(timeout);    // ap_done (or TimeoutError), status registers
//   Detection d = dev.ReadResults(st);     // header and records from out_mem
//
// Frames after the first need only Submit + Wait + ReadResults while the size and parameters
// stay (the configuration registers keep their values); Configure again to change them.
//
// With BufferOptions::slots = 2 the plan has two sets of buffers and frames alternate between
// them; a second frame may be submitted before the first is waited for, so that the device
// detects it while it still describes the first (kpa_accel takes the next frame as soon as
// the last one's detection is over, when their buffers do not meet; docs/rtl.md):
//
//   dev.Submit(a); dev.Submit(b);          // b waits in Submit until the device has taken a
//   FrameStatus sa = dev.Wait(t);          // a's status (frames finish in order)
//   Detection da = dev.ReadResults(sa);    // from a's buffers: read before submitting a third
//   dev.Submit(c); ...
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

#include "golden/constants.h"
#include "sw/driver/backend.h"
#include "sw/driver/bus.h"

namespace kpa::driver {

// The device did not signal done in time.
class TimeoutError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What the device says about itself (ID, VERSION, MAX_FRAME, MAX_LEVELS).
struct DeviceInfo {
  uint32_t id = 0, version = 0;
  int max_width = 0, max_height = 0, max_levels = 0;
};

// How the driver lays out device memory. Zero capacities mean "room for everything": the
// candidate region of a level holds hls::CandidateBound(level 0), out_mem the sum of the
// bounds over the levels, so nothing can be dropped.
struct BufferOptions {
  uint32_t out_capacity = 0;      // output records; smaller values make the device drop (counted)
  uint32_t cand_capacity = 0;     // candidate records per level
  uint32_t guard_bytes = 0;       // unused bytes left after each buffer (for overrun checks)
  bool frame_from_memory = true;  // INPUT.FROM_MEMORY; false: the AXI4-Stream video input
  int slots = 1;  // 1 or 2 sets of buffers (frame, level, candidates, output), see above
};

// Device addresses and sizes of the buffers, as written to the registers. The buffers of slot
// s are those of slot 0 plus s * slot_stride.
struct BufferPlan {
  uint64_t frame = 0, level = 0, cand = 0, out = 0;
  uint32_t frame_bytes = 0, level_bytes = 0, cand_capacity = 0, out_capacity = 0;
  int slots = 1;
  uint64_t slot_stride = 0;
  uint64_t end = 0;  // first address after the last slot's last buffer (and its guard)
};

// The status registers of one finished frame.
struct FrameStatus {
  uint32_t flags = 0;  // STATUS (hls::kFlag*)
  uint32_t out_count = 0, out_dropped = 0, stream_errors = 0;
  uint64_t cycles = 0;
  uint32_t cand_count[kMaxLevels] = {}, cand_dropped[kMaxLevels] = {};
  uint32_t cutoff[kMaxLevels] = {}, kept[kMaxLevels] = {};
  int slot = 0;                  // the buffer set the frame used (BufferPlan)
  int64_t Dropped() const;       // out_dropped plus every level's cand_dropped
  std::string Describe() const;  // one line: flags in words and the counts
};

class Device {
 public:
  // Throws std::runtime_error when the registers do not identify a kpa_accel of this map's
  // major version.
  explicit Device(Bus& bus);

  const DeviceInfo& Info() const { return info_; }

  // Throws std::invalid_argument (one line: what is wrong and what is allowed) for a frame
  // larger than the device was synthesized for, bad parameters, or device memory too small.
  void Configure(int width, int height, const Params& params, const BufferOptions& options = {});
  const BufferPlan& Plan() const { return plan_; }

  // Writes the frame to device memory (when the frame comes from memory) and sets ap_start.
  // Throws std::invalid_argument when the frame is not the configured size or not 8-bit grey,
  // std::logic_error before Configure or while BufferOptions::slots frames are in flight.
  // With a frame in flight, it first waits (up to `timeout`, else TimeoutError) until the
  // device has taken that frame's start, as the next frame's buffer addresses go into the
  // same registers.
  void Submit(const cv::Mat& grey,
              std::chrono::milliseconds timeout = std::chrono::milliseconds(60000));
  // The same without writing a frame (the AXI4-Stream input): the slot's buffer addresses,
  // the header at its OUT_ADDR cleared, ap_start.
  void Start(std::chrono::milliseconds timeout = std::chrono::milliseconds(60000));
  int InFlight() const { return int(in_flight_.size()); }

  // Polls CTRL until the oldest frame in flight is done; throws TimeoutError when it is not
  // within `timeout` (the device is then still busy, and this Device refuses further frames:
  // the map has no soft reset, so only a reset of the device itself recovers it).
  FrameStatus Wait(std::chrono::milliseconds timeout);

  // The records the device wrote (FrameStatus::out_count of them), in canonical order, with
  // the dropped count and flags. Throws std::runtime_error when the device refused its
  // registers (BAD_REGS), saw a memory bus error (BUS_ERROR), wrote no header at OUT_ADDR
  // (Start clears it) or one that disagrees with the status registers, or a record is not a
  // keypoint of the configured levels.
  Detection ReadResults(const FrameStatus& status);

 private:
  Bus& bus_;
  DeviceInfo info_;
  bool configured_ = false;
  bool stuck_ = false;          // a Wait timed out
  std::deque<int> in_flight_;   // slots of the frames started and not yet waited for
  int next_slot_ = 0;
  std::deque<FrameStatus> done_;  // frames seen done (status read), not yet taken by Wait
  int regs_slot_ = 0;           // the slot whose buffer addresses the registers hold
  void WriteSlotAddresses(int slot);
  // std::logic_error naming `what` when every slot holds a frame in flight (or a Wait timed
  // out): Submit checks before it writes the frame into the slot's buffer, Start again.
  void CheckSlotFree(const char* what) const;
  uint32_t ReadCtrl();          // reads CTRL; at AP_DONE, the status of the frame into done_
  FrameStatus ReadStatus();     // the status registers (and ISR acknowledged)
  int width_ = 0, height_ = 0;
  Params params_;
  BufferOptions options_;
  BufferPlan plan_;
};

// Configure, Submit, Wait and ReadResults: the sequence every register-level backend runs for
// one frame (the whole configuration is written every frame; it is a few dozen writes).
Detection RunFrame(Device& device, const cv::Mat& grey, const Params& params,
                   std::chrono::milliseconds timeout);

}  // namespace kpa::driver
