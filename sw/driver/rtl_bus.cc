#include "sw/driver/rtl_bus.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "Vkpa_accel.h"
#include "generated/kpa_regmap.h"
#include "sw/driver/device.h"
#include "verilated.h"
#include "verilated_vcd_c.h"

namespace kpa::driver {
namespace {

constexpr uint32_t kRespOkay = 0, kRespSlvErr = 2;
constexpr uint32_t kBurstIncr = 1;
constexpr uint32_t kSize8 = 3;
constexpr size_t kMaxOutstanding = 8;   // bursts accepted per direction before READY stays low
constexpr size_t kMaxEarlyBeats = 256;  // W beats taken before their AW
constexpr size_t kKeptViolations = 16;

std::string Hex(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%llx", static_cast<unsigned long long>(v));
  return buf;
}

uint64_t SplitMix(uint64_t* state) {
  uint64_t z = (*state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

uint32_t Threshold(double p) {
  if (!(p >= 0.0) || p >= 1.0)
    throw std::invalid_argument("RtlBusOptions::stall_probability must be in [0, 1), got " +
                                std::to_string(p));
  return uint32_t(p * 4294967296.0);
}

// The options of m_axi1's memory port: those of the bus with a seed of its own.
RtlBusOptions SecondPortOptions(const RtlBusOptions& options) {
  RtlBusOptions o = options;
  o.seed = SplitMix(&o.seed);
  return o;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// AxiMemory

AxiMemory::AxiMemory(uint64_t base, size_t bytes, const RtlBusOptions& options)
    : AxiMemory(base, bytes, Allocate(bytes), options) {}

AxiMemory::AxiMemory(const AxiMemory& shared, const RtlBusOptions& options)
    : AxiMemory(shared.base_, shared.bytes_, shared.mem_, options) {}

AxiMemory::AxiMemory(uint64_t base, size_t bytes, std::shared_ptr<uint8_t> mem,
                     const RtlBusOptions& options)
    : base_(base),
      bytes_(bytes),
      mem_(std::move(mem)),
      options_(options),
      rng_(options.seed * 0x2545f4914f6cdd1dull + 1),
      stall_threshold_(Threshold(options.stall_probability)) {
  if (options.max_latency < 0)
    throw std::invalid_argument("RtlBusOptions::max_latency must be >= 0");
  if (base % 4096 != 0)
    throw std::invalid_argument("the device memory base must be 4 KiB aligned, got " + Hex(base));
}

std::shared_ptr<uint8_t> AxiMemory::Allocate(size_t bytes) {
  std::shared_ptr<uint8_t> mem(static_cast<uint8_t*>(std::calloc(bytes, 1)), std::free);
  if (mem == nullptr)
    throw std::runtime_error("cannot allocate " + std::to_string(bytes) +
                             " bytes of device memory");
  return mem;
}

uint64_t AxiMemory::Random() {
  return SplitMix(&rng_);
}

bool AxiMemory::Chance() {
  return stall_threshold_ != 0 && uint32_t(Random() >> 32) < stall_threshold_;
}

uint8_t* AxiMemory::Host(uint64_t address, size_t bytes) {
  if (address < base_ || address - base_ > bytes_ || bytes > bytes_ - (address - base_))
    throw std::out_of_range("device memory range at " + Hex(address) + " of " +
                            std::to_string(bytes) + " bytes is outside the memory " + Hex(base_) +
                            ".." + Hex(base_ + bytes_));
  return mem_.get() + (address - base_);
}

void AxiMemory::Violation(const std::string& what, uint64_t address) {
  if (violations_.size() < kKeptViolations)
    violations_.push_back("cycle " + std::to_string(cycle_) + ": " + what + " at " + Hex(address));
  ++violation_count_;
}

std::vector<std::string> AxiMemory::TakeViolations(uint64_t* count) {
  *count = violation_count_;
  violation_count_ = 0;
  std::vector<std::string> v;
  v.swap(violations_);
  return v;
}

void AxiMemory::ResetCounters() {
  bytes_read_ = bytes_written_ = first_describe_read_ = 0;
  write_bursts_ = read_bursts_ = bursts_answered_ = 0;
}

bool AxiMemory::Busy() const {
  return !writes_.empty() || !wbeats_.empty() || !bqueue_.empty() || !reads_.empty();
}

const WriteWindow* AxiMemory::WindowOf(uint64_t address) const {
  for (const WriteWindow& w : windows_)
    if (address >= w.begin && address < w.end) return &w;
  return nullptr;
}

AxiSlavePins AxiMemory::Drive() {
  AxiSlavePins o;
  o.awready = writes_.size() < kMaxOutstanding && !Chance();
  o.wready = wbeats_.size() < kMaxEarlyBeats && !Chance();
  o.bvalid = !bqueue_.empty() && bqueue_.front().ready_at <= cycle_;
  o.bresp = o.bvalid && bqueue_.front().slverr ? kRespSlvErr : kRespOkay;
  o.arready = reads_.size() < kMaxOutstanding && !Chance();
  if (!r_showing_ && !reads_.empty() && reads_.front().ready_at <= cycle_ && !Chance())
    r_showing_ = true;
  if (r_showing_) {
    const Burst& r = reads_.front();
    const uint64_t a = (r.addr & ~uint64_t(7)) + 8 * uint64_t(r.done);
    o.rvalid = true;
    o.rlast = r.done + 1 == r.beats;
    if (a >= base_ && a + 8 <= base_ + bytes_) {
      std::memcpy(&o.rdata, mem_.get() + (a - base_), 8);
      o.rresp = r.slverr ? kRespSlvErr : kRespOkay;
    } else {
      o.rresp = kRespSlvErr;
    }
  }
  out_ = o;
  return o;
}

void AxiMemory::CheckBurst(const char* channel, uint64_t addr, uint32_t len, uint32_t size,
                           uint32_t burst) {
  const std::string ch = channel;
  if (size != kSize8) Violation(ch + " burst of AxSIZE " + std::to_string(size) + " (not 3)", addr);
  if (burst != kBurstIncr)
    Violation(ch + " burst of AxBURST " + std::to_string(burst) + " (not INCR)", addr);
  const uint64_t first = addr & ~uint64_t(7);
  const uint64_t last = first + 8 * uint64_t(len);  // address of the last beat
  if ((first >> 12) != (last >> 12))
    Violation(ch + " burst of " + std::to_string(len + 1) + " beats crosses a 4 KiB boundary",
              addr);
}

void AxiMemory::WriteBeat(Burst& b, uint64_t data, uint32_t strb, bool last) {
  const uint64_t a = (b.addr & ~uint64_t(7)) + 8 * uint64_t(b.done);
  const bool want_last = b.done + 1 == b.beats;
  if (last != want_last)
    Violation(std::string("WLAST ") + (last ? "set" : "missing") + " on beat " +
                  std::to_string(b.done) + " of a " + std::to_string(b.beats) + "-beat burst",
              a);
  if (b.done == 0 && (strb & ((1u << (b.addr & 7)) - 1)) != 0)
    Violation("WSTRB " + Hex(strb) + " enables bytes below the unaligned AWADDR " + Hex(b.addr), a);
  if (strb > 0xff) Violation("WSTRB " + Hex(strb) + " wider than 8 bytes", a);
  bool outside = false;
  for (int i = 0; i < 8; ++i) {
    if (!((strb >> i) & 1u)) continue;
    const uint64_t byte = a + uint64_t(i);
    if (byte < base_ || byte >= base_ + bytes_) {
      if (!outside) Violation("write outside the device memory", byte);
      outside = true;
      continue;
    }
    if (WindowOf(byte) == nullptr) {
      if (!outside) Violation("write outside the level and output buffers", byte);
      outside = true;
      continue;
    }
    mem_.get()[size_t(byte - base_)] = uint8_t(data >> (8 * i));
    ++bytes_written_;
  }
  ++b.done;
}

void AxiMemory::Edge(const AxiMasterPins& in) {
  // VALID, once up, stays with the same payload until its handshake (AXI4 A3.2.1).
  if (aw_pending_ && (!in.awvalid || in.awaddr != last_in_.awaddr || in.awlen != last_in_.awlen ||
                      in.awsize != last_in_.awsize || in.awburst != last_in_.awburst))
    Violation("AWVALID dropped or AW changed before AWREADY", last_in_.awaddr);
  if (w_pending_ && (!in.wvalid || in.wdata != last_in_.wdata || in.wstrb != last_in_.wstrb ||
                     in.wlast != last_in_.wlast))
    Violation("WVALID dropped or W changed before WREADY", last_in_.awaddr);
  if (ar_pending_ && (!in.arvalid || in.araddr != last_in_.araddr || in.arlen != last_in_.arlen ||
                      in.arsize != last_in_.arsize || in.arburst != last_in_.arburst))
    Violation("ARVALID dropped or AR changed before ARREADY", last_in_.araddr);

  if (in.awvalid && out_.awready) {
    CheckBurst("write", in.awaddr, in.awlen, in.awsize, in.awburst);
    writes_.push_back(Burst{in.awaddr, in.awlen + 1, 0, 0});
    ++write_bursts_;
  }
  aw_pending_ = in.awvalid && !out_.awready;
  if (in.wvalid && out_.wready) wbeats_.push_back(Beat{in.wdata, in.wstrb, in.wlast});
  w_pending_ = in.wvalid && !out_.wready;
  if (out_.bvalid && in.bready) bqueue_.pop_front();

  if (in.arvalid && out_.arready) {
    CheckBurst("read", in.araddr, in.arlen, in.arsize, in.arburst);
    const uint64_t first = in.araddr & ~uint64_t(7);
    const uint64_t end = first + 8 * (uint64_t(in.arlen) + 1);
    if (first < base_ || end > base_ + bytes_)
      Violation("read of " + std::to_string(in.arlen + 1) + " beats outside the device memory",
                in.araddr);
    if (first_describe_read_ == 0 && WindowOf(in.araddr) != nullptr) first_describe_read_ = cycle_;
    const uint64_t latency = 1 + Random() % uint64_t(options_.max_latency + 1);
    ++read_bursts_;
    reads_.push_back(
        Burst{in.araddr, in.arlen + 1, 0, cycle_ + latency, read_bursts_ == slverr_read_burst_});
  }
  ar_pending_ = in.arvalid && !out_.arready;
  if (out_.rvalid && in.rready) {
    bytes_read_ += 8;
    r_showing_ = false;
    if (++reads_.front().done == reads_.front().beats) reads_.pop_front();
  }

  // Data beats meet their addresses; a finished burst queues its response.
  while (!writes_.empty() && !wbeats_.empty()) {
    const Beat beat = wbeats_.front();
    wbeats_.pop_front();
    WriteBeat(writes_.front(), beat.data, beat.strb, beat.last);
    if (writes_.front().done == writes_.front().beats) {
      writes_.pop_front();
      const uint64_t latency = 1 + Random() % uint64_t(options_.max_latency + 1);
      ++bursts_answered_;
      bqueue_.push_back(
          Response{std::max(cycle_ + latency, bqueue_.empty() ? 0 : bqueue_.back().ready_at),
                   bursts_answered_ == slverr_write_burst_});
    }
  }
  last_in_ = in;
  ++cycle_;
}

// ---------------------------------------------------------------------------------------------
// RtlBus

RtlBus::RtlBus(const RtlBusOptions& options)
    : options_(options),
      context_(std::make_unique<VerilatedContext>()),
      memory_(options.memory_base, options.memory_bytes, options),
      memory1_(memory_, SecondPortOptions(options)),
      rng_(options.seed * 0x9e3779b97f4a7c15ull + 7),
      stall_threshold_(Threshold(options.stall_probability)),
      shadow_(regmap::kAddressBytes / 4, 0) {
  if (options.idle_cycles < 1 || options.register_timeout_cycles < 1)
    throw std::invalid_argument("RtlBusOptions: idle_cycles and register_timeout_cycles >= 1");
  if (!options.trace_path.empty()) context_->traceEverOn(true);
  context_->fatalOnError(options.assertions_fatal);
  top_ = std::make_unique<Vkpa_accel>(context_.get(), "kpa_accel");
  if (!options.trace_path.empty()) {
    trace_ = std::make_unique<VerilatedVcdC>();
    top_->trace(trace_.get(), 99);
    trace_->open(options.trace_path.c_str());
  }
  top_->rst_ni = 0;
  for (int i = 0; i < 8; ++i) Cycle();
  top_->rst_ni = 1;
  for (int i = 0; i < 4; ++i) Cycle();
  CheckViolations();
}

RtlBus::~RtlBus() {
  // The model's scopes unregister from the thread's current context: make it this bus's, not
  // that of another RtlBus destroyed before (Verilator 5.006 would lock a freed mutex).
  Verilated::threadContextp(context_.get());
  top_->final();
  if (trace_) trace_->close();
  trace_.reset();
  top_.reset();
}

void RtlBus::Cycle() {
  const AxiSlavePins m = memory_.Drive();
  top_->m_axi_awready_i = m.awready;
  top_->m_axi_wready_i = m.wready;
  top_->m_axi_bvalid_i = m.bvalid;
  top_->m_axi_bresp_i = m.bresp;
  top_->m_axi_arready_i = m.arready;
  top_->m_axi_rvalid_i = m.rvalid;
  top_->m_axi_rdata_i = m.rdata;
  top_->m_axi_rresp_i = m.rresp;
  top_->m_axi_rlast_i = m.rlast;
  const AxiSlavePins m1 = memory1_.Drive();
  top_->m_axi1_arready_i = m1.arready;
  top_->m_axi1_rvalid_i = m1.rvalid;
  top_->m_axi1_rdata_i = m1.rdata;
  top_->m_axi1_rresp_i = m1.rresp;
  top_->m_axi1_rlast_i = m1.rlast;

  if (!tvalid_ && !stream_.empty() &&
      !(stall_threshold_ != 0 && uint32_t(SplitMix(&rng_) >> 32) < stall_threshold_))
    tvalid_ = true;
  top_->s_axis_tvalid_i = tvalid_;
  top_->s_axis_tdata_i = tvalid_ ? stream_.front().data : 0;
  top_->s_axis_tuser_i = tvalid_ && stream_.front().user;
  top_->s_axis_tlast_i = tvalid_ && stream_.front().last;

  top_->s_axil_awvalid_i = lite_.awvalid;
  top_->s_axil_awaddr_i = lite_.addr;
  top_->s_axil_wvalid_i = lite_.wvalid;
  top_->s_axil_wdata_i = lite_.wdata;
  top_->s_axil_wstrb_i = 0xf;
  top_->s_axil_bready_i = lite_.bready;
  top_->s_axil_arvalid_i = lite_.arvalid;
  top_->s_axil_araddr_i = lite_.addr;
  top_->s_axil_rready_i = lite_.rready;

  top_->clk_i = 0;
  top_->eval();
  if (trace_) trace_->dump(2 * cycle_);

  // The handshakes of this rising edge, from the pins as they are just before it.
  AxiMasterPins p;
  p.awvalid = top_->m_axi_awvalid_o;
  p.awaddr = top_->m_axi_awaddr_o;
  p.awlen = top_->m_axi_awlen_o;
  p.awsize = top_->m_axi_awsize_o;
  p.awburst = top_->m_axi_awburst_o;
  p.wvalid = top_->m_axi_wvalid_o;
  p.wdata = top_->m_axi_wdata_o;
  p.wstrb = top_->m_axi_wstrb_o;
  p.wlast = top_->m_axi_wlast_o;
  p.bready = top_->m_axi_bready_o;
  p.arvalid = top_->m_axi_arvalid_o;
  p.araddr = top_->m_axi_araddr_o;
  p.arlen = top_->m_axi_arlen_o;
  p.arsize = top_->m_axi_arsize_o;
  p.arburst = top_->m_axi_arburst_o;
  p.rready = top_->m_axi_rready_o;
  AxiMasterPins p1;  // m_axi1 has no write channels: they stay idle
  p1.arvalid = top_->m_axi1_arvalid_o;
  p1.araddr = top_->m_axi1_araddr_o;
  p1.arlen = top_->m_axi1_arlen_o;
  p1.arsize = top_->m_axi1_arsize_o;
  p1.arburst = top_->m_axi1_arburst_o;
  p1.rready = top_->m_axi1_rready_o;
  const bool beat_taken = tvalid_ && top_->s_axis_tready_o;
  if (tvalid_ && !beat_taken && in_frame_ && !stream_.front().user) ++input_stalls_;
  if (beat_taken && stream_.front().user) in_frame_ = true;
  if (lite_.awvalid && top_->s_axil_awready_o) lite_.aw_done = true;
  if (lite_.wvalid && top_->s_axil_wready_o) lite_.w_done = true;
  if (lite_.bready && top_->s_axil_bvalid_o) {
    lite_.b_done = true;
    lite_.bresp = top_->s_axil_bresp_o;
  }
  if (lite_.arvalid && top_->s_axil_arready_o) lite_.ar_done = true;
  if (lite_.rready && top_->s_axil_rvalid_o) {
    lite_.r_done = true;
    lite_.rresp = top_->s_axil_rresp_o;
    lite_.rdata = top_->s_axil_rdata_o;
  }

  top_->clk_i = 1;
  top_->eval();
  if (trace_) trace_->dump(2 * cycle_ + 1);

  memory_.Edge(p);
  memory1_.Edge(p1);
  if (beat_taken) {
    stream_.pop_front();
    tvalid_ = false;
  }
  if (lite_.aw_done) lite_.awvalid = false;
  if (lite_.w_done) lite_.wvalid = false;
  if (lite_.b_done) lite_.bready = false;
  if (lite_.ar_done) lite_.arvalid = false;
  if (lite_.r_done) lite_.rready = false;
  ++cycle_;
}

void RtlBus::Run(uint64_t cycles) {
  for (uint64_t i = 0; i < cycles; ++i) Cycle();
}

void RtlBus::CheckViolations() {
  uint64_t count = 0, count1 = 0;
  const std::vector<std::string> v = memory_.TakeViolations(&count);
  const std::vector<std::string> v1 = memory1_.TakeViolations(&count1);
  if (count + count1 == 0) return;
  throw std::runtime_error(
      "kpa_accel broke the memory protocol (" + std::to_string(count + count1) + " violation" +
      (count + count1 == 1 ? "" : "s") +
      "), first: " + (count != 0 ? "m_axi, " + v.front() : "m_axi1, " + v1.front()));
}

void RtlBus::CheckOffset(uint32_t offset) const {
  if (offset % 4 != 0 || offset + 4 > regmap::kAddressBytes)
    throw std::out_of_range("register offset " + Hex(offset) + " outside the map");
}

uint32_t RtlBus::Read32(uint32_t offset) {
  CheckViolations();
  CheckOffset(offset);
  lite_ = Lite{};
  lite_.arvalid = lite_.rready = true;
  lite_.addr = offset;
  for (int n = 0; !lite_.r_done; ++n) {
    if (n == options_.register_timeout_cycles)
      throw std::runtime_error("AXI4-Lite read of register " + Hex(offset) + ": " +
                               (lite_.ar_done ? "no RVALID" : "no ARREADY") + " within " +
                               std::to_string(n) + " cycles");
    Cycle();
  }
  if (lite_.rresp != kRespOkay)
    throw std::runtime_error("AXI4-Lite read of register " + Hex(offset) + " answered RRESP " +
                             std::to_string(lite_.rresp));
  CheckViolations();
  return lite_.rdata;
}

void RtlBus::Write32(uint32_t offset, uint32_t value) {
  CheckViolations();
  CheckOffset(offset);
  if (offset == regmap::kCtrl && (value & regmap::kCtrlApStart)) OnStart();
  lite_ = Lite{};
  lite_.awvalid = lite_.wvalid = lite_.bready = true;
  lite_.addr = offset;
  lite_.wdata = value;
  for (int n = 0; !lite_.b_done; ++n) {
    if (n == options_.register_timeout_cycles)
      throw std::runtime_error("AXI4-Lite write of register " + Hex(offset) + ": " +
                               (!lite_.aw_done  ? "no AWREADY"
                                : !lite_.w_done ? "no WREADY"
                                                : "no BVALID") +
                               " within " + std::to_string(n) + " cycles");
    Cycle();
  }
  if (lite_.bresp != kRespOkay)
    throw std::runtime_error("AXI4-Lite write of register " + Hex(offset) + " answered BRESP " +
                             std::to_string(lite_.bresp));
  shadow_[offset / 4] = value;
  CheckViolations();
}

void RtlBus::OnStart() {
  auto reg = [&](uint32_t off) { return uint64_t(shadow_[off / 4]); };
  auto addr = [&](uint32_t lo, uint32_t hi) { return reg(lo) | reg(hi) << 32; };
  const uint64_t level = addr(regmap::kLevelAddrLo, regmap::kLevelAddrHi);
  const uint64_t out = addr(regmap::kOutAddrLo, regmap::kOutAddrHi);
  const uint64_t level_bytes = reg(regmap::kLevelBytes);
  const uint64_t out_bytes = hls::OutMemWords(uint32_t(reg(regmap::kOutCapacity))) * 8;
  // The frame before this one may still be in its description (kpa_accel overlaps the two):
  // its windows stay open beside this frame's.
  std::vector<WriteWindow> windows = {{"level_mem", level, level + level_bytes},
                                      {"out_mem", out, out + out_bytes}};
  const size_t own = windows.size();
  for (size_t i = 0; i < own && i < last_windows_.size(); ++i) {
    WriteWindow w = last_windows_[i];
    w.name = "the previous frame's " + w.name;
    windows.push_back(w);
  }
  last_windows_.assign(windows.begin(), windows.begin() + own);
  memory1_.SetWriteWindows(windows);
  memory_.SetWriteWindows(std::move(windows));
  memory_.ResetCounters();
  memory1_.ResetCounters();
  start_cycle_ = cycle_;
  started_ = true;
}

void RtlBus::ReadMemory(uint64_t address, void* dst, size_t bytes) {
  CheckViolations();
  std::memcpy(dst, memory_.Host(address, bytes), bytes);
}

void RtlBus::WriteMemory(uint64_t address, const void* src, size_t bytes) {
  CheckViolations();
  std::memcpy(memory_.Host(address, bytes), src, bytes);
}

uint64_t RtlBus::MemoryBase() const {
  return memory_.Base();
}

uint64_t RtlBus::MemoryBytes() const {
  return memory_.Bytes();
}

void RtlBus::Idle() {
  CheckViolations();
  Run(uint64_t(options_.idle_cycles));
  if (started_ && options_.frame_timeout_cycles != 0 &&
      cycle_ - start_cycle_ > options_.frame_timeout_cycles)
    throw TimeoutError("kpa_accel did not signal done within " +
                       std::to_string(options_.frame_timeout_cycles) + " cycles of the start");
  CheckViolations();
}

void RtlBus::QueueStream(const std::vector<hls::AxisPixel>& beats) {
  stream_.insert(stream_.end(), beats.begin(), beats.end());
}

RtlFrameStats RtlBus::FrameStats() const {
  RtlFrameStats s;
  s.start_cycle = start_cycle_;
  const uint64_t first = memory_.FirstDescribeReadCycle();
  const uint64_t first1 = memory1_.FirstDescribeReadCycle();
  s.first_describe_read = first == 0 ? first1 : first1 == 0 ? first : std::min(first, first1);
  s.bytes_read = memory_.BytesRead() + memory1_.BytesRead();
  s.bytes_read1 = memory1_.BytesRead();
  s.bytes_written = memory_.BytesWritten() + memory1_.BytesWritten();
  s.read_bursts = memory_.ReadBursts() + memory1_.ReadBursts();
  s.write_bursts = memory_.WriteBursts() + memory1_.WriteBursts();
  return s;
}

}  // namespace kpa::driver
