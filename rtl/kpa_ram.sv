// kpa_ram: simple dual-port RAM, one write port and one read port on one clock.
//
// OutReg = 0, read latency 1: rdata_o shows mem[raddr_i] the cycle after re_i, and holds it
// until the next read. A read and a write of the same address in one cycle return the old data
// (read first).
// OutReg = 1, read latency 2: that data registered once more, every cycle, so rdata_o is a
// flip-flop output with no logic between the RAM and it. Block RAMs have that register inside
// (Xilinx DOB_REG, ECP5 REGMODE OUTREG), where the path from the RAM to it is short. A read and a
// write of the same address in one cycle are not allowed (asserted): the ECP5 block RAM leaves
// that read undefined.
// Maps onto one or more block RAMs (Xilinx RAMB18/36, ECP5 DP16KD) when Depth*Width is large.
// With KPA_ECP5_EBR defined (scripts/fpga-report's ECP5 synthesis), OutReg = 1 instantiates
// DP16KD blocks with REGMODE_B OUTREG directly: Yosys's ECP5 block-RAM mapping never sets the
// output register itself.
module kpa_ram #(
  parameter int unsigned Width = 8,
  parameter int unsigned Depth = 1024,
  parameter bit          OutReg = 1'b0,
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

`ifdef KPA_ECP5_EBR
  localparam bit UseEbr = OutReg;
`else
  localparam bit UseEbr = 1'b0;
`endif

  if (UseEbr) begin : g_ebr
`ifdef KPA_ECP5_EBR
    kpa_ram_ecp5 #(.Width(Width), .Depth(Depth)) u_ebr (
      .clk_i, .we_i, .waddr_i, .wdata_i, .re_i, .raddr_i, .rdata_o
    );
`endif
  end else begin : g_generic
    logic [Width-1:0] mem_q [Depth];
    logic [Width-1:0] rd_q;  // the read latch

    always_ff @(posedge clk_i) begin
      if (we_i) mem_q[waddr_i] <= wdata_i;
    end

    always_ff @(posedge clk_i) begin
      if (re_i) rd_q <= mem_q[raddr_i];
    end

    if (OutReg) begin : g_outreg
      always_ff @(posedge clk_i) rdata_o <= rd_q;
    end else begin : g_direct
      assign rdata_o = rd_q;
    end
  end

`ifndef SYNTHESIS
  // Out-of-range addresses would alias silently in hardware.
  a_waddr_range: assert property (@(posedge clk_i) we_i |-> (int'(waddr_i) < int'(Depth)));
  a_raddr_range: assert property (@(posedge clk_i) re_i |-> (int'(raddr_i) < int'(Depth)));
  if (OutReg) begin : g_no_collision
    a_no_collision: assert property (@(posedge clk_i) !(we_i && re_i && waddr_i == raddr_i));
  end
`endif

endmodule
