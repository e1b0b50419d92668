// The Bus of the rtl backend: the Verilator model of the RTL top kpa_accel (rtl/kpa_accel.sv)
// clocked on the caller's thread. Register accesses are AXI4-Lite transactions on the model's
// s_axil port; the device memory is a byte array served to the model's AXI4 master m_axi and
// to its read-only master m_axi1 by two AxiMemory ports on the same bytes (each with random
// ready stalls, random in-order response latency, RVALID gaps, all from a seeded generator of
// its own), which check every burst the model issues; the video input is fed from a queue of
// beats with random tvalid gaps.
//
// A protocol violation of the model (a write outside the frame's level or output buffer, a
// burst across 4 KiB, a wrong WLAST, a size other than 8 bytes, a VALID dropped before its
// handshake, ...) is recorded and makes the next Bus call throw std::runtime_error naming the
// first one with its address.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "hls/kpa_types.h"
#include "sw/driver/bus.h"

class Vkpa_accel;
class VerilatedContext;
class VerilatedVcdC;

namespace kpa::driver {

// Timing of the simulated memory and video source; everything random comes from `seed`.
struct RtlBusOptions {
  uint64_t seed = 1;
  uint64_t memory_base = 0x10000000;        // device address of the first byte of the memory
  size_t memory_bytes = size_t(256) << 20;  // allocated lazily: untouched pages cost nothing
  int max_latency = 8;                      // B and first-R latency: 0..max_latency cycles, uniform
  double stall_probability = 0.2;  // AWREADY/WREADY/ARREADY low, an RVALID gap, a tvalid gap
  int idle_cycles = 256;           // cycles Idle() advances between two polls
  // A register access that has not completed after this many cycles throws.
  int register_timeout_cycles = 2000;
  // Idle() throws TimeoutError when a started frame has run this many cycles (0: no limit;
  // Device::Wait's wall-clock timeout still applies).
  uint64_t frame_timeout_cycles = 0;
  std::string trace_path;  // non-empty: a VCD of every cycle
  // A failed assertion of the RTL stops the process (false: it is printed and the model runs
  // on, for diagnosis).
  bool assertions_fatal = true;
};

// The pins of an AXI4 master (64-bit address and data, no IDs) as one cycle shows them.
struct AxiMasterPins {
  bool awvalid = false;
  uint64_t awaddr = 0;
  uint32_t awlen = 0, awsize = 0, awburst = 0;
  bool wvalid = false;
  uint64_t wdata = 0;
  uint32_t wstrb = 0;
  bool wlast = false;
  bool bready = false;
  bool arvalid = false;
  uint64_t araddr = 0;
  uint32_t arlen = 0, arsize = 0, arburst = 0;
  bool rready = false;
};

// What the memory drives back in that cycle.
struct AxiSlavePins {
  bool awready = false, wready = false;
  bool bvalid = false;
  uint32_t bresp = 0;
  bool arready = false;
  bool rvalid = false;
  uint64_t rdata = 0;
  uint32_t rresp = 0;
  bool rlast = false;
};

// A device address range [begin, end) the model may write, with its name for messages.
struct WriteWindow {
  std::string name;
  uint64_t begin = 0, end = 0;
};

// The memory behind the model's AXI4 master, one clock at a time: Drive() gives the slave's
// outputs for the coming cycle (a function of its state only), Edge() takes the master's pins
// as they are just before the rising edge and performs the handshakes of that edge. Writes are
// checked against the windows of SetWriteWindows; reads against the memory.
class AxiMemory {
 public:
  AxiMemory(uint64_t base, size_t bytes, const RtlBusOptions& options);
  // A second port onto the memory of `shared` (its bytes, base and size), with the timing of
  // `options` and state, windows, counters and violations of its own.
  AxiMemory(const AxiMemory& shared, const RtlBusOptions& options);

  AxiSlavePins Drive();
  void Edge(const AxiMasterPins& in);

