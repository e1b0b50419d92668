// kpa_describe_brief: the 256 rotated-BRIEF tests of one keypoint on its 37x37 blurred window.
//
// Test t compares the window pixels at the rotated pattern points 2t and 2t+1 of the angle
// bin (the generated table, points 2t and 2t+1 of bin b at line b*256+t, XXYY each):
// bit t of the descriptor (bit t % 8 of byte t / 8) is 1 iff I(p_2t) < I(p_2t+1), as
// hls::BriefDescriptor. One test a clock: the table is read one test (two points) a clock,
// from a read port of the shared table kpa_describe_pattern (outside this module), and the
// window has one read port per point (two copies of the window memory, outside too).
//
// The window memory holds each blurred window row as kpa_describe_blur wrote it: row r
// (0..36) at words 6r .. 6r+4 of its bank (bank * 256 + 6r + k), column c at byte c mod 8 of
// word c / 8.
//
// 32 bins use the even bins of the 64-bin table (bin b of 32 is bin 2b of 64; see
// kpa_describe_pattern), so one table serves both.
//
// Pipeline (9 stages; every block RAM output is registered once more before logic uses it):
// table read, its register, pattern point -> window row and column, the row's first word,
// word address, window read, its register, byte select, compare and shift. start_i to done_o:
// 256 + 9 cycles.
module kpa_describe_brief (
  input  logic         clk_i,
  input  logic         rst_ni,
  input  logic         start_i,    // accepted when !busy_o
  input  logic         bins64_i,
  input  logic [5:0]   bin_i,
  input  logic         bank_i,     // window bank
  output logic         busy_o,
  output logic         done_o,     // one pulse; desc_o valid from then until the next start
  output logic [255:0] desc_o,     // bit t = test t
  // Pattern table read (kpa_describe_pattern, read latency 1): {bin of 64, test}.
  output logic [13:0]  pat_addr_o,
  input  logic [31:0]  pat_data_i,   // point 2t in bits 15:0, point 2t+1 in bits 31:16
  // Window memory reads (two copies, read latency 1).
  output logic         win_re_o,
  output logic [8:0]   win_raddr0_o,
  output logic [8:0]   win_raddr1_o,
  input  logic [63:0]  win_rdata0_i,
  input  logic [63:0]  win_rdata1_i
);

  localparam int unsigned Radius = 18;  // kPatternRadius: window row/column of the keypoint

  // ------------------------------------------------------------------------------------------
  // Issue: test t = 0..255, one a clock.
  // ------------------------------------------------------------------------------------------
  logic       issue_q;
  logic [7:0] t_q;
  logic [5:0] pbin_q;  // bin in the 64-bin table
  logic       bank_q;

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

  // Stage 1: the two points of test t (the table's block RAM output, pat_data_i); stage 2:
  // registered again, after the multiplexer over the table's block RAMs and the route from the
  // table, which the other engine shares.
  logic [15:0] pt2_q [2];
  assign pat_addr_o = {pbin_q, t_q};
  always_ff @(posedge clk_i) begin
    pt2_q[0] <= pat_data_i[15:0];
    pt2_q[1] <= pat_data_i[31:16];
  end

  // Per point p: stage 3 window row and column, stage 4 the row's first word, stage 5 word
  // address and byte select, stage 6 window data (block RAM output), stage 7 registered again,
  // stage 8 the pixel.
  logic [5:0]  row3_q [2], col3_q [2];
  logic [5:0]  pos4_q [2];
  logic [7:0]  word4_q [2];
  logic [8:0]  addr5_q [2];
  logic [2:0]  sel5_q [2], sel6_q [2], sel7_q [2];
  logic [63:0] rdata6 [2], rdata7_q [2];
  logic [7:0]  pix8_q [2];

  assign rdata6[0] = win_rdata0_i;
  assign rdata6[1] = win_rdata1_i;

  for (genvar p = 0; p < 2; p++) begin : g_point
    always_ff @(posedge clk_i) begin
      row3_q[p]   <= 6'(pt2_q[p][7:0] + 8'(Radius));   // y
      col3_q[p]   <= 6'(pt2_q[p][15:8] + 8'(Radius));  // x
      pos4_q[p]   <= col3_q[p];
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
