// The register-and-memory bus a register-level backend drives the accelerator through: 32-bit
// reads and writes of the AXI4-Lite registers (byte offsets of kpa::regmap), and reads and
// writes of the memory the device's AXI4 master sees, by device address. The mmio backend
// implements it with a memory-mapped window (UIO, /dev/mem, or files standing for them); the
// rtl backend with the Verilator model of the top (RtlBus).
#pragma once

#include <cstddef>
#include <cstdint>

namespace kpa::driver {

class Bus {
 public:
  virtual ~Bus() = default;
  virtual uint32_t Read32(uint32_t offset) = 0;
  virtual void Write32(uint32_t offset, uint32_t value) = 0;
  // Device-visible memory at device (bus) addresses MemoryBase() .. MemoryBase()+MemoryBytes().
  // Throws std::out_of_range for a range outside it.
  virtual void ReadMemory(uint64_t address, void* dst, size_t bytes) = 0;
  virtual void WriteMemory(uint64_t address, const void* src, size_t bytes) = 0;
  virtual uint64_t MemoryBase() const = 0;
  virtual uint64_t MemoryBytes() const = 0;
  // Called between polls of CTRL while the driver waits for done: a real device needs a short
  // pause, a model on the caller's thread advances.
  virtual void Idle() {}
};

}  // namespace kpa::driver
