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
// sample before it weighs 256 - weight_o. trigger_next_o is the trigger of index d+1, from a
// flip-flop, for a user that compares its position with the next trigger a cycle ahead.
//
// Set-up: a change of src_i or dst_i (and reset) is seen a cycle later, from a flip-flop
// (changed_q: the comparison of the inputs with the sizes held is a path of its own, apart from the
// set-up registers it enables). Then a restoring divider computes 128 S = Q D + R in 18 cycles, the
// step's carry and remainder are registered in one more, and the tap pipeline computes its own
// state at index 0 in three more (no second copy of its logic); ready_o is low from the cycle after
// the change until then (24 cycles). restart_i loads index 0, advance_i moves to the next index;
// both take one cycle, so a tap can be used every cycle.
// ready_ahead_o is ready_o of the next cycle, from flip-flops only, for a user that decides a
// cycle ahead. Neither sees a change in the cycle it is made: that user must track changes
// itself for two cycles.
//
// Timing: the tap pipeline runs three indices ahead: the DDA state of index d+3 (next_q), the
// rounding, clamp tests and sums of index d+2 (part_q), the taps of index d+1 (tap1_q) and d
// (tap_q); all four move together. next_q and part_q are each carry chains side by side from
// the register before, then a few LUTs; tap1_q is choices among part_q's fields only.
module kpa_resize_dda #(
  localparam int unsigned CoordWidth = 11
) (
  input  logic                  clk_i,
  input  logic                  rst_ni,
  input  logic [CoordWidth-1:0] src_i,
  input  logic [CoordWidth-1:0] dst_i,
  output logic                  ready_o,
  output logic                  ready_ahead_o,
  input  logic                  restart_i,
  input  logic                  advance_i,
  output logic [CoordWidth-1:0] trigger_o,
  output logic [8:0]            weight_o,
  output logic [CoordWidth-1:0] trigger_next_o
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

  // A DDA state with its rounding and its clamp tests decided (s0 = floor(f) before the
  // rounding carry, q0 = 256 frac(f) truncated): everything derive2 needs but its choices.
  typedef struct packed {
    logic [CoordWidth-1:0] trig1;  // s0 + 1
    logic [CoordWidth-1:0] trig2;  // s0 + 2
    logic [7:0]            q0;
    logic [8:0]            q0p1;   // q0 + 1
    logic                  up;     // round up (q0 + 1)
    logic                  wrap;   // q0 + up = 256: the rounding carries into s
    logic                  ge1;    // s0 >= S-1
    logic                  ge2;    // s0 >= S-2
  } part_t;

  // ------------------------------------------------------------------------------------------
  // Set-up divider: 128 S = Q D + R.
  // ------------------------------------------------------------------------------------------
  logic [CoordWidth-1:0] src_q, dst_q;
  logic                  div_busy_q;
  logic [4:0]            div_cnt_q;
  logic [NumWidth-1:0]   div_num_q;   // numerator bits still to shift in (MSB first)
  logic [CoordWidth:0]   div_rem_q;
  logic [NumWidth-1:0]   div_quo_q;
  logic                  pre_ok_q;    // carry_q and rho_step_q below match src_q/dst_q
  logic                  const_ok_q;  // constants below match src_q/dst_q
  logic                  changed_q;   // the last cycle's inputs differed from src_q/dst_q

  // Reset to "changed", so that the first cycle takes the inputs. The cycle that takes them
  // into src_q/dst_q does not compare again (its comparison is with the values replaced).
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) changed_q <= 1'b1;
    else changed_q <= !changed_q && ((src_i != src_q) || (dst_i != dst_q));
  end

  logic [CoordWidth+1:0] rem_shift;
  assign rem_shift = {div_rem_q, div_num_q[NumWidth-1]};

  // Constants: step per destination index (the state of index 0 goes to init_next_q).
  logic [9:0]          step_pos_q;
  logic [CoordWidth:0] step_rho_q;

  // ------------------------------------------------------------------------------------------
  // DDA functions.
  // ------------------------------------------------------------------------------------------
  // The state of the next index: P + 256 S / D, as (pos, rho) with rho kept below D. Both
  // outcomes of the one possible wrap of rho are formed at once (srd = sr - D, sp1 = sp + 1;
  // pos + sp and pos + sp1 side by side, so that the wrap decides after the additions, not
  // between two carry chains) and the sign of rho + srd picks one.
  function automatic dda_t step(dda_t v, logic [9:0] sp, logic [9:0] sp1,
                                logic [CoordWidth:0] sr, logic [CoordWidth+1:0] srd);
    dda_t                  r;
    logic [CoordWidth:0]   ra;
    logic [CoordWidth+1:0] rb;
    logic [PosWidth-1:0]   pa, pb;
    ra = v.rho + sr;
    rb = {1'b0, v.rho} + srd;
    pa = v.pos + PosWidth'(sp);
    pb = v.pos + PosWidth'(sp1);
    if (!rb[CoordWidth+1]) begin  // rho + sr >= D
      r.pos = pb;
      r.rho = rb[CoordWidth:0];
    end else begin
      r.pos = pa;
      r.rho = ra;
    end
    step = r;
  endfunction

  // Rounding of 256 frac(f) to nearest, ties to even: up when 2 rho > D, or = D and odd. The
  // clamp tests ge1 = s0 >= S-1 and ge2 = s0 >= S-2 and the sums s0 + 1, s0 + 2, q0 + 1 are
  // formed here too, beside the rounding's comparison, so that derive2 is choices only.
  function automatic part_t derive1(dda_t v, logic [CoordWidth-1:0] d,
                                    logic [CoordWidth:0] s_m1_w, logic [CoordWidth:0] s_m2_w,
                                    logic s_lt2);
    part_t                 p;
    logic [CoordWidth+1:0] rho2;
    logic [PosWidth-8:0]   s0w;
    rho2    = {v.rho, 1'b0};
    s0w     = {1'b0, v.pos[PosWidth-1:8]};
    p.up    = (rho2 > {2'b00, d}) || ((rho2 == {2'b00, d}) && v.pos[0]);
    p.q0    = v.pos[7:0];
    p.q0p1  = {1'b0, v.pos[7:0]} + 9'd1;
    p.trig1 = CoordWidth'(s0w + (PosWidth-7)'(1));
    p.trig2 = CoordWidth'(s0w + (PosWidth-7)'(2));
    p.wrap  = p.up && (v.pos[7:0] == 8'hff);
    p.ge1   = (s0w >= (PosWidth-7)'(s_m1_w));
    p.ge2   = s_lt2 || (s0w >= (PosWidth-7)'(s_m2_w));
    derive1 = p;
  endfunction

  // The tap: s = s0 + wrap, q = q0 + up (0 on a wrap); s >= S-1 clamps to (S-1, 256), else
  // (s+1, q). ge1 and ge2 decide the clamp without forming s first.
  function automatic tap_t derive2(part_t p, logic [CoordWidth-1:0] s_m1);
    tap_t t;
    if (p.wrap ? p.ge2 : p.ge1) begin
      t.trigger = s_m1;
      t.weight  = 9'd256;
    end else begin
      t.trigger = p.wrap ? p.trig2 : p.trig1;
      t.weight  = p.wrap ? 9'd0 : (p.up ? p.q0p1 : {1'b0, p.q0});
    end
    derive2 = t;
  endfunction

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      src_q      <= '0;
      dst_q      <= '0;
      div_busy_q <= 1'b0;
      div_cnt_q  <= '0;
      div_num_q  <= '0;
      div_rem_q  <= '0;
      div_quo_q  <= '0;
      pre_ok_q   <= 1'b0;
      const_ok_q <= 1'b0;
    end else if (changed_q) begin
      src_q      <= src_i;
      dst_q      <= dst_i;
      div_busy_q <= 1'b1;
      div_cnt_q  <= 5'(NumWidth);
      div_num_q  <= {src_i, 7'd0};
      div_rem_q  <= '0;
      div_quo_q  <= '0;
      pre_ok_q   <= 1'b0;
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
    end else if (!pre_ok_q) begin
      pre_ok_q <= 1'b1;
    end else if (!const_ok_q) begin
      const_ok_q <= 1'b1;
    end
  end

  // Q = div_quo_q (128 <= Q < 256 for D <= S < 2D), R = div_rem_q. 256 S = 2Q D + 2R, so
  // stepI = 2Q + (2R >= D), stepR = 2R mod D; index 0: a = S - D, P = Q - 128 + R / D.
  // The carry and stepR are registered (carry_q, rho_step_q) in the cycle after the division,
  // so that the constants below are one carry chain from registers, not two in series.
  logic [CoordWidth+1:0] two_r;
  logic                  carry, carry_q;
  assign two_r = {div_rem_q, 1'b0};
  assign carry = (two_r >= {2'b00, dst_q});

  logic [CoordWidth:0] rho_step, rho_step_q;
  assign rho_step = carry ? (CoordWidth + 1)'(two_r - {2'b00, dst_q}) : two_r[CoordWidth:0];

  always_ff @(posedge clk_i) begin
    if (!div_busy_q && !pre_ok_q && !changed_q) begin
      carry_q    <= carry;
      rho_step_q <= rho_step;
    end
  end

  // Constants of the tap pipeline: steps, S-1, S-2 (s_lt2: S < 2, no S-2).
  logic [9:0]            step_pos1_q;
  logic [CoordWidth+1:0] step_rhod_q;   // step_rho - D, negative
  logic [CoordWidth-1:0] s_m1_q;
  logic [CoordWidth:0]   s_m1_w_q, s_m2_w_q;
  logic                  s_lt2_q;

  always_ff @(posedge clk_i) begin
    if (pre_ok_q && !const_ok_q && !changed_q) begin
      step_pos_q     <= {div_quo_q[8:0], carry_q};
      step_pos1_q    <= {div_quo_q[8:0], carry_q} + 10'd1;
      step_rho_q     <= rho_step_q;
      step_rhod_q    <= {1'b0, rho_step_q} - {2'b00, dst_q};
      s_m1_q         <= src_q - 1'b1;
      s_m1_w_q       <= {1'b0, src_q} - 1'b1;
      s_m2_w_q       <= {1'b0, src_q} - (CoordWidth + 1)'(2);
      s_lt2_q        <= (src_q < CoordWidth'(2));
    end
  end

  // Index 0 of the tap pipeline, computed by the tap pipeline itself (the set-up uses no
  // copy of step, derive1 or derive2): as the constants are written next_q takes index 0's
  // state (su_load); three advances follow (init_ph_q 0..2, su_adv), after which tap_q,
  // tap1_q, part_q and next_q hold indices 0 to 3; the third advance also writes its results
  // into init_*, which restart_i loads from then on. The taps are not in use while the set-up
  // runs (ready_o is low; a_used_ready), and a restart then is ignored (a_no_restart_setup).
  logic [1:0] init_ph_q;  // 0: constants written, 1, 2: steps done, 3: ready
  logic       su_load, su_adv, su_last;
  tap_t       init_tap_q, init_tap1_q;
  part_t      init_part_q;
  dda_t       init_next_q;

  assign su_load = pre_ok_q && !const_ok_q && !changed_q;
  assign su_adv  = const_ok_q && init_ph_q != 2'd3;
  assign su_last = const_ok_q && init_ph_q == 2'd2;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) init_ph_q <= '0;
    else if (changed_q || !const_ok_q) init_ph_q <= '0;
    else if (init_ph_q != 2'd3) init_ph_q <= init_ph_q + 1'b1;
  end

  // Ready once index 0 is complete (init_ph_q reaches 3 as ready_q rises).
  logic ready_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) ready_q <= 1'b0;
    else ready_q <= ready_ahead_o;
  end
  assign ready_o = ready_q && !changed_q;
  // ready_o's next value, unless changed_q rises (changed_q also clears const_ok_q and
  // init_ph_q, so the cycle after it says not ready).
  assign ready_ahead_o = const_ok_q && init_ph_q >= 2'd2 && !changed_q;

  // ------------------------------------------------------------------------------------------
  // Taps: tap_q is index d, tap1_q index d+1, part_q the rounding of index d+2, next_q the
  // state of index d+3.
  // ------------------------------------------------------------------------------------------
  tap_t  tap_q, tap1_q;
  part_t part_q;
  dda_t  next_q;
  tap_t  adv_tap1;
  part_t adv_part;
  dda_t  adv_next, index0;

  assign adv_tap1 = derive2(part_q, s_m1_q);
  assign adv_part = derive1(next_q, dst_q, s_m1_w_q, s_m2_w_q, s_lt2_q);
  assign adv_next = step(next_q, step_pos_q, step_pos1_q, step_rho_q, step_rhod_q);
  assign index0.pos = PosWidth'(div_quo_q) - PosWidth'(128);
  assign index0.rho = div_rem_q;

  always_ff @(posedge clk_i) begin
    if (su_load) begin
      next_q <= index0;
    end else if (restart_i && !su_adv) begin
      tap_q  <= init_tap_q;
      tap1_q <= init_tap1_q;
      part_q <= init_part_q;
      next_q <= init_next_q;
    end else if (advance_i || su_adv) begin
      tap_q  <= tap1_q;
      tap1_q <= adv_tap1;
      part_q <= adv_part;
      next_q <= adv_next;
    end
    if (su_last) begin
      init_tap_q  <= tap1_q;
      init_tap1_q <= adv_tap1;
      init_part_q <= adv_part;
      init_next_q <= adv_next;
    end
  end

  assign trigger_o      = tap_q.trigger;
  assign weight_o       = tap_q.weight;
  assign trigger_next_o = tap1_q.trigger;

`ifndef SYNTHESIS
  // Sizes the rule covers: S >= D >= 1 and S < 2D (ORB's 1.2 steps).
  a_sizes: assert property (@(posedge clk_i) disable iff (!rst_ni)
      ready_o && (restart_i || advance_i) |->
          dst_q != '0 && src_q >= dst_q && {1'b0, src_q} < {dst_q, 1'b0});
  a_quotient: assert property (@(posedge clk_i) disable iff (!rst_ni)
      ready_o && (restart_i || advance_i) |->
          div_quo_q >= NumWidth'(128) && div_quo_q < NumWidth'(256));
  // The registered step carry and remainder are those of the division held.
  a_pre: assert property (@(posedge clk_i) disable iff (!rst_ni)
      pre_ok_q |-> carry_q == carry && rho_step_q == rho_step);
  // Taps are used only once the set-up is done.
  a_used_ready: assert property (@(posedge clk_i) disable iff (!rst_ni)
      advance_i |-> ready_o);
  a_no_restart_setup: assert property (@(posedge clk_i) disable iff (!rst_ni)
      restart_i |-> !su_load && !su_adv);
`endif

endmodule
