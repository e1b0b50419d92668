// The register model of the kpa_accel top for tests and for `--device model:DIR`: it answers
// the register window of a MappedBus the way the RTL top will (docs/register-map.md) and runs
// the HLS C-sim kernel (hls::kpa_accel) at the accepted start, with the registers it reads
// from the window and pointers into the mapped device memory at the programmed addresses, so
// a write the kernel made outside its buffers would land in the memory file and be seen.
//
// It is driven on the caller's thread: ModelBus hands every register access to it, and a
// started frame completes at the first read of CTRL after the start. It has no clock:
// CYCLES reads 0.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "hls/kpa_types.h"
#include "sw/driver/mapped_bus.h"

namespace kpa::driver {

class RegisterModel {
 public:
  // `regs`: the register window (regmap::kAddressBytes); `bus` gives the device memory.
  RegisterModel(uint8_t* regs, MappedBus& bus);

  void Reset();  // every register to its reset value
  void OnWrite(uint32_t offset, uint32_t value);
  void BeforeRead(uint32_t offset);  // a pending frame runs on a read of CTRL
  void AfterRead(uint32_t offset);   // clear-on-read bits

  // The beats of the AXI4-Stream video input (INPUT.FROM_MEMORY = 0) for the next frame. A
  // frame started with fewer beats than WIDTH x HEIGHT never finishes, as on a board.
  void SetStreamInput(std::vector<hls::AxisPixel> beats) { stream_ = std::move(beats); }
  // A device that accepts the start and never signals done (timeout tests).
  void SetHang(bool hang) { hang_ = hang; }
  int FramesRun() const { return frames_run_; }

 private:
  uint32_t Get(uint32_t offset) const;
  void Set(uint32_t offset, uint32_t value);
  bool RunFrame();  // false: the stream input has not delivered the whole frame yet

  uint8_t* regs_;
  MappedBus& bus_;
  bool pending_ = false;
  bool hang_ = false;
  int frames_run_ = 0;
  std::vector<uint32_t> latched_;  // the register window at the accepted start
  std::vector<hls::AxisPixel> stream_;
};

// A MappedBus whose register window the RegisterModel answers.
class ModelBus : public Bus {
 public:
  // Maps `regs_path` (the register window) and `memory_path` (`memory_bytes` of device memory
  // at device address `memory_base`), creating them as sparse files if needed, and resets.
  ModelBus(const std::string& regs_path, const std::string& memory_path, size_t memory_bytes,
           uint64_t memory_base);
  uint32_t Read32(uint32_t offset) override;
  void Write32(uint32_t offset, uint32_t value) override;
  void ReadMemory(uint64_t address, void* dst, size_t bytes) override {
    mapped_->ReadMemory(address, dst, bytes);
  }
  void WriteMemory(uint64_t address, const void* src, size_t bytes) override {
    mapped_->WriteMemory(address, src, bytes);
  }
  uint64_t MemoryBase() const override { return mapped_->MemoryBase(); }
  uint64_t MemoryBytes() const override { return mapped_->MemoryBytes(); }

  RegisterModel& Model() { return *model_; }
  MappedBus& Mapped() { return *mapped_; }

 private:
  std::unique_ptr<MappedBus> mapped_;
  std::unique_ptr<RegisterModel> model_;
};

}  // namespace kpa::driver
