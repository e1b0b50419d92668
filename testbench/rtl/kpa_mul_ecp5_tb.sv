// kpa_mul_ecp5_tb: rtl/kpa_mul_ecp5.sv (on the MULT18X18D model mult18x18d_model.sv) beside
// the generic rtl/kpa_mul.sv, for four shapes: kpa_downscale's two (9 x 9 -> 19, 17 x 9 -> 26),
// the widest (18 x 18 -> 36) and one that keeps only the product's low bits (5 x 3 -> 6). Both
// get the same operands, each shape the low bits of a_i and b_i. mismatch_o[k] is sticky:
// shape k's outputs differed in a cycle after the first operands' product arrived.
module kpa_mul_ecp5_tb (
  input  logic        clk_i,
  input  logic [17:0] a_i,
  input  logic [17:0] b_i,
  output logic [3:0]  mismatch_o,
  output logic [18:0] p0_o        // shape 0's product (the generic kpa_mul's)
);

  localparam int unsigned NumShapes = 4;
  localparam int unsigned ShapeA [NumShapes] = '{9, 17, 18, 5};
  localparam int unsigned ShapeB [NumShapes] = '{9, 9, 18, 3};
  localparam int unsigned ShapeP [NumShapes] = '{19, 26, 36, 6};

  logic [2:0] age_q;  // cycles since the start, saturating at 3
  initial age_q = '0;
  always_ff @(posedge clk_i) if (age_q != 3'd3) age_q <= age_q + 3'd1;

  for (genvar k = 0; k < NumShapes; k++) begin : g_shape
    localparam int unsigned AW = ShapeA[k];
    localparam int unsigned BW = ShapeB[k];
    localparam int unsigned PW = ShapeP[k];

    logic signed [PW-1:0] p_dsp, p_ref;
    kpa_mul_ecp5 #(.AWidth(AW), .BWidth(BW), .PWidth(PW)) u_dsp (
      .clk_i, .a_i($signed(a_i[AW-1:0])), .b_i(b_i[BW-1:0]), .p_o(p_dsp)
    );
    kpa_mul #(.AWidth(AW), .BWidth(BW), .PWidth(PW)) u_ref (
      .clk_i, .a_i($signed(a_i[AW-1:0])), .b_i(b_i[BW-1:0]), .p_o(p_ref)
    );

    logic mismatch_q;
    initial mismatch_q = 1'b0;
    always_ff @(posedge clk_i) begin
      if (age_q == 3'd3 && p_dsp != p_ref) mismatch_q <= 1'b1;
    end
    assign mismatch_o[k] = mismatch_q;

    if (k == 0) begin : g_out
      assign p0_o = 19'(p_ref);
    end
  end

endmodule