  // Host access (the driver's ReadMemory/WriteMemory): std::out_of_range outside the memory.
  uint8_t* Host(uint64_t address, size_t bytes);
  uint64_t Base() const { return base_; }
  uint64_t Bytes() const { return bytes_; }

  // The ranges the model may write; a read inside one of them (the level images the describe
  // engines read back) marks the description phase.
  void SetWriteWindows(std::vector<WriteWindow> windows) { windows_ = std::move(windows); }
  // Error injection: the n-th write burst (its B) and the n-th read burst (each of its R beats)
  // since the last ResetCounters, counted from 1, are answered SLVERR; 0: none.
  void SetErrorInjection(uint64_t write_burst, uint64_t read_burst) {
    slverr_write_burst_ = write_burst;
    slverr_read_burst_ = read_burst;
  }

  // Violations recorded since the last TakeViolations, oldest first (at most 16 kept, all
  // counted).
  std::vector<std::string> TakeViolations(uint64_t* count);

  // Traffic since the last ResetCounters: bytes of accepted read beats (8 each) and of written
  // bytes (set strobes); the cycle of the first read handshake inside a write window.
  void ResetCounters();
  uint64_t BytesRead() const { return bytes_read_; }
  uint64_t BytesWritten() const { return bytes_written_; }
  uint64_t FirstDescribeReadCycle() const { return first_describe_read_; }  // 0: none yet
  uint64_t WriteBursts() const { return write_bursts_; }
  uint64_t ReadBursts() const { return read_bursts_; }
  bool Busy() const;  // a burst accepted and not yet answered

 private:
  struct Burst {
    uint64_t addr = 0;
    uint32_t beats = 0, done = 0;
    uint64_t ready_at = 0;  // cycle from which the response may be given
    bool slverr = false;    // answered SLVERR (error injection)
  };
  // Both public constructors: the checks of the options and base, on the storage given.
  AxiMemory(uint64_t base, size_t bytes, std::shared_ptr<uint8_t> mem,
            const RtlBusOptions& options);
  static std::shared_ptr<uint8_t> Allocate(size_t bytes);  // zeroed; throws if it cannot
  void Violation(const std::string& what, uint64_t address);
  bool Chance();  // true with stall_probability
  uint64_t Random();
  void CheckBurst(const char* channel, uint64_t addr, uint32_t len, uint32_t size, uint32_t burst);
  const WriteWindow* WindowOf(uint64_t address) const;
  void WriteBeat(Burst& b, uint64_t data, uint32_t strb, bool last);

  uint64_t base_;
  size_t bytes_;
  std::shared_ptr<uint8_t> mem_;  // calloc: pages are zero until first touched; shared by ports
  RtlBusOptions options_;
  uint64_t rng_;
  uint32_t stall_threshold_;
  uint64_t cycle_ = 0;

  AxiSlavePins out_;  // what Drive() returned for the current cycle
  AxiMasterPins last_in_;
  bool aw_pending_ = false, w_pending_ = false, ar_pending_ = false;  // valid without handshake
  std::deque<Burst> writes_;  // AW accepted, data beats outstanding
  struct Beat {
    uint64_t data;
    uint32_t strb;
    bool last;
  };
  std::deque<Beat> wbeats_;      // W beats accepted before their AW
  struct Response {
    uint64_t ready_at = 0;  // cycle from which the B may be given
    bool slverr = false;
  };
  std::deque<Response> bqueue_;  // B responses, in order
  uint64_t bursts_answered_ = 0;  // write bursts whose B was queued since ResetCounters
  uint64_t slverr_write_burst_ = 0, slverr_read_burst_ = 0;
  std::deque<Burst> reads_;      // AR accepted, beats outstanding
  bool r_showing_ = false;       // RVALID is up and must stay until RREADY

