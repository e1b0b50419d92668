// kpa_ram_fifo: a first-word-fall-through FIFO of Depth entries in a block RAM (kpa_ram, read
// latency 1), for a valid/ready stream too deep for kpa_fifo's registers.
//
// The RAM is read ahead into a two-entry kpa_fifo at the output: a read is issued while the
// RAM holds an entry and the output FIFO has room for it counting the read in flight. An entry
// is read at the earliest the cycle after its write (never the address being written). Input
// throughput one a clock; output one every other clock at worst (two entries of look-ahead
// against one cycle of read latency), latency 3 from write to read. usage_o counts every
// entry held: in the RAM, in flight, at the output.
module kpa_ram_fifo #(
  parameter int unsigned Width = 32,
  parameter int unsigned Depth = 4096,
  localparam int unsigned AddrWidth  = $clog2(Depth),
  localparam int unsigned UsageWidth = $clog2(Depth + 3 + 1)
) (
  input  logic                  clk_i,
  input  logic                  rst_ni,
  input  logic                  in_valid_i,
  output logic                  in_ready_o,
  input  logic [Width-1:0]      in_data_i,
  output logic                  out_valid_o,
  input  logic                  out_ready_i,
  output logic [Width-1:0]      out_data_o,
  output logic [UsageWidth-1:0] usage_o
);

  logic [AddrWidth-1:0] wptr_q, rptr_q;
  logic [AddrWidth:0]   ram_cnt_q;  // entries written and not yet read
  logic                 in_fire, rd_issue, inflight_q;
  logic [Width-1:0]     rdata;
  logic [1:0]           q_usage;

  assign in_ready_o = (ram_cnt_q != (AddrWidth + 1)'(Depth));
  assign in_fire    = in_valid_i && in_ready_o;
  assign rd_issue   = (ram_cnt_q != '0) && (32'(q_usage) + 32'(inflight_q) < 2);

  kpa_ram #(.Width(Width), .Depth(Depth)) u_ram (
    .clk_i,
    .we_i   (in_fire),
    .waddr_i(wptr_q),
    .wdata_i(in_data_i),
    .re_i   (rd_issue),
    .raddr_i(rptr_q),
    .rdata_o(rdata)
  );

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      wptr_q     <= '0;
      rptr_q     <= '0;
      ram_cnt_q  <= '0;
      inflight_q <= 1'b0;
    end else begin
      if (in_fire) wptr_q <= (wptr_q == AddrWidth'(Depth - 1)) ? '0 : wptr_q + 1'b1;
      if (rd_issue) rptr_q <= (rptr_q == AddrWidth'(Depth - 1)) ? '0 : rptr_q + 1'b1;
      ram_cnt_q  <= ram_cnt_q + (AddrWidth + 1)'(in_fire) - (AddrWidth + 1)'(rd_issue);
      inflight_q <= rd_issue;
    end
  end

  logic q_ready;
  kpa_fifo #(.Width(Width), .Depth(2), .CreditOnly(1'b1)) u_out (
    .clk_i,
    .rst_ni,
    .in_valid_i (inflight_q),
    .in_ready_o (q_ready),
    .in_data_i  (rdata),
    .out_valid_o,
    .out_ready_i,
    .out_data_o,
    .usage_o    (q_usage)
  );

  assign usage_o = UsageWidth'(ram_cnt_q) + UsageWidth'(inflight_q) + UsageWidth'(q_usage);

`ifndef SYNTHESIS
  a_out_room: assert property (@(posedge clk_i) disable iff (!rst_ni) inflight_q |-> q_ready);
  initial if (Depth < 2) $error("kpa_ram_fifo: Depth must be at least 2");
`endif

endmodule
