// kpa_fast_score: FAST-9/16 corner score of one pixel, exactly as cv::FAST computes it.
//
// With e_j = centre - circle_j (j = 0..15 around the Bresenham circle of radius 3), the score
// is max(max_i min(e_i..e_i+8), -min_i max(e_i..e_i+8)) - 1 over the 16 arcs of 9 contiguous
// circle pixels: the largest threshold for which the pixel is still a corner. The pixel is a
// corner at threshold t exactly when that score is >= t; score_o is the score of a corner and 0
// for a non-corner or when in_mask_i (the pixel is inside the level's 3-pixel FAST margin) is
// low.
//
// The darker-centre arcs are computed as brighter-centre arcs of the negated differences
// n_j = -e_j (-min_i max(e_i..e_i+8) = max_i min(n_i..n_i+8)), so both halves are the same
// min-then-max reduction and their results are compared directly, without a negation.
//
// Fully pipelined, one compare-and-select (or one subtraction) a stage: one pixel a cycle,
// latency 11. in_tag_i travels alongside, unchanged.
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

  localparam int unsigned Latency = 11;

  typedef logic signed [9:0] diff_t;  // -255..255

  function automatic diff_t min2(diff_t a, diff_t b);
    if (a < b) min2 = a;
    else min2 = b;
  endfunction
  function automatic diff_t max2(diff_t a, diff_t b);
    if (a > b) max2 = a;
    else max2 = b;
  endfunction

  // ------------------------------------------------------------------------------------------
  // Valid, mask and tag delay line.
  // ------------------------------------------------------------------------------------------
  logic [Latency-1:0] valid_q;
  logic [Latency-1:0] mask_q;
  logic [TagWidth-1:0] tag_q [Latency];

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) valid_q <= '0;
    else valid_q <= {valid_q[Latency-2:0], in_valid_i};
  end

  always_ff @(posedge clk_i) begin
    mask_q   <= {mask_q[Latency-2:0], in_mask_i};
    tag_q[0] <= in_tag_i;
    for (int s = 1; s < Latency; s++) tag_q[s] <= tag_q[s-1];
  end

  // ------------------------------------------------------------------------------------------
  // The two halves: h = 0, e_j = centre - circle_j (brighter centre); h = 1, n_j = -e_j
  // (darker centre). Per half: stage 1 differences; stages 2 to 4, min over the 2, 4 and 8
  // contiguous pixels starting at each j; stage 5, min over the 9-pixel arc starting at j (the
  // 8 from j and the 8 from j+1); stages 6 to 9, max over the 16 arcs (8, 4, 2, 1 values).
  // ------------------------------------------------------------------------------------------
  diff_t d1_q [2][16];   // differences
  diff_t mn2_q [2][16];  // min over pixels j, j+1
  diff_t mn4_q [2][16];  // ... j..j+3
  diff_t mn8_q [2][16];  // ... j..j+7
  diff_t mn9_q [2][16];  // ... j..j+8: the arc starting at j
  diff_t a8_q [2][8];    // max over arcs
  diff_t a4_q [2][4];
  diff_t a2_q [2][2];
  diff_t a1_q [2];

  always_ff @(posedge clk_i) begin
    for (int j = 0; j < 16; j++) begin
      d1_q[0][j] <= diff_t'({2'b00, in_centre_i}) - diff_t'({2'b00, in_circle_i[8*j +: 8]});
      d1_q[1][j] <= diff_t'({2'b00, in_circle_i[8*j +: 8]}) - diff_t'({2'b00, in_centre_i});
    end
    for (int h = 0; h < 2; h++) begin
      for (int j = 0; j < 16; j++) begin
        mn2_q[h][j] <= min2(d1_q[h][j], d1_q[h][(j+1)%16]);
        mn4_q[h][j] <= min2(mn2_q[h][j], mn2_q[h][(j+2)%16]);
        mn8_q[h][j] <= min2(mn4_q[h][j], mn4_q[h][(j+4)%16]);
        mn9_q[h][j] <= min2(mn8_q[h][j], mn8_q[h][(j+1)%16]);
      end
      for (int g = 0; g < 8; g++) a8_q[h][g] <= max2(mn9_q[h][2*g], mn9_q[h][2*g+1]);
      for (int g = 0; g < 4; g++) a4_q[h][g] <= max2(a8_q[h][2*g], a8_q[h][2*g+1]);
      for (int g = 0; g < 2; g++) a2_q[h][g] <= max2(a4_q[h][2*g], a4_q[h][2*g+1]);
      a1_q[h] <= max2(a2_q[h][0], a2_q[h][1]);
    end
  end

  // ------------------------------------------------------------------------------------------
  // Stage 10: m = max(best bright arc, best dark arc); the score is m - 1.
  // ------------------------------------------------------------------------------------------
  diff_t m10_q;
  always_ff @(posedge clk_i) begin
    m10_q <= max2(a1_q[0], a1_q[1]);
  end

  // ------------------------------------------------------------------------------------------
  // Stage 11: corner test (m - 1 >= threshold, i.e. m > threshold) and margin mask.
  // ------------------------------------------------------------------------------------------
  // The threshold, registered in the unit, so that the comparison starts at a flip-flop beside
  // it (in one placement the comparison sat 3 ns of route away from m10_q). threshold_o gives
  // the copy out: kpa_detect chains the units' thresholds down the levels (level k's unit takes
  // level k-1's threshold_o), because copies of one input are one flip-flop after Yosys's merge
  // (at c3125f8, ECP5 seed 1, level 2's copy fed level 1's comparison over 3.3 ns of route).
  // Asserted equal wherever read: the threshold changes only between frames.
  logic [7:0] threshold_q;
  always_ff @(posedge clk_i) threshold_q <= threshold_i;
  assign threshold_o = threshold_q;

  logic [7:0] score11;
  logic       corner11;
  assign score11  = 8'(m10_q - diff_t'(1));
  assign corner11 = (m10_q > diff_t'({2'b00, threshold_q})) && mask_q[Latency-2];

  logic [7:0] score_q;
  always_ff @(posedge clk_i) begin
    score_q <= corner11 ? score11 : 8'd0;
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
