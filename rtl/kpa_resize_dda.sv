// kpa_resize_dda: the source taps of cv::resize(INTER_LINEAR_EXACT) along one axis, by DDA.
//
// For destination index d of a source extent S and destination extent D (S >= D, S < 2D):
// f = ((2d+1)S - D) / 2D, s = floor(f), q = round-half-even(256 * frac(f)), q = 256 carries
// into s+1, s >= S-1 clamps to S-1 with q = 0 (the rule of hls/kpa_pyramid.h, equal to
// OpenCV's softdouble computation for every level chain). With P = 256 f = 128 a / D and
// a = (2d+1)S - D, the DDA keeps I = floor(P) and rho = 128 a mod D and advances by
// 128 * 2S / D = (stepI, stepR) per destination index; s = I >> 8, q from I[7:0] and rho.
//
// The tap of index d is given as the source index that completes it (trigger_o: s+1, or S-1
// when clamped) and the weight of that source sample (weight_o: q, or 256 when clamped); the
// sample before it weighs 256 - weight_o.
//
// Set-up: when src_i or dst_i change (and after reset) a restoring divider computes
// 128 S = Q D + R in 18 cycles; ready_o is low meanwhile. restart_i loads index 0, advance_i
// moves to the next index; both take one cycle, so a tap can be used every cycle.
module kpa_resize_dda #(
  localparam int unsigned CoordWidth = 11
) (
  input  logic                  clk_i,
  input  logic                  rst_ni,
  input  logic [CoordWidth-1:0] src_i,
  input  logic [CoordWidth-1:0] dst_i,
  output logic                  ready_o,
  input  logic                  restart_i,
  input  logic                  advance_i,
  output logic [CoordWidth-1:0] trigger_o,
  output logic [8:0]            weight_o
);

  localparam int unsigned NumWidth = CoordWidth + 7;  // 128 * S
  localparam int unsigned PosWidth = CoordWidth + 9;  // I = floor(256 f) < 256 * 2S

  typedef struct packed {
    logic [PosWidth-1:0]   pos;  // I
    logic [CoordWidth:0]   rho;  // 0..D-1
  } dda_t;

  typedef struct packed {
    logic [CoordWidth-1:0] trigger;
    logic [8:0]            weight;
  } tap_t;

  // ------------------------------------------------------------------------------------------
  // Set-up divider: 128 S = Q D + R.
  // ------------------------------------------------------------------------------------------
  logic [CoordWidth-1:0] src_q, dst_q;
  logic                  init_q;      // src_q/dst_q hold a configuration
  logic                  div_busy_q;
  logic [4:0]            div_cnt_q;
  logic [NumWidth-1:0]   div_num_q;   // numerator bits still to shift in (MSB first)
  logic [CoordWidth:0]   div_rem_q;
  logic [NumWidth-1:0]   div_quo_q;
  logic                  const_ok_q;  // constants below match src_q/dst_q
  logic                  changed;

  assign changed = !init_q || (src_i != src_q) || (dst_i != dst_q);

  logic [CoordWidth+1:0] rem_shift;
  assign rem_shift = {div_rem_q, div_num_q[NumWidth-1]};

  // Constants: step per destination index and the state of index 0.
  logic [9:0]          step_pos_q;
  logic [CoordWidth:0] step_rho_q;
  dda_t                init_dda_q;

  // ------------------------------------------------------------------------------------------
  // DDA functions.
  // ------------------------------------------------------------------------------------------
  function automatic dda_t step(dda_t v, logic [9:0] sp, logic [CoordWidth:0] sr,
                                logic [CoordWidth-1:0] d);
    dda_t                r;
    logic [CoordWidth+1:0] rho2;
    rho2 = {1'b0, v.rho} + {1'b0, sr};
    r.pos = v.pos + PosWidth'(sp);
    if (rho2 >= {2'b00, d}) begin
      rho2  = rho2 - {2'b00, d};
      r.pos = r.pos + 1'b1;
    end
    r.rho = rho2[CoordWidth:0];
    step = r;
  endfunction

  function automatic tap_t derive(dda_t v, logic [CoordWidth-1:0] s_ext,
                                  logic [CoordWidth-1:0] d);
    tap_t                  t;
    logic [PosWidth-9:0]   s;      // floor(f), one bit wider than a coordinate
    logic [8:0]            q;
    logic                  up;
    logic [CoordWidth+1:0] rho2;
    rho2 = {v.rho, 1'b0};
    up   = (rho2 > {2'b00, d}) || ((rho2 == {2'b00, d}) && v.pos[0]);
    q    = {1'b0, v.pos[7:0]} + 9'(up);
    s    = v.pos[PosWidth-1:8];
    if (q == 9'd256) begin
      s = s + 1'b1;
      q = 9'd0;
    end
    if (s >= (PosWidth-8)'(s_ext - 1'b1)) begin
      t.trigger = s_ext - 1'b1;
      t.weight  = 9'd256;
    end else begin
      t.trigger = CoordWidth'(s + 1'b1);
      t.weight  = q;
    end
    derive = t;
  endfunction

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      src_q      <= '0;
      dst_q      <= '0;
      init_q     <= 1'b0;
      div_busy_q <= 1'b0;
      div_cnt_q  <= '0;
      div_num_q  <= '0;
      div_rem_q  <= '0;
      div_quo_q  <= '0;
      const_ok_q <= 1'b0;
    end else if (changed) begin
      src_q      <= src_i;
      dst_q      <= dst_i;
      init_q     <= 1'b1;
      div_busy_q <= 1'b1;
      div_cnt_q  <= 5'(NumWidth);
      div_num_q  <= {src_i, 7'd0};
      div_rem_q  <= '0;
      div_quo_q  <= '0;
      const_ok_q <= 1'b0;
    end else if (div_busy_q) begin
      div_num_q <= div_num_q << 1;
      if (rem_shift >= {2'b00, dst_q}) begin
        div_rem_q <= (CoordWidth + 1)'(rem_shift - {2'b00, dst_q});
        div_quo_q <= {div_quo_q[NumWidth-2:0], 1'b1};
      end else begin
        div_rem_q <= rem_shift[CoordWidth:0];
        div_quo_q <= {div_quo_q[NumWidth-2:0], 1'b0};
      end
      div_cnt_q <= div_cnt_q - 1'b1;
      if (div_cnt_q == 5'd1) div_busy_q <= 1'b0;
    end else if (!const_ok_q) begin
      const_ok_q <= 1'b1;
    end
  end

  // Q = div_quo_q (128 <= Q < 256 for D <= S < 2D), R = div_rem_q. 256 S = 2Q D + 2R, so
  // stepI = 2Q + (2R >= D), stepR = 2R mod D; index 0: a = S - D, P = Q - 128 + R / D.
  logic [CoordWidth+1:0] two_r;
  logic                  carry;
  assign two_r = {div_rem_q, 1'b0};
  assign carry = (two_r >= {2'b00, dst_q});

  always_ff @(posedge clk_i) begin
    if (!div_busy_q && !const_ok_q && !changed) begin
      step_pos_q     <= {div_quo_q[8:0], carry};
      step_rho_q     <= carry ? (CoordWidth + 1)'(two_r - {2'b00, dst_q}) : two_r[CoordWidth:0];
      init_dda_q.pos <= PosWidth'(div_quo_q) - PosWidth'(128);
      init_dda_q.rho <= div_rem_q;
    end
  end

  // Ready one cycle after the constants are written (tap 0 below derives from them).
  logic ready_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) ready_q <= 1'b0;
    else ready_q <= const_ok_q && !changed;
  end
  assign ready_o = ready_q && !changed;

  // ------------------------------------------------------------------------------------------
  // Taps: tap_q is index d, next_q the DDA state of index d+1.
  // ------------------------------------------------------------------------------------------
  tap_t tap_q;
  dda_t next_q;

  always_ff @(posedge clk_i) begin
    if (restart_i) begin
      tap_q  <= derive(init_dda_q, src_q, dst_q);
      next_q <= step(init_dda_q, step_pos_q, step_rho_q, dst_q);
    end else if (advance_i) begin
      tap_q  <= derive(next_q, src_q, dst_q);
      next_q <= step(next_q, step_pos_q, step_rho_q, dst_q);
    end
  end

  assign trigger_o = tap_q.trigger;
  assign weight_o  = tap_q.weight;

`ifndef SYNTHESIS
  // Sizes the rule covers: S >= D >= 1 and S < 2D (ORB's 1.2 steps).
  a_sizes: assert property (@(posedge clk_i) disable iff (!rst_ni)
      ready_o && (restart_i || advance_i) |->
          dst_q != '0 && src_q >= dst_q && {1'b0, src_q} < {dst_q, 1'b0});
  a_quotient: assert property (@(posedge clk_i) disable iff (!rst_ni)
      ready_o && (restart_i || advance_i) |->
          div_quo_q >= NumWidth'(128) && div_quo_q < NumWidth'(256));
  // Taps are used only once the set-up is done.
  a_used_ready: assert property (@(posedge clk_i) disable iff (!rst_ni)
      advance_i |-> ready_o);
`endif

endmodule
