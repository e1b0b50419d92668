// kpa_fast_score: FAST-9/16 corner score of one pixel, exactly as cv::FAST computes it.
//
// With e_j = centre - circle_j (j = 0..15 around the Bresenham circle of radius 3), the score
// is max(max_i min(e_i..e_i+8), -min_i max(e_i..e_i+8)) - 1 over the 16 arcs of 9 contiguous
// circle pixels: the largest threshold for which the pixel is still a corner. The pixel is a
// corner at threshold t exactly when that score is >= t; score_o is the score of a corner and 0
// for a non-corner or when in_mask_i (the pixel is inside the level's 3-pixel FAST margin) is
// low.
//
// The reductions run on the 8-bit circle pixels themselves, not on 10-bit differences: with
// the centre c the same for every term, min_j (c - p_j) = c - max_j p_j and
// max_j (c - p_j) = c - min_j p_j, so
//   m = max(c - A, B - c),  A = min over the arcs of (max of the arc's pixels),
//                           B = max over the arcs of (min of the arc's pixels),
// and the score is m - 1, exactly. Only the last two stages see differences.
//
// Fully pipelined, one compare-and-select (or one subtraction) a stage: one pixel a cycle,
// latency 10. in_tag_i travels alongside, unchanged.
module kpa_fast_score #(
  parameter int unsigned TagWidth = 1
) (
  input  logic                clk_i,
  input  logic                rst_ni,
  input  logic                in_valid_i,
  input  logic [7:0]          in_centre_i,
  input  logic [16*8-1:0]     in_circle_i,  // circle pixel j at [8*j +: 8]
  input  logic                in_mask_i,
  input  logic [TagWidth-1:0] in_tag_i,
  input  logic [7:0]          threshold_i,
  output logic [7:0]          threshold_o,  // threshold_i a cycle later (the unit's copy)
  output logic                out_valid_o,
  output logic [7:0]          out_score_o,
  output logic [TagWidth-1:0] out_tag_o
);

  localparam int unsigned Latency = 10;

  typedef logic signed [9:0] diff_t;  // -255..255

  function automatic logic [7:0] min2(logic [7:0] a, logic [7:0] b);
    if (a < b) min2 = a;
    else min2 = b;
  endfunction
  function automatic logic [7:0] max2(logic [7:0] a, logic [7:0] b);
    if (a > b) max2 = a;
    else max2 = b;
  endfunction

  // ------------------------------------------------------------------------------------------
  // Valid, mask and tag delay line; the centre pixel waits for the reductions.
  // ------------------------------------------------------------------------------------------
  logic [Latency-1:0] valid_q;
  logic [Latency-1:0] mask_q;
  logic [TagWidth-1:0] tag_q [Latency];
  logic [7:0]          centre_q [7];  // centre_q[s]: the centre of stage s+1

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) valid_q <= '0;
    else valid_q <= {valid_q[Latency-2:0], in_valid_i};
  end

  always_ff @(posedge clk_i) begin
    mask_q   <= {mask_q[Latency-2:0], in_mask_i};
    tag_q[0] <= in_tag_i;
    for (int s = 1; s < Latency; s++) tag_q[s] <= tag_q[s-1];
    centre_q[0] <= in_centre_i;
    for (int s = 1; s < 7; s++) centre_q[s] <= centre_q[s-1];
  end

  // ------------------------------------------------------------------------------------------
  // Stages 1 to 3: runs of 8 from odd positions, by doubling: stage 1 the runs of 2 (i, i+1;
  // one comparison for the max (h = 0) and the min (h = 1)), stage 2 of 4 (i, i+2), stage 3 of
  // 8 (i, i+4). The arc from j (pixels j..j+8) is pixel j and the 8 from i = j+1 for even j, the
  // 8 from i = j and pixel j+8 for odd j: arcs 2k and 2k+1 share the run of 8 from 2k+1 (max h,
  // min l) and add e = pixel 2k and o = pixel 2k+9. The smaller of their two maxima is
  // min(max(e, h), max(o, h)) = max(min(e, o), h), the larger of their two minima
  // min(max(e, o), l) (max distributes over min): stage 1 also orders e and o (one comparison),
  // stage 4 forms those 8 + 8 values, one compare-and-select each. Stages 5 to 7: A, the min of
  // the 8 (4, 2, 1 values); B, the max of the other 8.
  // ------------------------------------------------------------------------------------------
  logic [7:0] r2_q [2][8];   // r2_q[h][k]: the run of 2 from i = 2k+1
  logic [7:0] r4_q [2][8];   // ... of 4
  logic [7:0] r8_q [2][8];   // ... of 8
  logic [7:0] eo_q [3][2][8];  // eo_q[s][0][k]: min(e, o) of arcs 2k, 2k+1; [1]: max (stages 1-3)
  logic [7:0] v4_q [2][8];   // [0]: the min of the two arcs' maxima; [1]: the max of their minima
  logic [7:0] a4_q [2][4];   // across the pairs: min for h = 0, max for h = 1
  logic [7:0] a2_q [2][2];
  logic [7:0] a1_q [2];      // A, B

  always_ff @(posedge clk_i) begin
    for (int k = 0; k < 8; k++) begin
      if (in_circle_i[8*(2*k+1) +: 8] > in_circle_i[8*((2*k+2)%16) +: 8]) begin
        r2_q[0][k] <= in_circle_i[8*(2*k+1) +: 8];
        r2_q[1][k] <= in_circle_i[8*((2*k+2)%16) +: 8];
      end else begin
        r2_q[0][k] <= in_circle_i[8*((2*k+2)%16) +: 8];
        r2_q[1][k] <= in_circle_i[8*(2*k+1) +: 8];
      end
      if (in_circle_i[8*(2*k) +: 8] > in_circle_i[8*((2*k+9)%16) +: 8]) begin
        eo_q[0][0][k] <= in_circle_i[8*((2*k+9)%16) +: 8];
        eo_q[0][1][k] <= in_circle_i[8*(2*k) +: 8];
      end else begin
        eo_q[0][0][k] <= in_circle_i[8*(2*k) +: 8];
        eo_q[0][1][k] <= in_circle_i[8*((2*k+9)%16) +: 8];
      end
      r4_q[0][k] <= max2(r2_q[0][k], r2_q[0][(k+1)%8]);
      r4_q[1][k] <= min2(r2_q[1][k], r2_q[1][(k+1)%8]);
      r8_q[0][k] <= max2(r4_q[0][k], r4_q[0][(k+2)%8]);
      r8_q[1][k] <= min2(r4_q[1][k], r4_q[1][(k+2)%8]);
      v4_q[0][k] <= max2(eo_q[2][0][k], r8_q[0][k]);
      v4_q[1][k] <= min2(eo_q[2][1][k], r8_q[1][k]);
    end
    for (int s = 1; s < 3; s++) begin
      for (int k = 0; k < 8; k++) begin
        eo_q[s][0][k] <= eo_q[s-1][0][k];
        eo_q[s][1][k] <= eo_q[s-1][1][k];
      end
    end
    for (int g = 0; g < 4; g++) begin
      a4_q[0][g] <= min2(v4_q[0][2*g], v4_q[0][2*g+1]);
      a4_q[1][g] <= max2(v4_q[1][2*g], v4_q[1][2*g+1]);
    end
    for (int g = 0; g < 2; g++) begin
      a2_q[0][g] <= min2(a4_q[0][2*g], a4_q[0][2*g+1]);
      a2_q[1][g] <= max2(a4_q[1][2*g], a4_q[1][2*g+1]);
    end
    a1_q[0] <= min2(a2_q[0][0], a2_q[0][1]);
    a1_q[1] <= max2(a2_q[1][0], a2_q[1][1]);
  end

  // ------------------------------------------------------------------------------------------
  // Stage 8: the best bright arc c - A and the best dark arc B - c. Stage 9: m, their max;
  // the score is m - 1.
  // ------------------------------------------------------------------------------------------
  diff_t bright8_q, dark8_q, m9_q;
  always_ff @(posedge clk_i) begin
    bright8_q <= diff_t'({2'b00, centre_q[6]}) - diff_t'({2'b00, a1_q[0]});
    dark8_q   <= diff_t'({2'b00, a1_q[1]}) - diff_t'({2'b00, centre_q[6]});
    m9_q      <= (bright8_q > dark8_q) ? bright8_q : dark8_q;
  end

  // ------------------------------------------------------------------------------------------
  // Stage 10: corner test (m - 1 >= threshold, i.e. m > threshold) and margin mask.
  // ------------------------------------------------------------------------------------------
  // The threshold, registered in the unit, so that the comparison starts at a flip-flop beside
  // it (in one placement the comparison sat 3 ns of route away from the max's register). threshold_o gives
  // the copy out: kpa_detect chains the units' thresholds down the levels (level k's unit takes
  // level k-1's threshold_o), because copies of one input are one flip-flop after Yosys's merge
  // (one unit's copy then feeds another unit's comparison across the chip).
  // Asserted equal wherever read: the threshold changes only between frames.
  logic [7:0] threshold_q;
  always_ff @(posedge clk_i) threshold_q <= threshold_i;
  assign threshold_o = threshold_q;

  logic [7:0] score10;
  logic       corner10;
  assign score10  = 8'(m9_q - diff_t'(1));
  assign corner10 = (m9_q > diff_t'({2'b00, threshold_q})) && mask_q[Latency-2];

  logic [7:0] score_q;
  always_ff @(posedge clk_i) begin
    score_q <= corner10 ? score10 : 8'd0;
  end

  assign out_valid_o = valid_q[Latency-1];
  assign out_score_o = score_q;
  assign out_tag_o   = tag_q[Latency-1];

`ifndef SYNTHESIS
  // A corner's score is at least the threshold and below 255 (|e| <= 255).
  a_score_range: assert property (@(posedge clk_i) disable iff (!rst_ni)
      out_valid_o && out_score_o != 0 |-> out_score_o >= threshold_i && out_score_o < 8'd255);
  a_threshold: assert property (@(posedge clk_i) disable iff (!rst_ni)
      valid_q[Latency-2] |-> threshold_q == threshold_i);
`endif

endmodule