  std::vector<WriteWindow> windows_;
  std::vector<std::string> violations_;
  uint64_t violation_count_ = 0;
  uint64_t bytes_read_ = 0, bytes_written_ = 0, first_describe_read_ = 0;
  uint64_t write_bursts_ = 0, read_bursts_ = 0;
};

// What the bus observed of the last started frame.
struct RtlFrameStats {
  uint64_t start_cycle = 0;          // cycle of the accepted write of CTRL.AP_START
  uint64_t first_describe_read = 0;  // cycle of the first read of the level images; 0: none
  // Memory traffic of the model since the start, both masters (m_axi1 only reads), and of it
  // the bytes m_axi1 read.
  uint64_t bytes_read = 0, bytes_written = 0, bytes_read1 = 0;
  uint64_t read_bursts = 0, write_bursts = 0;
};

class RtlBus : public Bus {
 public:
  explicit RtlBus(const RtlBusOptions& options = {});
  ~RtlBus() override;
  RtlBus(const RtlBus&) = delete;
  RtlBus& operator=(const RtlBus&) = delete;

  uint32_t Read32(uint32_t offset) override;
  void Write32(uint32_t offset, uint32_t value) override;
  void ReadMemory(uint64_t address, void* dst, size_t bytes) override;
  void WriteMemory(uint64_t address, const void* src, size_t bytes) override;
  uint64_t MemoryBase() const override;
  uint64_t MemoryBytes() const override;
  // Advances RtlBusOptions::idle_cycles cycles.
  void Idle() override;

  // Beats for the AXI4-Stream video input, fed in order with random tvalid gaps while the
  // model runs (any beats, malformed ones included).
  void QueueStream(const std::vector<hls::AxisPixel>& beats);
  size_t StreamBeatsLeft() const { return stream_.size(); }
  // Cycles in which the source offered a beat inside a frame (after a start-of-frame beat was
  // taken, the beat offered not the next one's) and the model did not take it: the time a
  // camera would have to wait. Counted since the bus was made.
  uint64_t InputStalls() const { return input_stalls_; }

  void SetFrameTimeoutCycles(uint64_t cycles) { options_.frame_timeout_cycles = cycles; }
  // AxiMemory::SetErrorInjection of m_axi (write_burst, read_burst) and of m_axi1
  // (read_burst1), counted from each accepted start.
  void SetErrorInjection(uint64_t write_burst, uint64_t read_burst, uint64_t read_burst1 = 0) {
    memory_.SetErrorInjection(write_burst, read_burst);
    memory1_.SetErrorInjection(0, read_burst1);
  }
  void Run(uint64_t cycles);  // advances the model
  uint64_t Cycles() const { return cycle_; }
  RtlFrameStats FrameStats() const;

 private:
  void Cycle();
  void CheckViolations();
  void CheckOffset(uint32_t offset) const;
  void OnStart();

  RtlBusOptions options_;
  std::unique_ptr<VerilatedContext> context_;
  std::unique_ptr<Vkpa_accel> top_;
  std::unique_ptr<VerilatedVcdC> trace_;
  AxiMemory memory_;   // m_axi
  AxiMemory memory1_;  // m_axi1 (reads only), on memory_'s bytes
  uint64_t cycle_ = 0;

  // AXI4-Lite master state: what is driven, and the handshakes of the last cycle.
  struct Lite {
    bool awvalid = false, wvalid = false, bready = false, arvalid = false, rready = false;
    uint32_t addr = 0, wdata = 0;
    bool aw_done = false, w_done = false, b_done = false, ar_done = false, r_done = false;
    uint32_t bresp = 0, rresp = 0, rdata = 0;
  } lite_;

  std::deque<hls::AxisPixel> stream_;
  bool tvalid_ = false;  // a beat is offered and must stay until taken
  bool in_frame_ = false;  // a start-of-frame beat has been taken
  uint64_t input_stalls_ = 0;
  uint64_t rng_;
  uint32_t stall_threshold_;

  std::vector<uint32_t> shadow_;  // the values written to each register
  std::vector<WriteWindow> last_windows_;  // the write windows of the last start
  uint64_t start_cycle_ = 0;
  bool started_ = false;
};

}  // namespace kpa::driver
