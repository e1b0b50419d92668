// kpa_fifo: synchronous first-word-fall-through FIFO for a valid/ready stream.
//
// Depth entries in a register array read asynchronously (distributed RAM in synthesis; the
// design uses depths up to 128: output staging, the writer ports, the frame reader). Full throughput, latency 1 from write to read. usage_o counts the
// entries held, for occupancy statistics and for credit-based producers.
module kpa_fifo #(
  parameter int unsigned Width = 8,
  parameter int unsigned Depth = 4,
  parameter bit          CreditOnly = 1'b0,  // the producer never offers a beat when full
  localparam int unsigned PtrWidth = (Depth > 1) ? $clog2(Depth) : 1,
  localparam int unsigned UsageWidth = $clog2(Depth + 1)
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

  logic [Width-1:0]      mem_q [Depth];
  logic [PtrWidth-1:0]   wptr_q, rptr_q;
  logic [UsageWidth-1:0] usage_q;
  logic                  in_fire, out_fire;

  assign in_ready_o  = (usage_q != UsageWidth'(Depth));
  assign out_valid_o = (usage_q != '0);
  assign out_data_o  = mem_q[rptr_q];
  assign usage_o     = usage_q;
  assign in_fire     = in_valid_i && in_ready_o;
  assign out_fire    = out_valid_o && out_ready_i;

  function automatic logic [PtrWidth-1:0] next_ptr(logic [PtrWidth-1:0] p);
    if (p == PtrWidth'(Depth - 1)) next_ptr = '0;
    else next_ptr = p + 1'b1;
  endfunction

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      wptr_q  <= '0;
      rptr_q  <= '0;
      usage_q <= '0;
    end else begin
      if (in_fire) wptr_q <= next_ptr(wptr_q);
      if (out_fire) rptr_q <= next_ptr(rptr_q);
      if (in_fire && !out_fire) usage_q <= usage_q + 1'b1;
      else if (out_fire && !in_fire) usage_q <= usage_q - 1'b1;
    end
  end

  always_ff @(posedge clk_i) begin
    if (in_fire) mem_q[wptr_q] <= in_data_i;
  end

`ifndef SYNTHESIS
  // No write is offered to a full FIFO when the producer works by credit (CreditOnly): a
  // beat offered while full would stall the producer, which a credit-based producer must
  // never need.
  if (CreditOnly) begin : g_credit
    a_no_write_when_full: assert property (@(posedge clk_i) disable iff (!rst_ni)
        in_valid_i |-> in_ready_o);
  end
  a_usage_bound: assert property (@(posedge clk_i) disable iff (!rst_ni)
      usage_q <= UsageWidth'(Depth));
  a_out_stable: assert property (@(posedge clk_i) disable iff (!rst_ni)
      out_valid_o && !out_ready_i |=> out_valid_o && $stable(out_data_o));
`endif

endmodule
