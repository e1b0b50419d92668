// kpa_describe_brief: the 256 rotated-BRIEF tests of one keypoint on its 37x37 blurred window.
//
// Test t compares the window pixels at the rotated pattern points 2t and 2t+1 of the angle
// bin (the generated table, point i of bin b at line b*512+i, XXYY = signed int8 x, y):
// bit t of the descriptor (bit t % 8 of byte t / 8) is 1 iff I(p_2t) < I(p_2t+1), as
// hls::BriefDescriptor. One test a clock: the table is read at two points a clock (a ROM with
// two read ports) and the window has one read port per point (two copies of the window
// memory, outside this module).
//
// The window memory holds the 64-bit words of each window row as they came from memory:
// row r (0..36) at words 6r .. 6r+5 of its bank (bank * 256 + 6r + k), its first pixel
// (column 0) at byte a_r of word 0, a_r = (align_i + r * stride_i) mod 8 (the row's start
// address mod 8; stride_i = the row stride mod 8).
//
// 32 bins use the even bins of the 64-bin table: bin b of 32 stands for the same angle
// (b * 11.25 degrees) as bin 2b of 64, and the generated tables agree (hls_stage_test
// Tables.ThirtyTwoBinPatternIsTheEvenBinsOfTheSixtyFourBinPattern); the simulation reads
// PatternFile32 and stops if it differs from the even bins of PatternFile64. This saves the
// 16 block RAMs of a second table.
//
// Pipeline (9 stages; every block RAM output is registered once more before logic uses it):
// table read, its register, pattern point -> window row and column, byte position in the row,
// word address, window read, its register, byte select, compare and shift. start_i to done_o:
// 256 + 9 cycles.
module kpa_describe_brief #(
  parameter PatternFile64 = "kpa_pattern64.memh",  // untyped: Yosys reads no string type
  parameter PatternFile32 = "kpa_pattern32.memh"
) (
  input  logic         clk_i,
  input  logic         rst_ni,
  input  logic         start_i,    // accepted when !busy_o
  input  logic         bins64_i,
  input  logic [5:0]   bin_i,
  input  logic         bank_i,     // window bank
  input  logic [2:0]   align_i,    // byte offset of window row 0, column 0 in its first word
  input  logic [2:0]   stride_i,   // row stride mod 8
  output logic         busy_o,
  output logic         done_o,     // one pulse; desc_o valid from then until the next start
  output logic [255:0] desc_o,     // bit t = test t
  // Window memory reads (two copies, read latency 1).
  output logic         win_re_o,
  output logic [8:0]   win_raddr0_o,
  output logic [8:0]   win_raddr1_o,
  input  logic [63:0]  win_rdata0_i,
  input  logic [63:0]  win_rdata1_i
);

  localparam int unsigned Radius = 18;  // kPatternRadius: window row/column of the keypoint

  // ------------------------------------------------------------------------------------------
  // The pattern table (ROM, two read ports).
  // ------------------------------------------------------------------------------------------
  logic [15:0] pattern_q [64 * 512];

  initial begin
`ifndef SYNTHESIS
    // $readmemh only warns about a missing file; a missing table is an error.
    begin : check_files
      int fd64, fd32;
      fd64 = $fopen(PatternFile64, "r");
      fd32 = $fopen(PatternFile32, "r");
      if (fd64 == 0 || fd32 == 0)
        $fatal(1, "pattern table %s or %s not found", PatternFile64, PatternFile32);
      $fclose(fd64);
      $fclose(fd32);
    end
`endif
    $readmemh(PatternFile64, pattern_q);
