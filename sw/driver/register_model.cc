#include "sw/driver/register_model.h"

#include <cstring>
#include <stdexcept>

#include "generated/kpa_regmap.h"
#include "hls/kpa_top.h"

namespace kpa::driver {
namespace {

bool ReadOnly(uint32_t off) {
  using namespace regmap;
  if (off == kId || off == kVersion || off == kMaxFrame || off == regmap::kMaxLevels) return true;
  if (off >= kStatus && off <= kCyclesHi) return true;
  return off >= kCandCount && off < Kept(kKeptCount - 1) + 4;
}

}  // namespace

RegisterModel::RegisterModel(uint8_t* regs, MappedBus& bus) : regs_(regs), bus_(bus) {
  Reset();
}

uint32_t RegisterModel::Get(uint32_t off) const {
  uint32_t v;
  std::memcpy(&v, regs_ + off, 4);
  return v;
}

void RegisterModel::Set(uint32_t off, uint32_t v) {
  std::memcpy(regs_ + off, &v, 4);
}

void RegisterModel::Reset() {
  std::memset(regs_, 0, regmap::kAddressBytes);
  Set(regmap::kCtrl, regmap::kCtrlReset);
  Set(regmap::kId, regmap::kIdReset);
  Set(regmap::kVersion, regmap::kVersionReset);
  Set(regmap::kMaxFrame, regmap::kMaxFrameReset);
  Set(regmap::kMaxLevels, regmap::kMaxLevelsReset);
  pending_ = false;
}

void RegisterModel::OnWrite(uint32_t off, uint32_t v) {
  using namespace regmap;
  if (ReadOnly(off)) return;
  if (off == kIsr) {
    Set(kIsr, Get(kIsr) ^ (v & (kIsrDone | kIsrReady)));
    return;
  }
  if (off == kGie) v &= kGieEnable;
  if (off == kIer) v &= kIerDone | kIerReady;
  if (off != kCtrl) {
    Set(off, v);
    return;
  }
  uint32_t ctrl =
      (Get(kCtrl) & ~(kCtrlApStart | kCtrlAutoRestart)) | (v & (kCtrlApStart | kCtrlAutoRestart));
  if ((ctrl & kCtrlApStart) && (ctrl & kCtrlApIdle)) {
    // Accepted start: the configuration is taken now (ap_ready), ap_start falls.
    latched_.assign(kAddressBytes / 4, 0);
    std::memcpy(latched_.data(), regs_, kAddressBytes);
    ctrl = (ctrl & ~(kCtrlApStart | kCtrlApIdle)) | kCtrlApReady;
    if (Get(kIer) & kIerReady) Set(kIsr, Get(kIsr) | kIsrReady);
    pending_ = true;
  }
  Set(kCtrl, ctrl);
}

void RegisterModel::BeforeRead(uint32_t off) {
  if (off != regmap::kCtrl || !pending_ || hang_) return;
  if (!RunFrame()) return;
  pending_ = false;
  ++frames_run_;
  Set(regmap::kCtrl, Get(regmap::kCtrl) | regmap::kCtrlApDone | regmap::kCtrlApIdle);
  if (Get(regmap::kIer) & regmap::kIerDone) Set(regmap::kIsr, Get(regmap::kIsr) | regmap::kIsrDone);
}

void RegisterModel::AfterRead(uint32_t off) {
  if (off == regmap::kCtrl) Set(off, Get(off) & ~(regmap::kCtrlApDone | regmap::kCtrlApReady));
}

bool RegisterModel::RunFrame() {
  using namespace regmap;
  auto reg = [&](uint32_t off) { return latched_[off / 4]; };
  auto addr = [&](uint32_t lo, uint32_t hi) { return uint64_t(reg(lo)) | uint64_t(reg(hi)) << 32; };
  hls::Regs r;
  r.width = uint16_t(reg(kWidth));
  r.height = uint16_t(reg(kHeight));
  r.levels = uint8_t(reg(kLevels));
  r.threshold = uint8_t(reg(kThreshold));
  r.bins = uint8_t(reg(kBins));
  for (int k = 0; k < kpa::kMaxLevels; ++k) {
    r.level_width[k] = uint16_t(reg(LevelWidth(k)));
    r.level_height[k] = uint16_t(reg(LevelHeight(k)));
    r.level_features[k] = uint16_t(reg(LevelFeatures(k)));
  }
  r.cand_capacity = reg(kCandCapacity);
  r.out_capacity = reg(kOutCapacity);
  const bool from_memory = reg(kInput) & kInputFromMemory;

  hls::Status st;
  // Registers the values of which a kernel run depends on for its memory ranges: a range
  // outside the device memory is refused like registers outside the contract (BAD_REGS).
  // Widths are checked first so that the range arithmetic cannot overflow.
  bool ok = reg(kWidth) == r.width && reg(kHeight) == r.height && reg(kLevels) == r.levels &&
            hls::RegsValid(r) && reg(kLevelBytes) >= hls::LevelImagesBytes(r);
  uint8_t *frame = nullptr, *level = nullptr, *cand = nullptr, *out = nullptr;
  if (ok) {
    try {
      const size_t pixels = size_t(r.width) * r.height;
      if (from_memory) frame = bus_.HostPointer(addr(kFrameAddrLo, kFrameAddrHi), pixels);
      level = bus_.HostPointer(addr(kLevelAddrLo, kLevelAddrHi), reg(kLevelBytes));
      cand =
          bus_.HostPointer(addr(kCandAddrLo, kCandAddrHi), size_t(r.cand_capacity) * 4 * r.levels);
      out = bus_.HostPointer(addr(kOutAddrLo, kOutAddrHi),
                             size_t(hls::OutMemWords(r.out_capacity)) * 8);
      ok = reinterpret_cast<uintptr_t>(cand) % 4 == 0 && reinterpret_cast<uintptr_t>(out) % 8 == 0;
    } catch (const std::out_of_range&) {
      ok = false;
    }
  }
  if (!ok) {
    st.flags = hls::kFlagBadRegs;
  } else {
    const size_t pixels = size_t(r.width) * r.height;
    if (!from_memory && stream_.size() < pixels) {
      // Not enough beats for the frame yet: the device waits for them.
      return false;
    }
    auto in = std::make_unique<hls::FrameStream>("frame");
    for (size_t i = 0; i < pixels; ++i) {
      if (from_memory) {
        const int x = int(i % r.width), y = int(i / r.width);
        in->write(hls::AxisPixel{frame[i], x == 0 && y == 0, x == r.width - 1});
      } else {
        in->write(stream_[i]);
      }
    }
    stream_.clear();
    hls::kpa_accel(*in, r, level, reinterpret_cast<uint32_t*>(cand),
                   reinterpret_cast<uint64_t*>(out), &st);
  }
  Set(kStatus, st.flags);
  Set(kOutCount, st.out_count);
  Set(kOutDropped, st.out_dropped);
  Set(kStreamErrors, st.stream_errors);
  Set(kCyclesLo, 0);
  Set(kCyclesHi, 0);
  for (int k = 0; k < kpa::kMaxLevels; ++k) {
    Set(CandCount(k), st.cand_count[k]);
    Set(CandDropped(k), st.cand_dropped[k]);
    Set(Cutoff(k), st.cutoff[k]);
    Set(Kept(k), st.kept[k]);
  }
  return true;
}

ModelBus::ModelBus(const std::string& regs_path, const std::string& memory_path,
                   size_t memory_bytes, uint64_t memory_base) {
  mapped_ = std::make_unique<MappedBus>(
      std::make_unique<MappedWindow>(regs_path, 0, regmap::kAddressBytes, true),
      std::make_unique<MappedWindow>(memory_path, 0, memory_bytes, true), memory_base);
  model_ = std::make_unique<RegisterModel>(mapped_->Registers(), *mapped_);
}

uint32_t ModelBus::Read32(uint32_t offset) {
  model_->BeforeRead(offset);
  const uint32_t v = mapped_->Read32(offset);
  model_->AfterRead(offset);
  return v;
}

void ModelBus::Write32(uint32_t offset, uint32_t value) {
  if (offset % 4 != 0 || offset + 4 > regmap::kAddressBytes)
    throw std::out_of_range("register offset " + std::to_string(offset) + " outside the map");
  model_->OnWrite(offset, value);
}

}  // namespace kpa::driver
