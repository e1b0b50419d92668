// The Bus of a memory-mapped device: the register window and the device memory mapped into
// this process from a file descriptor (a UIO device's maps, /dev/mem at physical offsets, or
// regular files standing for them in tests and in the file-backed register model).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "sw/driver/bus.h"

namespace kpa::driver {

// The device is held by another process (or another open of it in this one).
class DeviceBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An exclusive lock on a device for as long as the object lives: flock(LOCK_EX | LOCK_NB) on
// `path`, which is opened (created when `create`) and kept open. Taken without waiting: a
// second holder gets DeviceBusy at once, naming `device`. The kernel drops the lock when the
// descriptor closes, so a process that ends in any way (an exception, a signal, SIGKILL)
// leaves the device free for the next one.
class DeviceLock {
 public:
  DeviceLock(const std::string& path, const std::string& device, bool create);
  ~DeviceLock();
  DeviceLock(const DeviceLock&) = delete;
  DeviceLock& operator=(const DeviceLock&) = delete;

 private:
  int fd_ = -1;
};

// A shared read/write mapping of `bytes` bytes at `offset` of `path`. With `create`, a regular
// file is created (or grown, sparse) to offset + bytes first. Throws std::runtime_error naming
// the path and the system's reason.
class MappedWindow {
 public:
  MappedWindow(const std::string& path, uint64_t offset, size_t bytes, bool create);
  ~MappedWindow();
  MappedWindow(const MappedWindow&) = delete;
  MappedWindow& operator=(const MappedWindow&) = delete;
  uint8_t* data() const { return data_; }
  size_t size() const { return bytes_; }

 private:
  uint8_t* map_ = nullptr;  // page-aligned start of the mapping
  size_t map_bytes_ = 0;
  uint8_t* data_ = nullptr;
  size_t bytes_ = 0;
};

// Registers as volatile 32-bit accesses into `regs`; device memory address A is byte
// A - memory_base of `memory`.
class MappedBus : public Bus {
 public:
  MappedBus(std::unique_ptr<MappedWindow> regs, std::unique_ptr<MappedWindow> memory,
            uint64_t memory_base);
  uint32_t Read32(uint32_t offset) override;
  void Write32(uint32_t offset, uint32_t value) override;
  void ReadMemory(uint64_t address, void* dst, size_t bytes) override;
  void WriteMemory(uint64_t address, const void* src, size_t bytes) override;
  uint64_t MemoryBase() const override { return memory_base_; }
  uint64_t MemoryBytes() const override { return memory_->size(); }
  void Idle() override;

  // Host pointer of device address `address` for `bytes` bytes; throws std::out_of_range.
  uint8_t* HostPointer(uint64_t address, size_t bytes) const;
  uint8_t* Registers() const { return regs_->data(); }
  // Keeps `lock` until this bus is destroyed (after its mappings are gone).
  void HoldLock(std::unique_ptr<DeviceLock> lock) { lock_ = std::move(lock); }

 private:
  std::unique_ptr<DeviceLock> lock_;  // declared first: released last
  std::unique_ptr<MappedWindow> regs_, memory_;
  uint64_t memory_base_;
};

// Opens the device a --device string names:
//   /dev/uioN                     UIO map 0 = registers, map 1 = device memory (its physical
//                                 address, from /sys/class/uio/uioN/maps/map1/addr, is the
//                                 device address of its first byte)
//   /dev/mem:REGS:MEM:BYTES       /dev/mem, registers at physical address REGS, device memory
//                                 of BYTES bytes at physical address MEM (hex or decimal)
//   model:DIR[:BYTES]             files DIR/regs.bin and DIR/mem.bin (BYTES, default 256 MiB,
//                                 sparse) answered in this process by the C-sim register model
//                                 (sw/driver/register_model.h)
// The bus holds the device exclusively until it is destroyed (DeviceLock on the UIO node, on
// DIR/regs.bin, or on /run/lock/kpaccel-mem-REGS.lock for /dev/mem), taken before anything
// is read or written. Throws std::invalid_argument for a string of none of these forms,
// DeviceBusy when another holder has the device, std::runtime_error when it cannot be opened.
std::unique_ptr<Bus> OpenBus(const std::string& device);

}  // namespace kpa::driver