`ifndef SYNTHESIS
    begin : check32
      logic [15:0] pattern32 [32 * 512];
      $readmemh(PatternFile32, pattern32);
      for (int b = 0; b < 32; b++) begin
        for (int i = 0; i < 512; i++) begin
          if (pattern32[b * 512 + i] != pattern_q[2 * b * 512 + i])
            $fatal(1, "%s bin %0d point %0d is not bin %0d of %s", PatternFile32, b, i, 2 * b,
                   PatternFile64);
        end
      end
    end
`endif
  end

  // ------------------------------------------------------------------------------------------
  // Issue: test t = 0..255, one a clock.
  // ------------------------------------------------------------------------------------------
  logic       issue_q;
  logic [7:0] t_q;
  logic [5:0] pbin_q;  // bin in the 64-bin table
  logic       bank_q;
  logic [2:0] align_q, stride_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      issue_q <= 1'b0;
      t_q     <= '0;
    end else if (start_i && !busy_o) begin
      issue_q <= 1'b1;
      t_q     <= '0;
    end else if (issue_q) begin
      t_q <= t_q + 1'b1;
      if (t_q == 8'd255) issue_q <= 1'b0;
    end
  end

  always_ff @(posedge clk_i) begin
    if (start_i && !busy_o) begin
      pbin_q   <= bins64_i ? bin_i : {bin_i[4:0], 1'b0};
      bank_q   <= bank_i;
      align_q  <= align_i;
      stride_q <= stride_i;
    end
  end

  // Valid and last-test flags of stages 1..8.
  logic [8:1] v_q, l_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      v_q <= '0;
      l_q <= '0;
    end else begin
      v_q <= {v_q[7:1], issue_q};
      l_q <= {l_q[7:1], issue_q && t_q == 8'd255};
    end
  end

  // Stage 1: the two points of test t (block RAM output); stage 2: registered again, after the
  // multiplexer over the table's block RAMs.
  logic [15:0] pt1_q [2], pt2_q [2];
  always_ff @(posedge clk_i) begin
    pt1_q[0] <= pattern_q[{pbin_q, t_q, 1'b0}];
    pt1_q[1] <= pattern_q[{pbin_q, t_q, 1'b1}];
    pt2_q    <= pt1_q;
  end

  // Per point p: stage 3 window row and column and the row's alignment a_r, stage 4 byte
  // position in the row and the row's first word, stage 5 word address and byte select,
  // stage 6 window data (block RAM output), stage 7 registered again, stage 8 the pixel.
  logic [5:0]  row3_q [2], col3_q [2];
  logic [2:0]  ra3_q [2];
  logic [5:0]  pos4_q [2];
  logic [7:0]  word4_q [2];
  logic [8:0]  addr5_q [2];
  logic [2:0]  sel5_q [2], sel6_q [2], sel7_q [2];
  logic [63:0] rdata6 [2], rdata7_q [2];
  logic [7:0]  pix8_q [2];

  assign rdata6[0] = win_rdata0_i;
  assign rdata6[1] = win_rdata1_i;

  for (genvar p = 0; p < 2; p++) begin : g_point
    logic [2:0] r_lo;     // window row mod 8 = y + 18 mod 8
    logic [2:0] row_mul;  // r * stride mod 8, as shifts and adds (no multiplier)

    assign r_lo    = pt2_q[p][2:0] + 3'(Radius);
    assign row_mul = (r_lo[0] ? stride_q : 3'd0) + (r_lo[1] ? {stride_q[1:0], 1'b0} : 3'd0) +
                     (r_lo[2] ? {stride_q[0], 2'b0} : 3'd0);

    always_ff @(posedge clk_i) begin
      row3_q[p]   <= 6'(pt2_q[p][7:0] + 8'(Radius));   // y
      col3_q[p]   <= 6'(pt2_q[p][15:8] + 8'(Radius));  // x
      ra3_q[p]    <= align_q + row_mul;
      pos4_q[p]   <= col3_q[p] + 6'(ra3_q[p]);
      word4_q[p]  <= {row3_q[p], 2'b0} + {1'b0, row3_q[p], 1'b0};  // 6r
      addr5_q[p]  <= {bank_q, word4_q[p] + 8'(pos4_q[p][5:3])};
      sel5_q[p]   <= pos4_q[p][2:0];
      sel6_q[p]   <= sel5_q[p];
      sel7_q[p]   <= sel6_q[p];
      rdata7_q[p] <= rdata6[p];
      pix8_q[p]   <= rdata7_q[p][8 * sel7_q[p] +: 8];
    end
  end

  assign win_re_o     = v_q[5];
  assign win_raddr0_o = addr5_q[0];
  assign win_raddr1_o = addr5_q[1];

  // Stage 9: compare and shift in.
  logic [255:0] desc_q;
  logic         done_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      done_q <= 1'b0;
    end else begin
      done_q <= v_q[8] && l_q[8];
    end
  end

  always_ff @(posedge clk_i) begin
    if (v_q[8]) desc_q <= {pix8_q[0] < pix8_q[1], desc_q[255:1]};
  end

  assign busy_o = issue_q || (v_q != '0) || done_q;
  assign done_o = done_q;
  assign desc_o = desc_q;

`ifndef SYNTHESIS
  // Every rotated point lies inside the 37x37 window (the generator checks the radius).
  logic [5:0] row3_0, col3_0, row3_1, col3_1;
  assign row3_0 = row3_q[0];
  assign col3_0 = col3_q[0];
  assign row3_1 = row3_q[1];
  assign col3_1 = col3_q[1];
  a_in_window: assert property (@(posedge clk_i) disable iff (!rst_ni)
      v_q[3] |-> (row3_0 <= 6'(2 * Radius) && col3_0 <= 6'(2 * Radius) &&
                  row3_1 <= 6'(2 * Radius) && col3_1 <= 6'(2 * Radius)));
  a_one_job: assert property (@(posedge clk_i) disable iff (!rst_ni)
      start_i |-> !busy_o);
`endif

endmodule
