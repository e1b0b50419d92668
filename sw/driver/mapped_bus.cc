#include "sw/driver/mapped_bus.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "generated/kpa_regmap.h"
#include "sw/driver/register_model.h"

namespace kpa::driver {
namespace {

std::string SystemError(const std::string& what) {
  return what + ": " + std::strerror(errno);
}

uint64_t ParseNumber(const std::string& s, const std::string& device) {
  size_t used = 0;
  uint64_t v = 0;
  try {
    v = std::stoull(s, &used, 0);
  } catch (const std::exception&) {
    used = 0;
  }
  if (s.empty() || used != s.size())
    throw std::invalid_argument("--device " + device + ": '" + s + "' is not a number");
  return v;
}

uint64_t ReadSysfsNumber(const std::string& path) {
  std::ifstream in(path);
  std::string s;
  if (!(in >> s)) throw std::runtime_error(path + ": cannot be read");
  return std::stoull(s, nullptr, 0);
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  size_t from = 0;
  for (size_t at; (at = s.find(sep, from)) != std::string::npos; from = at + 1)
    parts.push_back(s.substr(from, at - from));
  parts.push_back(s.substr(from));
  return parts;
}

}  // namespace

DeviceLock::DeviceLock(const std::string& path, const std::string& device, bool create) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | (create ? O_CREAT : 0), 0644);
  if (fd_ < 0) throw std::runtime_error(SystemError(path));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    if (e == EWOULDBLOCK)
      throw DeviceBusy("device " + device +
                       " is busy: another process holds it (one frame sequence at a time on "
                       "a device)");
    errno = e;
    throw std::runtime_error(SystemError(path + ": lock"));
  }
}

DeviceLock::~DeviceLock() {
  if (fd_ >= 0) ::close(fd_);  // drops the lock
}

MappedWindow::MappedWindow(const std::string& path, uint64_t offset, size_t bytes, bool create) {
  const int fd = ::open(path.c_str(), O_RDWR | O_SYNC | (create ? O_CREAT : 0), 0644);
  if (fd < 0) throw std::runtime_error(SystemError(path));
  if (create) {
    struct stat st {};
    if (::fstat(fd, &st) != 0 ||
        (uint64_t(st.st_size) < offset + bytes && ::ftruncate(fd, off_t(offset + bytes)) != 0)) {
      const std::string e = SystemError(path);
      ::close(fd);
      throw std::runtime_error(e);
    }
  }
  const uint64_t page = uint64_t(::sysconf(_SC_PAGESIZE));
  const uint64_t start = offset / page * page;
  map_bytes_ = size_t(offset - start + bytes);
  void* p = ::mmap(nullptr, map_bytes_, PROT_READ | PROT_WRITE, MAP_SHARED, fd, off_t(start));
  const std::string e = SystemError(path + ": mmap of " + std::to_string(bytes) + " bytes");
  ::close(fd);
  if (p == MAP_FAILED) throw std::runtime_error(e);
  map_ = static_cast<uint8_t*>(p);
  data_ = map_ + (offset - start);
  bytes_ = bytes;
}

MappedWindow::~MappedWindow() {
  if (map_ != nullptr) ::munmap(map_, map_bytes_);
}

MappedBus::MappedBus(std::unique_ptr<MappedWindow> regs, std::unique_ptr<MappedWindow> memory,
                     uint64_t memory_base)
    : regs_(std::move(regs)), memory_(std::move(memory)), memory_base_(memory_base) {
  if (regs_->size() < regmap::kAddressBytes)
    throw std::invalid_argument("the register window has " + std::to_string(regs_->size()) +
                                " bytes, the map needs " + std::to_string(regmap::kAddressBytes));
}

uint32_t MappedBus::Read32(uint32_t offset) {
  if (offset % 4 != 0 || offset + 4 > regmap::kAddressBytes)
    throw std::out_of_range("register offset " + std::to_string(offset) + " outside the map");
  return *reinterpret_cast<volatile const uint32_t*>(regs_->data() + offset);
}

void MappedBus::Write32(uint32_t offset, uint32_t value) {
  if (offset % 4 != 0 || offset + 4 > regmap::kAddressBytes)
    throw std::out_of_range("register offset " + std::to_string(offset) + " outside the map");
  *reinterpret_cast<volatile uint32_t*>(regs_->data() + offset) = value;
}

