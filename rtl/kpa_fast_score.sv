// kpa_fast_score: FAST-9/16 corner score of one pixel, exactly as cv::FAST computes it.
//
// With e_j = centre - circle_j (j = 0..15 around the Bresenham circle of radius 3), the score
// is max(max_i min(e_i..e_i+8), -min_i max(e_i..e_i+8)) - 1 over the 16 arcs of 9 contiguous
// circle pixels: the largest threshold for which the pixel is still a corner. The pixel is a
// corner at threshold t exactly when that score is >= t; score_o is the score of a corner and 0
// for a non-corner or when in_mask_i (the pixel is inside the level's 3-pixel FAST margin) is
// low.
//
// Fully pipelined: one pixel a cycle, latency 7. in_tag_i travels alongside, unchanged.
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
  output logic                out_valid_o,
  output logic [7:0]          out_score_o,
  output logic [TagWidth-1:0] out_tag_o
);

  localparam int unsigned Latency = 7;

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
  // Stage 1: differences.
  // ------------------------------------------------------------------------------------------
  diff_t e1_q [16];
  always_ff @(posedge clk_i) begin
    for (int j = 0; j < 16; j++) begin
      e1_q[j] <= diff_t'({2'b00, in_centre_i}) - diff_t'({2'b00, in_circle_i[8*j +: 8]});
    end
  end

  // ------------------------------------------------------------------------------------------
  // Stage 2: min/max over 4 contiguous pixels starting at each j.
  // ------------------------------------------------------------------------------------------
  diff_t mn4_q [16], mx4_q [16], e2_q [16];
  always_ff @(posedge clk_i) begin
    for (int j = 0; j < 16; j++) begin
      mn4_q[j] <= min2(min2(e1_q[j], e1_q[(j+1)%16]), min2(e1_q[(j+2)%16], e1_q[(j+3)%16]));
      mx4_q[j] <= max2(max2(e1_q[j], e1_q[(j+1)%16]), max2(e1_q[(j+2)%16], e1_q[(j+3)%16]));
      e2_q[j]  <= e1_q[j];
    end
  end

  // ------------------------------------------------------------------------------------------
  // Stage 3: min/max over the 9-pixel arc starting at each j.
  // ------------------------------------------------------------------------------------------
  diff_t mn9_q [16], mx9_q [16];
  always_ff @(posedge clk_i) begin
    for (int j = 0; j < 16; j++) begin
      mn9_q[j] <= min2(min2(mn4_q[j], mn4_q[(j+4)%16]), e2_q[(j+8)%16]);
      mx9_q[j] <= max2(max2(mx4_q[j], mx4_q[(j+4)%16]), e2_q[(j+8)%16]);
    end
  end

  // ------------------------------------------------------------------------------------------
  // Stages 4 and 5: best arc (brightest-centre and darkest-centre), in two reduction steps.
  // ------------------------------------------------------------------------------------------
  diff_t a4_q [4], b4_q [4];
  always_ff @(posedge clk_i) begin
    for (int g = 0; g < 4; g++) begin
      a4_q[g] <= max2(max2(mn9_q[4*g], mn9_q[4*g+1]), max2(mn9_q[4*g+2], mn9_q[4*g+3]));
      b4_q[g] <= min2(min2(mx9_q[4*g], mx9_q[4*g+1]), min2(mx9_q[4*g+2], mx9_q[4*g+3]));
    end
  end

  diff_t a5_q, b5_q;
  always_ff @(posedge clk_i) begin
    a5_q <= max2(max2(a4_q[0], a4_q[1]), max2(a4_q[2], a4_q[3]));
    b5_q <= min2(min2(b4_q[0], b4_q[1]), min2(b4_q[2], b4_q[3]));
  end

  // ------------------------------------------------------------------------------------------
  // Stage 6: m = max(best bright arc, best dark arc); the score is m - 1.
  // ------------------------------------------------------------------------------------------
  diff_t m6_q;
  always_ff @(posedge clk_i) begin
    m6_q <= max2(a5_q, -b5_q);
  end

  // ------------------------------------------------------------------------------------------
  // Stage 7: corner test (m - 1 >= threshold, i.e. m > threshold) and margin mask.
  // ------------------------------------------------------------------------------------------
  logic [7:0] score7;
  logic       corner7;
  assign score7  = 8'(m6_q - diff_t'(1));
  assign corner7 = (m6_q > diff_t'({2'b00, threshold_i})) && mask_q[Latency-2];

  logic [7:0] score_q;
  always_ff @(posedge clk_i) begin
    score_q <= corner7 ? score7 : 8'd0;
  end

  assign out_valid_o = valid_q[Latency-1];
  assign out_score_o = score_q;
  assign out_tag_o   = tag_q[Latency-1];

`ifndef SYNTHESIS
  // A corner's score is at least the threshold and below 255 (|e| <= 255).
  a_score_range: assert property (@(posedge clk_i) disable iff (!rst_ni)
      out_valid_o && out_score_o != 0 |-> out_score_o >= threshold_i && out_score_o < 8'd255);
`endif

endmodule
