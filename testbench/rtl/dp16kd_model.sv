// DP16KD: a simulation model of the part of Lattice ECP5's DP16KD block RAM that
// rtl/kpa_ram_ecp5.sv uses, written from the behaviour the ECP5 memory usage guide documents.
// Used only by the kpa_ram_ecp5 co-simulation (kpa_ram_ecp5_test.cc) and its lint.
//
// Modelled: equal data widths on both ports (18, 9, 4, 2 or 1); 16 Kbit of data (plus the
// parity bits of the x9 and x18 modes) as 1024 rows of 18 bits, the row on AD[13:4] and the
// word within it on the address pins below, down to AD[0] in x1 mode (x18: AD[1:0] are the
// byte enables of a write); a write when CE and WE are high; a read when CE is high and WE low,
// into the read latch that the outputs show with REGMODE NOREG; with REGMODE OUTREG the output
// register loads the latch on every clock that OCE is high. Not modelled, and refused at
// elaboration or asserted: chip-select decoding other than "0b000" with CS pins low, resets,
// mixed widths, and a read of a row that the other port writes in the same cycle (the part
// leaves that read undefined).
// Lint: the module has the part's name, not the file's; and it takes the parameters it does not
// act on (resets, write modes, GSR) so that instances elaborate unchanged.
// No localparams: scripts/fpga-report hands this module to read_slang as the part's declaration
// (--blackboxed-module), and a blackbox's localparams would become parameters.
/* verilator lint_off DECLFILENAME */
/* verilator lint_off UNUSEDPARAM */
module DP16KD #(
  parameter int    DATA_WIDTH_A = 18,
  parameter int    DATA_WIDTH_B = 18,
  parameter string REGMODE_A = "NOREG",
  parameter string REGMODE_B = "NOREG",
  parameter string RESETMODE = "SYNC",
  parameter string ASYNC_RESET_RELEASE = "SYNC",
  parameter string CSDECODE_A = "0b000",
  parameter string CSDECODE_B = "0b000",
  parameter string WRITEMODE_A = "NORMAL",
  parameter string WRITEMODE_B = "NORMAL",
  parameter string GSR = "ENABLED"
) (
/* verilator lint_on UNUSEDPARAM */
  input  logic CLKA, CEA, OCEA, WEA, RSTA,
  input  logic CSA0, CSA1, CSA2,
  input  logic ADA0, ADA1, ADA2, ADA3, ADA4, ADA5, ADA6, ADA7, ADA8, ADA9, ADA10, ADA11, ADA12,
                ADA13,
  input  logic DIA0, DIA1, DIA2, DIA3, DIA4, DIA5, DIA6, DIA7, DIA8, DIA9, DIA10, DIA11, DIA12,
               DIA13, DIA14, DIA15, DIA16, DIA17,
  input  logic CLKB, CEB, OCEB, WEB, RSTB,
  input  logic CSB0, CSB1, CSB2,
  input  logic ADB0, ADB1, ADB2, ADB3, ADB4, ADB5, ADB6, ADB7, ADB8, ADB9, ADB10, ADB11, ADB12,
                ADB13,
  input  logic DIB0, DIB1, DIB2, DIB3, DIB4, DIB5, DIB6, DIB7, DIB8, DIB9, DIB10, DIB11, DIB12,
               DIB13, DIB14, DIB15, DIB16, DIB17,
  output logic DOA0, DOA1, DOA2, DOA3, DOA4, DOA5, DOA6, DOA7, DOA8, DOA9, DOA10, DOA11, DOA12,
               DOA13, DOA14, DOA15, DOA16, DOA17,
  output logic DOB0, DOB1, DOB2, DOB3, DOB4, DOB5, DOB6, DOB7, DOB8, DOB9, DOB10, DOB11, DOB12,
               DOB13, DOB14, DOB15, DOB16, DOB17
);

  if (DATA_WIDTH_A != DATA_WIDTH_B || !(DATA_WIDTH_A inside {18, 9, 4, 2, 1}))
  begin : g_bad_width
    $error("DP16KD model: widths %0d and %0d are not modelled", DATA_WIDTH_A, DATA_WIDTH_B);
  end
  if (CSDECODE_A != "0b000" || CSDECODE_B != "0b000") begin : g_bad_cs
    $error("DP16KD model: only CSDECODE 0b000 is modelled");
  end

  logic [17:0] mem_q [1024];

  logic [13:0] ada, adb;
  logic [17:0] dia, dib;
  assign ada = {ADA13, ADA12, ADA11, ADA10, ADA9, ADA8, ADA7, ADA6, ADA5, ADA4, ADA3, ADA2, ADA1,
                ADA0};
  assign adb = {ADB13, ADB12, ADB11, ADB10, ADB9, ADB8, ADB7, ADB6, ADB5, ADB4, ADB3, ADB2, ADB1,
                ADB0};
  assign dia = {DIA17, DIA16, DIA15, DIA14, DIA13, DIA12, DIA11, DIA10, DIA9, DIA8, DIA7, DIA6,
                DIA5, DIA4, DIA3, DIA2, DIA1, DIA0};
  assign dib = {DIB17, DIB16, DIB15, DIB14, DIB13, DIB12, DIB11, DIB10, DIB9, DIB8, DIB7, DIB6,
                DIB5, DIB4, DIB3, DIB2, DIB1, DIB0};

  // The bits of a row that address ad selects.
  function automatic logic [17:0] lane_mask(logic [3:0] ad);
    case (DATA_WIDTH_A)
      18:      lane_mask = {{9{ad[1]}}, {9{ad[0]}}};  // byte enables
      9:       lane_mask = 18'h1ff << (9 * int'(ad[3]));
      4:       lane_mask = 18'hf << (4 * int'(ad[3:2]));
      2:       lane_mask = 18'h3 << (2 * int'(ad[3:1]));
      default: lane_mask = 18'h1 << int'(ad[3:0]);
    endcase
  endfunction
  function automatic int lane_shift(logic [3:0] ad);
    case (DATA_WIDTH_A)
      18:      lane_shift = 0;
      9:       lane_shift = 9 * int'(ad[3]);
      4:       lane_shift = 4 * int'(ad[3:2]);
      2:       lane_shift = 2 * int'(ad[3:1]);
      default: lane_shift = int'(ad[3:0]);
    endcase
  endfunction

  logic [17:0] lat_a_q, lat_b_q, out_a_q, out_b_q;
  logic        sel_a, sel_b;
  assign sel_a = !CSA0 && !CSA1 && !CSA2;
  assign sel_b = !CSB0 && !CSB1 && !CSB2;

  always_ff @(posedge CLKA) begin
    if (CEA && sel_a) begin
      if (WEA) begin
        mem_q[ada[13:4]] <= (mem_q[ada[13:4]] & ~lane_mask(ada[3:0])) |
                            ((dia << lane_shift(ada[3:0])) & lane_mask(ada[3:0]));
      end else begin
        lat_a_q <= (mem_q[ada[13:4]] >> lane_shift(ada[3:0])) & ((18'h1 << DATA_WIDTH_A) - 18'h1);
      end
    end
    if (OCEA) out_a_q <= lat_a_q;
  end

  always_ff @(posedge CLKB) begin
    if (CEB && sel_b) begin
      if (WEB) begin
        mem_q[adb[13:4]] <= (mem_q[adb[13:4]] & ~lane_mask(adb[3:0])) |
                            ((dib << lane_shift(adb[3:0])) & lane_mask(adb[3:0]));
      end else begin
        lat_b_q <= (mem_q[adb[13:4]] >> lane_shift(adb[3:0])) & ((18'h1 << DATA_WIDTH_A) - 18'h1);
      end
    end
    if (OCEB) out_b_q <= lat_b_q;
  end

  logic [17:0] doa, dob;
  assign doa = (REGMODE_A == "OUTREG") ? out_a_q : lat_a_q;
  assign dob = (REGMODE_B == "OUTREG") ? out_b_q : lat_b_q;
  assign {DOA17, DOA16, DOA15, DOA14, DOA13, DOA12, DOA11, DOA10, DOA9, DOA8, DOA7, DOA6, DOA5,
          DOA4, DOA3, DOA2, DOA1, DOA0} = doa;
  assign {DOB17, DOB16, DOB15, DOB14, DOB13, DOB12, DOB11, DOB10, DOB9, DOB8, DOB7, DOB6, DOB5,
          DOB4, DOB3, DOB2, DOB1, DOB0} = dob;

  a_no_reset: assert property (@(posedge CLKA) !RSTA && !RSTB);
  a_no_collision: assert property (@(posedge CLKB)
    !(CEA && WEA && sel_a && CEB && !WEB && sel_b && ada[13:4] == adb[13:4] &&
      (lane_mask(ada[3:0]) & lane_mask(adb[3:0])) != 18'h0));

endmodule
/* verilator lint_on DECLFILENAME */
