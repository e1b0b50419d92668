// kpa_video_in: AXI4-Stream video input checker (8-bit pixels, tuser = start of frame,
// tlast = end of line).
//
// Accepts a frame that starts with tuser and has exactly height_i lines of width_i beats, each
// ending in tlast, and forwards its pixels (pix_valid_o/pix_o, at most one a cycle, two cycles
// after acceptance; start_o one cycle before the first pixel). Malformed input never hangs the
// block and never reaches the pipeline:
//   short line    tlast before column width_i-1   -> err_short_o, the frame is aborted;
//   long line     no tlast at column width_i-1    -> err_long_o, aborted;
//   early start   tuser inside a frame            -> err_sof_o, aborted; that beat is left on
//                 the bus (not accepted) and starts the next frame once enable_i is high.
// abort_o pulses with the error. Beats outside a frame (after an abort, or with no start of
// frame) are accepted and dropped; drop_o pulses for each. The input is ready at every beat of
// a frame: in_ready_o is low only for a start of frame while enable_i is low (the back end is
// still busy with the previous frame) and for an early start of frame.
module kpa_video_in #(
  localparam int unsigned CoordWidth = 11
) (
  input  logic                  clk_i,
  input  logic                  rst_ni,
  input  logic [CoordWidth-1:0] width_i,
  input  logic [CoordWidth-1:0] height_i,
  input  logic                  enable_i,   // a new frame may start
  input  logic                  in_valid_i,
  output logic                  in_ready_o,
  input  logic [7:0]            in_pix_i,
  input  logic                  in_sof_i,   // tuser
  input  logic                  in_eol_i,   // tlast
  output logic                  start_o,
  output logic                  pix_valid_o,
  output logic [7:0]            pix_o,
  output logic                  last_o,     // the last pixel of a well-formed frame
  output logic                  abort_o,
  output logic                  err_short_o,
  output logic                  err_long_o,
  output logic                  err_sof_o,
  output logic                  drop_o,
  output logic                  in_frame_o
);

  logic                  in_frame_q;
  logic [CoordWidth-1:0] pos_x, pos_y;
  logic                  fire;
  logic                  last_col, last_row;

  assign in_ready_o = in_frame_q ? !in_sof_i : (!in_sof_i || enable_i);
  assign fire       = in_valid_i && in_ready_o;
  assign in_frame_o = in_frame_q;

  // Events of this cycle (registered below).
  logic ev_start, ev_pix, ev_last, ev_short, ev_long, ev_sof, ev_drop;

  always_comb begin
    ev_start = 1'b0;
    ev_pix   = 1'b0;
    ev_last  = 1'b0;
    ev_short = 1'b0;
    ev_long  = 1'b0;
    ev_sof   = 1'b0;
    ev_drop  = 1'b0;
    if (!in_frame_q) begin
      if (fire) begin
        if (in_sof_i) begin
          // Frames are at least 2 columns wide (kpa::kMinWidth is 32): tlast here is short.
          if (in_eol_i) begin
            ev_short = 1'b1;
          end else begin
            ev_start = 1'b1;
            ev_pix   = 1'b1;
          end
        end else begin
          ev_drop = 1'b1;
        end
      end
    end else if (in_valid_i && in_sof_i) begin
      ev_sof = 1'b1;
    end else if (fire) begin
      if (in_eol_i && !last_col) ev_short = 1'b1;
      else if (!in_eol_i && last_col) ev_long = 1'b1;
      else begin
        ev_pix  = 1'b1;
        ev_last = last_col && last_row;
      end
    end
  end

  // Position of the next beat, with the last column and row as flip-flops (the input-side
  // events start from them). The start beat is pixel (0, 0); the sizes are taken with it.
  // Outside a frame the position is of no use until a start, so the counter is started on
  // every cycle that a start-of-frame beat waits (sof_wait), accepted or not, and advanced
  // only when it is accepted (ev_pix): the enable reaches the counter through ev_pix alone,
  // not through the start's load of the sizes and the position.
  logic sof_wait;
  assign sof_wait = !in_frame_q && in_valid_i && in_sof_i && !in_eol_i;

  kpa_raster_pos #(.CoordWidth(CoordWidth)) u_pos (
    .clk_i,
    .rst_ni,
    .width_i,
    .height_i,
    .start_i   (sof_wait),
    .advance_i (ev_pix),
    .x_o       (pos_x),
    /* verilator lint_off PINCONNECTEMPTY */
    .x_p1_o    (),  // x + 1 is not used here
    /* verilator lint_on PINCONNECTEMPTY */
    .y_o       (pos_y),
    .last_col_o(last_col),
    .last_row_o(last_row)
  );

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) in_frame_q <= 1'b0;
    else if (ev_start) in_frame_q <= 1'b1;
    else if (ev_short || ev_long || ev_sof || ev_last) in_frame_q <= 1'b0;
  end

  // Outputs: start one cycle after acceptance, the pixel one cycle later still.
  logic       start_q, pix_valid_q, pix_valid_qq, last_q, last_qq, abort_q;
  logic       err_short_q, err_long_q, err_sof_q, drop_q;
  logic [7:0] pix_q, pix_qq;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      start_q      <= 1'b0;
      pix_valid_q  <= 1'b0;
      pix_valid_qq <= 1'b0;
      last_q       <= 1'b0;
      last_qq      <= 1'b0;
      abort_q      <= 1'b0;
      err_short_q  <= 1'b0;
      err_long_q   <= 1'b0;
      err_sof_q    <= 1'b0;
      drop_q       <= 1'b0;
    end else begin
      start_q      <= ev_start;
      pix_valid_q  <= ev_pix;
      pix_valid_qq <= pix_valid_q;
      last_q       <= ev_last;
      last_qq      <= last_q;
      abort_q      <= (ev_short || ev_long) && in_frame_q || ev_sof;
      err_short_q  <= ev_short;
      err_long_q   <= ev_long;
      err_sof_q    <= ev_sof;
      drop_q       <= ev_drop || ((ev_short || ev_long) && !in_frame_q);
    end
  end

  always_ff @(posedge clk_i) begin
    pix_q  <= in_pix_i;
    pix_qq <= pix_q;
  end

  assign start_o     = start_q;
  assign pix_valid_o = pix_valid_qq;
  assign pix_o       = pix_qq;
  assign last_o      = last_qq;
  assign abort_o     = abort_q;
  assign err_short_o = err_short_q;
  assign err_long_o  = err_long_q;
  assign err_sof_o   = err_sof_q;
  assign drop_o      = drop_q;

