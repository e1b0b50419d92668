// kpa_mul_ecp5: kpa_mul on one ECP5 MULT18X18D with its input registers (REG_INPUTA_CLK,
// REG_INPUTB_CLK) and output register (REG_OUTPUT_CLK) on CLK0; a sign-extended to 18 bits
// (SIGNEDA), b zero-extended (SIGNEDB low). kpa_mul instantiates it when KPA_ECP5_DSP is
// defined (scripts/fpga-report's ECP5 synthesis). testbench/rtl/kpa_mul_ecp5_test.cc checks it
// against kpa_mul on a model of the MULT18X18D (testbench/rtl/mult18x18d_model.sv).
module kpa_mul_ecp5 #(
  parameter int unsigned AWidth = 9,
  parameter int unsigned BWidth = 9,
  parameter int unsigned PWidth = 19
) (
  input  logic                     clk_i,
  input  logic signed [AWidth-1:0] a_i,
  input  logic        [BWidth-1:0] b_i,
  output logic signed [PWidth-1:0] p_o
);

  if (AWidth > 18 || BWidth > 18 || PWidth > 36) begin : g_too_wide
    $error("kpa_mul_ecp5: %0d x %0d -> %0d bits is wider than one MULT18X18D", AWidth, BWidth,
           PWidth);
  end

  logic [17:0] a, b;
  logic [35:0] p;
  assign a   = 18'(a_i);           // sign-extended: a_i is signed
  assign b   = 18'(b_i);           // zero-extended
  assign p_o = $signed(p[PWidth-1:0]);
  if (PWidth < 36) begin : g_high
    logic unused_p;  // product bits above PWidth
    assign unused_p = ^p[35:PWidth];
  end
  logic [89:0] unused_sr;  // the cascade and register outputs (SRO*, RO*)
  logic        unused_signedp;

  MULT18X18D #(
    .REG_INPUTA_CLK("CLK0"),
    .REG_INPUTA_CE("CE0"),
    .REG_INPUTA_RST("RST0"),
    .REG_INPUTB_CLK("CLK0"),
    .REG_INPUTB_CE("CE0"),
    .REG_INPUTB_RST("RST0"),
    .REG_INPUTC_CLK("NONE"),
    .REG_PIPELINE_CLK("NONE"),
    .REG_OUTPUT_CLK("CLK0"),
    .REG_OUTPUT_CE("CE0"),
    .REG_OUTPUT_RST("RST0"),
    .GSR("DISABLED"),
    .SOURCEB_MODE("B_SHIFT"),
    .MULT_BYPASS("DISABLED"),
    .RESETMODE("SYNC")
  ) u_mult (
    .A0(a[0]), .A1(a[1]), .A2(a[2]), .A3(a[3]), .A4(a[4]), .A5(a[5]), .A6(a[6]), .A7(a[7]),
    .A8(a[8]), .A9(a[9]), .A10(a[10]), .A11(a[11]), .A12(a[12]), .A13(a[13]), .A14(a[14]),
    .A15(a[15]), .A16(a[16]), .A17(a[17]),
    .B0(b[0]), .B1(b[1]), .B2(b[2]), .B3(b[3]), .B4(b[4]), .B5(b[5]), .B6(b[6]), .B7(b[7]),
    .B8(b[8]), .B9(b[9]), .B10(b[10]), .B11(b[11]), .B12(b[12]), .B13(b[13]), .B14(b[14]),
    .B15(b[15]), .B16(b[16]), .B17(b[17]),
    .C0(1'b0), .C1(1'b0), .C2(1'b0), .C3(1'b0), .C4(1'b0), .C5(1'b0), .C6(1'b0), .C7(1'b0),
    .C8(1'b0), .C9(1'b0), .C10(1'b0), .C11(1'b0), .C12(1'b0), .C13(1'b0), .C14(1'b0),
    .C15(1'b0), .C16(1'b0), .C17(1'b0),
    .SIGNEDA(1'b1), .SIGNEDB(1'b0), .SOURCEA(1'b0), .SOURCEB(1'b0),
    // CLK1..3, CE1..3, RST1..3 and the shift inputs SRIA, SRIB (dedicated routes from the
    // neighbouring block) stay unconnected, as in Yosys's own mapping: the router cannot reach
    // the shift inputs from the fabric.
    .CLK0(clk_i), .CE0(1'b1), .RST0(1'b0),
    /* verilator lint_off PINCONNECTEMPTY */
    .CLK1(), .CLK2(), .CLK3(), .CE1(), .CE2(), .CE3(), .RST1(), .RST2(), .RST3(),
    .SRIA0(), .SRIA1(), .SRIA2(), .SRIA3(), .SRIA4(), .SRIA5(), .SRIA6(), .SRIA7(), .SRIA8(),
    .SRIA9(), .SRIA10(), .SRIA11(), .SRIA12(), .SRIA13(), .SRIA14(), .SRIA15(), .SRIA16(),
    .SRIA17(),
    .SRIB0(), .SRIB1(), .SRIB2(), .SRIB3(), .SRIB4(), .SRIB5(), .SRIB6(), .SRIB7(), .SRIB8(),
    .SRIB9(), .SRIB10(), .SRIB11(), .SRIB12(), .SRIB13(), .SRIB14(), .SRIB15(), .SRIB16(),
    .SRIB17(),
    /* verilator lint_on PINCONNECTEMPTY */
    .SROA0(unused_sr[0]), .SROA1(unused_sr[1]), .SROA2(unused_sr[2]), .SROA3(unused_sr[3]),
    .SROA4(unused_sr[4]), .SROA5(unused_sr[5]), .SROA6(unused_sr[6]), .SROA7(unused_sr[7]),
    .SROA8(unused_sr[8]), .SROA9(unused_sr[9]), .SROA10(unused_sr[10]), .SROA11(unused_sr[11]),
    .SROA12(unused_sr[12]), .SROA13(unused_sr[13]), .SROA14(unused_sr[14]), .SROA15(unused_sr[15]),
    .SROA16(unused_sr[16]), .SROA17(unused_sr[17]), .SROB0(unused_sr[18]), .SROB1(unused_sr[19]),
    .SROB2(unused_sr[20]), .SROB3(unused_sr[21]), .SROB4(unused_sr[22]), .SROB5(unused_sr[23]),
    .SROB6(unused_sr[24]), .SROB7(unused_sr[25]), .SROB8(unused_sr[26]), .SROB9(unused_sr[27]),
    .SROB10(unused_sr[28]), .SROB11(unused_sr[29]), .SROB12(unused_sr[30]), .SROB13(unused_sr[31]),
    .SROB14(unused_sr[32]), .SROB15(unused_sr[33]), .SROB16(unused_sr[34]), .SROB17(unused_sr[35]),
    .ROA0(unused_sr[36]), .ROA1(unused_sr[37]), .ROA2(unused_sr[38]), .ROA3(unused_sr[39]),
    .ROA4(unused_sr[40]), .ROA5(unused_sr[41]), .ROA6(unused_sr[42]), .ROA7(unused_sr[43]),
    .ROA8(unused_sr[44]), .ROA9(unused_sr[45]), .ROA10(unused_sr[46]), .ROA11(unused_sr[47]),
    .ROA12(unused_sr[48]), .ROA13(unused_sr[49]), .ROA14(unused_sr[50]), .ROA15(unused_sr[51]),
    .ROA16(unused_sr[52]), .ROA17(unused_sr[53]), .ROB0(unused_sr[54]), .ROB1(unused_sr[55]),
    .ROB2(unused_sr[56]), .ROB3(unused_sr[57]), .ROB4(unused_sr[58]), .ROB5(unused_sr[59]),
    .ROB6(unused_sr[60]), .ROB7(unused_sr[61]), .ROB8(unused_sr[62]), .ROB9(unused_sr[63]),
    .ROB10(unused_sr[64]), .ROB11(unused_sr[65]), .ROB12(unused_sr[66]), .ROB13(unused_sr[67]),
    .ROB14(unused_sr[68]), .ROB15(unused_sr[69]), .ROB16(unused_sr[70]), .ROB17(unused_sr[71]),
    .ROC0(unused_sr[72]), .ROC1(unused_sr[73]), .ROC2(unused_sr[74]), .ROC3(unused_sr[75]),
    .ROC4(unused_sr[76]), .ROC5(unused_sr[77]), .ROC6(unused_sr[78]), .ROC7(unused_sr[79]),
    .ROC8(unused_sr[80]), .ROC9(unused_sr[81]), .ROC10(unused_sr[82]), .ROC11(unused_sr[83]),
    .ROC12(unused_sr[84]), .ROC13(unused_sr[85]), .ROC14(unused_sr[86]), .ROC15(unused_sr[87]),
    .ROC16(unused_sr[88]), .ROC17(unused_sr[89]),
    .P0(p[0]), .P1(p[1]), .P2(p[2]), .P3(p[3]), .P4(p[4]), .P5(p[5]), .P6(p[6]), .P7(p[7]),
    .P8(p[8]), .P9(p[9]), .P10(p[10]), .P11(p[11]), .P12(p[12]), .P13(p[13]), .P14(p[14]),
    .P15(p[15]), .P16(p[16]), .P17(p[17]), .P18(p[18]), .P19(p[19]), .P20(p[20]),
    .P21(p[21]), .P22(p[22]), .P23(p[23]), .P24(p[24]), .P25(p[25]), .P26(p[26]),
    .P27(p[27]), .P28(p[28]), .P29(p[29]), .P30(p[30]), .P31(p[31]), .P32(p[32]),
    .P33(p[33]), .P34(p[34]), .P35(p[35]),
    .SIGNEDP(unused_signedp)
  );

endmodule
