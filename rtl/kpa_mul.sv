// kpa_mul: a registered multiplier, p_o = a * b (a signed, b unsigned), the product's low
// PWidth bits two cycles after a_i and b_i: the operands are registered, then the product.
// Both registers sit inside a DSP block where it has them (Xilinx DSP48E1 AREG/BREG and
// MREG or PREG, ECP5 MULT18X18D REG_INPUTA/B and REG_OUTPUT), so that neither the block's
// delay nor a route to it shares a path with other logic.
// With KPA_ECP5_DSP defined (scripts/fpga-report's ECP5 synthesis), the ECP5 form
// kpa_mul_ecp5 instantiates MULT18X18D with those registers on: Yosys's ECP5 mapping of a
// multiplier never sets them itself.
module kpa_mul #(
  parameter int unsigned AWidth = 9,   // at most 18
  parameter int unsigned BWidth = 9,   // at most 18
  parameter int unsigned PWidth = 19   // at most 36
) (
  input  logic                     clk_i,
  input  logic signed [AWidth-1:0] a_i,
  input  logic        [BWidth-1:0] b_i,
  output logic signed [PWidth-1:0] p_o
);

`ifdef KPA_ECP5_DSP
  kpa_mul_ecp5 #(.AWidth(AWidth), .BWidth(BWidth), .PWidth(PWidth)) u_dsp (.clk_i, .a_i, .b_i,
                                                                         .p_o);
`else
  logic signed [AWidth-1:0] a_q;
  logic        [BWidth-1:0] b_q;
  logic signed [PWidth-1:0] a_ext, b_ext;
  assign a_ext = PWidth'(a_q);             // sign-extended
  assign b_ext = $signed(PWidth'(b_q));    // zero-extended

  always_ff @(posedge clk_i) begin
    a_q <= a_i;
    b_q <= b_i;
    p_o <= a_ext * b_ext;
  end
`endif

endmodule
