// kpa_ram: simple dual-port RAM, one write port and one read port on one clock.
//
// Read latency 1: rdata_o shows mem[raddr_i] the cycle after re_i, and holds it until the next
// read. A read and a write of the same address in one cycle return the old data (read first).
// Maps onto one or more block RAMs (Xilinx RAMB18/36, ECP5 DP16KD) when Depth*Width is large.
module kpa_ram #(
  parameter int unsigned Width = 8,
  parameter int unsigned Depth = 1024,
  localparam int unsigned AddrWidth = (Depth > 1) ? $clog2(Depth) : 1
) (
  input  logic                 clk_i,
  input  logic                 we_i,
  input  logic [AddrWidth-1:0] waddr_i,
  input  logic [Width-1:0]     wdata_i,
  input  logic                 re_i,
  input  logic [AddrWidth-1:0] raddr_i,
  output logic [Width-1:0]     rdata_o
);

  logic [Width-1:0] mem_q [Depth];

  always_ff @(posedge clk_i) begin
    if (we_i) mem_q[waddr_i] <= wdata_i;
  end

  always_ff @(posedge clk_i) begin
    if (re_i) rdata_o <= mem_q[raddr_i];
  end

`ifndef SYNTHESIS
  // Out-of-range addresses would alias silently in hardware.
  a_waddr_range: assert property (@(posedge clk_i) we_i |-> (int'(waddr_i) < int'(Depth)));
  a_raddr_range: assert property (@(posedge clk_i) re_i |-> (int'(raddr_i) < int'(Depth)));
`endif

endmodule