uint8_t* MappedBus::HostPointer(uint64_t address, size_t bytes) const {
  if (address < memory_base_ || address - memory_base_ > memory_->size() ||
      bytes > memory_->size() - (address - memory_base_))
    throw std::out_of_range("device memory range at " + std::to_string(address) + " of " +
                            std::to_string(bytes) + " bytes is outside the mapped memory");
  return memory_->data() + (address - memory_base_);
}

void MappedBus::ReadMemory(uint64_t address, void* dst, size_t bytes) {
  std::memcpy(dst, HostPointer(address, bytes), bytes);
}

void MappedBus::WriteMemory(uint64_t address, const void* src, size_t bytes) {
  std::memcpy(HostPointer(address, bytes), src, bytes);
}

void MappedBus::Idle() {
  std::this_thread::sleep_for(std::chrono::microseconds(50));
}

std::unique_ptr<Bus> OpenBus(const std::string& device) {
  const std::vector<std::string> parts = Split(device, ':');
  if (parts[0] == "model" && (parts.size() == 2 || parts.size() == 3) && !parts[1].empty()) {
    const uint64_t bytes = parts.size() == 3 ? ParseNumber(parts[2], device) : (256ull << 20);
    auto lock = std::make_unique<DeviceLock>(parts[1] + "/regs.bin", device, true);
    // Device addresses above 4 GiB, so that the high halves of the address registers matter.
    auto bus = std::make_unique<ModelBus>(parts[1] + "/regs.bin", parts[1] + "/mem.bin",
                                          size_t(bytes), 0x100000000ull);
    bus->Mapped().HoldLock(std::move(lock));
    return bus;
  }
  if (parts[0] == "/dev/mem" && parts.size() == 4) {
    const uint64_t regs = ParseNumber(parts[1], device), mem = ParseNumber(parts[2], device);
    const uint64_t bytes = ParseNumber(parts[3], device);
    // /dev/mem is one node for every device: the lock names the register window.
    const std::string run = ::access("/run/lock", W_OK) == 0 ? "/run/lock" : "/tmp";
    char name[64];
    std::snprintf(name, sizeof name, "/kpaccel-mem-%llx.lock",
                  static_cast<unsigned long long>(regs));
    auto lock = std::make_unique<DeviceLock>(run + name, device, true);
    auto bus = std::make_unique<MappedBus>(
        std::make_unique<MappedWindow>("/dev/mem", regs, regmap::kAddressBytes, false),
        std::make_unique<MappedWindow>("/dev/mem", mem, size_t(bytes), false), mem);
    bus->HoldLock(std::move(lock));
    return bus;
  }
  if (parts.size() == 1 && device.rfind("/dev/uio", 0) == 0) {
    auto lock = std::make_unique<DeviceLock>(device, device, false);
    const std::string name = device.substr(5);  // uioN
    const std::string maps = "/sys/class/uio/" + name + "/maps/";
    const uint64_t page = uint64_t(::sysconf(_SC_PAGESIZE));
    const uint64_t regs_bytes = ReadSysfsNumber(maps + "map0/size");
    if (regs_bytes < regmap::kAddressBytes)
      throw std::runtime_error(device + ": map 0 has " + std::to_string(regs_bytes) +
                               " bytes, the register map needs " +
                               std::to_string(regmap::kAddressBytes));
    std::ifstream probe(maps + "map1/size");
    if (!probe)
      throw std::runtime_error(device +
                               ": no map 1; the device memory must be the UIO "
                               "device's second map");
    const uint64_t mem_addr = ReadSysfsNumber(maps + "map1/addr");
    const uint64_t mem_bytes = ReadSysfsNumber(maps + "map1/size");
    // UIO selects map N by the mmap offset N * page size.
    auto bus = std::make_unique<MappedBus>(
        std::make_unique<MappedWindow>(device, 0, size_t(regs_bytes), false),
        std::make_unique<MappedWindow>(device, page, size_t(mem_bytes), false), mem_addr);
    bus->HoldLock(std::move(lock));
    return bus;
  }
  throw std::invalid_argument("--device '" + device +
                              "' is not /dev/uioN, /dev/mem:REGS:MEM:BYTES or model:DIR[:BYTES]");
}

}  // namespace kpa::driver
