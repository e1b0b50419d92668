// kpa_spill: two-entry spill (skid) register for a valid/ready stream.
//
// Cuts the combinational paths of both valid/data and ready: in_ready_o and out_valid_o come
// straight from flip-flops. Full throughput (one beat a cycle), latency 1.
module kpa_spill #(
  parameter int unsigned Width = 8
) (
  input  logic             clk_i,
  input  logic             rst_ni,
  input  logic             in_valid_i,
  output logic             in_ready_o,
  input  logic [Width-1:0] in_data_i,
  output logic             out_valid_o,
  input  logic             out_ready_i,
  output logic [Width-1:0] out_data_o
);

  // Entry a drives the output; entry b catches the beat accepted while a was held.
  logic             a_full_q, b_full_q;
  logic [Width-1:0] a_data_q, b_data_q;

  logic in_fire, out_fire;
  assign in_ready_o  = !b_full_q;
  assign out_valid_o = a_full_q;
  assign out_data_o  = a_data_q;
  assign in_fire     = in_valid_i && in_ready_o;
  assign out_fire    = out_valid_o && out_ready_i;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      a_full_q <= 1'b0;
      b_full_q <= 1'b0;
    end else begin
      if (out_fire || !a_full_q) begin
        // a is free or drained: refill it from b first, else from the input.
        a_full_q <= b_full_q || in_fire;
        b_full_q <= 1'b0;
      end else if (in_fire) begin
        b_full_q <= 1'b1;
      end
    end
  end

  always_ff @(posedge clk_i) begin
    if (out_fire || !a_full_q) begin
      a_data_q <= b_full_q ? b_data_q : in_data_i;
    end
    if (in_fire && a_full_q && !out_fire) b_data_q <= in_data_i;
  end

`ifndef SYNTHESIS
  // Output held stable while valid and not ready.
  a_out_stable: assert property (@(posedge clk_i) disable iff (!rst_ni)
      out_valid_o && !out_ready_i |=> out_valid_o && $stable(out_data_o));
  // b is only filled while a is full.
  a_b_implies_a: assert property (@(posedge clk_i) disable iff (!rst_ni) b_full_q |-> a_full_q);
`endif

endmodule
