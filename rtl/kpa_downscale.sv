// kpa_downscale: one streaming step of the pyramid, cv::resize(INTER_LINEAR_EXACT) bit for bit.
//
// Source pixels arrive in raster order, at most one a cycle, with no back-pressure. The taps
// come from two kpa_resize_dda (columns, rows), computed from the source and destination
// sizes alone. Horizontal pass: when the column that completes destination column d arrives,
// the Q8 value prev * (256 - w) + pix * w leaves (prev = the column before; exact in 16 bits).
// Vertical pass: the horizontal row is kept in a line buffer; on the source row that completes
// destination row d, output pixel (lb * (256 - w) + h * w + 2^15) >> 16 leaves, lb being the
// previous source row's value. Each source column or row completes at most one destination
// column or row (S/D > 1), so the output rate never exceeds the input rate.
//
// Both passes are computed as a * 256 + (b - a) * w (the same integers, one multiplier each),
// pipelined: difference, operands, product, product, sum, each in its own cycle, and the line
// buffer's output is registered before use.
//
// Latency 10 cycles, throughput one pixel a cycle. ready_o is low for about 25 cycles from the
// cycle after the sizes change (tap set-up); ready_ahead_o is its value of the next cycle from
// flip-flops only. Neither sees a change in the cycle it is made (kpa_resize_dda).
module kpa_downscale #(
  parameter int unsigned MaxDstWidth = 1600,
  localparam int unsigned CoordWidth = 11,
  localparam int unsigned DstColWidth = $clog2(MaxDstWidth)
) (
  input  logic                  clk_i,
  input  logic                  rst_ni,
  input  logic [CoordWidth-1:0] src_width_i,
  input  logic [CoordWidth-1:0] src_height_i,
  input  logic [CoordWidth-1:0] dst_width_i,
  input  logic [CoordWidth-1:0] dst_height_i,
  output logic                  ready_o,
  output logic                  ready_ahead_o,
  // Frame start: resets the position counters before the first source pixel and takes the
  // source sizes (held until the frame's last pixel).
  input  logic                  start_i,
  input  logic                  in_valid_i,
  input  logic [7:0]            in_pix_i,
  output logic                  out_valid_o,
  output logic [7:0]            out_pix_o
);

  // ------------------------------------------------------------------------------------------
  // Source position and taps.
  // ------------------------------------------------------------------------------------------
  logic [CoordWidth-1:0]  col, col_p1, row;  // col_p1: col + 1, from a flip-flop
  logic [DstColWidth-1:0] hidx_q;       // index of the next horizontal output in the row
  logic [7:0]             prev_q;
  logic                   last_col, last_row;
  logic                   hemit, vemit_row;
  logic [CoordWidth-1:0]  htrig, htrig_next, vtrig, vtrig_next;
  logic [8:0]             hw, vw;
  logic                   hready, vready, hready_ahead, vready_ahead;
  logic                   vemit_row_q;

  // The taps move on flip-flops: last_col and last_row come from kpa_raster_pos, and
  // vemit_row_q, for the vertical taps' advance, says that row is the vertical trigger.
  // The vertical taps move (vstep_q) or restart (vrestart_q) in the cycle after a row's last
  // column, from flip-flops, so that the level's input valid reaches only those two and not the
  // taps' many enables. Column 0 of the next row never completes a destination column (its
  // trigger is at least 1), so it needs no vertical tap.
  // vemit_row_q is the comparison of the cycle before, which is current at every last column:
  // row changes at a last column and the vertical taps a cycle later, and the source is at
  // least 3 columns wide, so a row's last column comes at least two cycles after the last
  // column before it (asserted: a_vemit_row). The pixels' own vertical flag (vemit_row, into
  // the pipeline registers) is the comparison of the cycle.
  logic vstep_q, vrestart_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      vstep_q    <= 1'b0;
      vrestart_q <= 1'b0;
    end else begin
      vstep_q    <= in_valid_i && last_col && vemit_row_q && !start_i;
      vrestart_q <= in_valid_i && last_col && last_row && !start_i;
    end
  end

  always_ff @(posedge clk_i) begin
    vemit_row_q <= vemit_row;
  end

  // Source position; start_i takes the source sizes, and a pixel of that cycle is ignored.
  kpa_raster_pos #(.CoordWidth(CoordWidth)) u_pos (
    .clk_i,
    .rst_ni,
    .width_i   (src_width_i),
    .height_i  (src_height_i),
    .start_i,
    .advance_i (in_valid_i && !start_i),
    .x_o       (col),
    .x_p1_o    (col_p1),
    .y_o       (row),
    .last_col_o(last_col),
    .last_row_o(last_row)
  );

  // The trigger match, from a flip-flop: hmatch_q says that col is htrig, the tap's trigger.
  // It is set a cycle ahead, for the position and the tap of the next cycle: none after a
  // start or a row's last column (col becomes 0 and every trigger is at least 1); after a
  // pixel that completes a column, col + 1 against the next tap's trigger (trigger_next_o);
  // after another pixel, col + 1 against the same trigger. hemit, with its many loads (the tap
  // step, hidx_q, the pipeline), is then one gate from flip-flops. col + 1 is kpa_raster_pos's
  // flip-flop x_p1_o, so the two comparisons start at flip-flops too (a carry chain of col + 1
  // would be shared by Yosys with the counter's own and lie on the worst path).
  logic hmatch_q;
  logic hmatch_next, hmatch_same;

  assign hmatch_next = (col_p1 == htrig_next);
  assign hmatch_same = (col_p1 == htrig);

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) hmatch_q <= 1'b0;
    else if (start_i) hmatch_q <= 1'b0;
    else if (in_valid_i) hmatch_q <= !last_col && (hmatch_q ? hmatch_next : hmatch_same);
  end

  assign hemit         = in_valid_i && hmatch_q;
  assign vemit_row     = (row == vtrig);
  assign ready_o       = hready && vready;
  assign ready_ahead_o = hready_ahead && vready_ahead;

  kpa_resize_dda u_hdda (
    .clk_i,
    .rst_ni,
    .src_i         (src_width_i),
    .dst_i         (dst_width_i),
    .ready_o       (hready),
    .ready_ahead_o (hready_ahead),
    .restart_i     (start_i || (in_valid_i && last_col)),
    .advance_i     (hemit && !start_i),
    .trigger_o     (htrig),
    .weight_o      (hw),
    .trigger_next_o(htrig_next)
  );

  kpa_resize_dda u_vdda (
    .clk_i,
    .rst_ni,
    .src_i         (src_height_i),
    .dst_i         (dst_height_i),
    .ready_o       (vready),
    .ready_ahead_o (vready_ahead),
    .restart_i     (start_i || vrestart_q),
    .advance_i     (vstep_q),
    .trigger_o     (vtrig),
    .weight_o      (vw),
    .trigger_next_o(vtrig_next)
  );

  logic unused_vtrig_next;  // the vertical taps step a cycle after a row's end, from vemit_row_q
  assign unused_vtrig_next = ^vtrig_next;

  // hidx_q steps with hemit to hidx_p1_q, which holds hidx_q + 1 (asserted: a_hidx_p1): the
  // adder's carry chain is between flip-flops, and hemit (with its long route from hmatch_q, near
  // 5 ns on the ECP5) meets only a multiplexer before the flip-flops.
  logic [DstColWidth-1:0] hidx_p1_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      hidx_q    <= '0;
      hidx_p1_q <= DstColWidth'(1);
    end else if (start_i || (in_valid_i && last_col)) begin
      hidx_q    <= '0;
      hidx_p1_q <= DstColWidth'(1);
    end else if (hemit) begin
      hidx_q    <= hidx_p1_q;
      hidx_p1_q <= hidx_p1_q + 1'b1;
    end
  end

  always_ff @(posedge clk_i) begin
    if (in_valid_i) prev_q <= in_pix_i;
  end

  // ------------------------------------------------------------------------------------------
  // Horizontal pass (Q8, exact in 16 bits): h = prev * 256 + (pix - prev) * w.
  // Stage 1 difference; stage 2 the multiplier's operands again, stage 3 the product (both
  // kpa_mul's registers, inside the DSP block), stage 4 the product again; stage 5 sum (h_q).
  // ------------------------------------------------------------------------------------------
  localparam int unsigned Stages = 9;  // stage 9 is the last before the output register

  logic [Stages:1]        sv_q;            // sv_q[n]: stage n holds a horizontal result
  logic signed [8:0]      hd1_q;           // pix - prev
  logic [8:0]             hw1_q;
  logic signed [18:0]     hp3, hp4_q;      // (pix - prev) * w
  logic [7:0]             hprev_q [1:4];
  logic [DstColWidth-1:0] idx_q [1:5];
  logic [Stages:1]        vemit_q;         // the row completes a destination row
  logic [8:0]             vw_q [1:6];
  logic [15:0]            h_q;
  logic [15:0]            lb_rdata;        // stage 3: the line buffer's output register
  logic [15:0]            lb_q [4:5];

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) sv_q <= '0;
    else sv_q <= {sv_q[Stages-1:1], hemit && !start_i};
  end

  always_ff @(posedge clk_i) begin
    hd1_q      <= $signed({1'b0, in_pix_i}) - $signed({1'b0, prev_q});
    hw1_q      <= hw;
    hp4_q      <= hp3;
    h_q        <= 16'($signed({3'd0, hprev_q[4], 8'd0}) + hp4_q);

    hprev_q[1] <= prev_q;
    for (int n = 2; n <= 4; n++) hprev_q[n] <= hprev_q[n-1];
    idx_q[1] <= hidx_q;
    for (int n = 2; n <= 5; n++) idx_q[n] <= idx_q[n-1];
    vemit_q  <= {vemit_q[Stages-1:1], vemit_row};
    vw_q[1]  <= vw;
    for (int n = 2; n <= 6; n++) vw_q[n] <= vw_q[n-1];
    lb_q[4]  <= lb_rdata;  // read at stage 1: the previous source row's value of this column
    lb_q[5]  <= lb_q[4];
  end

  kpa_mul #(.AWidth(9), .BWidth(9), .PWidth(19)) u_hmul (
    .clk_i, .a_i(hd1_q), .b_i(hw1_q), .p_o(hp3)
  );

  // ------------------------------------------------------------------------------------------
  // Vertical pass: line buffer of the previous source row's horizontal values;
  // v = lb * 256 + (h - lb) * w + 2^15, out = v >> 16. Stage 6 difference; stage 7 the
  // operands again, stage 8 the product (kpa_mul), stage 9 the product again; then the sum and
  // output.
  // A column is written back 4 cycles after its read and read again a source row later, so
  // source rows of 6 columns or more are exact. The line buffer reads on every cycle, at
  // idx_q[1], which is hidx_q a cycle later: neither hemit nor hidx_q's step reaches the
  // block RAM (hemit's route into hidx_q, whose flip-flops the placer puts by the RAM they
  // address, would otherwise be the worst path). lb_rdata is used only three cycles after a pixel with
  // hemit (lb_q[4] takes it beside stage 3 of that pixel). That read never meets the
  // write-back of its own address for sources of 7 columns or more (the write of destination
  // column 0, at source column 1, is 4 cycles after its read; an earlier end of the row resets
  // hidx_q to 0): every level's source for frames of kpa::kMinWidth (32) or more, the
  // narrowest of them 11 columns. Narrower levels keep no candidate.
  // ------------------------------------------------------------------------------------------
  kpa_ram #(.Width(16), .Depth(MaxDstWidth), .OutReg(1'b1)) u_line (
    .clk_i,
    .we_i   (sv_q[5]),
    .waddr_i(idx_q[5]),
    .wdata_i(h_q),
    .re_i   (1'b1),
    .raddr_i(idx_q[1]),
    .rdata_o(lb_rdata)
  );

  logic signed [16:0] vd6_q;         // h - lb
  logic signed [25:0] vp8, vp9_q;    // (h - lb) * w
  logic [15:0]        lbv_q [6:9];
  logic [25:0]        vval;

  always_ff @(posedge clk_i) begin
    vd6_q    <= $signed({1'b0, h_q}) - $signed({1'b0, lb_q[5]});
    vp9_q    <= vp8;
    lbv_q[6] <= lb_q[5];
    for (int n = 7; n <= 9; n++) lbv_q[n] <= lbv_q[n-1];
  end

  kpa_mul #(.AWidth(17), .BWidth(9), .PWidth(26)) u_vmul (
    .clk_i, .a_i(vd6_q), .b_i(vw_q[6]), .p_o(vp8)
  );

  assign vval = 26'($signed({2'd0, lbv_q[9], 8'd0}) + vp9_q + 26'sd32768);

  logic       out_valid_q;
  logic [7:0] out_pix_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) out_valid_q <= 1'b0;
    else out_valid_q <= sv_q[Stages] && vemit_q[Stages];
  end

  always_ff @(posedge clk_i) begin
    out_pix_q <= vval[23:16];
  end

  logic unused_vval;  // the low 16 bits are the rounded-away fraction
  assign unused_vval = ^{vval[25:24], vval[15:0]};

  assign out_valid_o = out_valid_q;
  assign out_pix_o   = out_pix_q;

