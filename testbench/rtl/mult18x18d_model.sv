// MULT18X18D: a simulation model of the part of Lattice ECP5's MULT18X18D that
// rtl/kpa_mul_ecp5.sv uses, written from the behaviour the ECP5 sysDSP usage guide documents.
// Used only by the kpa_mul_ecp5 co-simulation (kpa_mul_ecp5_test.cc) and its lint.
//
// Modelled: the 18 x 18 product of A and B, each signed when its SIGNEDA / SIGNEDB is high,
// on P[35:0]; the input registers of A (with SIGNEDA) and of B (with SIGNEDB) and the output
// register, each on CLK0 with CE0 or absent ("NONE"). Not modelled, and refused at elaboration
// or asserted: the pipeline register, other clocks, clock enables and resets than CLK0 / CE0 /
// RST0, a reset, the C input, the shift and cascade ports (SRO*, RO* are driven 0).
// Lint: the module has the part's name, not the file's; and it takes the parameters and ports
// it does not act on so that instances elaborate unchanged.
/* verilator lint_off DECLFILENAME */
/* verilator lint_off UNUSEDPARAM */
/* verilator lint_off UNUSEDSIGNAL */
module MULT18X18D #(
  parameter string REG_INPUTA_CLK = "NONE",
  parameter string REG_INPUTA_CE = "CE0",
  parameter string REG_INPUTA_RST = "RST0",
  parameter string REG_INPUTB_CLK = "NONE",
  parameter string REG_INPUTB_CE = "CE0",
  parameter string REG_INPUTB_RST = "RST0",
  parameter string REG_INPUTC_CLK = "NONE",
  parameter string REG_INPUTC_CE = "CE0",
  parameter string REG_INPUTC_RST = "RST0",
  parameter string REG_PIPELINE_CLK = "NONE",
  parameter string REG_PIPELINE_CE = "CE0",
  parameter string REG_PIPELINE_RST = "RST0",
  parameter string REG_OUTPUT_CLK = "NONE",
  parameter string REG_OUTPUT_CE = "CE0",
  parameter string REG_OUTPUT_RST = "RST0",
  parameter string CLK0_DIV = "ENABLED",
  parameter string CLK1_DIV = "ENABLED",
  parameter string CLK2_DIV = "ENABLED",
  parameter string CLK3_DIV = "ENABLED",
  parameter string HIGHSPEED_CLK = "NONE",
  parameter string GSR = "ENABLED",
  parameter string CAS_MATCH_REG = "FALSE",
  parameter string SOURCEB_MODE = "B_SHIFT",
  parameter string MULT_BYPASS = "DISABLED",
  parameter string RESETMODE = "SYNC"
) (
  input  logic A0, A1, A2, A3, A4, A5, A6, A7, A8, A9, A10, A11, A12, A13, A14, A15, A16, A17, B0,
               B1, B2, B3, B4, B5, B6, B7, B8, B9, B10, B11, B12, B13, B14, B15, B16, B17, C0, C1,
               C2, C3, C4, C5, C6, C7, C8, C9, C10, C11, C12, C13, C14, C15, C16, C17, SIGNEDA,
               SIGNEDB, SOURCEA, SOURCEB, CLK0, CLK1, CLK2, CLK3, CE0, CE1, CE2, CE3, RST0, RST1,
               RST2, RST3, SRIA0, SRIA1, SRIA2, SRIA3, SRIA4, SRIA5, SRIA6, SRIA7, SRIA8, SRIA9,
               SRIA10, SRIA11, SRIA12, SRIA13, SRIA14, SRIA15, SRIA16, SRIA17, SRIB0, SRIB1, SRIB2,
               SRIB3, SRIB4, SRIB5, SRIB6, SRIB7, SRIB8, SRIB9, SRIB10, SRIB11, SRIB12, SRIB13,
               SRIB14, SRIB15, SRIB16, SRIB17,
  output logic SROA0, SROA1, SROA2, SROA3, SROA4, SROA5, SROA6, SROA7, SROA8, SROA9, SROA10, SROA11,
               SROA12, SROA13, SROA14, SROA15, SROA16, SROA17, SROB0, SROB1, SROB2, SROB3, SROB4,
               SROB5, SROB6, SROB7, SROB8, SROB9, SROB10, SROB11, SROB12, SROB13, SROB14, SROB15,
               SROB16, SROB17, ROA0, ROA1, ROA2, ROA3, ROA4, ROA5, ROA6, ROA7, ROA8, ROA9, ROA10,
               ROA11, ROA12, ROA13, ROA14, ROA15, ROA16, ROA17, ROB0, ROB1, ROB2, ROB3, ROB4, ROB5,
               ROB6, ROB7, ROB8, ROB9, ROB10, ROB11, ROB12, ROB13, ROB14, ROB15, ROB16, ROB17, ROC0,
               ROC1, ROC2, ROC3, ROC4, ROC5, ROC6, ROC7, ROC8, ROC9, ROC10, ROC11, ROC12, ROC13,
               ROC14, ROC15, ROC16, ROC17, P0, P1, P2, P3, P4, P5, P6, P7, P8, P9, P10, P11, P12,
               P13, P14, P15, P16, P17, P18, P19, P20, P21, P22, P23, P24, P25, P26, P27, P28, P29,
               P30, P31, P32, P33, P34, P35, SIGNEDP
);
/* verilator lint_on UNUSEDPARAM */

  // No localparams: scripts/fpga-report hands this module to read_slang as the part's
  // declaration (--blackboxed-module), and a blackbox's localparams would become parameters.
  if ((REG_INPUTA_CLK != "CLK0" && REG_INPUTA_CLK != "NONE") ||
      (REG_INPUTB_CLK != "CLK0" && REG_INPUTB_CLK != "NONE") ||
      (REG_OUTPUT_CLK != "CLK0" && REG_OUTPUT_CLK != "NONE") || REG_PIPELINE_CLK != "NONE" ||
      REG_INPUTC_CLK != "NONE" || REG_INPUTA_CE != "CE0" || REG_INPUTB_CE != "CE0" ||
      REG_OUTPUT_CE != "CE0" || MULT_BYPASS != "DISABLED") begin : g_not_modelled
    $error("MULT18X18D model: only CLK0 / CE0 input and output registers are modelled");
  end

  logic [17:0] a, b;
  assign a = {A17, A16, A15, A14, A13, A12, A11, A10, A9, A8, A7, A6, A5, A4, A3, A2, A1, A0};
  assign b = {B17, B16, B15, B14, B13, B12, B11, B10, B9, B8, B7, B6, B5, B4, B3, B2, B1, B0};

  logic [17:0] a_q, b_q;
  logic        sa_q, sb_q;
  always_ff @(posedge CLK0) begin
    if (CE0) begin
      a_q  <= a;
      sa_q <= SIGNEDA;
      b_q  <= b;
      sb_q <= SIGNEDB;
    end
  end

  logic        reg_a, reg_b, reg_p;  // which registers are on
  assign reg_a = (REG_INPUTA_CLK == "CLK0");
  assign reg_b = (REG_INPUTB_CLK == "CLK0");
  assign reg_p = (REG_OUTPUT_CLK == "CLK0");

  logic [17:0] a_m, b_m;
  logic        sa_m, sb_m;
  assign a_m  = reg_a ? a_q : a;
  assign sa_m = reg_a ? sa_q : SIGNEDA;
  assign b_m  = reg_b ? b_q : b;
  assign sb_m = reg_b ? sb_q : SIGNEDB;

  logic signed [36:0] a_ext, b_ext;  // 19 bits would do; 37 keeps the product exact
  logic [35:0]        prod, p_q;
  assign a_ext = sa_m ? 37'($signed(a_m)) : 37'(a_m);
  assign b_ext = sb_m ? 37'($signed(b_m)) : 37'(b_m);
  assign prod  = 36'(a_ext * b_ext);

  always_ff @(posedge CLK0) begin
    if (CE0) p_q <= prod;
  end

  logic [35:0] p;
  logic        signedp_q;
  always_ff @(posedge CLK0) begin
    if (CE0) signedp_q <= sa_m || sb_m;
  end
  assign p = reg_p ? p_q : prod;
  assign {P35, P34, P33, P32, P31, P30, P29, P28, P27, P26, P25, P24, P23, P22, P21, P20, P19, P18,
          P17, P16, P15, P14, P13, P12, P11, P10, P9, P8, P7, P6, P5, P4, P3, P2, P1, P0} = p;
  assign SIGNEDP = reg_p ? signedp_q : (sa_m || sb_m);
  assign {SROA17, SROA16, SROA15, SROA14, SROA13, SROA12, SROA11, SROA10, SROA9, SROA8, SROA7,
          SROA6, SROA5, SROA4, SROA3, SROA2, SROA1, SROA0} = 18'b0;
  assign {SROB17, SROB16, SROB15, SROB14, SROB13, SROB12, SROB11, SROB10, SROB9, SROB8, SROB7,
          SROB6, SROB5, SROB4, SROB3, SROB2, SROB1, SROB0} = 18'b0;
  assign {ROA17, ROA16, ROA15, ROA14, ROA13, ROA12, ROA11, ROA10, ROA9, ROA8, ROA7, ROA6, ROA5,
          ROA4, ROA3, ROA2, ROA1, ROA0} = 18'b0;
  assign {ROB17, ROB16, ROB15, ROB14, ROB13, ROB12, ROB11, ROB10, ROB9, ROB8, ROB7, ROB6, ROB5,
          ROB4, ROB3, ROB2, ROB1, ROB0} = 18'b0;
  assign {ROC17, ROC16, ROC15, ROC14, ROC13, ROC12, ROC11, ROC10, ROC9, ROC8, ROC7, ROC6, ROC5,
          ROC4, ROC3, ROC2, ROC1, ROC0} = 18'b0;

  a_no_reset: assert property (@(posedge CLK0) !RST0);

endmodule
/* verilator lint_on UNUSEDSIGNAL */
/* verilator lint_on DECLFILENAME */
