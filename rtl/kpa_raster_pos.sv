// kpa_raster_pos: the position (x, y) of the next pixel of a W x H raster, with the last column
// and the last row as flip-flops.
//
// start_i begins a raster and takes the sizes (W >= 2, H >= 1; held by the register until the
// next start_i). advance_i says that the pixel at the position is consumed; with start_i it is
// pixel (0, 0). After the last pixel the position wraps to (0, 0).
//
// last_col_o and last_row_o say that x_o is W - 1 and y_o is H - 1. They are set together with
// the counters, from a comparison with the sizes minus 2 made a cycle ahead, so what a user
// decides from them starts at flip-flops: no comparator and no size register lies between the
// counters and the user's logic.
//
// x_p1_o is x_o + 1 from a flip-flop of its own (x_q steps to it), so that a user comparing the
// next column with something starts at flip-flops, and the adder's carry chain lies between
// this module's flip-flops only.
module kpa_raster_pos #(
  parameter int unsigned CoordWidth = 11
) (
  input  logic                  clk_i,
  input  logic                  rst_ni,
  input  logic [CoordWidth-1:0] width_i,
  input  logic [CoordWidth-1:0] height_i,
  input  logic                  start_i,
  input  logic                  advance_i,
  output logic [CoordWidth-1:0] x_o,
  output logic [CoordWidth-1:0] x_p1_o,
  output logic [CoordWidth-1:0] y_o,
  output logic                  last_col_o,
  output logic                  last_row_o
);

  logic [CoordWidth-1:0] x_q, y_q;
  logic [CoordWidth-1:0] x_p1_q;  // x_q + 1
  logic [CoordWidth-1:0] w_m2_q, h_m2_q;  // W - 2, H - 2, taken at start_i
  logic                  last_col_q, last_row_q;

  always_ff @(posedge clk_i) begin
    if (start_i) begin
      w_m2_q <= width_i - CoordWidth'(2);
      h_m2_q <= height_i - CoordWidth'(2);
    end
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      x_q        <= '0;
      x_p1_q     <= CoordWidth'(1);
      y_q        <= '0;
      last_col_q <= 1'b0;
      last_row_q <= 1'b0;
    end else if (start_i) begin
      // W >= 2: column 0 is never the last, column 1 is when W is 2.
      x_q        <= advance_i ? CoordWidth'(1) : '0;
      x_p1_q     <= advance_i ? CoordWidth'(2) : CoordWidth'(1);
      y_q        <= '0;
      last_col_q <= advance_i && (width_i == CoordWidth'(2));
      last_row_q <= (height_i == CoordWidth'(1));
    end else if (advance_i) begin
      if (last_col_q) begin
        x_q        <= '0;
        x_p1_q     <= CoordWidth'(1);
        y_q        <= last_row_q ? '0 : y_q + 1'b1;
        last_col_q <= 1'b0;
        // From the last row back to row 0, which is the last when H is 1 (H - 2 is all ones).
        last_row_q <= last_row_q ? (h_m2_q == '1) : (y_q == h_m2_q);
      end else begin
        x_q        <= x_p1_q;
        x_p1_q     <= x_p1_q + 1'b1;
        last_col_q <= (x_q == w_m2_q);
      end
    end
  end

  assign x_o        = x_q;
  assign x_p1_o     = x_p1_q;
  assign y_o        = y_q;
  assign last_col_o = last_col_q;
  assign last_row_o = last_row_q;

`ifndef SYNTHESIS
  logic started_q;  // a start_i has been seen since reset (the size registers are set)
  logic sizes_ok_q;  // the sizes taken at the last start_i are W >= 2, H >= 1
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      started_q  <= 1'b0;
      sizes_ok_q <= 1'b0;
    end else if (start_i) begin
      started_q  <= 1'b1;
      sizes_ok_q <= width_i >= CoordWidth'(2) && height_i >= CoordWidth'(1);
    end
  end
  // A raster that is walked has W >= 2 and H >= 1 (an unused one may have any sizes).
  a_sizes: assert property (@(posedge clk_i) disable iff (!rst_ni)
      advance_i |-> (start_i ? width_i >= CoordWidth'(2) && height_i >= CoordWidth'(1)
                             : started_q && sizes_ok_q));
  a_x_p1: assert property (@(posedge clk_i) disable iff (!rst_ni) x_p1_q == x_q + 1'b1);
  // The flags are the plain comparisons with the sizes, and the position is inside them.
  a_flags: assert property (@(posedge clk_i) disable iff (!rst_ni)
      started_q && sizes_ok_q |->
          last_col_q == (x_q == w_m2_q + 1'b1) && last_row_q == (y_q == h_m2_q + 1'b1));
  a_inside: assert property (@(posedge clk_i) disable iff (!rst_ni)
      started_q && sizes_ok_q |-> 32'(x_q) < 32'(w_m2_q) + 2 && 32'(y_q) < 32'(h_m2_q) + 2);
`endif

endmodule