`ifndef SYNTHESIS
  a_hidx_p1: assert property (@(posedge clk_i) disable iff (!rst_ni)
      hidx_p1_q == hidx_q + 1'b1);
  // Pixels only once the taps are set up for the programmed sizes.
  a_ready: assert property (@(posedge clk_i) disable iff (!rst_ni) in_valid_i |-> ready_o);
  // The rounded vertical value never exceeds 255 (weights sum to 256).
  a_vrange: assert property (@(posedge clk_i) disable iff (!rst_ni)
      sv_q[Stages] && vemit_q[Stages] |-> vval[25:24] == 2'b00);
  // Every destination column of a row is completed by the row's last source column.
  a_row_taps: assert property (@(posedge clk_i) disable iff (!rst_ni)
      in_valid_i && last_col && !start_i |->
          32'(hidx_q) + 32'(hemit) == 32'(dst_width_i));
  a_hidx: assert property (@(posedge clk_i) disable iff (!rst_ni)
      hemit |-> 32'(hidx_q) < 32'(MaxDstWidth));
  a_dst_width: assert property (@(posedge clk_i) disable iff (!rst_ni)
      in_valid_i |-> 32'(dst_width_i) <= 32'(MaxDstWidth));
  // The registered flags and trigger match: sources of at least 3 columns; the flags are the
  // comparisons with the sizes, which are held from start_i to the frame's last pixel.
  a_src_width: assert property (@(posedge clk_i) disable iff (!rst_ni)
      start_i |-> src_width_i >= CoordWidth'(3) && src_height_i >= CoordWidth'(1));
  // A vertical step or restart never meets a pixel that completes a destination column.
  a_vstep_gap: assert property (@(posedge clk_i) disable iff (!rst_ni)
      (vstep_q || vrestart_q) && in_valid_i && !start_i |-> !hemit);
  a_last_flags: assert property (@(posedge clk_i) disable iff (!rst_ni)
      in_valid_i && !start_i |->
          last_col == (col == src_width_i - 1'b1) && last_row == (row == src_height_i - 1'b1));
  // The registered trigger match is the comparison of the cycle.
  a_hmatch: assert property (@(posedge clk_i) disable iff (!rst_ni)
      in_valid_i && !start_i |-> hmatch_q == (col == htrig));
  a_vemit_row: assert property (@(posedge clk_i) disable iff (!rst_ni)
      in_valid_i && last_col && !start_i |-> vemit_row_q == vemit_row);
`endif

endmodule
