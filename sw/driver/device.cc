#include "sw/driver/device.h"

#include <algorithm>
#include <cstdio>
#include <thread>
#include <vector>

#include "generated/kpa_regmap.h"
#include "hls/kpa_top.h"
#include "hls/kpa_types.h"
#include "sw/driver/records.h"

namespace kpa::driver {
namespace {

std::string Hex(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%llx", static_cast<unsigned long long>(v));
  return buf;
}

constexpr uint64_t kAlign = 64;  // buffer alignment: one AXI burst line, and u64 records
uint64_t AlignUp(uint64_t v) {
  return (v + kAlign - 1) / kAlign * kAlign;
}

void Write64(Bus& bus, uint32_t lo, uint32_t hi, uint64_t v) {
  bus.Write32(lo, uint32_t(v));
  bus.Write32(hi, uint32_t(v >> 32));
}

}  // namespace

int64_t FrameStatus::Dropped() const {
  int64_t d = out_dropped;
  for (int k = 0; k < kMaxLevels; ++k) d += cand_dropped[k];
  return d;
}

std::string FrameStatus::Describe() const {
  std::string words;
  auto add = [&](uint32_t bit, const char* name) {
    if (flags & bit) words += (words.empty() ? "" : ", ") + std::string(name);
  };
  add(hls::kFlagOutOverflow, "output buffer full");
  add(hls::kFlagCandOverflow, "candidate buffer full");
  add(hls::kFlagBadStream, "malformed input stream");
  add(hls::kFlagBadRegs, "registers refused");
  add(regmap::kStatusBusError, "memory bus error");
  int64_t cand_dropped = Dropped() - out_dropped;
  return "status " + Hex(flags) + (words.empty() ? "" : " (" + words + ")") + ", " +
         std::to_string(out_count) + " keypoints written, " + std::to_string(out_dropped) +
         " dropped for want of output room, " + std::to_string(cand_dropped) +
         " candidates dropped, " + std::to_string(stream_errors) + " stream errors";
}

Device::Device(Bus& bus) : bus_(bus) {
  info_.id = bus_.Read32(regmap::kId);
  info_.version = bus_.Read32(regmap::kVersion);
  if (info_.id != regmap::kAccelId)
    throw std::runtime_error("no kpa_accel at this register window: ID reads " + Hex(info_.id) +
                             ", expected " + Hex(regmap::kAccelId));
  if ((info_.version >> 16) != regmap::kMapVersionMajor)
    throw std::runtime_error("kpa_accel register map version " + Hex(info_.version) +
                             " is not major version " + std::to_string(regmap::kMapVersionMajor) +
                             " that this driver speaks");
  const uint32_t max_frame = bus_.Read32(regmap::kMaxFrame);
  info_.max_width = int(max_frame & regmap::kMaxFrameWidth);
  info_.max_height = int((max_frame & regmap::kMaxFrameHeight) >> regmap::kMaxFrameHeightShift);
  info_.max_levels = int(bus_.Read32(regmap::kMaxLevels));
  if (info_.max_levels < 1 || info_.max_levels > kMaxLevels || info_.max_width < kMinWidth ||
      info_.max_height < kMinHeight)
    throw std::runtime_error("kpa_accel reports MAX_LEVELS " + std::to_string(info_.max_levels) +
                             " and MAX_FRAME " + std::to_string(info_.max_width) + "x" +
                             std::to_string(info_.max_height) + "; the map allows 1.." +
                             std::to_string(kMaxLevels) + " levels and at least " +
                             std::to_string(kMinWidth) + "x" + std::to_string(kMinHeight));
}

void Device::Configure(int width, int height, const Params& params, const BufferOptions& options) {
  if (stuck_ || !in_flight_.empty())
    throw std::logic_error("Configure while a frame is in progress");
  if (options.slots != 1 && options.slots != 2)
    throw std::invalid_argument("buffer slots must be 1 or 2, got " +
                                std::to_string(options.slots));
  if (const std::string e = params.Check(); !e.empty()) throw std::invalid_argument(e);
  if (width < kMinWidth || height < kMinHeight || width > info_.max_width ||
      height > info_.max_height)
    throw std::invalid_argument(
        "frame must be " + std::to_string(kMinWidth) + "x" + std::to_string(kMinHeight) + " to " +
        std::to_string(info_.max_width) + "x" + std::to_string(info_.max_height) +
        " (the device's synthesized maximum), got " + std::to_string(width) + "x" +
        std::to_string(height));
  if (params.levels > info_.max_levels)
    throw std::invalid_argument("levels must be 1.." + std::to_string(info_.max_levels) +
                                " on this device, got " + std::to_string(params.levels));

  const hls::Regs r = hls::MakeRegs(width, height, params);
  BufferPlan p;
  p.frame_bytes = uint32_t(width) * uint32_t(height);
  p.level_bytes = hls::LevelImagesBytes(r);
  uint64_t all_kept = 0;
  for (int k = 0; k < params.levels; ++k)
    all_kept += hls::CandidateBound(r.level_width[k], r.level_height[k]);
  p.cand_capacity = options.cand_capacity != 0
                        ? options.cand_capacity
                        : std::max<uint32_t>(1, hls::CandidateBound(width, height));
  p.out_capacity =
      options.out_capacity != 0 ? options.out_capacity : uint32_t(std::max<uint64_t>(1, all_kept));
  uint64_t at = AlignUp(bus_.MemoryBase());
  auto take = [&](uint64_t bytes) {
    const uint64_t a = at;
    at = AlignUp(at + bytes + options.guard_bytes);
    return a;
  };
  p.frame = take(p.frame_bytes);
  p.level = take(p.level_bytes);
  p.cand = take(uint64_t(p.cand_capacity) * 4 * params.levels);
  p.out = take(hls::OutMemWords(p.out_capacity) * 8);
  p.slots = options.slots;
  p.slot_stride = at - p.frame;
  at += p.slot_stride * uint64_t(p.slots - 1);
  p.end = at;
  if (p.end > bus_.MemoryBase() + bus_.MemoryBytes())
    throw std::invalid_argument("device memory too small for a " + std::to_string(width) + "x" +
                                std::to_string(height) + " frame: needs " +
                                std::to_string(p.end - bus_.MemoryBase()) + " bytes, has " +
                                std::to_string(bus_.MemoryBytes()));

  // The configuration registers, in map order. The device takes them at the accepted start.
  bus_.Write32(regmap::kWidth, r.width);
  bus_.Write32(regmap::kHeight, r.height);
  bus_.Write32(regmap::kLevels, r.levels);
  bus_.Write32(regmap::kThreshold, r.threshold);
  bus_.Write32(regmap::kFeatures, uint32_t(params.features));
  bus_.Write32(regmap::kBins, r.bins);
  bus_.Write32(regmap::kInput, options.frame_from_memory ? regmap::kInputFromMemory : 0);
  for (int k = 0; k < kMaxLevels; ++k) {
    // Unused levels are written 0 so that no value of an earlier configuration lingers.
    bus_.Write32(regmap::LevelWidth(k), r.level_width[k]);
    bus_.Write32(regmap::LevelHeight(k), r.level_height[k]);
    bus_.Write32(regmap::LevelFeatures(k), r.level_features[k]);
  }
  plan_ = p;
  WriteSlotAddresses(0);
  next_slot_ = 0;
  bus_.Write32(regmap::kLevelBytes, p.level_bytes);
  bus_.Write32(regmap::kCandCapacity, p.cand_capacity);
  bus_.Write32(regmap::kOutCapacity, p.out_capacity);
  // Polled operation: no interrupt, and no auto-restart.
  bus_.Write32(regmap::kGie, 0);
  bus_.Write32(regmap::kIer, 0);

  width_ = width;
  height_ = height;
  params_ = params;
  options_ = options;
  configured_ = true;
}

void Device::WriteSlotAddresses(int slot) {
  const uint64_t d = plan_.slot_stride * uint64_t(slot);
  Write64(bus_, regmap::kFrameAddrLo, regmap::kFrameAddrHi, plan_.frame + d);
  Write64(bus_, regmap::kLevelAddrLo, regmap::kLevelAddrHi, plan_.level + d);
  Write64(bus_, regmap::kCandAddrLo, regmap::kCandAddrHi, plan_.cand + d);
  Write64(bus_, regmap::kOutAddrLo, regmap::kOutAddrHi, plan_.out + d);
  regs_slot_ = slot;
}

void Device::CheckSlotFree(const char* what) const {
  if (stuck_ || int(in_flight_.size()) == plan_.slots)
    throw std::logic_error(std::string(what) + " while " + std::to_string(in_flight_.size()) +
                           " frame(s) are in progress (the plan has " +
                           std::to_string(plan_.slots) + " buffer slot(s)): Wait first");
}

uint32_t Device::ReadCtrl() {
  const uint32_t ctrl = bus_.Read32(regmap::kCtrl);  // the read clears ap_done
  const size_t running = in_flight_.size() - done_.size();
  if (!(ctrl & regmap::kCtrlApDone) || running == 0) return ctrl;
  // Frames finish in order: this done is the oldest running frame's. The status registers
  // hold it until the next frame's done, so they are read now. One AP_DONE bit for two
  // frames: with both running, the second one's start taken (AP_START clear) and the device
  // idle, both have finished since the last read, and the first one's status is lost.
  if (running == 2 && (ctrl & regmap::kCtrlApIdle) && !(ctrl & regmap::kCtrlApStart)) {
    stuck_ = true;
    throw std::runtime_error(
        "kpa_accel finished two frames between two reads of CTRL: the first one's status "
        "registers were overwritten (poll more often)");
  }
  FrameStatus st = ReadStatus();
  st.slot = in_flight_[done_.size()];
  done_.push_back(st);
  return ctrl;
}

void Device::Submit(const cv::Mat& grey, std::chrono::milliseconds timeout) {
  if (!configured_) throw std::logic_error("Submit before Configure");
  CheckSlotFree("Submit");
  if (grey.empty() || grey.type() != CV_8UC1)
    throw std::invalid_argument("the frame must be 8-bit single-channel grey");
  if (grey.cols != width_ || grey.rows != height_)
    throw std::invalid_argument("the frame is " + std::to_string(grey.cols) + "x" +
                                std::to_string(grey.rows) + " but the device is configured for " +
                                std::to_string(width_) + "x" + std::to_string(height_));
  if (options_.frame_from_memory) {
    // The slot's frame buffer is not the one a frame in flight may still be read from.
    const uint64_t frame = plan_.frame + plan_.slot_stride * uint64_t(next_slot_);
    for (int y = 0; y < grey.rows; ++y)
      bus_.WriteMemory(frame + uint64_t(y) * uint64_t(width_), grey.ptr<uint8_t>(y),
                       size_t(width_));
  }
  Start(timeout);
}

void Device::Start(std::chrono::milliseconds timeout) {
  if (!configured_) throw std::logic_error("Start before Configure");
  CheckSlotFree("Start");
  if (in_flight_.empty()) {
    done_.clear();
    const uint32_t ctrl = bus_.Read32(regmap::kCtrl);  // also clears a stale ap_done
    if (!(ctrl & regmap::kCtrlApIdle))
      throw std::runtime_error("kpa_accel is not idle (CTRL " + Hex(ctrl) +
                               "): a frame is still running");
  } else {
    // The frame in flight has its configuration taken once its AP_START is cleared.
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (uint32_t ctrl = ReadCtrl(); ctrl & regmap::kCtrlApStart; ctrl = ReadCtrl()) {
      if (std::chrono::steady_clock::now() >= deadline)
        throw TimeoutError("kpa_accel did not take the previous frame's start within " +
                           std::to_string(timeout.count()) + " ms (CTRL " + Hex(ctrl) + ")");
      bus_.Idle();
    }
  }
  const int slot = next_slot_;
  if (slot != regs_slot_) WriteSlotAddresses(slot);
  // The header is cleared so that ReadResults tells this frame's header from a stale one.
  const uint64_t zero[hls::kHeaderWords] = {};
  bus_.WriteMemory(plan_.out + plan_.slot_stride * uint64_t(slot), zero, sizeof zero);
  bus_.Write32(regmap::kCtrl, regmap::kCtrlApStart);
  in_flight_.push_back(slot);
  next_slot_ = (slot + 1) % plan_.slots;
}

FrameStatus Device::Wait(std::chrono::milliseconds timeout) {
  if (in_flight_.empty()) throw std::logic_error("Wait without a frame started");
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (done_.empty()) {
    const uint32_t ctrl = ReadCtrl();
    if (!done_.empty()) break;
    if (std::chrono::steady_clock::now() >= deadline) {
      stuck_ = true;
      throw TimeoutError("kpa_accel did not signal done within " + std::to_string(timeout.count()) +
                         " ms (CTRL " + Hex(ctrl) + ")");
    }
    bus_.Idle();
  }
  const FrameStatus st = done_.front();
  done_.pop_front();
  in_flight_.pop_front();
  return st;
}

FrameStatus Device::ReadStatus() {
  FrameStatus st;
  st.flags = bus_.Read32(regmap::kStatus);
  st.out_count = bus_.Read32(regmap::kOutCount);
  st.out_dropped = bus_.Read32(regmap::kOutDropped);
  st.stream_errors = bus_.Read32(regmap::kStreamErrors);
  st.cycles = bus_.Read32(regmap::kCyclesLo);
  st.cycles |= uint64_t(bus_.Read32(regmap::kCyclesHi)) << 32;
  for (int k = 0; k < params_.levels; ++k) {
    st.cand_count[k] = bus_.Read32(regmap::CandCount(k));
    st.cand_dropped[k] = bus_.Read32(regmap::CandDropped(k));
    st.cutoff[k] = bus_.Read32(regmap::Cutoff(k));
    st.kept[k] = bus_.Read32(regmap::Kept(k));
  }
  // Acknowledge the interrupt status the event may have set (toggle-on-write).
  if (const uint32_t isr = bus_.Read32(regmap::kIsr); isr != 0) bus_.Write32(regmap::kIsr, isr);
  return st;
}

Detection Device::ReadResults(const FrameStatus& st) {
  if (st.flags & hls::kFlagBadRegs)
    throw std::runtime_error("kpa_accel refused its registers (STATUS.BAD_REGS): nothing was run");
  if (st.flags & regmap::kStatusBusError)
    throw std::runtime_error(
        "kpa_accel saw a memory response other than OKAY (STATUS.BUS_ERROR): the frame's "
        "output is not to be trusted");
  if (st.out_count > plan_.out_capacity)
    throw std::runtime_error("kpa_accel reports " + std::to_string(st.out_count) +
                             " records in a buffer of " + std::to_string(plan_.out_capacity));
  if (st.slot < 0 || st.slot >= plan_.slots)
    throw std::logic_error("FrameStatus of buffer slot " + std::to_string(st.slot) +
                           " in a plan of " + std::to_string(plan_.slots));
  std::vector<uint64_t> words(hls::kHeaderWords + size_t(st.out_count) * hls::kRecordWords);
  bus_.ReadMemory(plan_.out + plan_.slot_stride * uint64_t(st.slot), words.data(),
                  words.size() * 8);
  // The header in memory and the status registers are two reports of one frame.
  const hls::Header h = hls::UnpackHeader(words.data());
  if (h.magic != hls::kHeaderMagic)
    throw std::runtime_error("kpa_accel wrote no header at OUT_ADDR (word 1 is " + Hex(words[1]) +
                             "): the output is not this frame's");
  if (h.out_count != st.out_count || h.out_dropped != st.out_dropped || h.flags != st.flags)
    throw std::runtime_error("kpa_accel's header (count " + std::to_string(h.out_count) +
                             ", dropped " + std::to_string(h.out_dropped) + ", flags " +
                             Hex(h.flags) + ") disagrees with its status registers (count " +
                             std::to_string(st.out_count) + ", dropped " +
                             std::to_string(st.out_dropped) + ", flags " + Hex(st.flags) + ")");

  Detection d;
  d.width = width_;
  d.height = height_;
  d.params = params_;
  d.flags = st.flags;
  d.dropped = st.Dropped();
  ReadRecords(words.data() + hls::kHeaderWords, st.out_count, &d);
  return d;
}

Detection RunFrame(Device& device, const cv::Mat& grey, const Params& params,
                   std::chrono::milliseconds timeout) {
  device.Configure(grey.cols, grey.rows, params);
  device.Submit(grey);
  return device.ReadResults(device.Wait(timeout));
}

}  // namespace kpa::driver