`ifndef SYNTHESIS
  // One start of frame per frame: pixels are forwarded only inside a started frame.
  a_pix_in_frame: assert property (@(posedge clk_i) disable iff (!rst_ni)
      ev_pix |-> in_frame_q || ev_start);
  // Line lengths as programmed: a forwarded beat ends a line exactly at column width_i-1.
  a_line_length: assert property (@(posedge clk_i) disable iff (!rst_ni)
      ev_pix && in_frame_q |-> in_eol_i == last_col);
  // W >= 2 and H >= 1 at the start: u_pos's a_sizes (the start beat is also an advance).
  a_x_range: assert property (@(posedge clk_i) disable iff (!rst_ni)
      in_frame_q |-> pos_x < width_i && pos_y < height_i);
  // The registered flags are the comparisons with the sizes.
  a_last_flags: assert property (@(posedge clk_i) disable iff (!rst_ni)
      in_frame_q |->
          last_col == (pos_x == width_i - 1'b1) && last_row == (pos_y == height_i - 1'b1));
  // The source keeps a beat stable until it is accepted (AXI4-Stream rule).
  a_in_stable: assert property (@(posedge clk_i) disable iff (!rst_ni)
      in_valid_i && !in_ready_o |=> in_valid_i && $stable({in_pix_i, in_sof_i, in_eol_i}));
`endif

endmodule
