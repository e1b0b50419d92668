// kpa_fast: the window, NMS and ORB border drop of FAST-9 on one level, around a score unit.
//
// The level's pixels arrive in raster order, at most one a cycle, with no back-pressure. A
// 7-line window (six line buffers in one 48-bit RAM plus a 7x7 register window) gives the
// window centre and its circle on the score port (sc_*), a FAST score unit's input
// (kpa_fast_score, outside: kpa_detect gives some score units two levels, see there); the
// scores come back on the t_* port a fixed latency later, with the tag they were sent with.
// Scores form a second raster, T(x, y) = score of pixel (x-3, y-3) (0 outside the FAST margin
// of 3 pixels, and for non-corners), which goes through a 3-line window (two score line
// buffers in one 16-bit RAM). A candidate is the centre of that window when its score is
// strictly greater than its eight neighbours' (cv::FAST's rule) and it lies at least 31 pixels
// from every level border (KeyPointsFilter::runByImageBorder with 31).
//
// Both RAMs' outputs are registered before any use (read latency 2), so that a block RAM's
// clock-to-output and its route are the whole of a path. A column is read again a row after it
// was written back, at least width cycles later; the write-back two cycles after the read is in
// time for widths of 3 or more (narrower levels have no FAST score and no candidate).
//
// Candidates leave in raster order, at most one every two cycles (two horizontal neighbours
// cannot both be strict maxima). Latency from a pixel to the candidate it completes: 18 cycles
// with kpa_fast_score's 10. The last candidate of a level (y <= H-32) is complete 28 rows
// before the level ends, so no flush is needed. complete_o tells that exactly width*height
// pixels arrived since start_i. width_i and height_i are held from start_i to the end of the
// level (kpa_raster_pos takes them at start_i; the border drop's limits are registered from
// them on every cycle).
module kpa_fast #(
  parameter int unsigned MaxWidth = 1920,
  localparam int unsigned CoordWidth = 11
) (
  input  logic                  clk_i,
  input  logic                  rst_ni,
  input  logic [CoordWidth-1:0] width_i,
  input  logic [CoordWidth-1:0] height_i,
  input  logic                  start_i,
  input  logic                  in_valid_i,
  input  logic [7:0]            in_pix_i,
  // To the score unit: a window centre, its circle, the FAST margin mask, the tag.
  output logic                  sc_valid_o,
  output logic [7:0]            sc_centre_o,
  output logic [16*8-1:0]       sc_circle_o,  // circle pixel j at [8*j +: 8]
  output logic                  sc_mask_o,
  output logic [2*CoordWidth:0] sc_tag_o,     // {border, y, x}
  // From the score unit: the score of a window sent, and its tag.
  input  logic                  t_valid_i,
  input  logic [7:0]            t_score_i,
  input  logic [2*CoordWidth:0] t_tag_i,
  output logic                  cand_valid_o,
  output logic [CoordWidth-1:0] cand_x_o,
  output logic [CoordWidth-1:0] cand_y_o,
  output logic [7:0]            cand_score_o,
  output logic                  complete_o,
  output logic                  overrun_o   // a pixel arrived after the level was complete
);

  localparam int unsigned AddrWidth = $clog2(MaxWidth);
  localparam int unsigned EdgeThreshold = 31;  // ORB edgeThreshold
  localparam int unsigned NmsDelay = 4;         // centre of the NMS window behind its newest T

  // ------------------------------------------------------------------------------------------
  // Position of the arriving pixel.
  // ------------------------------------------------------------------------------------------
  logic [CoordWidth-1:0] x_pos, y_pos;
  logic                  last_col, last_row;
  logic                  take;       // a pixel of the level arrives
  logic                  done_q;     // all width*height pixels have arrived
  logic                  overrun_q;

  assign take       = in_valid_i && !done_q && !start_i;
  assign complete_o = done_q;
  assign overrun_o  = overrun_q;

  // A pixel that comes with start_i is not part of the level.
  kpa_raster_pos #(.CoordWidth(CoordWidth)) u_pos (
    .clk_i,
    .rst_ni,
    .width_i,
    .height_i,
    .start_i,
    .advance_i (take),
    .x_o       (x_pos),
    /* verilator lint_off PINCONNECTEMPTY */
    .x_p1_o    (),  // x + 1 is not used here
    /* verilator lint_on PINCONNECTEMPTY */
    .y_o       (y_pos),
    .last_col_o(last_col),
    .last_row_o(last_row)
  );

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      done_q    <= 1'b0;
      overrun_q <= 1'b0;
    end else if (start_i) begin
      done_q    <= 1'b0;
      overrun_q <= 1'b0;
    end else if (in_valid_i) begin
      if (done_q) overrun_q <= 1'b1;
      else if (last_col && last_row) done_q <= 1'b1;
    end
  end

  // ------------------------------------------------------------------------------------------
  // Stages A and C -> B: six pixel line buffers, read at the arriving column; the RAM's output
  // register (col_q, OutReg: read latency 2) is stage C, and the column is written back from it.
  // The RAM reads x_pos on every cycle, pixel or not, and col_q is used only in a pixel's stage
  // C: the level's input valid does not reach the block RAMs' enables (a route to each of them).
  // x_pos is always a column of the level, and it never equals the column written back (c_x_q,
  // two pixels or a row's wrap behind) for levels of 3 columns or more.
  // ------------------------------------------------------------------------------------------
  logic                  a_valid_q, c_valid_q;
  logic [7:0]            a_pix_q, c_pix_q;
  logic [CoordWidth-1:0] a_x_q, a_y_q, c_x_q, c_y_q;
  logic [47:0]           col_q;  // rows y-6 (bits 7:0) .. y-1 (bits 47:40) of column c_x_q

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      a_valid_q <= 1'b0;
      c_valid_q <= 1'b0;
    end else begin
      a_valid_q <= take;
      c_valid_q <= a_valid_q;
    end
  end

  // The border drop of the NMS centre: 31 <= x-4 <= W-32 and 31 <= y-4 <= H-32 for the T
  // position (x, y) of the newest score, which is the position of the pixel that completed it.
  // The two bounds of each axis are compared on a_x_q and a_y_q, whose only other load is the
  // next pipeline register (c_x_q, c_y_q feed the pixel line buffer's write address, which the
  // placer keeps by that RAM), into c_bx_q and c_by_q; their AND (b_border_q) travels with the
  // score as a bit of its tag, and out of the score unit down the NMS stages (n_border_q). The
  // limits W-28 and H-28 are held in registers (negative, bit CoordWidth set, for sizes below
  // 28), so that one comparison a bound lies between flip-flops. Levels of 62 pixels or less
  // keep nothing.
  localparam int unsigned HiMargin = EdgeThreshold + 1 - NmsDelay;
  logic [CoordWidth:0] x_lim_q, y_lim_q;
  logic                c_bx_q, c_by_q;

  always_ff @(posedge clk_i) begin
    a_pix_q <= in_pix_i;
    a_x_q   <= x_pos;
    a_y_q   <= y_pos;
    c_pix_q <= a_pix_q;
    c_x_q   <= a_x_q;
    c_y_q   <= a_y_q;
    x_lim_q <= {1'b0, width_i} - (CoordWidth + 1)'(HiMargin);
    y_lim_q <= {1'b0, height_i} - (CoordWidth + 1)'(HiMargin);
    c_bx_q  <= (a_x_q >= CoordWidth'(EdgeThreshold + NmsDelay)) && !x_lim_q[CoordWidth] &&
               ({1'b0, a_x_q} <= x_lim_q);
    c_by_q  <= (a_y_q >= CoordWidth'(EdgeThreshold + NmsDelay)) && !y_lim_q[CoordWidth] &&
               ({1'b0, a_y_q} <= y_lim_q);
  end

  kpa_ram #(.Width(48), .Depth(MaxWidth), .OutReg(1'b1)) u_pix_lines (
    .clk_i,
    .we_i   (c_valid_q),
    .waddr_i(c_x_q[AddrWidth-1:0]),
    .wdata_i({c_pix_q, col_q[47:8]}),
    .re_i   (1'b1),
    .raddr_i(x_pos[AddrWidth-1:0]),
    .rdata_o(col_q)
  );

  // ------------------------------------------------------------------------------------------
  // Stage B: 7x7 window; win_q[c][r] is pixel (x-6+c, y-6+r) of the newest pixel (x, y).
  // ------------------------------------------------------------------------------------------
  logic [7:0]            win_q [7][7];
  logic                  b_valid_q;
  logic [CoordWidth-1:0] b_x_q, b_y_q;
  logic                  b_border_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) b_valid_q <= 1'b0;
    else b_valid_q <= c_valid_q;
  end

  always_ff @(posedge clk_i) begin
    if (c_valid_q) begin
      for (int c = 0; c < 6; c++) begin
        for (int r = 0; r < 7; r++) win_q[c][r] <= win_q[c+1][r];
      end
      for (int r = 0; r < 6; r++) win_q[6][r] <= col_q[8*r +: 8];
      win_q[6][6] <= c_pix_q;
    end
    b_x_q      <= c_x_q;
    b_y_q      <= c_y_q;
    b_border_q <= c_bx_q && c_by_q;
  end

  // Bresenham circle of radius 3 in cv::FAST's order, as (dx, dy) from the centre (3, 3).
  logic [16*8-1:0] circle;
  assign circle = {win_q[2][6], win_q[1][5], win_q[0][4], win_q[0][3],
                   win_q[0][2], win_q[1][1], win_q[2][0], win_q[3][0],
                   win_q[4][0], win_q[5][1], win_q[6][2], win_q[6][3],
                   win_q[6][4], win_q[5][5], win_q[4][6], win_q[3][6]};

  // The centre (x-3, y-3) is inside the FAST margin [3, W-4] x [3, H-4] exactly when x >= 6
  // and y >= 6 (x <= W-1 and y <= H-1 always hold).
  logic b_mask;
  assign b_mask = (b_x_q >= CoordWidth'(6)) && (b_y_q >= CoordWidth'(6));

  logic                  t_valid;
  logic [7:0]            t_score;
  logic [CoordWidth-1:0] t_x, t_y;
  logic                  t_border;

  assign sc_valid_o  = b_valid_q;
  assign sc_centre_o = win_q[3][3];
  assign sc_circle_o = circle;
  assign sc_mask_o   = b_mask;
  assign sc_tag_o    = {b_border_q, b_y_q, b_x_q};
  assign t_valid     = t_valid_i;
  assign t_score     = t_score_i;
  assign {t_border, t_y, t_x} = t_tag_i;

  // ------------------------------------------------------------------------------------------
  // Score raster T: two score line buffers, read at the arriving column; the RAM's output
  // register (tcol_q, OutReg: read latency 2) is stage V, and the column is written back from it.
  // ------------------------------------------------------------------------------------------
  logic                  u_valid_q, v_valid_q;
  logic [7:0]            u_score_q, v_score_q;
  logic [CoordWidth-1:0] u_x_q, u_y_q, v_x_q, v_y_q;
  logic                  u_border_q, v_border_q;
  logic [15:0]           tcol_q;  // T rows y-2 (bits 7:0) and y-1 (bits 15:8) of column v_x_q

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      u_valid_q <= 1'b0;
      v_valid_q <= 1'b0;
    end else begin
      u_valid_q <= t_valid;
      v_valid_q <= u_valid_q;
    end
  end

  always_ff @(posedge clk_i) begin
    u_score_q  <= t_score;
    u_x_q      <= t_x;
    u_y_q      <= t_y;
    u_border_q <= t_border;
    v_score_q  <= u_score_q;
    v_x_q      <= u_x_q;
    v_y_q      <= u_y_q;
    v_border_q <= u_border_q;
  end

  kpa_ram #(.Width(16), .Depth(MaxWidth), .OutReg(1'b1)) u_score_lines (
    .clk_i,
    .we_i   (v_valid_q),
    .waddr_i(v_x_q[AddrWidth-1:0]),
    .wdata_i({v_score_q, tcol_q[15:8]}),
    .re_i   (t_valid),
    .raddr_i(t_x[AddrWidth-1:0]),
    .rdata_o(tcol_q)
  );

  // 3x3 window of T; nw_q[c][r] is T(x-2+c, y-2+r) of the newest T at (x, y).
  logic [7:0]            nw_q [3][3];
  logic                  n_valid_q;
  logic [CoordWidth-1:0] n_x_q, n_y_q;
  logic                  n_border_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) n_valid_q <= 1'b0;
    else n_valid_q <= v_valid_q;
  end

  always_ff @(posedge clk_i) begin
    if (v_valid_q) begin
      for (int c = 0; c < 2; c++) begin
        for (int r = 0; r < 3; r++) nw_q[c][r] <= nw_q[c+1][r];
      end
      nw_q[2][0] <= tcol_q[7:0];
      nw_q[2][1] <= tcol_q[15:8];
      nw_q[2][2] <= v_score_q;
    end
    n_x_q      <= v_x_q;
    n_y_q      <= v_y_q;
    n_border_q <= v_border_q;
  end

  // ------------------------------------------------------------------------------------------
  // Non-maximum suppression and border drop. The centre is pixel (x-4, y-4).
  // ------------------------------------------------------------------------------------------
  // The eight strict-maximum comparisons are registered (gt_q) before their AND, with the
  // window's valid, centre and position beside them (nms_*_q), so that the window and the
  // candidate's valid are a comparison and an AND of flip-flops apart.
  logic [7:0]            centre;
  logic [7:0]            gt_q;        // centre > neighbour k, of the window a cycle before
  logic                  nms_valid_q;
  logic [7:0]            nms_centre_q;
  logic [CoordWidth-1:0] nms_x_q, nms_y_q;
  logic                  nms_border_q;
  assign centre = nw_q[1][1];

  always_ff @(posedge clk_i) begin
    for (int k = 0; k < 8; k++) begin
      // Neighbour k of the eight, the centre (1, 1) left out.
      gt_q[k] <= centre > nw_q[(k < 4 ? k : k + 1) / 3][(k < 4 ? k : k + 1) % 3];
    end
    nms_centre_q <= centre;
    nms_x_q      <= n_x_q - CoordWidth'(NmsDelay);
    nms_y_q      <= n_y_q - CoordWidth'(NmsDelay);
    nms_border_q <= n_border_q;  // the border test of the centre, carried from stage C
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) nms_valid_q <= 1'b0;
    else nms_valid_q <= n_valid_q;
  end

  logic                  cand_valid_q;
  logic [CoordWidth-1:0] cand_x_q, cand_y_q;
  logic [7:0]            cand_score_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) cand_valid_q <= 1'b0;
    else cand_valid_q <= nms_valid_q && (&gt_q) && nms_border_q;
  end

  always_ff @(posedge clk_i) begin
    cand_x_q     <= nms_x_q;
    cand_y_q     <= nms_y_q;
    cand_score_q <= nms_centre_q;
  end

  assign cand_valid_o = cand_valid_q;
  assign cand_x_o     = cand_x_q;
  assign cand_y_o     = cand_y_q;
  assign cand_score_o = cand_score_q;

`ifndef SYNTHESIS
  // The border flip-flop is the border test of the window centre.
  a_border: assert property (@(posedge clk_i) disable iff (!rst_ni)
      n_valid_q |-> n_border_q ==
          ((n_x_q >= CoordWidth'(EdgeThreshold + NmsDelay)) &&
           ({1'b0, n_x_q} + (CoordWidth + 1)'(HiMargin) <= {1'b0, width_i}) &&
           (n_y_q >= CoordWidth'(EdgeThreshold + NmsDelay)) &&
           ({1'b0, n_y_q} + (CoordWidth + 1)'(HiMargin) <= {1'b0, height_i})));
  // Line lengths and frame size as programmed: no level pixel after the level is complete.
  a_no_overrun: assert property (@(posedge clk_i) disable iff (!rst_ni)
      in_valid_i && !start_i |-> !done_q);
  // Two candidates are never on consecutive cycles (the histogram update relies on it).
  a_cand_spacing: assert property (@(posedge clk_i) disable iff (!rst_ni)
      cand_valid_o |=> !cand_valid_o);
  // Candidates are corners: non-zero score.
  a_cand_score: assert property (@(posedge clk_i) disable iff (!rst_ni)
      cand_valid_o |-> cand_score_o != 8'd0);
  a_width: assert property (@(posedge clk_i) disable iff (!rst_ni)
      in_valid_i |-> int'(width_i) <= int'(MaxWidth));
`endif

endmodule
